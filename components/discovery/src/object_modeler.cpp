// Object models aggregated over keyframes in a voxel grid (no PCL: a hash of voxel keys).
#include "rendezvous/discovery/object_modeler.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::discovery {
namespace {

// 21 bits per axis: +-2^20 voxels around the object origin (5 km at 5 mm).
constexpr int64_t kAxisOffset = int64_t{1} << 20;
constexpr int64_t kAxisMask = (int64_t{1} << 21) - 1;

int64_t PackKey(int64_t x, int64_t y, int64_t z) {
  return (((x + kAxisOffset) & kAxisMask) << 42) | (((y + kAxisOffset) & kAxisMask) << 21) |
         ((z + kAxisOffset) & kAxisMask);
}

}  // namespace

bool ModelerParams::IsValid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(voxel_size_m > 0)) return fail("voxel_size_m must be > 0");
  if (!(association_distance_m >= 0)) return fail("association_distance_m must be >= 0");
  if (!(min_overlap > 0 && min_overlap <= 1)) return fail("min_overlap must be in (0, 1]");
  return true;
}

std::vector<Eigen::Vector3f> VoxelGridFilter(const std::vector<Eigen::Vector3f>& points,
                                             double leaf) {
  std::map<std::array<int64_t, 3>, std::pair<Eigen::Vector3d, uint32_t>> cells;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const std::array<int64_t, 3> key{static_cast<int64_t>(std::floor(p.x() / leaf)),
                                     static_cast<int64_t>(std::floor(p.y() / leaf)),
                                     static_cast<int64_t>(std::floor(p.z() / leaf))};
    auto& cell = cells.try_emplace(key, Eigen::Vector3d::Zero(), 0u).first->second;
    cell.first += p.cast<double>();
    ++cell.second;
  }
  std::vector<Eigen::Vector3f> out;
  out.reserve(cells.size());
  for (const auto& [key, cell] : cells) out.push_back((cell.first / cell.second).cast<float>());
  return out;
}

ObjectModel::ObjectModel(int id, const Eigen::Vector3d& origin_world, double voxel_size)
    : id_(id), T_world_object_(Eigen::Matrix3d::Identity(), origin_world), voxel_(voxel_size) {}

int64_t ObjectModel::Key(const Eigen::Vector3d& p) const {
  return PackKey(static_cast<int64_t>(std::floor(p.x() / voxel_)),
                 static_cast<int64_t>(std::floor(p.y() / voxel_)),
                 static_cast<int64_t>(std::floor(p.z() / voxel_)));
}

std::vector<Eigen::Vector3f> ObjectModel::Points() const {
  std::vector<std::pair<int64_t, Eigen::Vector3f>> keyed;
  keyed.reserve(voxels_.size());
  for (const auto& [key, cell] : voxels_)
    keyed.emplace_back(key, (cell.sum / cell.count).cast<float>());
  std::sort(keyed.begin(), keyed.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Vector3f> out;
  out.reserve(keyed.size());
  for (const auto& kv : keyed) out.push_back(kv.second);
  return out;
}

Eigen::Vector3d ObjectModel::CentroidWorld() const {
  return count_ ? Eigen::Vector3d(sum_world_ / static_cast<double>(count_)) : T_world_object_.t;
}

void ObjectModel::Add(const std::vector<Eigen::Vector3d>& points_world, int keyframe) {
  const Pose3 T_object_world = T_world_object_.Inverse();
  for (const auto& p_world : points_world) {
    const Eigen::Vector3d p = T_object_world * p_world;
    Cell& cell = voxels_[Key(p)];
    cell.sum += p;
    ++cell.count;
    sum_world_ += p_world;
    ++count_;
  }
  ++num_observations_;
  if (std::find(keyframes_.begin(), keyframes_.end(), keyframe) == keyframes_.end()) {
    keyframes_.push_back(keyframe);
  }
}

double ObjectModel::Overlap(const std::vector<Eigen::Vector3d>& points_world) const {
  if (points_world.empty()) return 0.0;
  const Pose3 T_object_world = T_world_object_.Inverse();
  size_t hits = 0;
  for (const auto& p_world : points_world) {
    const Eigen::Vector3d p = T_object_world * p_world;
    const int64_t x = static_cast<int64_t>(std::floor(p.x() / voxel_));
    const int64_t y = static_cast<int64_t>(std::floor(p.y() / voxel_));
    const int64_t z = static_cast<int64_t>(std::floor(p.z() / voxel_));
    bool hit = false;
    for (int dx = -1; dx <= 1 && !hit; ++dx) {
      for (int dy = -1; dy <= 1 && !hit; ++dy) {
        for (int dz = -1; dz <= 1 && !hit; ++dz)
          hit = voxels_.count(PackKey(x + dx, y + dy, z + dz)) > 0;
      }
    }
    hits += hit ? 1 : 0;
  }
  return static_cast<double>(hits) / points_world.size();
}

ObjectModeler::ObjectModeler(ModelerParams params) : params_(params) {
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError("object_modeler", why);
}

int ObjectModeler::AddSegment(const Pose3& T_world_sensor,
                              const std::vector<Eigen::Vector3f>& points_sensor, int keyframe) {
  std::vector<Eigen::Vector3d> world;
  world.reserve(points_sensor.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points_sensor) {
    if (!p.allFinite()) continue;
    world.push_back(T_world_sensor * p.cast<double>());
    centroid += world.back();
  }
  if (world.empty()) return -1;
  centroid /= static_cast<double>(world.size());
  // The thesis' rule: the segment matches the nearest aggregated object segment; we accept the
  // match when the centroids are close or the voxels overlap (views of different sides).
  int best = -1;
  double best_distance = std::numeric_limits<double>::max();
  for (size_t k = 0; k < models_.size(); ++k) {
    const double distance = (models_[k].CentroidWorld() - centroid).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best = static_cast<int>(k);
    }
  }
  const bool match = best >= 0 && (best_distance <= params_.association_distance_m ||
                                   models_[best].Overlap(world) >= params_.min_overlap);
  if (!match) {
    models_.emplace_back(static_cast<int>(models_.size()), centroid, params_.voxel_size_m);
    best = static_cast<int>(models_.size()) - 1;
  }
  models_[best].Add(world, keyframe);
  return models_[best].id();
}

std::vector<int> ObjectModeler::AddKeyframe(const Pose3& T_world_sensor, const Cloud& cloud,
                                            const std::vector<Segment>& segments, int keyframe) {
  std::vector<int> ids;
  ids.reserve(segments.size());
  for (const Segment& s : segments) {
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(s.indices.size());
    for (uint32_t i : s.indices) {
      if (i < cloud.size()) pts.push_back(cloud.points[i]);
    }
    ids.push_back(AddSegment(T_world_sensor, pts, keyframe));
  }
  return ids;
}

}  // namespace rendezvous::discovery
