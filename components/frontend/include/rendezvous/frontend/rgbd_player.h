// One robot's share of a recorded RGB-D sequence, played keyframe by keyframe through the
// visual odometry: what the `rgbd_player` front-end component publishes (its DDS-free core).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/frontend/backprojection.h"
#include "rendezvous/frontend/dataset_player.h"
#include "rendezvous/frontend/visual_odometry.h"
#include "rendezvous/interfaces/params.h"

namespace rendezvous::frontend {

/// Reads a camera file in the ROS camera_calibration YAML format (what
/// `camera_calibration` and `camera_info_manager` write): image_width, image_height,
/// camera_matrix {rows: 3, cols: 3, data: [9 numbers]}, optional distortion_model and
/// distortion_coefficients {rows, cols, data} (all zero: rectified images), optional
/// camera_name. Throws IoError when unreadable, ConfigError naming FILE:LINE and the field
/// when a field is missing, malformed or the camera invalid (rendezvous::CameraInfo::IsValid).
CameraInfo ReadCameraFile(const std::string& path);

/// The `rgbd_player` YAML section. Frames are the dataset's (after rgb-depth association),
/// numbered from 0; the robot plays [first_frame, last_frame].
struct RgbdPlayerParams {
  std::string dataset;  ///< folder in the TUM or the keyframe layout (DatasetPlayer); required
  DatasetLayout layout = DatasetLayout::kAuto;  ///< `layout`: auto | tum | keyframes
  /// `camera`: a camera file (ReadCameraFile); empty: `camera.yaml` in the dataset folder when
  /// it exists, else the TUM freiburg3 camera.
  std::string camera_file;
  double depth_units_per_m = 5000;          ///< depth PNG value per metre (TUM 5000)
  std::string detection_class = "cabinet";  ///< class of the keyframe layout's boxes
  double min_detection_score = 0.0;         ///< weaker boxes are dropped, [0, 1]
  long first_frame = 0;                     ///< first frame this robot plays, >= 0
  long last_frame = -1;                     ///< last frame it plays (inclusive); -1: the last
  /// Clock seconds between keyframes; 0: the dataset's stamps, relative to first_frame's.
  double frame_period_s = 1.0;
  double start_s = 0.0;      ///< clock time of the first keyframe, s
  int cloud_stride = 2;      ///< every stride-th depth pixel in u and v goes into the cloud
  double max_depth_m = 4.0;  ///< farther depth is left out of the cloud (NaN), m
  int expect_readers = 1;    ///< readers each writer waits for before the first tick
  VoParams vo;               ///< the odometry (VoParams' defaults; not read from YAML)
  BoxPointsParams box;       ///< the detections' centroids (BoxPointsParams' defaults)

  bool IsValid(std::string* why) const;
  /// Throws ConfigError naming FILE:LINE and the field (unknown keys included).
  static RgbdPlayerParams FromParams(const ParamNode& node);
};

/// One played keyframe, in the robot's own odometry frame (its first frame at identity).
struct PlayedKeyframe {
  uint64_t index = 0;                         ///< robot keyframe index: 0 for first_frame
  std::size_t frame = 0;                      ///< dataset frame
  double stamp_s = 0.0;                       ///< clock time of the keyframe, s
  Pose3 T_odom_camera;                        ///< the odometry's estimate (never the ground truth)
  Pose3 T_previous_this;                      ///< motion since keyframe index - 1 (identity for 0)
  Matrix6 information = Matrix6::Identity();  ///< of T_previous_this (g2o order)
  TrackingStatus status = TrackingStatus::kFirstFrame;
  /// Organised camera-frame cloud on the stride grid (row-major, NaN: no depth).
  std::vector<Eigen::Vector3f> cloud;
  uint32_t cloud_width = 0, cloud_height = 0;
  bool has_detections_file = false;
  std::vector<Detection> detections;
  /// Per detection: centroid of its depth points (camera frame) and their count; 0 points:
  /// the box had too few depth points (centroid zero).
  std::vector<Eigen::Vector3d> centroids;
  std::vector<int> centroid_points;
};

/// Plays frames [first_frame, last_frame] of a dataset through VisualOdometry.
class RgbdPlayer {
 public:
  /// Opens the dataset and the camera file. Throws ConfigError for invalid params or a frame
  /// range outside the dataset, IoError / ParseError naming the file (and line) of a missing
  /// or malformed list, pose, box or camera file.
  explicit RgbdPlayer(const RgbdPlayerParams& params);
  ~RgbdPlayer();
  RgbdPlayer(RgbdPlayer&&) noexcept;
  RgbdPlayer& operator=(RgbdPlayer&&) noexcept;

  std::size_t size() const;  ///< keyframes this robot plays
  std::size_t next() const;  ///< keyframes played so far
  bool done() const { return next() >= size(); }
  double StampOf(std::size_t keyframe) const;  ///< clock time of keyframe k, s
  const CameraInfo& camera() const;
  const DatasetPlayer& dataset() const;
  /// Plays the next keyframe. Throws IoError naming an image that cannot be read.
  PlayedKeyframe Next();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::frontend
