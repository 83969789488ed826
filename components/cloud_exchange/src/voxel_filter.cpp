#include "rendezvous/cloud_exchange/voxel_filter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rendezvous::cloud_exchange {
namespace {

// 21 bits per axis: +-2^20 voxels around the origin (+-52 km at 5 cm); points beyond are
// skipped like non-finite ones.
constexpr int64_t kHalfRange = int64_t{1} << 20;

bool VoxelKey(const Eigen::Vector3f& p, double voxel_m, uint64_t* key) {
  uint64_t k = 0;
  for (int i = 0; i < 3; ++i) {
    const double c = std::floor(static_cast<double>(p[i]) / voxel_m);
    if (!(c >= -kHalfRange && c < kHalfRange)) return false;  // also NaN
    k = (k << 21) | static_cast<uint64_t>(static_cast<int64_t>(c) + kHalfRange);
  }
  *key = k;
  return true;
}

}  // namespace

VoxelGrid::VoxelGrid(double voxel_m) : voxel_m_(voxel_m) {
  if (!(voxel_m > 0)) {
    std::fprintf(stderr, "VoxelGrid: voxel_m must be > 0, got %g\n", voxel_m);
    std::abort();
  }
}

void VoxelGrid::Insert(const Eigen::Vector3f& p) {
  uint64_t key = 0;
  if (!p.allFinite() || !VoxelKey(p, voxel_m_, &key)) {
    ++skipped_;
    return;
  }
  Cell& c = cells_[key];
  c.sum += p.cast<double>();
  ++c.count;
}

void VoxelGrid::Insert(const std::vector<Eigen::Vector3f>& points) {
  for (const auto& p : points) Insert(p);
}

std::vector<Eigen::Vector3f> VoxelGrid::Points() const {
  std::vector<std::pair<uint64_t, const Cell*>> sorted;
  sorted.reserve(cells_.size());
  for (const auto& [k, c] : cells_) sorted.emplace_back(k, &c);
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Vector3f> out;
  out.reserve(sorted.size());
  for (const auto& [k, c] : sorted) out.push_back((c->sum / c->count).cast<float>());
  return out;
}

std::vector<Eigen::Vector3f> VoxelFilter(const std::vector<Eigen::Vector3f>& points,
                                         double voxel_m) {
  VoxelGrid g(voxel_m);
  g.Insert(points);
  return g.Points();
}

}  // namespace rendezvous::cloud_exchange
