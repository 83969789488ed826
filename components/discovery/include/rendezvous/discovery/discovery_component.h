// Object discovery as a component: every depth cloud of the robot's front-end goes through
// Discover() (support planes removed, the rest clustered), and each object candidate is
// published as a class-agnostic ObjectDetection_ on the robot's domain.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>

#include "rendezvous/dds/topics.h"
#include "rendezvous/discovery/cloud.h"
#include "rendezvous/discovery/discovery.h"
#include "rendezvous/interfaces/component.h"

namespace rendezvous::discovery {

// Topics, keyed by the robot id (rendezvous/dds/topics.h): reads dds::kPointCloudTopic
// (PointCloud_), writes dds::kDiscoveredObjectsTopic (ObjectDetection_).

/// Pinhole intrinsics of the camera the clouds come from (optical frame: z forward, x right,
/// y down). fx = fy = 0 (the default) means unknown: detections then carry an all-zero box.
struct PinholeIntrinsics {
  double fx = 0.0;  ///< focal length, pixels; 0: unknown
  double fy = 0.0;  ///< focal length, pixels; 0: unknown
  double cx = 0.0;  ///< principal point, pixels
  double cy = 0.0;  ///< principal point, pixels

  bool Known() const { return fx > 0 && fy > 0; }
};

/// The `object_discovery` YAML section. Every key is optional; defaults are those of
/// DiscoveryParams and below:
///   plane_distance_m 0.01, min_plane_fraction 0.10, max_planes 3, ransac_iterations 300,
///   min_height_m 0.012, max_height_m 1.0, cluster_tolerance_m 0.015, split_stacks true,
///   min_points 500, max_points 200000, min_extent_m 0.03, max_extent_m 1.0,
///   fx fy cx cy 0 (no box), max_pending_clouds 16, idle_exit_s 0.
struct ObjectDiscoveryParams {
  DiscoveryParams discovery;     ///< the keys above that DiscoveryParams has
  PinholeIntrinsics intrinsics;  ///< fx, fy, cx, cy
  int max_pending_clouds = 16;   ///< clouds queued between spins; the oldest is dropped beyond
  double idle_exit_s =
      0.0;  ///< > 0: Done() once a cloud was processed and none came for this long (s)

  bool IsValid(std::string* why) const;
  /// Throws ConfigError naming the field (unknown keys included).
  static ObjectDiscoveryParams FromParams(const ParamNode& node);
};

/// Image box {u_min, v_min, u_max, v_max} (pixels) of the axis-aligned camera-frame box
/// [bbox_min, bbox_max]: its corners in front of the camera projected. All zeros when the
/// intrinsics are unknown or no corner is in front of the camera.
std::array<double, 4> ProjectBox(const Eigen::Vector3f& bbox_min, const Eigen::Vector3f& bbox_max,
                                 const PinholeIntrinsics& intrinsics);

/// Covariance of a segment's centroid (camera frame, m^2): the sample covariance of its points
/// divided by their count (the standard error of the mean), each variance floored at 1e-6.
Eigen::Matrix3d CentroidCovariance(const Cloud& cloud, const Segment& segment);

class ObjectDiscoveryComponent : public Component {
 public:
  explicit ObjectDiscoveryComponent(const ComponentOptions& options);
  ~ObjectDiscoveryComponent() override;
  /// Runs Discover() on every queued cloud and publishes its segments.
  void Spin() override;
  bool Done() const override;
  /// Clouds processed, objects published, and rejected samples by reason.
  std::string Status() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::discovery
