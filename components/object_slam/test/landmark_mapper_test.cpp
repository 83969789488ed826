#include "rendezvous/object_slam/landmark_mapper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "rendezvous/interfaces/errors.h"
#include "synthetic_fixture.h"

namespace rendezvous::object_slam {
namespace {

// A robot drives along x in 1 m keyframes and sees every object within 3.5 m, each sighting
// of a symmetric class returned as another element of its group (as a model aligner would).
LandmarkMapper DriveBy(std::map<uint64_t, int>* object_of_landmark, std::map<int, int>* sightings) {
  const auto objects = testing::SyntheticObjects();
  LandmarkMapper m(0, testing::SyntheticClasses());
  const Pose3 step(Matrix3::Identity(), Eigen::Vector3d(1, 0, 0));
  for (uint64_t k = 0; k < 12; ++k) {
    const Matrix6 information = k == 0 ? Matrix6(Matrix6::Zero()) : Matrix6(Matrix6::Identity() * 1e4);
    m.AddKeyframe(k, k == 0 ? Pose3() : step, information);
    const Pose3 T_world_robot(Matrix3::Identity(), Eigen::Vector3d(static_cast<double>(k), 0, 0));
    for (size_t i = 0; i < objects.size(); ++i) {
      ObjectObservation o;
      o.keyframe = k;
      o.class_id = objects[i].class_id;
      o.T_robot_object = T_world_robot.Inverse() * objects[i].T_world_object;
      if (o.T_robot_object.t.head<2>().norm() > 3.5) continue;
      const int order = testing::SyntheticClasses()[o.class_id].symmetry.order;
      if (order != 1) o.T_robot_object.R = o.T_robot_object.R * Rz(order == 0 ? 0.7 * k : M_PI * (k % 2));
      o.information = Matrix6::Identity() * 400.0;
      (*object_of_landmark)[m.AddObservation(o)] = static_cast<int>(i);
      ++(*sightings)[static_cast<int>(i)];
    }
    if (k % 5 == 4) m.Optimize();
  }
  m.Optimize();
  return m;
}

TEST(LandmarkMapper, OneLandmarkPerObjectSeenTwiceAtItsPose) {
  std::map<uint64_t, int> object_of;
  std::map<int, int> sightings;
  const LandmarkMapper m = DriveBy(&object_of, &sightings);
  const auto objects = testing::SyntheticObjects();
  std::set<int> seen_twice, mapped;
  for (const auto& [i, n] : sightings) {
    if (n >= 2) seen_twice.insert(i);
  }
  ASSERT_GE(seen_twice.size(), 5u);  // the fixture sees most objects more than once
  for (const auto& l : m.ConfirmedLandmarks()) {
    const int i = object_of.at(l.index);
    EXPECT_TRUE(mapped.insert(i).second) << "object " << i << " mapped twice";
    // Exact odometry: the odometry frame is the world frame.
    EXPECT_LT((l.T_odom_object.t - objects[i].T_world_object.t).norm(), 1e-6) << "object " << i;
    EXPECT_EQ(l.class_id, objects[i].class_id);
  }
  EXPECT_EQ(mapped, seen_twice);
}

TEST(LandmarkMapper, GraphHasOdometryAndObjectFactors) {
  std::map<uint64_t, int> object_of;
  std::map<int, int> sightings;
  const LandmarkMapper m = DriveBy(&object_of, &sightings);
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

TEST(LandmarkMapper, RejectsBadInput) {
  LandmarkMapper m(0, {{"box", Eigen::Vector3d::Ones(), {2}}});
  EXPECT_THROW(m.AddKeyframe(1, Pose3(), Matrix6::Identity()), std::invalid_argument);
  m.AddKeyframe(0, Pose3(), Matrix6::Identity());
  Pose3 nan;
  nan.t.x() = std::nan("");
  EXPECT_THROW(m.AddKeyframe(1, nan, Matrix6::Identity()), std::invalid_argument);
  ObjectObservation o;
  o.keyframe = 5;
  EXPECT_THROW(m.AddObservation(o), std::invalid_argument);
  o.keyframe = 0;
  o.class_id = 3;
  EXPECT_THROW(m.AddObservation(o), std::invalid_argument);
  o.class_id = 0;
  o.T_robot_object.t.y() = std::nan("");
  EXPECT_THROW(m.AddObservation(o), std::invalid_argument);
  MapperParams bad;
  bad.min_observations = 0;
  EXPECT_THROW(LandmarkMapper(0, {}, bad), rendezvous::ConfigError);
}

}  // namespace
}  // namespace rendezvous::object_slam
