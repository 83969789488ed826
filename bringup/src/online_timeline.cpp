#include "online_timeline.h"

#include <algorithm>
#include <filesystem>
#include <map>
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
};

// Team ATE (one SE(3) alignment for all members' keyframes) of `est` (indexed like g).
double TeamAte(const PoseGraph& g, const std::vector<Pose3>& est, const simulator::ObjectWorld& world) {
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
Json Evaluate(uint32_t run, const Json& first, const std::set<uint32_t>& team, const std::vector<MemberRun>& members,
              const std::string& out, const simulator::ObjectWorld& world,
              std::map<uint32_t, size_t>* last_constraints_of, OnlineTimeline* result) {
  std::map<uint32_t, size_t>& last_constraints = *last_constraints_of;
  // The team graph: each member's own variables at its estimate; factors once each.
  PoseGraph g;
  std::vector<PoseGraph> parts;
  double t_end = 0.0, messages = 0.0;
  int rotation = 0, pose = 0, refine = 0, exchanges = 0, waves = 0;
  bool warm = false;
  // Fields of runs.json entries written before refinement and warm starts existed count as 0.
  auto number = [](const Json& j, const char* key) {
    const Json* v = j.Find(key);
    return v ? static_cast<int>(v->AsNumber()) : 0;
  };
  for (const auto& m : members) {
    const std::string file = out + "/robot" + std::to_string(m.robot) + "/" + m.entry.Find("estimate")->AsString();
    parts.push_back(ReadG2o(file, {G2oKeyFormat::kGtsamSymbol, m.robot}));
    for (size_t i = 0; i < parts.back().NumVariables(); ++i) {
      const Key& k = parts.back().KeyAt(i);
      if (k.robot_id == m.robot) g.AddVariable(k, parts.back().Estimate(i));
    }
    t_end = std::max(t_end, m.entry.Find("t_end_s")->AsNumber());
    messages += m.entry.Find("messages_sent")->AsNumber();
    rotation = std::max(rotation, static_cast<int>(m.entry.Find("rotation_rounds")->AsNumber()));
    pose = std::max(pose, static_cast<int>(m.entry.Find("pose_rounds")->AsNumber()));
    refine = std::max(refine, number(m.entry, "refine_steps"));
    exchanges = std::max(exchanges, number(m.entry, "refine_exchanges"));
    waves = std::max(waves, number(m.entry, "warm_waves"));
    const Json* w = m.entry.Find("warm");
    warm = warm || (w && w->AsBool());
  }
  std::set<std::pair<Key, Key>> seen;
  for (const auto& p : parts) {
    for (const auto& f : p.factors()) {
      if (!g.HasVariable(f.from) || !g.HasVariable(f.to)) continue;
      if (f.IsInterRobot() && !seen.insert({std::min(f.from, f.to), std::max(f.from, f.to)}).second) continue;
      g.AddFactor(f);
    }
  }
  const std::vector<Pose3> dist = g.estimates();
  std::vector<Pose3> central = optimizer::ChordalInitialization(g);
  optimizer::SolveCentralized(g, &central);
  Json e;
  e["run"] = run;
  e["t_s"] = first.Find("t_call_s")->AsNumber();
  e["t_end_s"] = t_end;
  e["robots"] = Json::Array();
  for (uint32_t m : team) e["robots"].Push(m);
  const uint32_t coordinator = *team.begin();
  const size_t constraints = g.NumInterRobotFactors();
  e["constraints"] = constraints;
  e["constraints_added"] = static_cast<double>(constraints) - static_cast<double>(last_constraints[coordinator]);
  last_constraints[coordinator] = constraints;
  e["keyframes_and_objects"] = g.NumVariables();
  e["cost"] = optimizer::ChordalCost(g, dist);
  e["cost_centralized"] = optimizer::ChordalCost(g, central);
  const double ate = TeamAte(g, dist, world), ate_c = TeamAte(g, central, world);
  e["ate_m"] = ate;
  e["ate_centralized_m"] = ate_c;
  e["ate_ratio"] = ate / std::max(ate_c, 1e-12);
  e["rounds"]["rotation"] = rotation;
  e["rounds"]["pose"] = pose;
  e["rounds"]["refine_steps"] = refine;
  e["rounds"]["refine_exchanges"] = exchanges;
  e["rounds"]["warm_waves"] = waves;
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
    for (const auto& e : j.Find("runs")->items()) {
      by_run[static_cast<uint32_t>(e.Find("run")->AsNumber())].push_back({r, e});
    }
  }
  OnlineTimeline result;
  std::map<uint32_t, size_t> last_constraints;  // by coordinator
  std::vector<std::pair<double, Json>> entries;
  for (const auto& [run, members] : by_run) {
    const Json& first = members.front().entry;
    std::set<uint32_t> team;
    for (const auto& m : first.Find("team")->items()) team.insert(static_cast<uint32_t>(m.AsNumber()));
    std::string failure;
    std::set<uint32_t> completed;
    for (const auto& m : members) {
      if (m.entry.Find("ok")->AsBool()) {
        completed.insert(m.robot);
      } else if (failure.empty()) {
        failure = "robot " + std::to_string(m.robot) + ": " + m.entry.Find("reason")->AsString();
      }
    }
    for (uint32_t m : team) {
      if (!completed.count(m) && failure.empty()) failure = "robot " + std::to_string(m) + " never started it";
    }
    if (!failure.empty()) {
      Json a;
      a["run"] = run;
      a["t_s"] = first.Find("t_call_s")->AsNumber();
      a["reason"] = failure;
      result.abandoned.Push(a);
      continue;
    }
    try {
      Json e = Evaluate(run, first, team, members, out, world, &last_constraints, &result);
      const double t = e.Find("t_s")->AsNumber();
      entries.push_back({t, e});
    } catch (const std::exception& ex) {
      Json a;
      a["run"] = run;
      a["t_s"] = first.Find("t_call_s")->AsNumber();
      a["reason"] = std::string("cannot evaluate: ") + ex.what();
      result.abandoned.Push(a);
    }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [t, e] : entries) result.timeline.Push(e);
  return result;
}

}  // namespace rendezvous::cli
