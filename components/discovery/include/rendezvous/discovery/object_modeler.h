// Object modeling across keyframes (Choudhary et al., IROS 2014, "object modeling"; thesis
// defence part 3): segments of one object seen from several keyframes are aggregated, through
// the keyframe poses, into one voxelised model; a new segment joins the nearest model.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "rendezvous/discovery/cloud.h"
#include "rendezvous/discovery/discovery.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::discovery {

struct ModelerParams {
  double voxel_size_m = 0.005;           ///< voxel grid leaf of the models
  double association_distance_m = 0.08;  ///< a segment whose centroid is this close joins a model
  double min_overlap = 0.3;  ///< or: this share of its voxels touches the model's voxels
  bool IsValid(std::string* why) const;
};

/// Voxel grid filter: one point per occupied voxel of side `leaf` (the centroid of its points).
/// NaN points are skipped; the output is sorted by voxel.
std::vector<Eigen::Vector3f> VoxelGridFilter(const std::vector<Eigen::Vector3f>& points,
                                             double leaf);

/// One aggregated object. Its frame has the world's axes and its origin at the centroid of the
/// first segment (T_world_object = (I, centroid_world)), so the model never moves under merges.
class ObjectModel {
 public:
  ObjectModel(int id, const Eigen::Vector3d& origin_world, double voxel_size);

  int id() const { return id_; }
  const Pose3& T_world_object() const { return T_world_object_; }
  /// Voxelised points in the object frame (one per voxel, the centroid of all points added).
  std::vector<Eigen::Vector3f> Points() const;
  /// Centroid of all points ever added, world frame.
  Eigen::Vector3d CentroidWorld() const;
  size_t NumVoxels() const { return voxels_.size(); }
  int num_observations() const { return num_observations_; }
  const std::vector<int>& keyframes() const { return keyframes_; }

  /// Adds world-frame points of one observation from `keyframe`.
  void Add(const std::vector<Eigen::Vector3d>& points_world, int keyframe);
  /// Share of `points_world` whose voxel or a neighbouring voxel is occupied in the model.
  double Overlap(const std::vector<Eigen::Vector3d>& points_world) const;

 private:
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    uint32_t count = 0;
  };
  int64_t Key(const Eigen::Vector3d& p_object) const;

  int id_;
  Pose3 T_world_object_;
  double voxel_;
  std::unordered_map<int64_t, Cell> voxels_;
  Eigen::Vector3d sum_world_ = Eigen::Vector3d::Zero();
  size_t count_ = 0;
  int num_observations_ = 0;
  std::vector<int> keyframes_;
};

/// Aggregates segments into object models, one keyframe at a time.
class ObjectModeler {
 public:
  /// Throws ConfigError when `params` is invalid.
  explicit ObjectModeler(ModelerParams params = {});

  /// Adds one segment, given as sensor-frame points seen from a keyframe with pose
  /// T_world_sensor. It joins the model with the nearest centroid when that is within
  /// association_distance_m or overlaps it by min_overlap; otherwise it starts a new model.
  /// Returns the model id. Empty (or all-NaN) segments are ignored and return -1.
  int AddSegment(const Pose3& T_world_sensor, const std::vector<Eigen::Vector3f>& points_sensor,
                 int keyframe = -1);
  /// Adds every segment of one discovery result on `cloud`; returns their model ids.
  std::vector<int> AddKeyframe(const Pose3& T_world_sensor, const Cloud& cloud,
                               const std::vector<Segment>& segments, int keyframe = -1);

  const std::vector<ObjectModel>& models() const { return models_; }

 private:
  ModelerParams params_;
  std::vector<ObjectModel> models_;
};

}  // namespace rendezvous::discovery
