// OctoMap occupancy map fused from posed point clouds, written as an OctoMap binary tree (.bt).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::map_export {

/// Occupancy model of the octree; defaults are OctoMap's (Hornung et al., Auton. Robots 2013).
struct OctomapParams {
  double resolution_m = 0.05;    ///< edge of a leaf voxel, m
  double max_range_m = 10.0;     ///< longer rays add free space up to here only; 0 = no limit, m
  double prob_hit = 0.7;         ///< P(occupied | endpoint in voxel), (0.5, 1)
  double prob_miss = 0.4;        ///< P(occupied | ray through voxel), (0, 0.5)
  double clamping_min = 0.1192;  ///< lower occupancy clamp (keeps the map updatable), (0, 1)
  double clamping_max = 0.971;   ///< upper occupancy clamp, (0, 1)
  double occupancy_threshold = 0.5;  ///< occupied above this probability, (clamp_min, clamp_max)
  /// One ray per distinct endpoint voxel instead of per point (OctoMap's `discretize`): much
  /// faster for dense clouds, slightly different free space near grazing surfaces.
  bool discretize = false;

  bool IsValid(std::string* why) const;
  /// Reads a params section (keys as the field names); throws ConfigError naming the field.
  static OctomapParams FromParams(const ParamNode& node);
};

enum class Occupancy { kUnknown, kFree, kOccupied };

struct OctomapStats {
  double resolution_m = 0.0;
  std::size_t occupied_leaves = 0;  ///< leaves (at any depth, after pruning) that are occupied
  std::size_t free_leaves = 0;
  double occupied_volume_m3 = 0.0;
  double free_volume_m3 = 0.0;
  std::size_t memory_bytes = 0;  ///< OcTree::memoryUsage()
  std::size_t clouds_inserted = 0;
  std::size_t points_inserted = 0;  ///< finite points given to the ray caster
  std::size_t points_skipped = 0;   ///< NaN / inf points (depth holes) that were dropped
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();  ///< bounds of the known space, world frame
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
};

/// Fuses posed clouds into one octree by ray casting (OcTree::insertPointCloud): voxels on each
/// sensor-to-point ray get a miss, the endpoint voxel a hit; a voxel hit by any point of a cloud
/// is not also marked free by that cloud. Not thread-safe. OctoMap stays out of this header.
class OctomapBuilder {
 public:
  /// Throws ConfigError naming the field when `params` is invalid.
  explicit OctomapBuilder(const OctomapParams& params = {});
  ~OctomapBuilder();
  OctomapBuilder(OctomapBuilder&&) noexcept;
  OctomapBuilder& operator=(OctomapBuilder&&) noexcept;
  OctomapBuilder(const OctomapBuilder&) = delete;
  OctomapBuilder& operator=(const OctomapBuilder&) = delete;

  /// Reads a .bt file (any resolution; the file's resolution replaces params.resolution_m).
  /// Throws IoError when it cannot be opened, ParseError naming it when it is not a .bt tree.
  static OctomapBuilder ReadOctomap(const std::string& path, OctomapParams params = {});

  /// Inserts one cloud. `points_sensor` are in the sensor frame; T_world_sensor maps them to
  /// the world frame, and its translation is the origin of every ray. Non-finite points are
  /// skipped (counted in Stats().points_skipped).
  void InsertCloud(const std::vector<Eigen::Vector3f>& points_sensor, const Pose3& T_world_sensor);
  void InsertCloud(const std::vector<Eigen::Vector3d>& points_sensor, const Pose3& T_world_sensor);

  /// Occupancy of the voxel that holds `p_world` (kUnknown outside the observed space).
  Occupancy Query(const Eigen::Vector3d& p_world) const;
  /// Walks the leaves: O(number of leaves).
  OctomapStats Stats() const;

  /// Writes the tree as an OctoMap binary file (.bt, maximum-likelihood occupancy: 2 bits per
  /// node, readable by OcTree::readBinary and octovis). The tree itself is not changed.
  /// Throws IoError naming the path when it cannot be written.
  void WriteOctomap(const std::string& path) const;

  const OctomapParams& params() const { return params_; }

 private:
  struct Impl;
  OctomapParams params_;
  std::unique_ptr<Impl> impl_;
  std::size_t clouds_inserted_ = 0;
  std::size_t points_inserted_ = 0;
  std::size_t points_skipped_ = 0;
};

}  // namespace rendezvous::map_export
