#include "rendezvous/object_slam/local_maps.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/so3.h"
#include "rendezvous/object_slam/local_map_messages.h"
#include "synthetic_fixture.h"

namespace rendezvous::object_slam {
namespace {

std::vector<YawSymmetry> LocalSymmetries() {
  std::vector<YawSymmetry> s;
  for (const auto& c : testing::SyntheticClasses()) s.push_back(c.symmetry);
  return s;
}

// A robot that drives along y = 0 past the synthetic objects (from x0 towards x1, one keyframe
// every 0.5 m) with exact odometry and measures every object within 4 m with a little noise.
struct Drive {
  LandmarkMapper mapper;
  std::vector<Pose3> T_world_node;
};

Drive DriveAlong(uint32_t robot, double x0, double x1, uint64_t seed) {
  Drive d{LandmarkMapper(robot, testing::SyntheticClasses()), {}};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> t_noise(0, 0.01), r_noise(0, 0.005);
  const double heading = x1 > x0 ? 0.0 : M_PI;
  const int n = static_cast<int>(std::abs(x1 - x0) / 0.5) + 1;
  Matrix6 info = Matrix6::Identity();
  info.topLeftCorner<3, 3>() *= 1.0 / (0.01 * 0.01);
  info.bottomRightCorner<3, 3>() *= 1.0 / (0.005 * 0.005);
  for (int k = 0; k < n; ++k) {
    const double x = x0 + (x1 > x0 ? 0.5 : -0.5) * k;
    d.T_world_node.push_back(Pose3(Rz(heading), Eigen::Vector3d(x, 0, 0)));
    const Pose3 odo = k == 0 ? Pose3() : d.T_world_node[k - 1].Inverse() * d.T_world_node[k];
    d.mapper.AddKeyframe(static_cast<uint64_t>(k), odo, 1e4 * Matrix6::Identity());
    for (const auto& o : testing::SyntheticObjects()) {
      Pose3 T_node_object = d.T_world_node[k].Inverse() * o.T_world_object;
      if (T_node_object.t.norm() > 4.0) continue;
      T_node_object.t += Eigen::Vector3d(t_noise(rng), t_noise(rng), t_noise(rng));
      T_node_object.R =
          T_node_object.R * so3::Exp(Eigen::Vector3d(r_noise(rng), r_noise(rng), r_noise(rng)));
      ObjectObservation obs;
      obs.keyframe = static_cast<uint64_t>(k);
      obs.class_id = o.class_id;
      obs.T_robot_object = T_node_object;
      obs.information = info;
      d.mapper.AddObservation(obs);
    }
  }
  d.mapper.Optimize();
  return d;
}

// Two robots drive past the same objects in opposite directions; their local maps share most
// objects. Pairs of different chairs, table flips and the like are wrong candidates: the
// alignment keeps only edges that agree with the true relative poses.
TEST(LocalMaps, AlignsTwoRobotsThroughTheObjectsBothMeasured) {
  const Drive a = DriveAlong(0, 0.0, 11.0, 1);
  const Drive b = DriveAlong(1, 11.0, 0.0, 2);
  LocalMapExchangeParams params;
  const SensedLocalMap la = LastNodes(a.mapper, params.nodes);
  const SensedLocalMap lb = LastNodes(b.mapper, params.nodes);
  ASSERT_EQ(la.map.nodes.size(), 20u);
  EXPECT_EQ(la.map.nodes.front().index, a.mapper.num_keyframes() - 20);
  EXPECT_EQ(la.map.nodes.back().covariance.norm(), 0.0);  // the newest node is the reference
  EXPECT_GT(la.map.nodes.front().covariance.norm(), 0.0);
  EXPECT_FALSE(la.objects.empty());

  const auto candidates = MeasurementCandidates(la, lb, LocalSymmetries(), params);
  size_t wrong = 0;
  for (const auto& [source, e] : candidates) {
    const Pose3 truth = a.T_world_node[e.a].Inverse() * b.T_world_node[e.b];
    wrong += (e.T_a_b.t - truth.t).norm() > 0.2;
  }
  ASSERT_GT(wrong, candidates.size() / 4) << "the scene must produce wrong candidates";

  LocalMapMatcher matcher(0, 1, LocalSymmetries(), params);
  const LocalMapMatcher::Update u = matcher.Align(la, lb);
  EXPECT_EQ(u.added, candidates.size());
  ASSERT_EQ(u.pool.alignment.termination, optimizer::LocalMapAlignmentTermination::kAligned)
      << u.pool.alignment.message;
  EXPECT_TRUE(u.edges_changed);
  std::printf("%zu candidates, %zu wrong, %zu inliers on %zu objects, %zu edges\n",
              candidates.size(), wrong, u.pool.inliers.size(), u.objects, matcher.edges().size());
  ASSERT_GE(matcher.edges().size(), 3u);
  for (const RelativePoseFactor& f : matcher.edges()) {
    EXPECT_EQ(f.from.robot_id, 0u);
    EXPECT_EQ(f.to.robot_id, 1u);
    EXPECT_EQ(f.from.kind, KeyKind::kPose);
    const Pose3 truth = a.T_world_node[f.from.index].Inverse() * b.T_world_node[f.to.index];
    EXPECT_LT((f.T_from_to.t - truth.t).norm(), 0.1) << f.from.ToString() << f.to.ToString();
    EXPECT_LT(so3::Log(f.T_from_to.R.transpose() * truth.R).norm(), 0.05);
  }
  // Each measurement in one edge at most.
  EXPECT_LE(matcher.edges().size(), la.objects.size());

  // The same maps again: nothing new to pool, the same edges.
  const auto edges = matcher.edges();
  const LocalMapMatcher::Update again = matcher.Align(la, lb);
  EXPECT_EQ(again.added, 0u);
  EXPECT_FALSE(again.edges_changed);
  EXPECT_EQ(matcher.edges().size(), edges.size());
  EXPECT_EQ(matcher.alignments_accepted(), 2u);
}

TEST(LocalMaps, UnrelatedMapsGiveNoEdges) {
  const Drive a = DriveAlong(0, 0.0, 11.0, 1);
  Drive b = DriveAlong(1, 11.0, 0.0, 2);
  SensedLocalMap lb = LastNodes(b.mapper, 20);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-4, 4), yaw(-M_PI, M_PI);
  for (auto& o : lb.objects)
    o.T_node_object = Pose3(Rz(yaw(rng)), Eigen::Vector3d(u(rng), u(rng), 0.4));
  LocalMapMatcher matcher(0, 1, LocalSymmetries());
  const auto up = matcher.Align(LastNodes(a.mapper, 20), lb);
  EXPECT_NE(up.pool.alignment.termination, optimizer::LocalMapAlignmentTermination::kAligned);
  EXPECT_TRUE(matcher.edges().empty());
  EXPECT_EQ(matcher.alignments_rejected(), 1u);
}

TEST(LocalMaps, ParamsNameTheirFields) {
  EXPECT_EQ(LocalMapExchangeParams::FromParams(ParamNode::Parse("nodes: 8\n")).nodes, 8);
  EXPECT_EQ(LocalMapExchangeParams::FromParams(ParamNode::Parse("alignment:\n  min_inliers: 5\n"))
                .alignment.min_inliers,
            5);
  EXPECT_THROW(LocalMapExchangeParams::FromParams(ParamNode::Parse("nodez: 8\n")), ConfigError);
  try {
    LocalMapExchangeParams::FromParams(ParamNode::Parse("nodes: 1\n"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nodes"), std::string::npos) << e.what();
  }
}

TEST(LocalMapMessages, SplitsIntoEthernetFramesAndReassemblesInAnyOrder) {
  const Drive a = DriveAlong(4, 0.0, 11.0, 1);
  const SensedLocalMap map = LastNodes(a.mapper, 20);
  std::vector<LocalMapPart> parts = SplitLocalMap(map, 3, 77);
  ASSERT_GT(parts.size(), 3u);
  for (const auto& p : parts) {
    EXPECT_LE(EncodedSize(p), 1400u);
    EXPECT_EQ(p.parts, parts.size());
    EXPECT_EQ(p.from_robot, 4u);
  }
  std::reverse(parts.begin(), parts.end());
  LocalMapAssembler assembler;
  std::optional<SensedLocalMap> got;
  for (size_t i = 0; i < parts.size(); ++i) {
    got = assembler.Add(parts[i]);
    if (i + 1 < parts.size()) {
      EXPECT_FALSE(got);
      EXPECT_FALSE(assembler.Add(parts[i]));  // a duplicate changes nothing
    }
  }
  ASSERT_TRUE(got);
  ASSERT_EQ(got->map.nodes.size(), map.map.nodes.size());
  ASSERT_EQ(got->objects.size(), map.objects.size());
  for (size_t i = 0; i < map.objects.size(); ++i)
    EXPECT_EQ(got->objects[i].node, map.objects[i].node);
  EXPECT_EQ(assembler.latest_version(), 3u);
  EXPECT_FALSE(assembler.Add(SplitLocalMap(map, 2, 1)[0]));  // older than what it holds

  // Hostile: a measurement at a node the map does not have; a node twice.
  SensedLocalMap bad = map;
  bad.objects[0].node = 999;
  LocalMapAssembler b1;
  EXPECT_THROW(
      {
        for (const auto& p : SplitLocalMap(bad, 1, 0)) b1.Add(p);
      },
      ValueError);
  bad = map;
  bad.map.nodes.push_back(bad.map.nodes[0]);
  LocalMapAssembler b2;
  EXPECT_THROW(
      {
        for (const auto& p : SplitLocalMap(bad, 1, 0)) b2.Add(p);
      },
      ValueError);
  EXPECT_THROW(SplitLocalMap(map, 1, 0, 100), ValueError);
}

}  // namespace
}  // namespace rendezvous::object_slam
