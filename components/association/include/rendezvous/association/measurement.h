// Object detections and their measurement models: the box centre's pinhole projection (Bowman
// et al. Sec. III-C and IV-B.1) and a planar robot's range-bearing, with Jacobians.
#pragma once

#include <Eigen/Core>
#include <limits>

#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::association {

enum class MeasurementKind {
  kBox,           ///< a bounding box in the keyframe's image
  kRangeBearing,  ///< range and bearing of the object in the robot frame (MR.CLAM)
};

/// One object detection of a keyframe (Bowman et al. s_k = (class, score, box)).
struct Detection {
  MeasurementKind kind = MeasurementKind::kBox;
  int class_id = 0;    ///< detected class, 0 .. C-1 of the DetectorModel
  double score = 1.0;  ///< detector confidence in [0, 1]
  /// kBox: the box centre (u, v), pixels. kRangeBearing: (range m, bearing rad), the object's
  /// position in the robot frame's x-y plane, bearing counter-clockwise from x.
  Eigen::Vector2d z = Eigen::Vector2d::Zero();
  Eigen::Vector2d box_size_px = Eigen::Vector2d::Zero();  ///< kBox: width, height (> 0)
  /// kBox: median depth inside the box along the optical axis, metres; NaN when unknown.
  double depth_m = std::numeric_limits<double>::quiet_NaN();
  /// kBox: when finite (> 0, with depth_m known), depth_m measures the landmark's (the object
  /// centre's, see ObjectCentreDepth) depth along the optical axis with this sigma, metres: a
  /// depth factor beside the box centre's in the E and M steps. NaN: the depth only places a
  /// new landmark (a box alone does not observe depth).
  double depth_sigma_m = std::numeric_limits<double>::quiet_NaN();
  /// kRangeBearing: covariance of (range, bearing), m^2 / rad^2. kBox: unused (from the box).
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
};

/// Predicted measurement of a landmark and its Jacobians with respect to the pose perturbation
/// T_world_robot * Exp(xi), xi = (translation, rotation), and to the landmark's world position.
struct Prediction {
  bool valid = false;  ///< false: behind the camera (or at the robot, for range-bearing)
  Eigen::Vector2d h = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 2, 6> J_h_pose = Eigen::Matrix<double, 2, 6>::Zero();
  Eigen::Matrix<double, 2, 3> J_h_landmark = Eigen::Matrix<double, 2, 3>::Zero();
};

/// kBox: the depth along the optical axis of p_world, with Jacobians like Prediction's.
struct DepthPrediction {
  bool valid = false;  ///< false: closer than kMinDepthM or behind the camera
  double h = 0.0;
  Eigen::Matrix<double, 1, 6> J_h_pose = Eigen::Matrix<double, 1, 6>::Zero();
  Eigen::Matrix<double, 1, 3> J_h_landmark = Eigen::Matrix<double, 1, 3>::Zero();
};

/// Whether the detection carries a depth measurement (a box with finite depth_m and
/// depth_sigma_m).
bool HasDepthFactor(const Detection& detection);

/// Landmarks closer to the camera than this along the optical axis are not predicted, metres.
inline constexpr double kMinDepthM = 0.05;

/// Pinhole projection (CameraInfo::Project) of p_world through
/// T_world_camera = T_world_robot * camera.T_robot_camera.
Prediction PredictBox(const CameraInfo& camera, const Pose3& T_world_robot,
                      const Eigen::Vector3d& p_world);
/// Depth along the optical axis of p_world through T_world_robot * camera.T_robot_camera.
DepthPrediction PredictDepth(const CameraInfo& camera, const Pose3& T_world_robot,
                             const Eigen::Vector3d& p_world);
/// (range, bearing) of p_world in the x-y plane of the robot frame.
Prediction PredictRangeBearing(const Pose3& T_world_robot, const Eigen::Vector3d& p_world);
/// The one that fits the detection's kind.
Prediction Predict(const Detection& detection, const CameraInfo& camera, const Pose3& T_world_robot,
                   const Eigen::Vector3d& p_world);

/// z - h, with a bearing difference wrapped to (-pi, pi].
Eigen::Vector2d Residual(const Detection& detection, const Eigen::Vector2d& h);

/// The measurement covariance: for a box diag((f w)^2, (f h)^2) with f = box_sigma_fraction,
/// each sigma at least min_sigma_px ("covariance proportional to the dimensions of the
/// detected bounding box", Bowman et al. Sec. III-C); for range-bearing the detection's own.
Eigen::Matrix2d MeasurementCovariance(const Detection& detection, double box_sigma_fraction,
                                      double min_sigma_px);

/// A new landmark's world position: on the camera ray through the box centre at the detection's
/// depth (default_depth_m when it has none), or at range and bearing in the robot's plane.
Eigen::Vector3d InitialLandmark(const Detection& detection, const CameraInfo& camera,
                                const Pose3& T_world_robot, double default_depth_m);

/// The extent model of a large object: a depth camera sees the object's near side, but the
/// landmark is its centre, so views from different sides agree only when the measured depth is
/// moved back along the ray. The expected distance from the visible surface to the centre of
/// an object of full size (x, y, z) seen from a random horizontal direction is the mean half
/// width over directions, about (x + y) / 4; it varies with the direction between x / 2 and
/// y / 2. Returns the centre's depth along the optical axis for a box centred at (u, v) whose
/// visible points lie at `surface_depth_m`, with *sigma_m (when not null) combining
/// `depth_sigma_fraction` of the depth (the sensor) and the direction's spread |x - y| / 4
/// plus a quarter of that mean half width (parts seen through, such as a table's far legs).
double ObjectCentreDepth(const CameraInfo& camera, const Eigen::Vector2d& box_centre_px,
                         double surface_depth_m, const Eigen::Vector3d& class_extent_m,
                         double depth_sigma_fraction, double* sigma_m = nullptr);

/// Throws ValueError naming what is wrong: a class outside 0..num_classes-1, a score outside
/// [0, 1], a non-finite number, a box without positive size, a depth <= 0, a depth sigma that
/// is neither NaN nor > 0 (or set without a depth), a negative range or
/// a range-bearing covariance that is not positive definite.
void CheckDetection(const Detection& detection, int num_classes);

}  // namespace rendezvous::association
