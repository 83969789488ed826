// LandmarkMapper on the simulator's object world (ground-truth object poses with noise).
#include <gtest/gtest.h>

#include <set>

#include "rendezvous/object_slam/landmark_mapper.h"
#include "sim_fixture.h"

namespace rendezvous::object_slam {
namespace {

TEST(LandmarkMapperOnSimulatedWorld, OneLandmarkPerObjectSeen) {
  const auto& w = testing::World();
  for (size_t r = 0; r < w.robots.size(); ++r) {
    std::map<uint64_t, int64_t> truth;
    LandmarkMapper m = testing::BuildMap(w, r, 7 + r, &truth);
    // Re-sighted objects close loops: the optimised local map (the fixture optimises as it
    // goes) is within the odometry's drift.
    std::set<int64_t> seen_twice;
    std::map<int64_t, int> count;
    for (const auto& kf : w.robots[r].keyframes) {
      for (const auto& d : kf.detections) {
        if (d.object_id >= 0 && ++count[d.object_id] >= 2) seen_twice.insert(d.object_id);
      }
    }
    std::set<int64_t> mapped;
    for (const auto& l : m.ConfirmedLandmarks()) {
      EXPECT_TRUE(mapped.insert(truth.at(l.index)).second)
          << "robot " << r << ": object mapped twice";
      // In the odometry frame (the first keyframe), within the drift of the odometry.
      const auto& obj = w.objects[truth.at(l.index)];
      const Pose3 T_truth = w.robots[r].T_world_robot[0].Inverse() * obj.T_world_object;
      EXPECT_LT((l.T_odom_object.t - T_truth.t).norm(), 1.0)
          << "robot " << r << " landmark " << l.index;
    }
    EXPECT_EQ(mapped, seen_twice) << "robot " << r;
  }
}

TEST(LandmarkMapperOnSimulatedWorld, GraphHasOdometryAndObjectFactors) {
  const auto& w = testing::World();
  const LandmarkMapper m = testing::BuildMap(w, 0, 1);
  const PoseGraph g = m.Graph();
  EXPECT_EQ(g.NumVariables(), m.num_keyframes() + m.ConfirmedLandmarks().size());
  size_t object_factors = 0;
  for (const auto& f : g.factors()) {
    object_factors += f.to.kind == KeyKind::kObject;
    EXPECT_TRUE(std::isfinite(f.kappa) && f.kappa > 0);
    EXPECT_TRUE(std::isfinite(f.tau) && f.tau > 0);
  }
  EXPECT_EQ(g.NumFactors(), m.num_keyframes() - 1 + object_factors);
  EXPECT_GT(object_factors, 10u);
}

}  // namespace
}  // namespace rendezvous::object_slam
