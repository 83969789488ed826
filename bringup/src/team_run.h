// The Distributed Gauss-Seidel team over DDS on this host: one optimizer container and one
// radio process per robot (the radio bridges the robot's domain to the team domain), run to
// convergence. Shared by `rendezvous run` for pose-graph datasets and object experiments.
#pragma once

#include <atomic>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiment.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::cli {

/// "[1, 2, 3]": a YAML flow list of robot ids for the processes' params files.
std::string YamlList(const std::vector<uint32_t>& v);

/// Set by SIGINT / SIGTERM once InstallInterruptHandlers() ran.
std::atomic<bool>& Interrupted();
void InstallInterruptHandlers();

struct TeamRun {
  std::string failure;          ///< empty when every robot finished
  std::vector<Pose3> poses;     ///< the team's estimate, indexed as the graph's variables
  std::vector<uint32_t> order;  ///< the Gauss-Seidel order used
  /// Robots lost for good (ExperimentConfig::lost_after_s): `poses` holds the graph's initial
  /// estimates for theirs; report.json `lost_robots` and `missing` describe them.
  std::vector<uint32_t> lost;
  Json report;  ///< robot_results, iterations, messages, bytes_sent, processes, links, times
};

/// report `lost_robots` (ids) and `missing`: per lost robot its poses (count, first and last
/// key), its inter-robot edges and the robots they join, i.e. the parts of the map the team's
/// result does not have.
void AddLostRobots(const PoseGraph& graph, const std::vector<uint32_t>& lost, Json* report);

/// Writes DIR/robotK/{graph.g2o, params.yaml} for every robot of `graph` (>= 2 robots, one
/// connected team), starts the processes, waits, stops them and merges their results.
/// `session` names the DDS partitions (unique per run). Throws ConfigError / IoError for bad
/// input; process failures and time-outs are reported in `failure`.
TeamRun RunTeamOverDds(const PoseGraph& graph, const ExperimentConfig& cfg, const std::string& out,
                       const std::string& session, bool verbose);

}  // namespace rendezvous::cli
