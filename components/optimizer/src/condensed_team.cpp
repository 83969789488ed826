// In-process team of robots sharing condensed graphs or whole graphs (Lazaro et al., IROS 2013,
// Sec. IV-B and V-B). The inter-robot edges of the input stand for the matches the robots' map
// alignment found (Sec. IV-C); robot A tells robot B which of B's nodes it matched, B answers
// with its condensed graph for them, and both add the edges they share to their own graphs.
#include "rendezvous/optimizer/condensed_team.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <set>
#include <unordered_map>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/condensed_node.h"
#include "rendezvous/optimizer/linearization.h"
#include "rendezvous/optimizer/objective.h"

namespace rendezvous::optimizer {

std::string ToString(TeamSharing sharing) {
  return sharing == TeamSharing::kIdeal ? "ideal" : "condensed";
}

bool CondensedTeamParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (steps < 1) return fail("steps must be >= 1");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (max_message_bytes < 512) return fail("max_message_bytes must be >= 512");
  return true;
}

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Robot {
  uint32_t id = 0;
  std::vector<size_t> vars;                // graph variables, in graph order
  std::unordered_map<size_t, size_t> pos;  // graph variable -> position in vars
  std::vector<size_t> intra;               // own factors
  std::set<uint32_t> peers;
  size_t prefix = 0;                // poses held at the current step
  std::vector<Pose3> own_estimate;  // own-graph optimum (condensed: for condensing)
  PoseGraph team_graph;             // its last optimisation
  std::vector<Pose3> team_estimate;
  bool converged = true;
};

// The robot's graph at its current prefix: own poses and the factors among them.
PoseGraph OwnGraph(const PoseGraph& graph, const Robot& r) {
  PoseGraph own;
  for (size_t p = 0; p < r.prefix; ++p) own.AddVariable(graph.KeyAt(r.vars[p]));
  for (size_t k : r.intra) {
    const auto& f = graph.factors()[k];
    if (own.HasVariable(f.from) && own.HasVariable(f.to)) own.AddFactor(f);
  }
  return own;
}

}  // namespace

CondensedSummary RunCondensedTeam(const PoseGraph& graph, const CondensedTeamParams& params,
                                  std::vector<Pose3>* poses) {
  const auto start = Clock::now();
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("condensed", why);
  // Robots, their poses and factors.
  std::map<uint32_t, Robot> robots;
  for (size_t v = 0; v < graph.NumVariables(); ++v) {
    const Key& k = graph.KeyAt(v);
    Robot& r = robots[k.robot_id];
    r.id = k.robot_id;
    r.pos[v] = r.vars.size();
    r.vars.push_back(v);
  }
  std::vector<size_t> inter;
  for (size_t k = 0; k < graph.NumFactors(); ++k) {
    const auto& f = graph.factors()[k];
    if (f.IsInterRobot()) {
      inter.push_back(k);
      robots[f.from.robot_id].peers.insert(f.to.robot_id);
      robots[f.to.robot_id].peers.insert(f.from.robot_id);
    } else {
      robots[f.from.robot_id].intra.push_back(k);
    }
  }
  if (robots.empty()) throw ProblemError("condensed team: the graph has no poses");
  {  // every robot reachable from the lowest id through shared edges
    std::set<uint32_t> seen{robots.begin()->first};
    std::deque<uint32_t> todo{robots.begin()->first};
    while (!todo.empty()) {
      for (uint32_t p : robots[todo.front()].peers) {
        if (seen.insert(p).second) todo.push_back(p);
      }
      todo.pop_front();
    }
    for (const auto& [id, r] : robots) {
      if (!seen.count(id)) {
        throw ProblemError("condensed team: robot " + std::to_string(id) +
                           " shares no chain of inter-robot edges with robot " +
                           std::to_string(robots.begin()->first));
      }
    }
  }

  CondensedSummary summary;
  std::map<uint32_t, CondensedRobotStats> stats;
  for (const auto& [id, r] : robots) {
    stats[id].robot = id;
    stats[id].poses = r.vars.size();
    stats[id].peers.assign(r.peers.begin(), r.peers.end());
  }
  auto count = [&](uint32_t from, uint32_t to, size_t bytes, size_t* received) {
    summary.messages += 1;
    summary.bytes_sent += bytes;
    summary.max_message_bytes = std::max(summary.max_message_bytes, bytes);
    summary.link_bytes[{from, to}] += bytes;
    CondensedRobotStats& s = stats[from];
    s.messages_sent += 1;
    s.bytes_sent += bytes;
    s.max_message_bytes = std::max(s.max_message_bytes, bytes);
    *received += bytes;
  };

  // (A, B): B's node positions A matched, the condensed graph B sent A, B's factors A holds.
  std::map<std::pair<uint32_t, uint32_t>, std::vector<size_t>> matched;
  std::map<std::pair<uint32_t, uint32_t>, CondensedGraph> condensed;
  std::map<std::pair<uint32_t, uint32_t>, std::set<size_t>> shared_factors;
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> versions;

  for (int step = 1; step <= params.steps; ++step) {
    std::map<uint32_t, bool> grew;
    for (auto& [id, r] : robots) {
      const size_t n = r.vars.size();
      const size_t prefix = static_cast<size_t>(
          std::ceil(static_cast<double>(n) * step / static_cast<double>(params.steps)));
      grew[id] = prefix != r.prefix;
      r.prefix = prefix;
    }
    auto present = [&](const Key& k) {
      const Robot& r = robots.at(k.robot_id);
      return r.pos.at(graph.IndexOf(k)) < r.prefix;
    };
    std::vector<size_t> live;  // inter-robot edges both robots hold now
    for (size_t k : inter) {
      const auto& f = graph.factors()[k];
      if (present(f.from) && present(f.to)) live.push_back(k);
    }
    std::map<uint32_t, size_t> received;
    std::map<uint32_t, bool> dirty = grew;    // B condenses again: own map or matches changed
    std::map<uint32_t, bool> changed = grew;  // A optimises again: own map or inbox changed
    // 1. A tells B which of B's nodes it matched (when the list changed).
    std::map<std::pair<uint32_t, uint32_t>, std::vector<size_t>> now;
    for (size_t k : live) {
      const auto& f = graph.factors()[k];
      const Robot& rf = robots.at(f.from.robot_id);
      const Robot& rt = robots.at(f.to.robot_id);
      now[{rf.id, rt.id}].push_back(rt.pos.at(graph.IndexOf(f.to)));
      now[{rt.id, rf.id}].push_back(rf.pos.at(graph.IndexOf(f.from)));
    }
    for (auto& [ab, list] : now) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
      if (matched[ab] == list) continue;
      matched[ab] = list;
      std::vector<Key> nodes;
      for (size_t p : list) nodes.push_back(graph.KeyAt(robots.at(ab.second).vars[p]));
      for (const auto& part : SplitMatchedNodes(ab.first, ab.second, ++versions[ab], nodes,
                                                params.max_message_bytes)) {
        count(ab.first, ab.second, EncodedSize(part), &received[ab.second]);
      }
      dirty[ab.second] = true;
    }
    // 2. B answers every robot that matched its nodes: condensed graph or new own factors.
    std::map<uint32_t, double> condense_time;
    for (auto& [b, rb] : robots) {
      if (!dirty[b]) continue;
      const PoseGraph own = OwnGraph(graph, rb);
      const auto t0 = Clock::now();
      bool solved = false;
      for (const auto& [ab, list] : matched) {
        if (ab.second != b || list.empty()) continue;
        const uint32_t a = ab.first;
        CondensedGraph out;
        out.robot = b;
        if (params.sharing == TeamSharing::kCondensed) {
          if (!solved) {
            rb.own_estimate = OptimiseGraph(own, params.max_iterations, nullptr);
            solved = true;
          }
          std::vector<Key> keys;
          for (size_t p : list) keys.push_back(graph.KeyAt(rb.vars[p]));
          MedianFirst(&keys);
          out = Condense(b, own, rb.own_estimate, keys);
          condensed[{a, b}] = out;
        } else {
          out.gauge = graph.KeyAt(rb.vars[list.front()]);
          std::set<size_t>& have = shared_factors[{a, b}];
          for (size_t k : rb.intra) {
            const auto& f = graph.factors()[k];
            if (present(f.from) && present(f.to) && have.insert(k).second) {
              out.factors.push_back(f);
            }
          }
          if (out.factors.empty()) continue;
        }
        for (const auto& part :
             SplitCondensed(out, a, ++versions[{b, a}], params.max_message_bytes)) {
          count(b, a, EncodedSize(part), &received[a]);
        }
        changed[a] = true;
      }
      condense_time[b] = Since(t0);
    }
    // 3. Every robot whose map or inbox changed optimises its graph.
    for (auto& [a, ra] : robots) {
      if (!changed[a]) continue;
      PoseGraph g;
      for (size_t p = 0; p < ra.prefix; ++p) g.AddVariable(graph.KeyAt(ra.vars[p]));
      auto add = [&g](const RelativePoseFactor& f) {
        g.EnsureVariable(f.from);
        g.EnsureVariable(f.to);
        g.AddFactor(f);
      };
      for (size_t k : ra.intra) {
        const auto& f = graph.factors()[k];
        if (present(f.from) && present(f.to)) add(f);
      }
      for (size_t k : live) {
        const auto& f = graph.factors()[k];
        if (f.from.robot_id == a || f.to.robot_id == a) add(f);
      }
      for (uint32_t b : ra.peers) {
        if (params.sharing == TeamSharing::kCondensed) {
          const auto it = condensed.find({a, b});
          if (it == condensed.end()) continue;
          for (const auto& f : it->second.factors) add(f);
        } else {
          for (size_t k : shared_factors[{a, b}]) add(graph.factors()[k]);
        }
      }
      const auto t0 = Clock::now();
      ra.team_estimate = OptimiseGraph(g, params.max_iterations, &ra.converged);
      CondensedStepStats st;
      st.step = step;
      st.robot = a;
      st.own_poses = ra.prefix;
      st.variables = g.NumVariables();
      st.factors = g.NumFactors();
      st.solve_time_s = Since(t0);
      st.condense_time_s = condense_time[a];
      st.bytes_received = received[a];
      summary.timeline.push_back(st);
      ra.team_graph = std::move(g);
    }
  }

  // The team estimate in the lowest id's frame (FitTeamFrames).
  std::map<uint32_t, RobotSolution> solutions;
  for (const auto& [id, r] : robots) solutions[id] = {r.team_graph, r.team_estimate};
  std::vector<RelativePoseFactor> inter_factors;
  for (size_t k : inter) inter_factors.push_back(graph.factors()[k]);
  const std::map<uint32_t, Pose3> frame = FitTeamFrames(inter_factors, solutions);
  poses->assign(graph.NumVariables(), Pose3());
  summary.converged = true;
  for (const auto& [id, r] : robots) {
    for (size_t p = 0; p < r.vars.size(); ++p) {
      (*poses)[r.vars[p]] =
          frame.at(id) * r.team_estimate[r.team_graph.IndexOf(graph.KeyAt(r.vars[p]))];
    }
    if (!r.converged) {
      summary.converged = false;
      summary.message += "robot " + std::to_string(id) + "'s last solve did not converge; ";
    }
    summary.robots.push_back(stats.at(id));
  }
  if (summary.converged) summary.message = "every robot's last solve converged";
  summary.cost = ChordalCost(graph, *poses);
  summary.geodesic_cost = GeodesicCost(graph, *poses);
  summary.wall_time_s = Since(start);
  return summary;
}

}  // namespace rendezvous::optimizer
