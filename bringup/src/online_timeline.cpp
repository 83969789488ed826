#include "online_timeline.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/objective.h"

namespace rendezvous::cli {

namespace {

struct MemberRun {
  uint32_t robot = 0;
  Json entry;
  std::string where;  // "robotK/runs.json: runs[i]", for errors
};

// Team ATE (one SE(3) alignment for all members' keyframes) of `est` (indexed like g).
double TeamAte(const PoseGraph& g, const std::vector<Pose3>& est,
               const simulator::ObjectWorld& world) {
  Trajectory ref, e;
  for (size_t v = 0; v < g.NumVariables(); ++v) {
    const Key& k = g.KeyAt(v);
    if (k.kind != KeyKind::kPose) continue;
    const auto& truth = world.robots.at(k.robot_id).T_world_robot;
    if (k.index >= truth.size()) throw Error("keyframe " + k.ToString() + " has no ground truth");
    const double stamp = static_cast<double>(ref.size());
    ref.push_back({stamp, truth[k.index]});
    e.push_back({stamp, est[v]});
  }
  return eval::ComputeAte(ref, e).translation.rmse;
}

// One completed run: the team graph (each member's own variables at its estimate, factors
// once each), its centralized optimum, both costs and both team ATEs.
Json Evaluate(uint32_t run, const Json& first, const std::set<uint32_t>& team,
              const std::vector<MemberRun>& members, const std::string& out,
              const simulator::ObjectWorld& world, std::map<uint32_t, size_t>* last_constraints_of,
              OnlineTimeline* result) {
  std::map<uint32_t, size_t>& last_constraints = *last_constraints_of;
  // The team graph: each member's own variables at its estimate; factors once each.
  PoseGraph g;
  std::vector<PoseGraph> parts;
  double t_end = 0.0;
  int64_t messages = 0, rotation = 0, pose = 0, refine = 0, exchanges = 0, waves = 0;
  bool warm = false;
  // Fields of runs.json entries written before refinement and warm starts existed count as 0.
  auto count = [](const MemberRun& m, const char* key) {
    const Json* v = JsonFind(m.entry, key);
    return v ? JsonInteger(*v, JsonPath(m.where, key)) : 0;
  };
  auto field = [](const MemberRun& m, const char* key) -> const Json& {
    return JsonField(m.entry, key, m.where);
  };
  for (const auto& m : members) {
    const std::string file = out + "/robot" + std::to_string(m.robot) + "/" +
                             JsonString(field(m, "estimate"), JsonPath(m.where, "estimate"));
    parts.push_back(ReadG2o(file, {G2oKeyFormat::kGtsamSymbol, m.robot}));
    for (size_t i = 0; i < parts.back().NumVariables(); ++i) {
      const Key& k = parts.back().KeyAt(i);
      if (k.robot_id == m.robot) g.AddVariable(k, parts.back().Estimate(i));
    }
    t_end = std::max(t_end, JsonNumber(field(m, "t_end_s"), JsonPath(m.where, "t_end_s")));
    messages += JsonInteger(field(m, "messages_sent"), JsonPath(m.where, "messages_sent"));
    rotation = std::max(
        rotation, JsonInteger(field(m, "rotation_rounds"), JsonPath(m.where, "rotation_rounds")));
    pose = std::max(pose, JsonInteger(field(m, "pose_rounds"), JsonPath(m.where, "pose_rounds")));
    refine = std::max(refine, count(m, "refine_steps"));
    exchanges = std::max(exchanges, count(m, "refine_exchanges"));
    waves = std::max(waves, count(m, "warm_waves"));
    const Json* w = JsonFind(m.entry, "warm");
    warm = warm || (w && JsonBool(*w, JsonPath(m.where, "warm")));
  }
  std::set<std::pair<Key, Key>> seen;
  for (const auto& p : parts) {
    for (const auto& f : p.factors()) {
      if (!g.HasVariable(f.from) || !g.HasVariable(f.to)) continue;
      if (f.IsInterRobot() && !seen.insert({std::min(f.from, f.to), std::max(f.from, f.to)}).second)
        continue;
      g.AddFactor(f);
    }
  }
  const std::vector<Pose3> dist = g.estimates();
  std::vector<Pose3> central = optimizer::ChordalInitialization(g);
  optimizer::SolveCentralized(g, &central);
  Json e;
  e["run"] = run;
  e["t_s"] = first["t_call_s"];
  e["t_end_s"] = t_end;
  e["robots"] = team;
  const uint32_t coordinator = *team.begin();
  const size_t constraints = g.NumInterRobotFactors();
  e["constraints"] = constraints;
  e["constraints_added"] =
      static_cast<int64_t>(constraints) - static_cast<int64_t>(last_constraints[coordinator]);
  last_constraints[coordinator] = constraints;
  e["keyframes_and_objects"] = g.NumVariables();
  e["cost"] = optimizer::ChordalCost(g, dist);
  e["cost_centralized"] = optimizer::ChordalCost(g, central);
  const double ate = TeamAte(g, dist, world), ate_c = TeamAte(g, central, world);
  e["ate_m"] = ate;
  e["ate_centralized_m"] = ate_c;
  e["ate_ratio"] = ate / std::max(ate_c, 1e-12);
  Json rounds;
  rounds["rotation"] = rotation;
  rounds["pose"] = pose;
  rounds["refine_steps"] = refine;
  rounds["refine_exchanges"] = exchanges;
  rounds["warm_waves"] = waves;
  e["rounds"] = std::move(rounds);
  e["warm_start"] = warm;
  e["messages"] = messages;
  result->worst_ate_ratio = std::max(result->worst_ate_ratio, ate / std::max(ate_c, 1e-12));
  return e;
}

}  // namespace

OnlineTimeline EvaluateOnlineRuns(const std::string& out, const simulator::ObjectWorld& world) {
  std::map<uint32_t, std::vector<MemberRun>> by_run;
  for (uint32_t r = 0; r < world.robots.size(); ++r) {
    const std::string path = out + "/robot" + std::to_string(r) + "/runs.json";
    if (!std::filesystem::exists(path)) continue;
    const Json j = ReadJsonFile(path);
    const Json& runs = JsonArray(JsonField(j, "runs", path + ":"), path + ": runs");
    for (size_t i = 0; i < runs.size(); ++i) {
      const std::string where = JsonPath(path + ": runs", i);
      const auto run = static_cast<uint32_t>(
          JsonInteger(JsonField(runs[i], "run", where), JsonPath(where, "run"), 0, UINT32_MAX));
      // The fields read below without a check (t_call_s, ok, reason, team) are checked here.
      JsonNumber(JsonField(runs[i], "t_call_s", where), JsonPath(where, "t_call_s"));
      JsonBool(JsonField(runs[i], "ok", where), JsonPath(where, "ok"));
      JsonString(JsonField(runs[i], "reason", where), JsonPath(where, "reason"));
      for (const Json& m : JsonArray(JsonField(runs[i], "team", where), JsonPath(where, "team"))) {
        JsonInteger(m, JsonPath(where, "team"), 0, UINT32_MAX);
      }
      by_run[run].push_back({r, runs[i], where});
    }
  }
  OnlineTimeline result;
  std::map<uint32_t, size_t> last_constraints;  // by coordinator
  std::vector<std::pair<double, Json>> entries;
  for (const auto& [run, members] : by_run) {
    const Json& first = members.front().entry;
    std::set<uint32_t> team;
    for (const Json& m : first["team"]) team.insert(m.get<uint32_t>());
    std::string failure;
    std::set<uint32_t> completed;
    for (const auto& m : members) {
      if (m.entry["ok"].get<bool>()) {
        completed.insert(m.robot);
      } else if (failure.empty()) {
        failure = "robot " + std::to_string(m.robot) + ": " + m.entry["reason"].get<std::string>();
      }
    }
    for (uint32_t m : team) {
      if (!completed.count(m) && failure.empty())
        failure = "robot " + std::to_string(m) + " never started it";
    }
    if (!failure.empty()) {
      Json a;
      a["run"] = run;
      a["t_s"] = first["t_call_s"];
      a["reason"] = failure;
      result.abandoned.push_back(std::move(a));
      continue;
    }
    try {
      Json e = Evaluate(run, first, team, members, out, world, &last_constraints, &result);
      const double t = e["t_s"].get<double>();
      entries.emplace_back(t, std::move(e));
    } catch (const std::exception& ex) {
      Json a;
      a["run"] = run;
      a["t_s"] = first["t_call_s"];
      a["reason"] = std::string("cannot evaluate: ") + ex.what();
      result.abandoned.push_back(std::move(a));
    }
  }
  std::stable_sort(entries.begin(), entries.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [t, e] : entries) result.timeline.push_back(std::move(e));
  return result;
}

}  // namespace rendezvous::cli
