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
    const Matrix6 information =
        k == 0 ? Matrix6(Matrix6::Zero()) : Matrix6(Matrix6::Identity() * 1e4);
    m.AddKeyframe(k, k == 0 ? Pose3() : step, information);
    const Pose3 T_world_robot(Matrix3::Identity(), Eigen::Vector3d(static_cast<double>(k), 0, 0));
    for (size_t i = 0; i < objects.size(); ++i) {
      ObjectObservation o;
      o.keyframe = k;
      o.class_id = objects[i].class_id;
      o.T_robot_object = T_world_robot.Inverse() * objects[i].T_world_object;
      if (o.T_robot_object.t.head<2>().norm() > 3.5) continue;
      const int order = testing::SyntheticClasses()[o.class_id].symmetry.order;
      if (order != 1)
        o.T_robot_object.R = o.T_robot_object.R * Rz(order == 0 ? 0.7 * k : M_PI * (k % 2));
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

// The same drive with odometry and sightings off by a few centimetres and degrees, not
// optimised: the first Gauss-Newton step still has much to do.
LandmarkMapper NoisyDriveBy(const MapperParams& params) {
  const auto objects = testing::SyntheticObjects();
  LandmarkMapper m(0, testing::SyntheticClasses(), params);
  for (uint64_t k = 0; k < 12; ++k) {
    const double x = static_cast<double>(k);
    const Pose3 step(Rz(0.03 * std::sin(3 * x)),
                     Eigen::Vector3d(1 + 0.05 * std::sin(x), 0.04 * std::cos(x), 0));
    m.AddKeyframe(k, k == 0 ? Pose3() : step,
                  k == 0 ? Matrix6(Matrix6::Zero()) : Matrix6(Matrix6::Identity() * 1e4));
    // The truth moves 1 m along x per keyframe: the odometry above is off.
    const Pose3 T_world_robot(Matrix3::Identity(), Eigen::Vector3d(x, 0, 0));
    for (size_t i = 0; i < objects.size(); ++i) {
      ObjectObservation o;
      o.keyframe = k;
      o.class_id = objects[i].class_id;
      o.T_robot_object = T_world_robot.Inverse() * objects[i].T_world_object;
      if (o.T_robot_object.t.head<2>().norm() > 3.5) continue;
      o.T_robot_object.t += 0.05 * Eigen::Vector3d(std::sin(x + i), std::cos(x * i), 0);
      o.T_robot_object.R = o.T_robot_object.R * Rz(0.05 * std::cos(x + 2.0 * i));
      o.information = Matrix6::Identity() * 400.0;
      m.AddObservation(o);
    }
  }
  return m;
}

TEST(LandmarkMapper, OptimizeReportsConvergenceOnAnEasyProblem) {
  std::map<uint64_t, int> object_of;
  std::map<int, int> sightings;
  LandmarkMapper m = DriveBy(&object_of, &sightings);  // exact, and optimised already
  const optimizer::Summary s = m.Optimize();
  EXPECT_EQ(s.termination, optimizer::TerminationType::kConvergence) << s.message;
  EXPECT_TRUE(s.converged());
  EXPECT_FALSE(s.message.empty());
  EXPECT_LE(s.iterations, MapperParams().solver_max_iterations);
  EXPECT_LE(s.final_cost, s.initial_cost);
  EXPECT_GE(s.wall_time_s, 0.0);
  // No factor yet: nothing to optimise, which is convergence too.
  LandmarkMapper empty(0, testing::SyntheticClasses());
  empty.AddKeyframe(0, Pose3(), Matrix6::Zero());
  const optimizer::Summary e = empty.Optimize();
  EXPECT_TRUE(e.converged());
  EXPECT_EQ(e.message, "nothing to optimise");
  EXPECT_EQ(e.iterations, 0);
}

TEST(LandmarkMapper, OptimizeReportsNoConvergenceWhenTheIterationsRunOut) {
  MapperParams one;
  one.solver_max_iterations = 1;
  LandmarkMapper m = NoisyDriveBy(one);
  const PoseGraph before = m.Graph();
  const optimizer::Summary s = m.Optimize();
  EXPECT_EQ(s.termination, optimizer::TerminationType::kNoConvergence) << s.message;
  EXPECT_FALSE(s.converged());
  EXPECT_EQ(s.message, "reached max_iterations");
  EXPECT_EQ(s.iterations, 1);
  EXPECT_LT(s.final_cost, s.initial_cost);
  EXPECT_GT(s.initial_cost, 0.0);
  // The estimates are taken all the same: the map moved.
  EXPECT_GT((m.Graph().Estimate(1).t - before.Estimate(1).t).norm(), 0.0);
  // The same problem with the default iterations converges.
  const optimizer::Summary full = NoisyDriveBy(MapperParams()).Optimize();
  EXPECT_TRUE(full.converged()) << full.message;
  EXPECT_GT(full.iterations, 1);
}

TEST(MapperParams, DefaultsAreValidAndIterationsAreRead) {
  std::string why;
  EXPECT_TRUE(MapperParams().IsValid(&why)) << why;
  MapperParams p;
  p.solver_max_iterations = 0;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("solver_max_iterations"), std::string::npos) << why;
  const MapperParams read = MapperParams::FromParams(
      ParamNode::Parse("mapper:\n  solver_max_iterations: 5\n").Section("mapper"));
  EXPECT_EQ(read.solver_max_iterations, 5);
  EXPECT_THROW(MapperParams::FromParams(
                   ParamNode::Parse("mapper:\n  solver_max_iterations: 0\n").Section("mapper")),
               ConfigError);
}

TEST(LandmarkMapper, RejectsBadInput) {
  LandmarkMapper m(0, {{"box", Eigen::Vector3d::Ones(), {2}}});
  EXPECT_THROW(m.AddKeyframe(1, Pose3(), Matrix6::Identity()), ValueError);
  m.AddKeyframe(0, Pose3(), Matrix6::Identity());
  Pose3 nan;
  nan.t.x() = std::nan("");
  EXPECT_THROW(m.AddKeyframe(1, nan, Matrix6::Identity()), ValueError);
  ObjectObservation o;
  o.keyframe = 5;
  EXPECT_THROW(m.AddObservation(o), ValueError);
  o.keyframe = 0;
  o.class_id = 3;
  EXPECT_THROW(m.AddObservation(o), ValueError);
  o.class_id = 0;
  o.T_robot_object.t.y() = std::nan("");
  try {
    m.AddObservation(o);
    FAIL() << "no exception";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite object observation in keyframe 0"),
              std::string::npos)
        << e.what();
  }
  MapperParams bad;
  bad.min_observations = 0;
  EXPECT_THROW(LandmarkMapper(0, {}, bad), rendezvous::ConfigError);
}

}  // namespace
}  // namespace rendezvous::object_slam
