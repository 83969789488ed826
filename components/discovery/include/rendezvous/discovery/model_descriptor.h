// The compact descriptor of an object model that crosses the radio: its pose, its floor normal
// and its surface voxelised and quantised (int16 millimetres in the object frame).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rendezvous/discovery/object_modeler.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::discovery {

/// Limits every received descriptor is checked against (ObjectModelList_ bounds).
inline constexpr std::size_t kMaxDescriptorPoints = 8000;
inline constexpr std::size_t kMaxDescriptorKeyframes = 4096;
inline constexpr std::size_t kMaxListObjects = 16;

struct ModelDescriptor {
  int id = 0;                                          ///< the model's id at its robot
  Pose3 T_odom_object;                                 ///< the model frame in the robot's odometry
  Eigen::Vector3d up_odom = Eigen::Vector3d::UnitZ();  ///< floor normal, odometry frame
  double voxel_m = 0.02;                               ///< voxel of the points below, m
  std::vector<int16_t> xyz_mm;  ///< object-frame points, x y z interleaved, mm
  uint32_t num_observations = 0;
  std::vector<uint32_t> keyframes;  ///< the robot's keyframes that saw it, ascending

  std::size_t NumPoints() const { return xyz_mm.size() / 3; }
};

/// One robot's object models after one of its keyframes (what ObjectModelList_ carries).
struct ModelList {
  uint32_t robot = 0;
  uint64_t keyframe = 0;  ///< the latest keyframe aggregated
  uint64_t stamp_ns = 0;
  Eigen::Vector4d floor_odom = Eigen::Vector4d::Zero();  ///< n, d of the floor, n up
  std::vector<ModelDescriptor> objects;                  ///< largest first
};

/// The descriptor of `model`: its points re-voxelised at `voxel_m` (at most max_points, evenly
/// thinned) and rounded to millimetres; points beyond +-32.767 m of its origin are left out.
/// Throws ValueError when voxel_m <= 0 or max_points is 0 or above kMaxDescriptorPoints.
ModelDescriptor Describe(const ObjectModel& model, const Eigen::Vector3d& up_odom, double voxel_m,
                         std::size_t max_points = 4000);

/// The descriptor's points in its object frame, metres.
std::vector<Eigen::Vector3f> DescriptorPoints(const ModelDescriptor& d);

/// Throws MessageError naming what is wrong: points not a multiple of 3 or above the limit,
/// too many keyframes, non-finite or non-rigid pose, up not a unit vector, voxel outside
/// (0, 1] m.
void Validate(const ModelDescriptor& d);

/// Bytes of the descriptor's payload (what the radio carries, without DDS headers).
std::size_t PayloadBytes(const ModelDescriptor& d);

}  // namespace rendezvous::discovery
