// Building blocks of Discover(), shared by its .cpp files and tests; not a public header.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "rendezvous/discovery/cloud.h"
#include "rendezvous/discovery/discovery.h"

namespace rendezvous::discovery::internal {

/// The dominant plane of cloud.points[indices] by RANSAC on a strided sample, refined by least
/// squares on the sample's inliers, oriented to the sensor side; `inliers` are taken from all of
/// `indices`. False when no plane was found.
bool FitPlane(const Cloud& cloud, const std::vector<uint32_t>& indices,
              const DiscoveryParams& params, Plane* plane, std::vector<uint32_t>* inliers);

/// Connected groups of cloud.points[indices]: 4-neighbour pixels closer than `tolerance` for
/// organised clouds, a kd-tree radius search otherwise. Each group is sorted ascending.
std::vector<std::vector<uint32_t>> ClusterPoints(const Cloud& cloud,
                                                 const std::vector<uint32_t>& indices,
                                                 double tolerance);

/// A convex polygon in a plane's own 2D coordinates.
class PlaneHull {
 public:
  PlaneHull() = default;
  /// The convex hull of cloud.points[indices] projected onto `plane`.
  PlaneHull(const Plane& plane, const Cloud& cloud, const std::vector<uint32_t>& indices);
  /// True when p's projection lies inside the hull or within `margin` metres outside it.
  bool Contains(const Eigen::Vector3f& p, float margin = 0.f) const;
  bool empty() const { return vertices_.size() < 3; }
  /// Largest distance between two hull vertices (0 for fewer than 2).
  double Diameter() const;

 private:
  Eigen::Vector2f Project(const Eigen::Vector3f& p) const;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f u_ = Eigen::Vector3f::UnitX();
  Eigen::Vector3f v_ = Eigen::Vector3f::UnitY();
  std::vector<Eigen::Vector2f> vertices_;  ///< counter-clockwise
};

}  // namespace rendezvous::discovery::internal
