// Tests of the point mapper's em/hard association through SemanticSlam: the range-bearing
// conversion, its params, and a planar robot's unlabelled sightings of three landmarks.
#include "rendezvous/object_slam/point_semantic_association.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/object_slam/point_landmark_mapper.h"

namespace rendezvous::object_slam {
namespace {

TEST(PointSemanticParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(PointSemanticParams().IsValid(&why)) << why;
  PointMapperParams p;
  p.association = PointAssociation::kEm;
  EXPECT_TRUE(p.IsValid(&why)) << why;
}

TEST(PointSemanticParams, FromParamsReadsAndNamesBadFields) {
  const PointMapperParams p = PointMapperParams::FromParams(ParamNode::Parse(
      "association: hard\nsemantic:\n  solve_every_keyframes: 4\n  solve_window_keyframes: 0\n"
      "  odometry_rotation_variance_scale: 14\n  slam:\n    landmark_sigma_m: 0.5\n"));
  EXPECT_EQ(p.association, PointAssociation::kHard);
  EXPECT_EQ(p.semantic.solve_every_keyframes, 4);
  EXPECT_EQ(p.semantic.solve_window_keyframes, 0);
  EXPECT_EQ(p.semantic.odometry_rotation_variance_scale, 14.0);
  EXPECT_EQ(p.semantic.slam.landmark_sigma_m, 0.5);
  EXPECT_EQ(PointMapperParams().association, PointAssociation::kNearest);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"association: soft\n", "association"},
      {"semantic:\n  solve_every_keyframes: 0\n", "solve_every_keyframes"},
      {"semantic:\n  solve_window_keyframes: -1\n", "solve_window_keyframes"},
      {"semantic:\n  odometry_rotation_variance_scale: 0\n", "odometry_rotation_variance_scale"},
      {"semantic:\n  sighting_variance_scale: -2\n", "sighting_variance_scale"},
      {"semantic:\n  clutter_landmark_weight: -0.5\n", "clutter_landmark_weight"},
      {"semantic:\n  slam:\n    method: em\n", "method"},
      {"semantic:\n  slam:\n    landmark_sigma_m: -1\n", "landmark_sigma_m"},
      {"semantic:\n  windw: 3\n", "windw"},
  };
  for (const auto& [yaml, field] : bad) {
    try {
      PointMapperParams::FromParams(ParamNode::Parse(yaml));
      FAIL() << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(RangeBearingFromPoint, FirstOrderCovarianceMatchesNumericalJacobian) {
  const Eigen::Vector2d t(1.5, -0.7);
  Eigen::Matrix2d cov;
  cov << 0.04, 0.01, 0.01, 0.09;
  const association::Detection d = RangeBearingFromPoint(t, cov);
  EXPECT_EQ(d.kind, association::MeasurementKind::kRangeBearing);
  EXPECT_NEAR(d.z[0], t.norm(), 1e-12);
  EXPECT_NEAR(d.z[1], std::atan2(t.y(), t.x()), 1e-12);
  auto f = [](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(p.norm(), std::atan2(p.y(), p.x()));
  };
  Eigen::Matrix2d J;
  const double h = 1e-6;
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    e[i] = h;
    J.col(i) = (f(t + e) - f(t - e)) / (2 * h);
  }
  EXPECT_TRUE(d.covariance.isApprox(J * cov * J.transpose(), 1e-6)) << d.covariance;
  EXPECT_THROW(RangeBearingFromPoint(Eigen::Vector2d::Zero(), cov), ValueError);
}

// A robot on a circle sighting three landmarks without ids, each sighting 0.05 m noisy.
TEST(PointLandmarkMapper, EmAndHardAssociateUnlabelledSightings) {
  const std::vector<Eigen::Vector2d> truth = {{2, 1}, {-1.5, 2}, {0.5, -2.5}};
  for (PointAssociation method : {PointAssociation::kEm, PointAssociation::kHard}) {
    std::mt19937 rng(7);
    std::normal_distribution<double> gauss(0.0, 1.0);
    PointMapperParams params;
    params.association = method;
    PointLandmarkMapper m(3, params);
    const Matrix6 info = LiftPlanarInformation(Eigen::Vector3d(2500, 2500, 10000).asDiagonal());
    const Pose3 T_first = Pose3::FromPlanar(0, 0, M_PI / 2);
    Pose3 previous = T_first;
    std::map<size_t, int> truth_of;  // observation -> true landmark
    for (uint64_t k = 0; k < 40; ++k) {
      const double a = 2 * M_PI * static_cast<double>(k) / 40;
      const Pose3 T = Pose3::FromPlanar(4 * std::cos(a) - 4, 4 * std::sin(a), a + M_PI / 2);
      m.AddKeyframe(k, previous.Inverse() * T, info);
      previous = T;
      for (size_t o = 0; o < truth.size(); ++o) {
        const Eigen::Vector3d p = T.Inverse() * Eigen::Vector3d(truth[o].x(), truth[o].y(), 0);
        PointObservation s;
        s.keyframe = k;
        s.t_robot_landmark = p.head<2>() + 0.05 * Eigen::Vector2d(gauss(rng), gauss(rng));
        s.covariance = Eigen::Matrix2d::Identity() * 0.05 * 0.05;
        truth_of[m.num_observations()] = static_cast<int>(o);
        EXPECT_EQ(m.AddObservation(s), kNotYetAssociated);
      }
    }
    m.Finish();
    ASSERT_EQ(m.landmarks().size(), truth.size()) << ToString(method);
    const PoseGraph g = m.Graph();
    // Every sighting is a factor to one landmark, and one landmark holds one true landmark's.
    std::map<uint64_t, std::set<int>> truths_of_landmark;
    size_t sightings = 0;
    for (const RelativePoseFactor& fac : g.factors()) {
      if (fac.to.kind != KeyKind::kObject) continue;
      EXPECT_GE(fac.to.index, kUnlabelledLandmarkBase);
      truths_of_landmark[fac.to.index].insert(truth_of.at(sightings++));
    }
    EXPECT_EQ(sightings, truth_of.size()) << ToString(method);
    for (const auto& [l, t] : truths_of_landmark) EXPECT_EQ(t.size(), 1u) << ToString(method);
    for (const auto& l : m.landmarks()) {
      double best = 1e9;
      for (const auto& t : truth) {
        const Eigen::Vector3d t_odom = T_first.Inverse() * Eigen::Vector3d(t.x(), t.y(), 0);
        best = std::min(best, (l.t_odom - t_odom.head<2>()).norm());
      }
      EXPECT_LT(best, 0.3) << ToString(method);
    }
  }
}

}  // namespace
}  // namespace rendezvous::object_slam
