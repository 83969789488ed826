// The `map_export` component, one in every robot's container, on the lockstep clock (send
// phase: after the radio delivered, the front-end sensed, the mapper mapped and the team
// optimizer optimized). On the robot's domain it reads the front-end's depth clouds
// (rt/rendezvous/point_cloud) and camera extrinsics (rt/rendezvous/camera_info), the mapper's
// graph (rt/rendezvous/local_graph) and own objects (rt/rendezvous/own_objects), the lists other
// robots sent through the radio (rt/rendezvous/object_map) and the team optimizer's estimate
// after each team run (rt/rendezvous/team_estimate), and keeps them in a RobotMap. It writes
// map.bt, objects.json, objects.ply, map_trajectory.tum and map_export.json into its output
// folder at the mission's last tick (or at shutdown if the mission did not end), and whenever
// an ExportRequest_ for its robot arrives on rt/rendezvous/export_request, answering on
// rt/rendezvous/export_reply with the files written.
#pragma once

#include <memory>
#include <string>

#include "rendezvous/interfaces/component.h"
#include "rendezvous/map_export/robot_map.h"

namespace rendezvous::map_export {

/// The `map_export` YAML section. Unknown keys are errors naming the field.
struct MapExportParams {
  std::string catalogue;  ///< catalogue.yaml or its folder (required): the class names
  RobotMapParams map;  ///< resolution_m (0.1 m), max_range_m (6 m), max_points_per_keyframe (5000)
  std::string output_dir;  ///< where the files go; empty (default): the container's --out
  int expect_optimizer =
      1;  ///< team optimizers (0 or 1) whose estimates to wait for before the clock starts

  /// Throws ConfigError naming the field (and the catalogue's own errors).
  static MapExportParams FromParams(const ParamNode& node);
};

}  // namespace rendezvous::map_export
