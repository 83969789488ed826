// The camera model every component shares: ROS 2 sensor_msgs/CameraInfo plus the extrinsics.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "rendezvous/interfaces/se3.h"

namespace rendezvous {

/// A calibrated camera on a robot: the one camera model of the project (front-ends, the
/// simulator, segmentation, discovery, the mapper and eval all take this type). The fields mean
/// what they mean in ROS 2 sensor_msgs/msg/CameraInfo (header.frame_id is `frame_id`; the region
/// of interest is omitted: images are always full frames). Camera frame (optical): origin at
/// the centre of projection, z forward along the optical axis, x right, y down in the image.
/// Image coordinates (u, v): u along rows to the right, v down, in pixels as K maps them (a
/// dataset's K fixes where pixel centres lie: TUM and OpenCV put them at integer coordinates,
/// the simulator at integer + 0.5). Project, Ray and Backproject are the pinhole through K and
/// ignore d: callers that cannot handle distortion check HasDistortion().
struct CameraInfo {
  /// Largest width, height or binning accepted: anything above is a corrupt sample.
  static constexpr uint32_t kMaxImageSide = 100000;

  uint32_t height = 0;  ///< image rows, pixels
  uint32_t width = 0;   ///< image columns, pixels
  /// "plumb_bob" (5 coefficients), "rational_polynomial" (8), "equidistant" (4), or "" with no
  /// coefficients.
  std::string distortion_model = "plumb_bob";
  std::vector<double> d = std::vector<double>(5, 0.0);  ///< distortion coefficients
  /// Intrinsics, row-major [fx s cx; 0 fy cy; 0 0 1]: pixel = K p_camera / z.
  std::array<double, 9> k{};
  /// Rectification rotation, row-major (identity for a monocular camera).
  std::array<double, 9> r{1, 0, 0, 0, 1, 0, 0, 0, 1};
  /// Projection of the rectified image, row-major 3x4 [fx' 0 cx' Tx; 0 fy' cy' Ty; 0 0 1 0].
  std::array<double, 12> p{};
  uint32_t binning_x = 0;  ///< 0 and 1 both mean no binning
  uint32_t binning_y = 0;
  std::string frame_id;  ///< name of the optical frame
  /// Extrinsics: p_robot = T_robot_camera * p_camera (robot frame: x ahead, y left, z up).
  Pose3 T_robot_camera;

  /// An undistorted pinhole camera (no skew, d all zero, r identity, p = [K | 0]).
  static CameraInfo Pinhole(uint32_t width, uint32_t height, double fx, double fy, double cx,
                            double cy, const Pose3& T_robot_camera = Pose3());

  double fx() const { return k[0]; }
  double fy() const { return k[4]; }
  double cx() const { return k[2]; }
  double cy() const { return k[5]; }
  /// Whether any distortion coefficient is non-zero: Project and Ray ignore distortion.
  bool HasDistortion() const;

  /// Image coordinates of a camera-frame point with z > 0 (pinhole through K, no distortion).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const {
    return Eigen::Vector2d((k[0] * p_camera.x() + k[1] * p_camera.y()) / p_camera.z() + k[2],
                           k[4] * p_camera.y() / p_camera.z() + k[5]);
  }
  /// Unit camera-frame ray through image coordinates (u, v): the inverse of Project.
  Eigen::Vector3d Ray(double u, double v) const { return Backproject(u, v, 1.0).normalized(); }
  /// The camera-frame point at depth z (along the optical axis, not the ray) seen at image
  /// coordinates (u, v): what a depth image's pixel holds.
  Eigen::Vector3d Backproject(double u, double v, double z) const {
    const double y = (v - k[5]) / k[4];
    return Eigen::Vector3d((u - k[2] - k[1] * y) / k[0] * z, y * z, z);
  }
  /// Whether image coordinates fall on the image: [0, width) x [0, height).
  bool InImage(const Eigen::Vector2d& uv) const;

  /// False, with `why` naming the field ("k[0] (fx): must be > 0, got -1"), when the sizes are
  /// 0 or above kMaxImageSide, a number is not finite, fx, fy, fx' or fy' is not > 0, K or P
  /// has the wrong last row, r or T_robot_camera.R is not a rotation (1e-6), or d does not fit
  /// distortion_model.
  bool IsValid(std::string* why) const;
};

}  // namespace rendezvous
