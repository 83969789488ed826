// Object discovery in one RGB-D cloud: remove the dominant (support) planes, cluster what stands
// on them into object candidates (Choudhary et al., "SLAM with Object Discovery, Modeling and
// Mapping", IROS 2014; thesis defence, part 3 "joint object modeling and mapping").
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rendezvous/discovery/cloud.h"

namespace rendezvous::discovery {

struct DiscoveryParams {
  // Support planes (RANSAC, pcl::SampleConsensusModelPlane).
  double plane_distance_m = 0.01;  ///< RANSAC inlier distance to a plane
  double min_plane_fraction =
      0.10;                     ///< stop when a plane holds fewer than this share of valid points
  int max_planes = 3;           ///< planes removed at most
  int ransac_iterations = 300;  ///< RANSAC iterations at most per plane
  size_t ransac_sample_points = 20000;  ///< RANSAC runs on this many evenly strided points
  // Object candidates: points on the sensor side of a support plane, inside its convex hull.
  double min_height_m = 0.012;  ///< closer to the support plane than this is background
  double max_height_m = 1.0;    ///< farther above the support plane than this is background
  // Clustering (organised connected components, or a kd-tree for unorganised clouds).
  double cluster_tolerance_m = 0.015;  ///< neighbours closer than this join one cluster
  // Stacks: a cluster with a horizontal face that supports another component is split there.
  bool split_stacks = true;
  double face_band_m = 0.01;      ///< half thickness of a horizontal face, along the plane normal
  size_t min_face_points = 1000;  ///< a supporting face has at least this many points
  double face_peak_ratio = 2.0;   ///< and this many times the points of the slices next to it
  double min_face_inside = 0.5;   ///< share of the upper part's base that must lie over the face
  double overhang_ratio = 2.5;  ///< or: split where the horizontal diameter grows this much upwards
  // Size filter: one segment per object candidate within these bounds.
  size_t min_points = 500;     ///< fewer points is noise
  size_t max_points = 200000;  ///< more points is structure, not an object
  double min_extent_m = 0.03;  ///< largest bounding-box side at least this
  double max_extent_m = 1.0;   ///< largest bounding-box side at most this

  /// False (and the reason in `why`) when a value is out of range.
  bool IsValid(std::string* why) const;
};

/// A plane removed as support: n . p + d = 0, n unit and pointing to the sensor side.
struct Plane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0.f;
  size_t num_inliers = 0;
};

/// One object candidate.
struct Segment {
  std::vector<uint32_t> indices;  ///< into the input cloud, ascending; only valid points
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  ///< metres, sensor frame
  Eigen::Vector3f bbox_min = Eigen::Vector3f::Zero();  ///< axis-aligned box in the sensor frame
  Eigen::Vector3f bbox_max = Eigen::Vector3f::Zero();
  int support_plane = -1;  ///< index into DiscoveryResult::planes

  size_t size() const { return indices.size(); }
  Eigen::Vector3f extent() const { return bbox_max - bbox_min; }
};

struct DiscoveryResult {
  std::vector<Segment> segments;  ///< ordered by decreasing size
  std::vector<Plane> planes;      ///< support planes, in the order they were removed
  size_t num_valid = 0;           ///< finite points in the input
};

/// Discovers object candidates in `cloud`. NaN points are skipped. An empty or all-NaN cloud, or
/// one without a plane large enough to support objects, gives no segments. Throws ConfigError
/// when `params` is invalid.
DiscoveryResult Discover(const Cloud& cloud, const DiscoveryParams& params = {});

/// Per-point labels for a cloud of `num_points`: 0 background, k + 1 for segments[k].
std::vector<uint32_t> SegmentLabels(const std::vector<Segment>& segments, size_t num_points);

/// Centroid and bounding box of `segment.indices` in `cloud` (the other fields are kept).
void ComputeSegmentGeometry(const Cloud& cloud, Segment* segment);

}  // namespace rendezvous::discovery
