// Objects modelled online from a robot's keyframes (Choudhary et al., IROS 2014, "object
// modeling"; thesis defence part 3): the floor found once and tracked through the keyframe
// poses, each keyframe's strongest detection segmented above the floor, the segments
// aggregated by the ObjectModeler. What the object_discovery component runs per keyframe.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/discovery/cloud.h"
#include "rendezvous/discovery/object_modeler.h"
#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/pixel_box.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::discovery {

/// Plane n . p + d = 0 as (n, d), n unit.
using PlaneCoefficients = Eigen::Vector4d;

/// (n, d) normalised, with the origin on the positive side (d >= 0).
PlaneCoefficients OrientedPlane(Eigen::Vector3d n, double d);
/// The plane in frame a, given it in frame c and T_a_c.
PlaneCoefficients TransformPlane(const Pose3& T_a_c, const PlaneCoefficients& plane_c);
/// Least-squares plane (PCA) through the points within `band_m` of `plane`, twice (the second
/// time with half the band). Returns `plane` unchanged when fewer than `min_points` support it.
PlaneCoefficients RefitPlane(const std::vector<Eigen::Vector3f>& points, PlaneCoefficients plane,
                             double band_m, std::size_t min_points = 500);

struct KeyframeObjectsParams {
  /// Floor: among the dominant planes of the first keyframe that has one (Discover's RANSAC
  /// plane removal), those whose normal has at least this component along the optical -y (a
  /// roughly upright camera); the one farthest below the camera.
  double floor_min_up = 0.5;
  double floor_band_m = 0.03;        ///< points closer to the floor than this are floor, m
  double floor_refit_band_m = 0.08;  ///< band about the predicted floor of the per-frame refit, m
  double box_margin_px = 0.0;        ///< grows the detection box on every side, pixels
  int min_segment_points = 200;      ///< a segment needs at least this many points
  double max_depth_m = 4.0;          ///< the segmentation ignores farther points, m
  /// Voxel size 0.01 m, association 0.5 m (a segment's centroid moves with the visible side).
  ModelerParams modeler = DefaultModeler();

  static ModelerParams DefaultModeler();
  bool IsValid(std::string* why) const;
};

/// A detection box of one keyframe (any class), with its score.
struct BoxDetection {
  PixelBox box;
  double score = 0.0;
};

/// What one keyframe gave.
struct KeyframeOutcome {
  bool segmented = false;
  std::string reason;                             ///< why not segmented ("no detection", ...)
  std::vector<Eigen::Vector3f> segment;           ///< camera-frame points of the segment
  int model = -1;                                 ///< the model it joined, or -1
  std::optional<PlaneCoefficients> floor_camera;  ///< this keyframe's floor, camera frame
};

/// Per-keyframe object modelling of one robot (DDS-free; the component feeds it).
class KeyframeObjects {
 public:
  /// Throws ConfigError for invalid params or camera.
  KeyframeObjects(const CameraInfo& camera, KeyframeObjectsParams params = {});

  /// One keyframe: its pose in the robot's odometry frame, its camera-frame cloud (organised
  /// clouds give the same floor as the recorded frames; NaN: no depth) and its detections
  /// (the best scoring one, the first of equal scores, is segmented).
  KeyframeOutcome Add(const Pose3& T_odom_camera, const Cloud& cloud,
                      const std::vector<BoxDetection>& detections, int keyframe);

  const ObjectModeler& modeler() const { return modeler_; }
  /// The floor in the odometry frame (n up), once found.
  const std::optional<PlaneCoefficients>& floor_odom() const { return floor_odom_; }
  /// Index of the model with the most voxels, -1 when none.
  int LargestModel() const;
  std::size_t keyframes() const { return keyframes_; }
  const CameraInfo& camera() const { return camera_; }

 private:
  CameraInfo camera_;
  KeyframeObjectsParams params_;
  ObjectModeler modeler_;
  std::optional<PlaneCoefficients> floor_odom_;
  std::size_t keyframes_ = 0;
};

}  // namespace rendezvous::discovery
