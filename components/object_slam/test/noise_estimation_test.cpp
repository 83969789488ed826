// Tests of variance component estimation: exact redundancy, recovery of a known mis-scaled
// covariance on a simulated planar pose + landmark graph, and typed errors for bad input.
#include "rendezvous/object_slam/noise_estimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/object_slam/point_landmark_mapper.h"

namespace rendezvous::object_slam {
namespace {

TEST(NoiseEstimationParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(NoiseEstimationParams().IsValid(&why)) << why;
  NoiseEstimationParams p;
  p.max_iterations = 0;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("max_iterations"), std::string::npos);
}

TEST(ScaleCovariance, ScalesTheGroupsRowsAndColumns) {
  RelativePoseFactor f;
  f.planar = true;
  f.information = LiftPlanarInformation(Eigen::Vector3d(100, 100, 400).asDiagonal());
  f.information(0, 5) = f.information(5, 0) = 10.0;
  const RelativePoseFactor g = ScaleCovariance(f, {0, 0, -1, -1, -1, 1}, {4.0, 16.0});
  EXPECT_DOUBLE_EQ(g.information(0, 0), 25.0);
  EXPECT_DOUBLE_EQ(g.information(5, 5), 25.0);
  EXPECT_DOUBLE_EQ(g.information(0, 5), 10.0 / 8.0);
  EXPECT_DOUBLE_EQ(g.information(2, 2), f.information(2, 2));
  EXPECT_DOUBLE_EQ(g.kappa, 25.0);
}

Matrix6 Information(double sigma_t, double sigma_r) {
  return LiftPlanarInformation(
      Eigen::Vector3d(1 / (sigma_t * sigma_t), 1 / (sigma_t * sigma_t), 1 / (sigma_r * sigma_r))
          .asDiagonal());
}

// A ring of poses: with every component in one group the redundancies add up to the number of
// measurements minus the number of parameters, 6 F - 6 (N - 1), whatever the noise.
TEST(EstimateVarianceScales, RedundancyIsMeasurementsMinusParameters) {
  PoseGraph g;
  const int n = 5;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int i = 0; i < n; ++i) g.AddVariable(Key::Pose(0, i), Pose3::FromPlanar(i, 0.1 * i, 0.2));
  for (int i = 0; i < n; ++i) {
    RelativePoseFactor f;
    f.from = Key::Pose(0, i);
    f.to = Key::Pose(0, (i + 1) % n);
    const double a = 2 * M_PI / n;
    f.T_from_to = Pose3::FromPlanar(1 + noise(rng), noise(rng), a + noise(rng));
    f.information = Matrix6::Identity() * 400;
    f.ComputeIsotropicWeights();
    g.AddFactor(f);
  }
  NoiseEstimationParams p;
  p.min_redundancy = 1;
  p.max_iterations = 1;
  const NoiseEstimate e =
      EstimateVarianceScales(g, std::vector<ComponentGroups>(n, {0, 0, 0, 0, 0, 0}), {"all"}, p);
  ASSERT_EQ(e.groups.size(), 1u);
  EXPECT_EQ(e.groups[0].components, 6u * n);
  EXPECT_NEAR(e.groups[0].redundancy, 6.0 * n - 6.0 * (n - 1), 1e-6);
  // Two groups: the shares still add up.
  std::vector<ComponentGroups> split(n, {0, 0, 0, 1, 1, 1});
  int rounds = 0;
  p.progress = [&](int, const std::vector<GroupScale>& gs) { rounds += gs.size() == 2; };
  const NoiseEstimate s = EstimateVarianceScales(g, split, {"t", "r"}, p);
  EXPECT_NEAR(s.groups[0].redundancy + s.groups[1].redundancy, 6.0, 1e-6);
  EXPECT_EQ(rounds, 1);
  // Six degrees of freedom are too few for the default min_redundancy: declared covariances.
  const NoiseEstimate few = EstimateVarianceScales(g, split, {"t", "r"});
  for (const auto& group : few.groups) {
    EXPECT_FALSE(group.estimated) << group.name;
    EXPECT_EQ(group.scale, 1.0) << group.name;
  }
}

// A robot driving circles among point landmarks with known noise; the odometry's declared
// rotation variance is the true one over `rotation_understated`.
PointLandmarkMapper Simulate(double rotation_understated, bool estimate, uint32_t seed) {
  const double sigma_t = 0.02, sigma_r = 0.02, sigma_l = 0.05, range = 6.0;
  PointMapperParams p;
  p.estimate_odometry_rotation_variance_scale = estimate;
  PointLandmarkMapper m(0, p);
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> where(-6.0, 6.0);
  std::vector<Eigen::Vector2d> landmarks;
  for (int i = 0; i < 20; ++i) landmarks.push_back(Eigen::Vector2d(where(rng), where(rng)));
  const Matrix6 declared = Information(sigma_t, sigma_r / std::sqrt(rotation_understated));
  Pose3 truth;
  for (uint64_t k = 0; k < 200; ++k) {
    if (k == 0) {
      m.AddKeyframe(0, Pose3(), Matrix6::Zero());
    } else {
      const Pose3 step = Pose3::FromPlanar(0.3, 0.0, 0.1);  // circles of radius 3 m
      truth = truth * step;
      const Pose3 measured = Pose3::FromPlanar(0.3 + sigma_t * unit(rng), sigma_t * unit(rng),
                                               0.1 + sigma_r * unit(rng));
      m.AddKeyframe(k, measured, declared);
    }
    for (size_t l = 0; l < landmarks.size(); ++l) {
      const Eigen::Vector3d local =
          truth.Inverse() * Eigen::Vector3d(landmarks[l].x(), landmarks[l].y(), 0.0);
      if (local.head<2>().norm() > range) continue;
      PointObservation o;
      o.keyframe = k;
      o.label = std::to_string(l);
      o.t_robot_landmark = local.head<2>() + sigma_l * Eigen::Vector2d(unit(rng), unit(rng));
      o.covariance = Eigen::Matrix2d::Identity() * sigma_l * sigma_l;
      m.AddObservation(o);
    }
  }
  return m;
}

TEST(PointLandmarkMapper, EstimatesAnUnderstatedRotationVariance) {
  PointLandmarkMapper m = Simulate(10.0, true, 7);
  const PointNoiseScales s = m.EstimateNoiseScales();
  ASSERT_EQ(s.per_group.groups.size(), 3u);
  EXPECT_TRUE(s.per_group.converged) << s.per_group.message;
  EXPECT_TRUE(s.pooled.converged) << s.pooled.message;
  for (const auto& g : s.per_group.groups) EXPECT_TRUE(g.estimated) << g.name;
  EXPECT_NEAR(s.per_group.groups[1].scale, 10.0, 2.5);  // odometry rotation
  EXPECT_NEAR(s.per_group.groups[0].scale, 1.0, 0.25);  // odometry translation
  EXPECT_NEAR(s.per_group.groups[2].scale, 1.0, 0.25);  // landmarks
  EXPECT_NEAR(s.rotation_variance_scale, 10.0, 2.5);
  EXPECT_TRUE(s.applied);
  EXPECT_DOUBLE_EQ(m.odometry_rotation_variance_scale(), s.rotation_variance_scale);
  // The graph now carries the estimate: the odometry's yaw weight over the scale.
  const PoseGraph g = m.Graph();
  const double declared_kappa = 1.0 / (0.02 * 0.02 / 10.0);
  EXPECT_NEAR(g.factors()[0].kappa, declared_kappa / s.rotation_variance_scale, 1e-6);
}

TEST(PointLandmarkMapper, CorrectCovariancesGiveScalesNearOne) {
  PointLandmarkMapper m = Simulate(1.0, false, 11);
  const PointNoiseScales s = m.EstimateNoiseScales();
  for (const auto& g : s.per_group.groups) {
    EXPECT_TRUE(g.estimated) << g.name;
    EXPECT_NEAR(g.scale, 1.0, 0.25) << g.name;
  }
  EXPECT_NEAR(s.rotation_variance_scale, 1.0, 0.25);
  EXPECT_FALSE(s.applied);  // a fixed scale: reported, not applied
  EXPECT_DOUBLE_EQ(m.odometry_rotation_variance_scale(), 1.0);
}

TEST(PointLandmarkMapper, NoiseEstimationNeedsObservations) {
  PointLandmarkMapper m(0);
  m.AddKeyframe(0, Pose3(), Matrix6::Zero());
  try {
    m.EstimateNoiseScales();
    FAIL();
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("no noise to estimate"), std::string::npos) << e.what();
  }
}

TEST(PointMapperParams, RotationVarianceScaleAuto) {
  const PointMapperParams p =
      PointMapperParams::FromParams(ParamNode::Parse("odometry_rotation_variance_scale: auto\n"));
  EXPECT_TRUE(p.estimate_odometry_rotation_variance_scale);
  EXPECT_EQ(p.odometry_rotation_variance_scale, 1.0);
  EXPECT_FALSE(PointMapperParams().estimate_odometry_rotation_variance_scale);
  try {
    PointMapperParams::FromParams(ParamNode::Parse("odometry_rotation_variance_scale: often\n"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("odometry_rotation_variance_scale"), std::string::npos);
  }
}

PoseGraph TwoPoses() {
  PoseGraph g;
  g.AddVariable(Key::Pose(0, 0), Pose3());
  g.AddVariable(Key::Pose(0, 1), Pose3::FromPlanar(1, 0, 0));
  RelativePoseFactor f;
  f.from = Key::Pose(0, 0);
  f.to = Key::Pose(0, 1);
  f.T_from_to = Pose3::FromPlanar(1, 0, 0);
  g.AddFactor(f);
  return g;
}

void ExpectValueError(const PoseGraph& g, const std::vector<ComponentGroups>& groups,
                      const std::string& message) {
  try {
    EstimateVarianceScales(g, groups, {"a"});
    FAIL() << "expected " << message;
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(EstimateVarianceScales, BadInputIsAValueError) {
  ExpectValueError(PoseGraph(), {}, "empty graph");
  PoseGraph g = TwoPoses();
  ExpectValueError(g, {}, "1 factors");
  ExpectValueError(g, {{0, 0, 0, 0, 0, 3}}, "out of range");
  ExpectValueError(g, {kNoGroups}, "no components");
  PoseGraph nan_measurement = g;
  nan_measurement.mutable_factors()[0].T_from_to.t.x() = std::nan("");
  ExpectValueError(nan_measurement, {{0, 0, 0, 0, 0, 0}}, "non-finite measurement");
  PoseGraph nan_estimate = g;
  nan_estimate.SetEstimate(1,
                           Pose3(Eigen::Matrix3d::Identity(),
                                 Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0, 0)));
  ExpectValueError(nan_estimate, {{0, 0, 0, 0, 0, 0}}, "non-finite estimate");
}

}  // namespace
}  // namespace rendezvous::object_slam
