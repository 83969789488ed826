// The team's estimated trajectories as files: one TUM file per robot, one g2o file for the team.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::map_export {

/// Time of a pose in seconds; by default its index.
using StampOf = std::function<double(const Key&)>;

/// Writes robot `robot`'s pose estimates T_world_body in TUM RGB-D format
/// (`# timestamp tx ty tz qx qy qz qw` header, then `t tx ty tz qx qy qz qw` per line, full
/// precision), sorted by pose index; the format ReadTum reads. Poses without an estimate
/// are left out. Returns the number of poses written. Throws IoError naming the path.
std::size_t WriteRobotTum(const PoseGraph& estimate, uint32_t robot, const std::string& path,
                          const StampOf& stamp_of = {});

/// `dir/robotK.tum` for every robot that owns a pose in `estimate`; returns the paths written.
/// `dir` must exist.
std::vector<std::string> WriteTeamTum(const PoseGraph& estimate, const std::string& dir,
                                      const StampOf& stamp_of = {});

/// The team's poses and the factors between poses as one g2o file with GTSAM symbol ids
/// (robot character in the top 8 bits, as in distributed-mapper; interfaces' WriteG2o). Object
/// variables and their factors are left out: their keys share the symbol space with poses.
/// Throws IoError naming the path, ValueError for robot ids >= 52.
void WriteTeamG2o(const PoseGraph& estimate, const std::string& path);

}  // namespace rendezvous::map_export
