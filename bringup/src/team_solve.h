// After a recorded-data mission: the team's graph from the robots' files (graph.g2o,
// mission.json in each robot's folder), its connected teams, and per team the centralized
// optimum and Distributed Gauss-Seidel over DDS; each robot alone on its own graph; the
// odometry (the files' estimates). Shared by the PyFG and RGB-D experiments.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "experiment.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::cli {

struct TeamSolve {
  PoseGraph graph;  ///< every robot's variables (from its own file) and factors, once each
  /// Estimates of graph's variables: the team's (over DDS), its centralized optimum, each robot
  /// on its own graph, and the files' own estimates.
  std::vector<Pose3> distributed, centralized, alone, odometry;
  std::vector<std::set<uint32_t>> teams;  ///< robots connected by inter-robot constraints
  std::map<uint32_t, Json> missions;      ///< each robot's mission.json
  Json teams_json = Json::array();        ///< per team: robots, costs, iterations, bytes
  Json processes = Json::array();         ///< the DGS runs' processes
  std::string failure;                    ///< non-empty: a DGS run failed
};

/// `robots`: id and output folder of each robot. Writes out/team_graph.g2o and the DGS runs
/// under out/optimizer/. Throws on unreadable files (ParseError names file and line).
TeamSolve SolveTeams(const std::vector<std::pair<uint32_t, std::string>>& robots,
                     const ExperimentConfig& cfg, const std::string& out, bool verbose);

/// The variables of `robots` and the factors between them (inter-robot ones when inter_robot).
PoseGraph Subgraph(const PoseGraph& g, const std::set<uint32_t>& robots, bool inter_robot);

}  // namespace rendezvous::cli
