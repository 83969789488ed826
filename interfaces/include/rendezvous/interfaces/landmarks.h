// What the object-landmark maps share (object_slam::LandmarkMapper, frontend::CentroidLandmarkMap):
// nearest-neighbour association within a gate, and the mean and scatter of a landmark's sightings.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <vector>

namespace rendezvous {

/// Nearest-neighbour data association: the candidate i in [0, n) with the smallest
/// distance(i) below `gate`, the lowest index among equals; n when none is below the gate.
/// distance(i) = +infinity rules candidate i out (another class).
template <class Distance>
size_t NearestWithinGate(size_t n, double gate, Distance&& distance) {
  size_t best = n;
  double best_distance = gate;
  for (size_t i = 0; i < n; ++i) {
    const double d = distance(i);
    if (d < best_distance) {
      best = i;
      best_distance = d;
    }
  }
  return best;
}

/// Mean and scatter (sum of (x - mean)(x - mean)^T) of a landmark's sightings.
struct PointStatistics {
  size_t count = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();

  /// scatter / (count - 1); zero for fewer than two points.
  Eigen::Matrix3d SampleCovariance() const {
    if (count < 2) return Eigen::Matrix3d::Zero();
    return scatter / (static_cast<double>(count) - 1.0);
  }
};

/// The statistics of `points` (all zero when empty).
inline PointStatistics Statistics(const std::vector<Eigen::Vector3d>& points) {
  PointStatistics s;
  s.count = points.size();
  if (points.empty()) return s;
  for (const auto& x : points) s.mean += x;
  s.mean /= static_cast<double>(points.size());
  for (const auto& x : points) s.scatter += (x - s.mean) * (x - s.mean).transpose();
  return s;
}

}  // namespace rendezvous
