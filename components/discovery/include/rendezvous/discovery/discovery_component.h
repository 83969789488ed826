// Object discovery as a component: every depth cloud of the robot's front-end goes through
// Discover() (support planes removed, the rest clustered), and each object candidate is
// published as a class-agnostic ObjectDetection_ on the robot's domain.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "rendezvous/dds/topics.h"
#include "rendezvous/discovery/cloud.h"
#include "rendezvous/discovery/discovery.h"
#include "rendezvous/discovery/keyframe_objects.h"
#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/pixel_box.h"

namespace rendezvous::discovery {

// Topics, keyed by the robot id (rendezvous/dds/topics.h). Mode `candidates`: reads
// dds::kPointCloudTopic (PointCloud_), writes dds::kDiscoveredObjectsTopic (ObjectDetection_).
// Mode `models`: reads dds::kCameraInfoTopic, dds::kKeyframesTopic, dds::kPointCloudTopic and
// dds::kDetectionsTopic; once a keyframe is complete (its Keyframe_, its cloud and its
// num_detections detections) it goes through KeyframeObjects, and after each keyframe that
// added a segment the robot's models are published as compact descriptors on
// dds::kObjectModelsTopic (ObjectModelList_, largest model first); with view_stride > 0 every
// modelled keyframe is published on dds::kObjectViewsTopic (ObjectView_).

/// What the component does with the front-end's data.
enum class DiscoveryMode {
  kCandidates,  ///< `candidates`: Discover() on every cloud, one detection per candidate
  kModels,      ///< `models`: per-keyframe object modelling (KeyframeObjects)
};
/// "candidates" / "models"; ParseDiscoveryMode throws ConfigError naming `field` otherwise.
std::string ToString(DiscoveryMode mode);
DiscoveryMode ParseDiscoveryMode(const std::string& text, const std::string& field);

/// The `object_discovery` YAML section. Every key is optional; defaults are those of
/// DiscoveryParams and below:
///   plane_distance_m 0.01, min_plane_fraction 0.10, max_planes 3, ransac_iterations 300,
///   min_height_m 0.012, max_height_m 1.0, cluster_tolerance_m 0.015, split_stacks true,
///   min_points 500, max_points 200000, min_extent_m 0.03, max_extent_m 1.0,
///   max_pending_clouds 16, idle_exit_s 0; the camera: width, height (pixels), fx, fy, cx, cy
///   (pixels), all six or none (no camera: no box); mode candidates; for mode models (the
///   camera comes from camera_info): floor_min_up 0.5, floor_band_m 0.03, floor_refit_band_m
///   0.08, box_margin_px 0, min_segment_points 200, max_depth_m 4, model_voxel_m 0.01,
///   association_distance_m 0.5, descriptor_voxel_m 0.02, descriptor_max_points 4000,
///   max_models 16, clocked false, view_stride 0 (no views), view_max_depth_m 6.
struct ObjectDiscoveryParams {
  DiscoveryMode mode = DiscoveryMode::kCandidates;
  DiscoveryParams discovery;         ///< the keys above that DiscoveryParams has
  KeyframeObjectsParams modeling;    ///< mode models: floor, segmentation, ObjectModeler
  double descriptor_voxel_m = 0.02;  ///< voxel of the published model points, m
  int descriptor_max_points = 4000;  ///< points per published model at most
  int max_models = 16;               ///< models per ObjectModelList_ (the largest), <= 16
  /// Mode models: follow the lockstep clock (rt/rendezvous/clock), modelling what arrived in
  /// the map phase of each tick and acknowledging once the lists are delivered (results then
  /// do not depend on machine speed); false: model keyframes as they complete.
  bool clocked = false;
  /// Mode models, > 0: every modelled keyframe is also published as a KeyframeView
  /// (dds::kObjectViewsTopic, ObjectView_) at this many camera pixels per view pixel (a
  /// multiple of the cloud's stride), for the object match's verification; 0: no views.
  int view_stride = 0;
  /// Depth beyond this is left out of the views, m. The modelling itself never sees points
  /// beyond max_depth_m (the floor included).
  double view_max_depth_m = 6.0;
  /// The camera the clouds come from (optical frame), a pinhole without distortion; none:
  /// detections carry an all-zero box.
  std::optional<CameraInfo> camera;
  int max_pending_clouds = 16;  ///< clouds queued between spins; the oldest is dropped beyond
  double idle_exit_s =
      0.0;  ///< > 0: Done() once a cloud was processed and none came for this long (s)

  bool IsValid(std::string* why) const;
  /// Throws ConfigError naming the field (unknown keys included).
  static ObjectDiscoveryParams FromParams(const ParamNode& node);
};

/// Image box of the axis-aligned camera-frame box [bbox_min, bbox_max]: the bounds of its
/// corners in front of the camera, projected. All zeros when there is no camera or no corner is
/// in front of it.
PixelBox ProjectBox(const Eigen::Vector3f& bbox_min, const Eigen::Vector3f& bbox_max,
                    const std::optional<CameraInfo>& camera);

/// Covariance of a segment's centroid (camera frame, m^2): the sample covariance of its points
/// divided by their count (the standard error of the mean), each variance floored at 1e-6.
Eigen::Matrix3d CentroidCovariance(const Cloud& cloud, const Segment& segment);

}  // namespace rendezvous::discovery
