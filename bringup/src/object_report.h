// Evaluation of an object experiment: the team's estimate against the simulator's ground truth,
// each robot's own map (robotK/map.bt, objects.json, written by its map_export component)
// against the true objects, trajectories, and the HTML report with SVG plots.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/simulator/object_world.h"
// TeamSummary(report): the teams of a run as plain-text lines for the terminal.
#include "report_teams.h"

namespace rendezvous::cli {

struct ObjectRunData {
  const simulator::ObjectWorld* world = nullptr;
  PoseGraph graph;                    ///< the team's graph (poses and objects, all robots)
  std::vector<Pose3> distributed;     ///< estimate per graph variable (DGS or own map)
  std::vector<Pose3> centralized;     ///< the same graph solved centrally
  std::vector<int> team;              ///< per robot id: the number of its connected team
  std::map<uint32_t, Json> missions;  ///< robotK/mission.json
  std::vector<Json> links;            ///< radio links of the mapping and optimizing phases
  std::string exchange =
      "objects";  ///< what crossed the links while mapping: objects | point_clouds
  std::map<uint32_t, Json> radio_links;      ///< robotK/radio_links.json of the mapping phase
  std::map<uint32_t, Json> cloud_exchanges;  ///< robotK/cloud_exchange.json (point_clouds only)
  std::string out;
};

/// Adds ate_m, ate_centralized_m, objects, memory_bytes, exchange and the link set-up numbers to
/// `report` (measured at the radios; see WriteLinkSetup in object_report.cpp). Reads every
/// robot's map files (robotK/map.bt, objects.json, map_trajectory.tum, map_export.json), aligns
/// each map's frame to the world through the robot's own trajectory in it, and adds per robot
/// maps.robotK (frame, object metrics, OctoMap size). The top-level files map.bt, objects.json
/// and objects.ply are a copy of one robot's map (map_source: the lowest id of the largest
/// team), and the top-level object metrics are that map's: mapped objects matched one-to-one to
/// true objects of their class within 1 m (eval::MatchObjects), objects_evaluated (matched
/// pairs), objects_mapped, objects_true, object_precision, object_recall,
/// object_position_rmse_m (over the matched pairs); octomap (robots, occupied_leaves,
/// memory_bytes, resolution_m, frame_in_world, trajectories); landmarks (count, count_per_robot,
/// true_count, matched, position_rmse_m, gate_m, association_accuracy from
/// robotK/associations.json: see object_association_report.h). Adds inter_robot_constraints to each
/// of report.teams. Writes robotK.tum (the post-mission estimate) and report.html (teams first: see
/// report_teams.h) into data.out. Throws IoError / ParseError naming a missing or malformed robot
/// file.
void EvaluateAndExport(const ObjectRunData& data, Json* report);

}  // namespace rendezvous::cli
