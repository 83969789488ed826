#include "rendezvous/simulator/grid_world.h"

#include <gtest/gtest.h>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::simulator {
namespace {

TEST(GridWorldParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(GridWorldParams().IsValid(&why)) << why;
}

TEST(GridWorld, HasEveryRobotAndInterRobotEdges) {
  GridWorldParams p;
  const GridWorld w = MakeGridWorld(p);
  EXPECT_EQ(w.graph.NumVariables(), p.num_robots * p.side * p.side * p.side);
  EXPECT_EQ(w.graph.RobotIds().size(), p.num_robots);
  EXPECT_GT(w.graph.NumInterRobotFactors(), 0u);
  EXPECT_EQ(w.ground_truth.size(), w.graph.NumVariables());
}

TEST(GridWorld, IsDeterministicInTheSeed) {
  GridWorldParams p;
  const GridWorld a = MakeGridWorld(p), b = MakeGridWorld(p);
  ASSERT_EQ(a.graph.NumFactors(), b.graph.NumFactors());
  for (size_t k = 0; k < a.graph.NumFactors(); ++k) {
    EXPECT_EQ(a.graph.factors()[k].T_from_to.t, b.graph.factors()[k].T_from_to.t);
  }
  p.seed = 2;
  const GridWorld c = MakeGridWorld(p);
  EXPECT_NE(a.graph.factors()[0].T_from_to.t, c.graph.factors()[0].T_from_to.t);
}

TEST(GridWorld, InvalidParamsNameTheField) {
  GridWorldParams p;
  p.side = 1;
  try {
    MakeGridWorld(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("side"), std::string::npos);
  }
}

}  // namespace
}  // namespace rendezvous::simulator
