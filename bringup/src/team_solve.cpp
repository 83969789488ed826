// The team's graph and its solutions after a recorded-data mission (see team_solve.h).
#include "team_solve.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/union_find.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/objective.h"
#include "team_run.h"

namespace rendezvous::cli {

PoseGraph Subgraph(const PoseGraph& g, const std::set<uint32_t>& robots, bool inter_robot) {
  PoseGraph s;
  for (size_t i = 0; i < g.NumVariables(); ++i) {
    if (robots.count(g.KeyAt(i).robot_id)) s.AddVariable(g.KeyAt(i), g.Estimate(i));
  }
  for (const auto& f : g.factors()) {
    if (!inter_robot && f.IsInterRobot()) continue;
    if (robots.count(f.from.robot_id) && robots.count(f.to.robot_id)) s.AddFactor(f);
  }
  return s;
}

TeamSolve SolveTeams(const std::vector<std::pair<uint32_t, std::string>>& robots,
                     const ExperimentConfig& cfg, const std::string& out, bool verbose) {
  TeamSolve r;
  PoseGraph& graph = r.graph;
  uint32_t n = 0;
  // The team's graph from the robots' files; a constraint in both robots' files counts once.
  std::vector<PoseGraph> locals;
  for (const auto& [id, dir] : robots) {
    const PoseGraph g = ReadG2o(dir + "/graph.g2o", {G2oKeyFormat::kGtsamSymbol, id});
    for (size_t i = 0; i < g.NumVariables(); ++i) {
      if (g.KeyAt(i).robot_id == id) graph.AddVariable(g.KeyAt(i), g.Estimate(i));
    }
    r.missions[id] = ReadJsonFile(dir + "/mission.json");
    locals.push_back(g);
    n = std::max(n, id + 1);
  }
  std::set<std::pair<Key, Key>> seen;
  for (const auto& g : locals) {
    for (const auto& f : g.factors()) {
      if (!graph.HasVariable(f.from) || !graph.HasVariable(f.to)) continue;
      if (f.IsInterRobot() && !seen.insert({f.from, f.to}).second) continue;
      graph.AddFactor(f);
    }
  }
  WriteG2o(graph, out + "/team_graph.g2o", G2oKeyFormat::kGtsamSymbol);
  UnionFind uf(n);
  for (const auto& f : graph.factors()) {
    if (f.IsInterRobot()) uf.Union(f.from.robot_id, f.to.robot_id);
  }
  const std::vector<int> label = uf.Labels();
  std::map<int, std::set<uint32_t>> team_of;
  for (const auto& [id, dir] : robots) team_of[label[id]].insert(id);
  for (const auto& [l, members] : team_of) r.teams.push_back(members);

  // Each team: centralized optimum and Distributed Gauss-Seidel over DDS; a robot that met no
  // one keeps its own optimum. Each robot alone: its own graph without inter-robot constraints.
  r.distributed = r.centralized = r.alone = r.odometry = graph.estimates();
  for (const auto& members : r.teams) {
    const PoseGraph sub = Subgraph(graph, members, true);
    std::vector<Pose3> central = optimizer::ChordalInitialization(sub);
    const optimizer::Summary cs = optimizer::SolveCentralized(sub, &central);
    std::vector<Pose3> dist = central;
    Json t;
    t["robots"] = members;
    t["inter_robot_constraints"] = sub.NumInterRobotFactors();
    t["centralized_termination"] = optimizer::ToString(cs.termination);
    if (members.size() >= 2) {
      const uint32_t lead = *members.begin();
      const std::string dir = out + "/optimizer/team" + std::to_string(lead);
      std::filesystem::create_directories(dir);
      if (verbose)
        std::fprintf(stderr, "[run] optimizing team %s over DDS\n",
                     YamlList({members.begin(), members.end()}).c_str());
      TeamRun run = RunTeamOverDds(
          sub, cfg, dir,
          cfg.name + "-dgs" + std::to_string(lead) + "-" + std::to_string(::getpid()), verbose);
      if (!run.failure.empty()) {
        r.failure = run.failure;
        return r;
      }
      dist = run.poses;
      for (const char* k : {"iterations", "messages", "bytes_sent", "wall_time_s"}) {
        if (run.report.contains(k)) t[k] = std::move(run.report[k]);
      }
      for (Json& p : run.report["processes"]) r.processes.push_back(std::move(p));
    }
    t["cost_distributed"] = optimizer::ChordalCost(sub, dist);
    t["cost_centralized"] = optimizer::ChordalCost(sub, central);
    r.teams_json.push_back(std::move(t));
    for (size_t i = 0; i < sub.NumVariables(); ++i) {
      r.distributed[graph.IndexOf(sub.KeyAt(i))] = dist[i];
      r.centralized[graph.IndexOf(sub.KeyAt(i))] = central[i];
    }
  }
  for (const auto& [id, dir] : robots) {
    const PoseGraph own = Subgraph(graph, {id}, false);
    std::vector<Pose3> est = optimizer::ChordalInitialization(own);
    optimizer::SolveCentralized(own, &est);
    for (size_t i = 0; i < own.NumVariables(); ++i) r.alone[graph.IndexOf(own.KeyAt(i))] = est[i];
  }
  return r;
}

}  // namespace rendezvous::cli
