// Voxel-grid filter of point clouds: one point per occupied voxel, without PCL.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace rendezvous::cloud_exchange {

/// Accumulates points into a grid of cubic voxels (edge voxel_m, aligned at the origin of the
/// frame the points are in) and returns the centroid of each occupied voxel, the way PCL's
/// VoxelGrid does. Hash grid: memory grows with the occupied voxels, not with the extent.
class VoxelGrid {
 public:
  /// `voxel_m` > 0 (programmer error otherwise: aborts).
  explicit VoxelGrid(double voxel_m);
  /// Non-finite points are skipped (and counted).
  void Insert(const Eigen::Vector3f& p);
  void Insert(const std::vector<Eigen::Vector3f>& points);
  /// Centroids of the occupied voxels, ordered by voxel index (deterministic).
  std::vector<Eigen::Vector3f> Points() const;
  size_t size() const { return cells_.size(); }
  uint64_t skipped() const { return skipped_; }

 private:
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    uint32_t count = 0;
  };
  double voxel_m_;
  std::unordered_map<uint64_t, Cell> cells_;  // key: 21 bits per axis
  uint64_t skipped_ = 0;
};

/// One-shot: VoxelGrid(voxel_m) over `points`.
std::vector<Eigen::Vector3f> VoxelFilter(const std::vector<Eigen::Vector3f>& points,
                                         double voxel_m);

}  // namespace rendezvous::cloud_exchange
