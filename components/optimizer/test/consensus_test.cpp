#include "rendezvous/optimizer/consensus.h"

#include <gtest/gtest.h>

namespace rendezvous::optimizer {
namespace {

TEST(Consensus, KeepsTheLargestSetAndBreaksTiesByLowerCost) {
  // Hypothesis h is consistent with candidates 0..h-1 except for h = 3 and 4, which both explain
  // two at different costs.
  ConsensusSearch<int> search([](const int& h) {
    if (h == 3) return ConsensusSet{{0, 1}, 5.0};
    if (h == 4) return ConsensusSet{{0, 1}, 1.0};
    ConsensusSet s;
    for (int k = 0; k < h; ++k) s.inliers.push_back(k);
    return s;
  });
  EXPECT_FALSE(search.found());
  for (int h : {1, 3, 4, 0}) search.Consider(h);
  EXPECT_TRUE(search.found());
  EXPECT_EQ(search.best(), 4);
  EXPECT_EQ(search.best_set().inliers.size(), 2u);
  EXPECT_EQ(search.considered(), 4);
}

TEST(Consensus, FirstHypothesisIsKeptEvenWithoutInliers) {
  ConsensusSearch<int> search([](const int&) { return ConsensusSet{}; });
  search.Consider(7);
  search.Consider(8);
  EXPECT_TRUE(search.found());
  EXPECT_EQ(search.best(), 7);
  EXPECT_TRUE(search.best_set().inliers.empty());
}

}  // namespace
}  // namespace rendezvous::optimizer
