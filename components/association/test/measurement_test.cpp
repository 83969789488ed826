#include "rendezvous/association/measurement.h"

#include <gtest/gtest.h>

#include <limits>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::association {
namespace {

CameraInfo TestCamera() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical axis along robot x
  return CameraInfo::Pinhole(640, 480, 500, 480, 320, 240, Pose3(R, Eigen::Vector3d(0.1, 0, 0.4)));
}

template <typename F>
Eigen::Matrix<double, 2, 6> NumericPoseJacobian(const F& h, const Pose3& T) {
  Eigen::Matrix<double, 2, 6> j;
  for (int i = 0; i < 6; ++i) {
    Vector6 d = Vector6::Zero();
    d[i] = 1e-6;
    j.col(i) = (h(T * se3::Exp(d)) - h(T * se3::Exp(-d))) / 2e-6;
  }
  return j;
}

template <typename F>
Eigen::Matrix<double, 2, 3> NumericPointJacobian(const F& h, const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 2, 3> j;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d::Unit(i) * 1e-6;
    j.col(i) = (h(p + d) - h(p - d)) / 2e-6;
  }
  return j;
}

TEST(Measurement, BoxJacobiansMatchNumericalDifferentiation) {
  const CameraInfo cam = TestCamera();
  const Pose3 T =
      Pose3::FromQuaternion(Eigen::Quaterniond(0.9, 0.1, -0.2, 0.3), Eigen::Vector3d(1, -2, 0.3));
  const Eigen::Vector3d p = T * Eigen::Vector3d(4, 0.5, 0.6);
  const Prediction pr = PredictBox(cam, T, p);
  ASSERT_TRUE(pr.valid);
  const auto by_pose = [&](const Pose3& x) { return PredictBox(cam, x, p).h; };
  const auto by_point = [&](const Eigen::Vector3d& x) { return PredictBox(cam, T, x).h; };
  EXPECT_LT((pr.J_h_pose - NumericPoseJacobian(by_pose, T)).norm(), 1e-4);
  EXPECT_LT((pr.J_h_landmark - NumericPointJacobian(by_point, p)).norm(), 1e-4);
}

TEST(Measurement, RangeBearingJacobiansMatchNumericalDifferentiation) {
  const Pose3 T = Pose3::FromPlanar(1, 2, 0.7);
  const Eigen::Vector3d p(3, 4.5, 0.0);
  const Prediction pr = PredictRangeBearing(T, p);
  ASSERT_TRUE(pr.valid);
  const auto by_pose = [&](const Pose3& x) { return PredictRangeBearing(x, p).h; };
  const auto by_point = [&](const Eigen::Vector3d& x) { return PredictRangeBearing(T, x).h; };
  EXPECT_LT((pr.J_h_pose - NumericPoseJacobian(by_pose, T)).norm(), 1e-6);
  EXPECT_LT((pr.J_h_landmark - NumericPointJacobian(by_point, p)).norm(), 1e-6);
}

TEST(Measurement, NewLandmarkLiesOnTheRayAtTheDepth) {
  const CameraInfo cam = TestCamera();
  const Pose3 T = Pose3::FromPlanar(1, 2, 0.3);
  Detection d;
  d.z = Eigen::Vector2d(400, 200);
  d.box_size_px = Eigen::Vector2d(40, 60);
  d.depth_m = 6.0;
  const Eigen::Vector3d p = InitialLandmark(d, cam, T, 5.0);
  const Prediction pr = PredictBox(cam, T, p);
  ASSERT_TRUE(pr.valid);
  EXPECT_LT((pr.h - d.z).norm(), 1e-9);
  const Eigen::Vector3d p_c = (T * cam.T_robot_camera).Inverse() * p;
  EXPECT_NEAR(p_c.z(), 6.0, 1e-9);
  d.depth_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NEAR(((T * cam.T_robot_camera).Inverse() * InitialLandmark(d, cam, T, 5.0)).z(), 5.0,
              1e-9);
  const Eigen::Matrix2d cov = MeasurementCovariance(d, 0.1, 1.0);
  EXPECT_DOUBLE_EQ(cov(0, 0), 16.0);
  EXPECT_DOUBLE_EQ(cov(1, 1), 36.0);
}

TEST(Measurement, DepthJacobiansMatchNumericalDifferentiation) {
  const CameraInfo cam = TestCamera();
  const Pose3 T =
      Pose3::FromQuaternion(Eigen::Quaterniond(0.9, 0.1, -0.2, 0.3), Eigen::Vector3d(1, -2, 0.3));
  const Eigen::Vector3d p = T * Eigen::Vector3d(4, 0.5, 0.6);
  const DepthPrediction dp = PredictDepth(cam, T, p);
  ASSERT_TRUE(dp.valid);
  EXPECT_NEAR(dp.h, ((T * cam.T_robot_camera).Inverse() * p).z(), 1e-12);
  // The depth as the first row of a 2-vector, so the 2-row numeric helpers apply.
  const auto by_pose = [&](const Pose3& x) {
    return Eigen::Vector2d(PredictDepth(cam, x, p).h, 0.0);
  };
  const auto by_point = [&](const Eigen::Vector3d& x) {
    return Eigen::Vector2d(PredictDepth(cam, T, x).h, 0.0);
  };
  EXPECT_LT((dp.J_h_pose - NumericPoseJacobian(by_pose, T).row(0)).norm(), 1e-6);
  EXPECT_LT((dp.J_h_landmark - NumericPointJacobian(by_point, p).row(0)).norm(), 1e-6);
  EXPECT_FALSE(PredictDepth(cam, T, T * Eigen::Vector3d(-4, 0, 0.4)).valid);
}

TEST(Measurement, ObjectCentreLiesBehindTheVisibleSurface) {
  const CameraInfo cam = TestCamera();
  double sigma = 0.0;
  // On the optical axis: half the mean half width (1.2 + 0.8) / 4 = 0.5 m behind the surface.
  const double centre = ObjectCentreDepth(cam, Eigen::Vector2d(320, 240), 3.0,
                                          Eigen::Vector3d(1.2, 0.8, 0.75), 0.02, &sigma);
  EXPECT_NEAR(centre, 3.5, 1e-9);
  // 0.02 * 3 m from the sensor, |1.2 - 0.8| / 4 + 0.5 / 4 from the direction.
  EXPECT_NEAR(sigma, std::hypot(0.06, 0.1 + 0.125), 1e-9);
  // Off the axis the offset along the ray has a smaller share of the depth.
  const double off =
      ObjectCentreDepth(cam, Eigen::Vector2d(620, 240), 3.0, Eigen::Vector3d(1.2, 0.8, 0.75), 0.02);
  EXPECT_GT(off, 3.0);
  EXPECT_LT(off, 3.5);
}

TEST(Measurement, BearingResidualIsWrapped) {
  Detection d;
  d.kind = MeasurementKind::kRangeBearing;
  d.z = Eigen::Vector2d(2.0, M_PI - 0.01);
  EXPECT_NEAR(Residual(d, Eigen::Vector2d(2.0, -M_PI + 0.01))[1], -0.02, 1e-12);
}

TEST(Measurement, BadDetectionsAreNamed) {
  Detection d;
  d.box_size_px = Eigen::Vector2d(10, 10);
  EXPECT_NO_THROW(CheckDetection(d, 3));
  d.class_id = 3;
  try {
    CheckDetection(d, 3);
    FAIL() << "no throw";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("class 3 unknown"), std::string::npos) << e.what();
  }
  d.class_id = 0;
  d.z.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CheckDetection(d, 3), ValueError);
  d.z.x() = 1;
  d.box_size_px.x() = 0;
  EXPECT_THROW(CheckDetection(d, 3), ValueError);
  d.box_size_px.x() = 10;
  d.depth_sigma_m = 0.1;  // without a depth
  try {
    CheckDetection(d, 3);
    FAIL() << "no throw";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("depth_sigma_m"), std::string::npos) << e.what();
  }
  d.depth_m = 2.0;
  EXPECT_NO_THROW(CheckDetection(d, 3));
  EXPECT_TRUE(HasDepthFactor(d));
  d.depth_sigma_m = 0.0;
  EXPECT_THROW(CheckDetection(d, 3), ValueError);
  d.kind = MeasurementKind::kRangeBearing;
  d.covariance = Eigen::Matrix2d::Zero();
  EXPECT_THROW(CheckDetection(d, 3), ValueError);
}

}  // namespace
}  // namespace rendezvous::association
