#include "rendezvous/optimizer/dgs.h"

#include <gtest/gtest.h>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/dgs_node.h"
#include "rendezvous/simulator/grid_world.h"
#include "rendezvous/test_support/data.h"

namespace rendezvous::optimizer {
namespace {

double Optimum(const PoseGraph& g) {
  auto poses = ChordalInitialization(g);
  return SolveCentralized(g, &poses).final_cost;
}

TEST(DgsParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(DgsParams().IsValid(&why)) << why;
  DgsParams bad;
  bad.sor_gamma = 2.5;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("sor_gamma"), std::string::npos);
}

TEST(Dgs, TwoStagesMatchCentralizedTwoStage) {
  const PoseGraph g = simulator::GridGraph(4, 4, 3);
  std::vector<Pose3> poses;
  DgsParams p;
  p.rotation_tolerance = p.pose_tolerance = 1e-7;
  p.max_iterations = 5000;
  const DgsSummary s = RunDistributedGaussSeidel(g, p, &poses);
  EXPECT_TRUE(s.converged) << s.message;
  const double reference = ChordalCost(g, TwoStageCentralized(g));
  EXPECT_NEAR(s.two_stage_cost, reference, 1e-6 * reference);
}

// Object landmarks share index numbers with poses (Object(r, 0) and Pose(r, 0)); separator
// messages must keep them apart, and the anchor must be a pose.
TEST(Dgs, ObjectLandmarksAsSeparators) {
  PoseGraph g = simulator::GridGraph(2, 4, 3);
  const PoseGraph grid = g;
  // Each robot observes one object of its own from its first poses; the two objects are the
  // same physical one (an object-object inter-robot factor).
  const Pose3 T_world_object(Eigen::Matrix3d(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())),
                             Eigen::Vector3d(1, 2, 0.5));
  std::vector<Pose3> truth_poses = ChordalInitialization(grid);
  SolveCentralized(grid, &truth_poses);
  for (uint32_t r = 0; r < 2; ++r) {
    g.AddVariable(Key::Object(r, 0), Pose3());
    for (uint64_t k = 0; k < 3; ++k) {
      RelativePoseFactor f;
      f.from = Key::Pose(r, k);
      f.to = Key::Object(r, 0);
      f.T_from_to = truth_poses[grid.IndexOf(f.from)].Inverse() * T_world_object;
      f.information = Matrix6::Identity() * 100.0;
      f.ComputeIsotropicWeights();
      g.AddFactor(f);
    }
  }
  RelativePoseFactor oo;
  oo.from = Key::Object(0, 0);
  oo.to = Key::Object(1, 0);
  oo.information = Matrix6::Identity() * 100.0;
  oo.ComputeIsotropicWeights();
  g.AddFactor(oo);
  EXPECT_EQ(TeamAnchor(g), Key::Pose(0, 0));
  DgsParams p;
  p.rotation_tolerance = p.pose_tolerance = 1e-7;
  p.max_iterations = 5000;
  std::vector<Pose3> poses;
  const DgsSummary s = RunDistributedGaussSeidel(g, p, &poses);
  EXPECT_TRUE(s.converged) << s.message;
  const double reference = ChordalCost(g, TwoStageCentralized(g));
  EXPECT_NEAR(s.two_stage_cost, reference, 1e-6 * reference);
  EXPECT_EQ(KeyOfSeparatorIndex(3, SeparatorIndexOfKey(Key::Object(3, 7))), Key::Object(3, 7));
  EXPECT_EQ(KeyOfSeparatorIndex(3, SeparatorIndexOfKey(Key::Pose(3, 7))), Key::Pose(3, 7));
}

TEST(Dgs, GaussNewtonPassesApproachTheOptimum) {
  // Beyond the paper's single Gauss-Newton pass: each pass relinearizes, so the two-stage gap
  // to the optimum of the same objective shrinks.
  const PoseGraph g = simulator::GridGraph(4, 4, 3);
  const double optimum = Optimum(g);
  DgsParams p;
  p.rotation_tolerance = p.pose_tolerance = 1e-6;
  std::vector<Pose3> poses;
  const double one = RunDistributedGaussSeidel(g, p, &poses).two_stage_cost;
  p.pose_passes = 4;
  const double four = RunDistributedGaussSeidel(g, p, &poses).two_stage_cost;
  EXPECT_LE(four, one * (1 + 1e-9));
  EXPECT_LT(four - optimum, 1e-4 * optimum)
      << "one pass " << one << ", four " << four << ", optimum " << optimum;
  p.pose_passes = 0;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("pose_passes"), std::string::npos);
}

TEST(Dgs, JacobiAndGaussSeidelBothConverge) {
  const PoseGraph g = simulator::GridGraph(3, 4, 3);
  const double reference = ChordalCost(g, TwoStageCentralized(g));
  for (DgsOrder order : {DgsOrder::kGaussSeidel, DgsOrder::kJacobi}) {
    std::vector<Pose3> poses;
    DgsParams p;
    p.order = order;
    p.rotation_tolerance = p.pose_tolerance = 1e-7;
    p.max_iterations = 5000;
    const DgsSummary s = RunDistributedGaussSeidel(g, p, &poses);
    EXPECT_TRUE(s.converged) << s.message;
    EXPECT_NEAR(s.two_stage_cost, reference, 1e-5 * reference);
  }
}

TEST(Dgs, FlaggedInitializationCutsIterations) {
  const PoseGraph g = simulator::GridGraph(4, 4, 3);
  std::vector<Pose3> poses;
  DgsParams p;
  const DgsSummary flagged = RunDistributedGaussSeidel(g, p, &poses);
  p.flagged_init = false;
  const DgsSummary plain = RunDistributedGaussSeidel(g, p, &poses);
  EXPECT_LT(flagged.rotation_iterations + flagged.pose_iterations,
            plain.rotation_iterations + plain.pose_iterations);
}

TEST(Dgs, RefinementReachesCentralizedOptimum) {
  const PoseGraph g = simulator::GridGraph(4, 4, 3);
  std::vector<Pose3> poses;
  DgsParams p;
  p.refine = true;
  const DgsSummary s = RunDistributedGaussSeidel(g, p, &poses);
  EXPECT_TRUE(s.converged) << s.message;
  const double optimum = Optimum(g);
  EXPECT_NEAR(s.final_cost, optimum, 1e-8 * optimum);
  EXPECT_LT(s.final_cost, s.two_stage_cost);
}

TEST(Dgs, CountsMessagesAndBytes) {
  const PoseGraph g = simulator::GridGraph(2, 4, 3);
  std::vector<Pose3> poses;
  const DgsSummary s = RunDistributedGaussSeidel(g, DgsParams(), &poses);
  EXPECT_GT(s.messages, 0u);
  EXPECT_GT(s.bytes_sent, s.payload_min_bytes);
  EXPECT_LT(double(s.bytes_sent) / s.payload_min_bytes, 1.2);
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_GT(s.robots[0].separators, 0u);
}

TEST(Dgs, RobotWithoutInterRobotEdgeIsNamed) {
  PoseGraph g = simulator::GridGraph(2, 4, 3);
  // A third robot linked to nobody else.
  RelativePoseFactor f;
  f.from = Key::Pose(7, 0);
  f.to = Key::Pose(7, 1);
  g.AddFactor(f);
  std::vector<Pose3> poses;
  try {
    RunDistributedGaussSeidel(g, DgsParams(), &poses);
    FAIL() << "expected ProblemError";
  } catch (const ProblemError& e) {
    // The team is disconnected, which the connectivity check reports first.
    EXPECT_NE(std::string(e.what()).find("disconnected"), std::string::npos) << e.what();
  }
}

TEST(Dgs, TeamWithoutInterRobotEdgesIsRejected) {
  // Two robots without any edge between them: a clear ProblemError, not a hang.
  PoseGraph g;
  RelativePoseFactor f;
  f.from = Key::Pose(0, 0);
  f.to = Key::Pose(0, 1);
  g.AddFactor(f);
  f.from = Key::Pose(1, 0);
  f.to = Key::Pose(1, 1);
  g.AddFactor(f);
  std::vector<Pose3> poses;
  EXPECT_THROW(RunDistributedGaussSeidel(g, DgsParams(), &poses), ProblemError);
}

struct DmSet {
  const char* folder;
  double f_star;
};

class DistributedMapperSets : public ::testing::TestWithParam<DmSet> {};

// distributed-mapper's multi-robot grids: the distributed two-stage result within 1% of the
// centralized two-stage, with few iterations thanks to flagged initialisation.
TEST_P(DistributedMapperSets, TwoStageMatchesCentralizedAndRefinementReachesFStar) {
  const std::string rel = std::string("multi_robot/distributed_mapper/") + GetParam().folder;
  RENDEZVOUS_REQUIRE_DATA(rel);
  const PoseGraph g = LoadGraph(DataPath(rel));
  std::vector<Pose3> poses;
  // distributed-mapper's defaults (change thresholds 0.1): its iteration counts (2-8 rotation,
  // 3-8 pose on these sets), within 3% of the centralized two-stage cost.
  const DgsSummary s = RunDistributedGaussSeidel(g, DgsParams(), &poses);
  const double reference = ChordalCost(g, TwoStageCentralized(g));
  EXPECT_NEAR(s.two_stage_cost, reference, 0.03 * reference);
  EXPECT_LE(s.rotation_iterations, 8);
  EXPECT_LE(s.pose_iterations, 8);
  // Tighter pose-stage threshold: within 0.2%.
  DgsParams tight;
  tight.pose_tolerance = 1e-3;
  const DgsSummary t = RunDistributedGaussSeidel(g, tight, &poses);
  EXPECT_NEAR(t.two_stage_cost, reference, 0.002 * reference);
  DgsParams refine;
  refine.refine = true;
  const DgsSummary r = RunDistributedGaussSeidel(g, refine, &poses);
  EXPECT_LT((r.final_cost - GetParam().f_star) / GetParam().f_star, 1e-5) << r.final_cost;
}

INSTANTIATE_TEST_SUITE_P(Sets, DistributedMapperSets,
                         ::testing::Values(DmSet{"example_2robots", 0.9856413042},
                                           DmSet{"example_4robots", 5.549197088},
                                           DmSet{"example_9robots", 10.26274408},
                                           DmSet{"example_16robots", 16.65360231}),
                         [](const auto& info) { return std::string(info.param.folder); });

}  // namespace
}  // namespace rendezvous::optimizer
