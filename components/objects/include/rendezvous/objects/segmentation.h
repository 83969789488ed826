// The points of one detected object in a depth cloud: the detection's image box, minus the
// support plane and the background.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/pixel_box.h"

namespace rendezvous::objects {

struct SegmentParams {
  double box_margin_px = 0.0;        ///< grows the box on every side, pixels
  int min_points = 10;               ///< fewer points in the final segment: not ok
  double plane_distance_m = 0.02;    ///< RANSAC inlier distance of the support plane
  int plane_iterations = 200;        ///< RANSAC iterations for the support plane
  double plane_min_fraction = 0.15;  ///< a plane holding less of the box's points is kept
  /// Only planes whose normal is within this angle of `up_camera` are removed (floor, table);
  /// pi/2 or more removes any dominant plane.
  double plane_max_tilt_rad = 0.35;
  /// Up direction (against gravity) in the camera frame; zero: unknown, any plane qualifies.
  Eigen::Vector3d up_camera = Eigen::Vector3d::Zero();
  double cluster_tolerance_m = 0.0;  ///< Euclidean clustering distance; 0: from the cloud's
                                     ///< spacing (3x the median nearest-neighbour distance,
                                     ///< at least 0.02 m)
  double max_depth_m = 0.0;          ///< points farther than this are dropped; 0: no limit

  bool IsValid(std::string* why) const;
};

/// How SegmentDetection ended.
enum class SegmentationTermination {
  kSegmented,             ///< a cluster of at least min_points was kept
  kInvalidCamera,         ///< CameraInfo::IsValid fails
  kInvalidBox,            ///< the box (with its margin) is empty
  kTooFewBoxPoints,       ///< fewer than min_points finite points project into the box
  kTooFewOffPlanePoints,  ///< fewer than min_points left after removing the support plane
  kNoCluster,             ///< no Euclidean cluster of at least min_points
};
/// "segmented", "invalid_camera", ... (for logs).
std::string ToString(SegmentationTermination termination);

struct Segment {
  SegmentationTermination termination = SegmentationTermination::kNoCluster;
  std::string message;       ///< the numbers behind the termination (empty when segmented)
  std::vector<int> indices;  ///< into points_camera
  Eigen::Vector3d centroid_camera = Eigen::Vector3d::Zero();
  int box_points = 0;    ///< finite points that project into the box
  int plane_points = 0;  ///< of those, removed as the support plane
};

/// Segments a detection (Choudhary et al., ISER 2016 / thesis defence: objects detected in the
/// image become landmarks; their points are the box's points without the floor and the
/// background). Steps: points projecting into the box (z > 0, finite), minus the dominant
/// support plane found by RANSAC, then Euclidean clusters; the kept cluster is the one nearest
/// to the box centre ray and the median depth, large clusters preferred. `camera` took the
/// cloud (optical frame) and the box (its distortion, if any, is ignored). Never throws on bad
/// input (empty cloud, NaN, empty box, invalid camera): the termination says why nothing was
/// kept. Throws ConfigError for invalid params.
Segment SegmentDetection(const std::vector<Eigen::Vector3f>& points_camera, const PixelBox& box,
                         const CameraInfo& camera, const SegmentParams& params = {});

/// Object candidates in a whole cloud without a detector (real scenes: the PCL milk-carton
/// scene): minus the dominant support plane, the Euclidean clusters of at least min_points,
/// largest first, each kSegmented (box_points counts the finite points, centroid_camera is the
/// cluster's). max_depth_m applies to the distance from the origin. Throws ConfigError for invalid
/// params.
std::vector<Segment> SegmentScene(const std::vector<Eigen::Vector3f>& points,
                                  const SegmentParams& params = {});

}  // namespace rendezvous::objects
