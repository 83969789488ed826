// Pieces of the object world shared by its source files: validation, robot paths, random
// streams and the ray caster. Not installed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "rendezvous/simulator/object_world.h"

namespace rendezvous::simulator {

/// False when `p` is valid; otherwise the first bad field ("camera.hfov_rad") and why.
bool FirstInvalidField(const ObjectWorldParams& p, std::string* field, std::string* reason);

struct GridShape {
  int cols = 1, rows = 1;
};
/// Near-square grid of robot cells: cols = ceil(sqrt(n)), rows = ceil(n / cols).
GridShape RobotGrid(int num_robots);

/// Floor waypoints of robot `robot`'s path: a lawnmower over its cell that starts at the corner
/// farthest from the hub and detours to the hub after some lanes. Consecutive waypoints differ
/// along one axis only.
std::vector<Eigen::Vector2d> RobotWaypoints(const ObjectWorldParams& p, int robot);

/// Keyframe poses along the waypoints: turns in place of at most `max_turn_rad` per keyframe,
/// then straight steps of at most `spacing_m`. The robot faces its direction of travel.
std::vector<Pose3> SampleKeyframes(const std::vector<Eigen::Vector2d>& waypoints, double spacing_m,
                                   double max_turn_rad);

/// An independent generator per (seed, stream, index): changing one knob (say the miss rate)
/// leaves the other random draws (say the range noise) as they were.
std::mt19937_64 RandomStream(uint64_t seed, uint64_t stream, uint64_t index);

/// Scene the depth camera sees: the room (floor and walls) and the objects.
class RayCaster {
 public:
  RayCaster(const ObjectWorld& world);
  /// Casts every pixel's ray from `T_world_camera`. Per pixel (row-major): the range (< 0 when
  /// there is no return in [min_range, max_range]) and the label (0 room, k + 1 object k).
  void Cast(const Pose3& T_world_camera, std::vector<double>* range,
            std::vector<uint16_t>* label) const;
  /// Unit ray per pixel (row-major), camera frame.
  const std::vector<Eigen::Vector3d>& rays() const { return rays_camera_; }

 private:
  // An object near enough to be hit from the current camera pose.
  struct Candidate {
    size_t object;
    Eigen::Matrix3d R_object_world;
    Eigen::Vector3d origin_object;  ///< camera centre in the object frame
    Eigen::Vector3d center_world;
    double radius;  ///< bounding sphere
  };
  const ObjectWorld& world_;
  std::vector<Eigen::Vector3d> rays_camera_;  ///< unit, per pixel
};

}  // namespace rendezvous::simulator
