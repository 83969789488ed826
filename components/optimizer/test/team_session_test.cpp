// Who optimises with whom: constraint versions, the coordinator's decision, the run graph.
#include "rendezvous/optimizer/team_session.h"

#include <gtest/gtest.h>

namespace rendezvous::optimizer {
namespace {

RelativePoseFactor Between(const Key& a, const Key& b) {
  RelativePoseFactor f;
  f.from = a;
  f.to = b;
  f.information = Matrix6::Identity();
  return f;
}

// Robot r's graph: two keyframes and an object, and constraints from its objects to others'.
PoseGraph RobotGraph(uint32_t r, const std::vector<std::pair<uint32_t, uint64_t>>& constraints) {
  PoseGraph g;
  g.AddVariable(Key::Pose(r, 0), Pose3());
  g.AddVariable(Key::Pose(r, 1), Pose3());
  g.AddVariable(Key::Object(r, 0), Pose3());
  g.AddFactor(Between(Key::Pose(r, 0), Key::Pose(r, 1)));
  g.AddFactor(Between(Key::Pose(r, 1), Key::Object(r, 0)));
  for (const auto& [other, index] : constraints) {
    const Key lo = Key::Object(std::min(r, other), r < other ? 0 : index);
    const Key hi = Key::Object(std::max(r, other), r < other ? index : 0);
    g.EnsureVariable(r == lo.robot_id ? hi : lo);
    g.AddFactor(Between(lo, hi));
  }
  return g;
}

TeamBeacon Beacon(uint32_t r, const PoseGraph& g, std::vector<uint32_t> links, double t = 0.0,
                  uint32_t version = 1) {
  TeamBeacon b;
  b.robot = r;
  b.t_s = t;
  b.links_up = links;
  b.constraints = ConstraintVersions(g, r);
  b.graph_version = version;
  return b;
}

TEST(ConstraintVersions, BothEndsOfTheSameSetAgree) {
  const PoseGraph g0 = RobotGraph(0, {{1, 0}, {2, 0}});
  const PoseGraph g1 = RobotGraph(1, {{0, 0}});
  const auto v0 = ConstraintVersions(g0, 0), v1 = ConstraintVersions(g1, 1);
  ASSERT_EQ(v0.size(), 2u);
  ASSERT_EQ(v1.size(), 1u);
  EXPECT_EQ(v0[0].b, 1u);
  EXPECT_EQ(v0[0].count, 1u);
  EXPECT_EQ(v0[0].hash, v1[0].hash);
  // Another set (another object of robot 1) hashes differently.
  const PoseGraph g1b = RobotGraph(1, {{0, 5}});
  EXPECT_NE(ConstraintVersions(g1b, 1)[0].hash, v1[0].hash);
}

TEST(TeamCoordinator, LowestIdOfALinkedConstrainedTeamCallsOnceUntilSomethingChanges) {
  const PoseGraph g0 = RobotGraph(0, {{1, 0}}), g1 = RobotGraph(1, {{0, 0}, {2, 0}}),
                  g2 = RobotGraph(2, {{1, 0}});
  std::map<uint32_t, TeamBeacon> peers = {{1, Beacon(1, g1, {0, 2})}, {2, Beacon(2, g2, {0, 1})}};
  TeamCoordinator c0(0, {});
  auto call = c0.Decide(Beacon(0, g0, {1, 2}), peers, 1.0);
  ASSERT_TRUE(call) << c0.why_not();
  EXPECT_EQ(call->team, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(call->order.front(), 0u);
  EXPECT_EQ(call->pairs.size(), 2u);
  EXPECT_FALSE(call->warm) << "nobody has an estimate yet: the two stages";
  EXPECT_FALSE(c0.Decide(Beacon(0, g0, {1, 2}), peers, 2.0)) << "nothing changed";
  peers[2].graph_version = 2;    // robot 2 mapped more
  peers[2].has_estimate = true;  // and was in a team before
  call = c0.Decide(Beacon(0, g0, {1, 2}), peers, 3.0);
  ASSERT_TRUE(call);
  EXPECT_TRUE(call->warm);
  TeamSessionParams cold;
  cold.warm_start = false;
  TeamCoordinator c0_cold(0, cold);
  EXPECT_FALSE(c0_cold.Decide(Beacon(0, g0, {1, 2}), peers, 3.0)->warm);
  // Robot 1 is not the coordinator of that team.
  TeamCoordinator c1(1, {});
  std::map<uint32_t, TeamBeacon> peers1 = {{0, Beacon(0, g0, {1, 2})}, {2, Beacon(2, g2, {0, 1})}};
  EXPECT_FALSE(c1.Decide(Beacon(1, g1, {0, 2}), peers1, 1.0));
}

TEST(TeamCoordinator, WaitsForConstraintsInFlightAndLeavesOutRobotsOutOfRange) {
  const PoseGraph g0 = RobotGraph(0, {{1, 0}}), g1_old = RobotGraph(1, {});
  TeamCoordinator c0(0, {});
  std::map<uint32_t, TeamBeacon> peers = {{1, Beacon(1, g1_old, {0})}};
  EXPECT_FALSE(c0.Decide(Beacon(0, g0, {1}), peers, 1.0));
  EXPECT_NE(c0.why_not().find("not the same at both ends"), std::string::npos) << c0.why_not();
  // Robot 2 shares constraints with 1 but is not in range of 0: the team is {0, 1}.
  const PoseGraph g1 = RobotGraph(1, {{0, 0}, {2, 0}}), g2 = RobotGraph(2, {{1, 0}});
  peers = {{1, Beacon(1, g1, {0, 2})}, {2, Beacon(2, g2, {1})}};
  auto call = c0.Decide(Beacon(0, g0, {1}), peers, 2.0);
  ASSERT_TRUE(call) << c0.why_not();
  EXPECT_EQ(call->team, (std::vector<uint32_t>{0, 1}));
  // A stale beacon does not count.
  TeamCoordinator fresh(0, {});
  EXPECT_FALSE(fresh.Decide(Beacon(0, g0, {1}), peers, 100.0));
}

TEST(RunGraph, KeepsOwnFactorsAndConstraintsToTheTeamOnly) {
  const PoseGraph g1 = RobotGraph(1, {{0, 0}, {2, 0}});
  const PoseGraph r = RunGraph(g1, 1, {0, 1});
  EXPECT_EQ(r.NumInterRobotFactors(), 1u);
  EXPECT_TRUE(r.HasVariable(Key::Object(0, 0)));
  EXPECT_FALSE(r.HasVariable(Key::Object(2, 0)));
  TeamRunCall call;
  call.team = {0, 1};
  call.pairs = ConstraintVersions(RobotGraph(0, {{1, 0}}), 0);
  std::string why;
  EXPECT_TRUE(HoldsCallPairs(g1, 1, call, &why)) << why;
  call.pairs[0].count = 2;
  EXPECT_FALSE(HoldsCallPairs(g1, 1, call, &why));
}

TEST(WarmStart, EarlierEstimateWhereThereIsOneAndNewKeyframesCarriedByOdometry) {
  PoseGraph local;
  for (uint64_t k = 0; k < 3; ++k)
    local.AddVariable(Key::Pose(4, k),
                      Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(k, 0, 0)));
  local.AddVariable(Key::Object(4, 0),
                    Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(2, 1, 0)));
  local.AddVariable(Key::Object(7, 3), Pose3());  // another robot's: not ours to start
  // The team estimate of keyframes 0 and 1 (in the team's frame: shifted by 10 in y).
  const Pose3 shift(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 10, 0));
  std::map<Key, Pose3> estimate = {{Key::Pose(4, 0), shift * local.Estimate(0)},
                                   {Key::Pose(4, 1), shift * local.Estimate(1)}};
  const auto warm = WarmStart(local, 4, estimate);
  ASSERT_EQ(warm.size(), 4u);
  EXPECT_FALSE(warm.count(Key::Object(7, 3)));
  EXPECT_TRUE(warm.at(Key::Pose(4, 2)).t.isApprox(Eigen::Vector3d(2, 10, 0)));
  EXPECT_TRUE(warm.at(Key::Object(4, 0)).t.isApprox(Eigen::Vector3d(2, 11, 0)));
  // Nothing earlier: the robot's own frame.
  EXPECT_TRUE(WarmStart(local, 4, {}).at(Key::Pose(4, 2)).t.isApprox(Eigen::Vector3d(2, 0, 0)));
}

}  // namespace
}  // namespace rendezvous::optimizer
