// Outlier rejection in object missions: wrong inter-robot pose-pose constraints among right
// ones on the simulator's object world are rejected, and the rejection is scored against the
// simulator's truth.
#include "mission_robust.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "rendezvous/interfaces/se3.h"

namespace rendezvous::cli {
namespace {

RelativePoseFactor Edge(const Key& a, const Key& b, const Pose3& T, double info) {
  RelativePoseFactor f;
  f.from = a;
  f.to = b;
  f.T_from_to = T;
  f.information = Matrix6::Identity() * info;
  f.ComputeIsotropicWeights();
  return f;
}

TEST(MissionRobust, RejectsWrongInterRobotConstraintsAndScoresThemAgainstTheTruth) {
  simulator::ObjectWorldParams wp;
  wp.num_robots = 2;
  wp.seed = 3;
  const simulator::ObjectWorld world = simulator::MakeObjectWorld(wp);
  // Each robot's odometry chain (true relative poses with noise), estimates at dead reckoning.
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  PoseGraph g;
  for (uint32_t r = 0; r < 2; ++r) {
    const auto& T = world.robots[r].T_world_robot;
    Pose3 dead = T[0];
    g.AddVariable(Key::Pose(r, 0), dead);
    for (uint64_t k = 1; k < T.size(); ++k) {
      Vector6 d;
      for (int i = 0; i < 6; ++i) d[i] = n(rng) * (i < 3 ? 0.01 : 0.002);
      const Pose3 odo = (T[k - 1].Inverse() * T[k]) * se3::Exp(d);
      dead = dead * odo;
      g.AddVariable(Key::Pose(r, k), dead);
      g.AddFactor(Edge(Key::Pose(r, k - 1), Key::Pose(r, k), odo, 1e4));
    }
  }
  // Right inter-robot constraints every 10th keyframe, and 3 wrong ones (a look-alike place
  // 2 m away and turned by 0.5 rad).
  const auto& A = world.robots[0].T_world_robot;
  const auto& B = world.robots[1].T_world_robot;
  const size_t m = std::min(A.size(), B.size());
  size_t right = 0;
  for (size_t k = 0; k < m; k += 10, ++right)
    g.AddFactor(Edge(Key::Pose(0, k), Key::Pose(1, k), A[k].Inverse() * B[k], 100.0));
  Vector6 off;
  off << 2.0, 0.5, 0.0, 0.0, 0.0, 0.5;
  for (size_t k = 5; k < 35; k += 10)
    g.AddFactor(
        Edge(Key::Pose(0, k), Key::Pose(1, k), A[k].Inverse() * B[k] * se3::Exp(off), 100.0));
  ASSERT_GE(right, 4u);
  const size_t factors = g.NumFactors();

  ExperimentConfig cfg;
  cfg.robust = "pcm+gnc";
  const Json r = RejectMissionOutliers(cfg, world, {0, 0}, &g);
  const Json& t = r.at("robust_truth");
  EXPECT_EQ(t.at("right").get<size_t>(), right);
  EXPECT_EQ(t.at("wrong").get<size_t>(), 3u);
  EXPECT_EQ(t.at("rejected_wrong").get<size_t>(), 3u) << r.dump();
  EXPECT_EQ(t.at("rejected_right").get<size_t>(), 0u) << r.dump();
  EXPECT_DOUBLE_EQ(t.at("precision").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(t.at("recall").get<double>(), 1.0);
  EXPECT_EQ(r.at("rejected_count").get<size_t>(), 3u);
  EXPECT_EQ(g.NumFactors(), factors - 3);
  for (const auto& f : g.factors()) EXPECT_FALSE(WrongPoseEdge(f, world));
}

TEST(MissionRobust, ATeamOfOneIsLeftAlone) {
  simulator::ObjectWorldParams wp;
  wp.num_robots = 2;
  const simulator::ObjectWorld world = simulator::MakeObjectWorld(wp);
  PoseGraph g;
  g.AddVariable(Key::Pose(0, 0), Pose3());
  g.AddVariable(Key::Pose(0, 1), Pose3());
  g.AddFactor(Edge(Key::Pose(0, 0), Key::Pose(0, 1), Pose3(), 1.0));
  ExperimentConfig cfg;
  cfg.robust = "pcm+gnc";
  const Json r = RejectMissionOutliers(cfg, world, {0, 1}, &g);
  EXPECT_EQ(r.at("rejected_count").get<size_t>(), 0u);
  EXPECT_EQ(g.NumFactors(), 1u);
  EXPECT_TRUE(r.at("robust_truth").at("precision").is_null());
}

}  // namespace
}  // namespace rendezvous::cli
