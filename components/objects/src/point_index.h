// Nearest-neighbour queries over a fixed point set (a PCL kd-tree behind a PCL-free header).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace rendezvous::objects {

class PointIndex {
 public:
  /// Keeps a copy of the points; they must be finite.
  explicit PointIndex(const std::vector<Eigen::Vector3f>& points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  size_t size() const { return size_; }
  /// Index of the nearest point, or -1 when the set is empty; *squared_distance is set.
  int Nearest(const Eigen::Vector3f& query, float* squared_distance) const;
  /// Indices of the k nearest points (fewer when the set is smaller), nearest first.
  std::vector<int> Knn(const Eigen::Vector3f& query, int k) const;
  /// Indices of all points within radius.
  std::vector<int> Radius(const Eigen::Vector3f& query, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  size_t size_ = 0;
};

}  // namespace rendezvous::objects
