// Depth images to points: a subsampled camera-frame cloud for mapping, and the points of one
// detection box (median-depth gate) giving the object's centroid and extent.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/frontend/dataset_player.h"
#include "rendezvous/frontend/image.h"

namespace rendezvous::frontend {

struct CloudParams {
  int stride = 4;            ///< every stride-th pixel in u and v, >= 1
  double min_depth_m = 0.2;  ///< nearer depth is dropped, m
  double max_depth_m = 5.0;  ///< farther depth is dropped (noise grows as z^2), m

  bool IsValid(std::string* why) const;
};

/// Camera-frame points (optical frame) of the valid depth pixels on the stride grid.
std::vector<Eigen::Vector3f> DepthToCloud(const DepthImage& depth, const CameraInfo& K,
                                          const CloudParams& params = {});

struct BoxPointsParams {
  int stride = 2;  ///< every stride-th pixel of the box, >= 1
  /// The box is shrunk by this fraction of its width / height on every side: detector boxes
  /// are loose and their border pixels are mostly background, [0, 0.5).
  double shrink_fraction = 0.1;
  /// Points farther than this from the box's median depth (along z) are background or
  /// foreground clutter, m.
  double depth_gate_m = 0.5;
  double min_depth_m = 0.2;  ///< m
  double max_depth_m = 6.0;  ///< m
  int min_points = 30;       ///< fewer gated points: no observation
  /// Extent = range between these lower / upper quantiles of the gated points per axis, so a
  /// few stray points do not inflate it, [0, 0.5).
  double extent_quantile = 0.02;
  std::size_t max_points = 2000;  ///< kept in BoxPoints::points_camera (evenly thinned)

  bool IsValid(std::string* why) const;
};

/// The depth points of one detection box in one frame, in that frame's camera (optical) frame.
struct BoxPoints {
  std::string class_name;
  double score = 0.0;
  Eigen::Vector3d centroid_camera = Eigen::Vector3d::Zero();  ///< mean of the gated points, m
  /// Quantile range of the gated points along the camera axes (visible surfaces only), m.
  Eigen::Vector3d extent_camera_m = Eigen::Vector3d::Zero();
  double median_depth_m = 0.0;
  int num_points = 0;                          ///< gated points
  std::vector<Eigen::Vector3d> points_camera;  ///< at most params.max_points of them
};

/// The depth points inside the (shrunk) box whose depth is within depth_gate_m of the box's
/// median depth. Returns nullopt with `why` set when the box misses the image or too few points
/// remain. Throws ConfigError for invalid params.
std::optional<BoxPoints> ObserveObject(const DepthImage& depth, const CameraInfo& K,
                                       const Detection& detection,
                                       const BoxPointsParams& params = {},
                                       std::string* why = nullptr);

}  // namespace rendezvous::frontend
