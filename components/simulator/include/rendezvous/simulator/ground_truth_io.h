// Ground truth of an object world written next to an experiment's output.
#pragma once

#include <string>

#include "rendezvous/simulator/object_world.h"

namespace rendezvous::simulator {

/// Writes into `dir` (created if missing):
/// - robotK_gt.tum: T_world_robot per keyframe, `t tx ty tz qx qy qz qw` (TUM RGB-D format);
/// - objects_gt.json: {"objects": [{id, class, pose: {position, quaternion_xyzw}, extent}]}
///   with T_world_object (bounding-box centre, z up) and the full box size in metres;
/// - rendezvous_gt.json: {"comm_range_m", "windows": [{robot_a, robot_b, start_s, end_s}]}.
/// Throws IoError when a file cannot be written.
void WriteGroundTruth(const ObjectWorld& world, const std::string& dir);

}  // namespace rendezvous::simulator
