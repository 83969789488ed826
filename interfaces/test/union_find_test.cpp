#include "rendezvous/interfaces/union_find.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace rendezvous {
namespace {

TEST(UnionFind, StartsAsSingletons) {
  UnionFind uf(4);
  EXPECT_EQ(uf.size(), 4u);
  EXPECT_EQ(uf.NumSets(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(uf.Find(i), i);
    EXPECT_EQ(uf.SetSize(i), 1u);
  }
  EXPECT_EQ(uf.Labels(), (std::vector<int>{0, 1, 2, 3}));
}

TEST(UnionFind, UnionJoinsOnceAndCountsSets) {
  UnionFind uf(5);
  EXPECT_TRUE(uf.Union(0, 3));
  EXPECT_TRUE(uf.Union(3, 4));
  EXPECT_FALSE(uf.Union(4, 0));
  EXPECT_EQ(uf.NumSets(), 3u);
  EXPECT_TRUE(uf.Connected(0, 4));
  EXPECT_FALSE(uf.Connected(0, 1));
  EXPECT_EQ(uf.SetSize(4), 3u);
  EXPECT_EQ(uf.SetSize(2), 1u);
}

TEST(UnionFind, LabelsAndGroupsFollowLowestElement) {
  UnionFind uf(6);
  uf.Union(5, 1);
  uf.Union(4, 2);
  uf.Union(2, 0);
  EXPECT_EQ(uf.Labels(), (std::vector<int>{0, 1, 0, 2, 0, 1}));
  const std::vector<std::vector<size_t>> groups = uf.Groups();
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0], (std::vector<size_t>{0, 2, 4}));
  EXPECT_EQ(groups[1], (std::vector<size_t>{1, 5}));
  EXPECT_EQ(groups[2], (std::vector<size_t>{3}));
}

TEST(UnionFind, EmptyHasNoSets) {
  UnionFind uf(0);
  EXPECT_EQ(uf.NumSets(), 0u);
  EXPECT_TRUE(uf.Labels().empty());
  EXPECT_TRUE(uf.Groups().empty());
}

// Against a brute-force labelling (flood fill over the links) on random link sets.
TEST(UnionFind, MatchesFloodFillOnRandomLinks) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const size_t n = 1 + rng() % 40;
    std::vector<std::pair<size_t, size_t>> links(rng() % (2 * n));
    for (auto& l : links) l = {rng() % n, rng() % n};
    UnionFind uf(n);
    for (auto [a, b] : links) uf.Union(a, b);

    std::vector<int> expected(n, -1);
    int next = 0;
    for (size_t s = 0; s < n; ++s) {
      if (expected[s] >= 0) continue;
      expected[s] = next;
      for (bool grew = true; grew;) {
        grew = false;
        for (auto [a, b] : links) {
          if ((expected[a] == next) != (expected[b] == next)) {
            expected[a] = expected[b] = next;
            grew = true;
          }
        }
      }
      ++next;
    }
    EXPECT_EQ(uf.Labels(), expected);
    EXPECT_EQ(uf.NumSets(), static_cast<size_t>(next));
  }
}

TEST(UnionFindDeathTest, FindOutOfRangeAborts) {
  UnionFind uf(2);
  EXPECT_DEATH(uf.Find(2), "element 2 of 2");
}

}  // namespace
}  // namespace rendezvous
