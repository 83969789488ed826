// Driver of the in-process Distributed Gauss-Seidel team: stages, iteration order, message
// delivery and accounting, stopping rules (Choudhary et al. IJRR 2017 Sec. 4; the stopping rule
// |y^{k+1} - y^k| <= threshold per robot is the thesis' Sec. 2 rule).
#include "rendezvous/optimizer/dgs.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>

#include "dgs_agent.h"
#include "graph_indexing.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/dgs_node.h"
#include "rendezvous/optimizer/linearization.h"

namespace rendezvous::optimizer {

std::string ToString(DgsStage stage) {
  switch (stage) {
    case DgsStage::kRotation:
      return "rotation";
    case DgsStage::kPose:
      return "pose";
    case DgsStage::kRefine:
      return "refine";
  }
  return "?";
}

size_t SeparatorMessage::EncodedSize() const {
  // from, to, iteration, count (4 bytes each), stage and flags (1 byte each), the sequences.
  return 4 * 4 + 3 + 4 * indices.size() + 8 * values.size();
}

bool DgsParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(sor_gamma > 0 && sor_gamma < 2)) return fail("sor_gamma must be in (0, 2)");
  if (!(rotation_tolerance > 0)) return fail("rotation_tolerance must be > 0");
  if (!(pose_tolerance > 0)) return fail("pose_tolerance must be > 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (pose_passes < 0 || pose_passes > 100) return fail("pose_passes must be in [0, 100]");
  if (pose_passes == 0 && !refine)
    return fail(
        "pose_passes must be >= 1 without refine (0: the refinement takes the pose stage's place)");
  if (!(refine_relative_tolerance >= 0)) return fail("refine_relative_tolerance must be >= 0");
  if (max_refine_steps < 0) return fail("max_refine_steps must be >= 0");
  if (!(refine_inner_tolerance > 0)) return fail("refine_inner_tolerance must be > 0");
  if (max_inner_iterations < 1) return fail("max_inner_iterations must be >= 1");
  return true;
}

namespace {

// The order that makes flagged initialisation effective (as distributed-mapper's orderRobots):
// start from the anchor's robot, then repeatedly append the robots with the most inter-robot
// edges to those already ordered, most first.
std::vector<uint32_t> FlaggedOrderOf(const PoseGraph& graph, const std::vector<uint32_t>& robots,
                                     uint32_t first) {
  std::map<std::pair<uint32_t, uint32_t>, int> links;
  for (const auto& f : graph.factors()) {
    if (!f.IsInterRobot()) continue;
    links[{f.from.robot_id, f.to.robot_id}] += 1;
    links[{f.to.robot_id, f.from.robot_id}] += 1;
  }
  std::vector<uint32_t> order = {first};
  std::set<uint32_t> placed = {first};
  while (true) {
    std::vector<std::pair<int, uint32_t>> next;
    for (uint32_t r : robots) {
      if (placed.count(r)) continue;
      int n = 0;
      for (uint32_t o : order) {
        auto it = links.find({r, o});
        if (it != links.end()) n += it->second;
      }
      if (n > 0) next.emplace_back(-n, r);
    }
    if (next.empty()) break;
    std::sort(next.begin(), next.end());
    for (const auto& [n, r] : next) {
      order.push_back(r);
      placed.insert(r);
    }
  }
  for (uint32_t r : robots) {
    if (!placed.count(r)) order.push_back(r);
  }
  return order;
}

class Team {
 public:
  Team(const PoseGraph& graph, const DgsParams& params) : params_(params) {
    const auto robots = graph.RobotIds();
    anchor_ = TeamAnchor(graph);
    for (uint32_t r : robots) {
      agents_.push_back(std::make_unique<DgsAgent>(r, graph, anchor_, params));
      index_[r] = agents_.size() - 1;
    }
    for (const auto& a : agents_) {
      if (a->neighbours().empty() && robots.size() > 1) {
        throw ProblemError("robot " + std::to_string(a->robot()) +
                           " has no inter-robot edge: the team cannot estimate its poses in a "
                           "common frame (give it a loop closure to another robot, or optimise "
                           "it alone)");
      }
    }
    order_ = !params.robot_order.empty() ? params.robot_order
             : params.flagged_init       ? FlaggedOrderOf(graph, robots, anchor_.robot_id)
                                         : robots;
    for (uint32_t r : order_) {
      if (!index_.count(r))
        throw ConfigError("robot_order", "robot " + std::to_string(r) + " is not in the graph");
    }
    if (order_.size() != robots.size())
      throw ConfigError("robot_order", "must list every robot once");
    stats_.resize(agents_.size());
    for (size_t i = 0; i < agents_.size(); ++i) {
      stats_[i].robot = agents_[i]->robot();
      stats_[i].poses = agents_[i]->NumPoses();
      stats_[i].separators = agents_[i]->NumSeparators();
    }
  }

  DgsAgent& agent(uint32_t robot) { return *agents_[index_.at(robot)]; }
  std::vector<std::unique_ptr<DgsAgent>>& agents() { return agents_; }
  std::vector<DgsRobotStats>& stats() { return stats_; }

  void Send(DgsAgent& from, uint32_t iteration, bool converged) {
    auto& st = stats_[index_.at(from.robot())];
    for (auto& m : from.Outgoing(iteration, converged)) {
      st.messages_sent += 1;
      st.bytes_sent += m.EncodedSize();
      st.payload_bytes += m.PayloadSize();
      agent(m.to_robot).Receive(m);
    }
  }

  void SendAll(uint32_t iteration) {
    for (auto& a : agents_) Send(*a, iteration, false);
  }
  // Robot i shares `doubles` numbers with every other robot.
  void CountAllGather(int i, size_t doubles) {
    stats_[i].bytes_sent += 8 * doubles * (agents_.size() - 1);
  }
  // A scalar all-reduce: every robot sends one double to every neighbour.
  void CountScalars() {
    for (size_t i = 0; i < agents_.size(); ++i) {
      stats_[i].bytes_sent += 8 * agents_[i]->neighbours().size();
    }
  }

  /// Block Gauss-Seidel / Jacobi rounds until every robot's change is below `tol` (relative to
  /// its solution norm when `relative`). Returns the number of rounds.
  int Iterate(double tol, bool relative, int max_rounds, bool* converged) {
    std::map<uint32_t, double> change;
    for (int round = 1; round <= max_rounds; ++round) {
      bool all = true;
      if (params_.order == DgsOrder::kGaussSeidel) {
        for (uint32_t r : order_) {
          DgsAgent& a = agent(r);
          const bool ok = Step(a, tol, relative);
          all = all && ok;
          Send(a, round, ok);
        }
      } else {
        std::vector<bool> ok(order_.size());
        for (size_t i = 0; i < order_.size(); ++i) ok[i] = Step(agent(order_[i]), tol, relative);
        for (size_t i = 0; i < order_.size(); ++i) {
          Send(agent(order_[i]), round, ok[i]);
          all = all && ok[i];
        }
      }
      if (all) {
        *converged = true;
        return round;
      }
    }
    *converged = false;
    return max_rounds;
  }

  /// Preconditioned conjugate gradients over the team (two-level preconditioner, see
  /// DgsAgent::PcgStart): per iteration one separator exchange, an all-gather of 6 numbers per
  /// robot and two scalar sums. False if the system turned out not to be positive definite.
  /// Inexact Newton (Eisenstat & Walker, SIAM J. Sci. Comput. 1996): the relative residual
  /// target is min(0.1, |g| / |g_0|), floored at `min_tol`, so early steps stay cheap and the
  /// outer iteration is still superlinear. `g0` keeps the first step's gradient norm.
  bool Pcg(double min_tol, double* g0, int max_iterations, int* iterations) {
    const int n = static_cast<int>(agents_.size());
    double bb = 0;
    for (auto& a : agents_) bb += a->PcgStart();
    CountScalars();
    if (*g0 <= 0) *g0 = std::sqrt(bb);
    const double tol = std::max(min_tol, std::min(0.1, std::sqrt(bb) / std::max(*g0, 1e-300)));
    // Coarse matrix E = Z^T H Z (6 per robot), gathered once per step.
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(6 * n, 6 * n);
    for (int i = 0; i < n; ++i) {
      for (const auto& [robot, block] : agents_[i]->CoarseRows()) {
        e.block<6, 6>(6 * i, 6 * static_cast<int>(index_.at(robot))) = block;
      }
      CountAllGather(i, 36 * agents_[i]->CoarseRows().size());
    }
    const Eigen::LDLT<Eigen::MatrixXd> coarse(0.5 * (e + e.transpose()));
    auto precondition = [&]() {
      Eigen::VectorXd rc(6 * n);
      for (int i = 0; i < n; ++i) {
        rc.segment<6>(6 * i) = agents_[i]->CoarseResidual();
        CountAllGather(i, 6);
      }
      const Eigen::VectorXd c = coarse.solve(rc);
      double rz = 0;
      for (int i = 0; i < n; ++i) rz += agents_[i]->Precondition(c.segment<6>(6 * i));
      CountScalars();
      return rz;
    };
    double rz = precondition();
    for (auto& a : agents_) a->PcgDirection(0.0);
    SendAll(0);
    const double target = tol * std::sqrt(bb);
    *iterations = 0;
    for (int it = 1; it <= max_iterations; ++it) {
      double pq = 0;
      for (auto& a : agents_) pq += a->PcgApply();
      CountScalars();
      if (!(pq > 0)) return false;
      const double alpha = rz / pq;
      double rr = 0;
      for (auto& a : agents_) rr += a->PcgStep(alpha);
      CountScalars();
      *iterations = it;
      if (std::sqrt(rr) <= target) break;
      const double rz_new = precondition();
      const double beta = rz_new / rz;
      rz = rz_new;
      for (auto& a : agents_) a->PcgDirection(beta);
      SendAll(it);
    }
    for (auto& a : agents_) a->PcgFinish();
    SendAll(static_cast<uint32_t>(*iterations + 1));
    return true;
  }

  double Cost() const {
    double c = 0.0;
    for (const auto& a : agents_) c += a->LocalCost();
    return c;
  }

 private:
  // One robot's update; true when its change is below the threshold.
  bool Step(DgsAgent& a, double tol, bool relative) {
    if (!a.CanUpdate()) return false;  // flagged initialisation: waits for a neighbour
    const double change = a.Update();
    const double scale = relative ? std::max(a.SolutionNorm(), 1e-12) : 1.0;
    return change <= tol * scale;
  }

  DgsParams params_;
  Key anchor_;
  std::vector<std::unique_ptr<DgsAgent>> agents_;
  std::map<uint32_t, size_t> index_;
  std::vector<uint32_t> order_;
  std::vector<DgsRobotStats> stats_;
};

}  // namespace

std::vector<uint32_t> FlaggedOrder(const PoseGraph& graph, uint32_t first) {
  return FlaggedOrderOf(graph, graph.RobotIds(), first);
}

uint32_t SeparatorIndexOfKey(const Key& key) {
  constexpr uint64_t kObjectBit = uint64_t{1} << 31;
  if (key.index >= kObjectBit)
    throw ValueError("variable " + key.ToString() + ": index too large for a message");
  return static_cast<uint32_t>(key.kind == KeyKind::kObject ? key.index | kObjectBit : key.index);
}

Key KeyOfSeparatorIndex(uint32_t robot, uint32_t index) {
  constexpr uint32_t kObjectBit = uint32_t{1} << 31;
  return (index & kObjectBit) ? Key::Object(robot, index & ~kObjectBit) : Key::Pose(robot, index);
}

Key TeamAnchor(const PoseGraph& graph) {
  // The lowest robot's first pose (objects are never the anchor, unless a graph has no poses).
  Key anchor = graph.KeyAt(0);
  auto before = [](const Key& a, const Key& b) {
    if (a.kind != b.kind) return a.kind == KeyKind::kPose;
    return a.robot_id < b.robot_id || (a.robot_id == b.robot_id && a.index < b.index);
  };
  for (const Key& k : graph.keys()) {
    if (before(k, anchor)) {
      anchor = k;
    }
  }
  return anchor;
}

PoseGraph LocalGraph(const PoseGraph& graph, uint32_t robot) {
  PoseGraph local;
  for (size_t v = 0; v < graph.NumVariables(); ++v) {
    if (graph.KeyAt(v).robot_id == robot) {
      local.AddVariable(graph.KeyAt(v), graph.HasEstimate(v)
                                            ? std::optional<Pose3>(graph.Estimate(v))
                                            : std::nullopt);
    }
  }
  for (const auto& f : graph.factors()) {
    if (f.from.robot_id == robot || f.to.robot_id == robot) local.AddFactor(f);
  }
  return local;
}

DgsSummary RunDistributedGaussSeidel(const PoseGraph& graph, const DgsParams& params,
                                     std::vector<Pose3>* poses) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("dgs", why);
  if (graph.NumVariables() == 0) throw ProblemError("the pose graph is empty");
  RequireConnected(graph, FactorEndpoints(graph));
  Team team(graph, params);
  DgsSummary summary;

  bool ok = false;
  for (auto& a : team.agents()) a->StartRotationStage();
  summary.rotation_iterations =
      team.Iterate(params.rotation_tolerance, false, params.max_iterations, &ok);
  bool converged = ok;
  for (auto& a : team.agents()) a->FinishStage();

  for (int pass = 0; pass < params.pose_passes; ++pass) {
    for (auto& a : team.agents()) a->StartPoseStage(/*first_pass=*/pass == 0);
    summary.pose_iterations +=
        team.Iterate(params.pose_tolerance, false, params.max_iterations, &ok);
    converged = converged && ok;
    for (auto& a : team.agents()) a->FinishStage();
  }
  summary.two_stage_cost = team.Cost();
  summary.cost_trace.emplace_back(elapsed(), summary.two_stage_cost);
  summary.message = converged ? "two stages converged" : "a stage reached max_iterations";

  if (params.refine) {
    // Beyond the paper: distributed Newton steps (exact chordal Hessian) from the two-stage
    // estimate, each solved by conjugate gradients preconditioned with the robots' own blocks
    // (the Gauss-Seidel blocks of the stages); Gauss-Newton where Newton's model is not
    // positive definite or does not decrease the cost.
    double cost = summary.two_stage_cost;
    double g0 = 0.0;
    bool refined = false;
    for (int step = 1; step <= params.max_refine_steps; ++step) {
      bool newton = true;
      for (int attempt = 0; attempt < 2; ++attempt) {
        bool pd = true;
        for (auto& a : team.agents()) pd = a->StartRefineStep(newton) && pd;
        if (!pd) {
          newton = false;
          continue;
        }
        int inner = 0;
        const bool spd =
            team.Pcg(params.refine_inner_tolerance, &g0, params.max_inner_iterations, &inner);
        summary.refine_inner_iterations += inner;
        if (!spd) {
          if (!newton) break;
          newton = false;
          continue;
        }
        for (auto& a : team.agents()) a->FinishStage();
        const double new_cost = team.Cost();
        if (new_cost > cost * (1 + 1e-12) && newton) {
          for (auto& a : team.agents()) a->RevertStep();
          newton = false;
          continue;
        }
        summary.refine_steps = step;
        const double rel = (cost - new_cost) / std::max(cost, 1e-300);
        cost = std::min(cost, new_cost);
        summary.cost_trace.emplace_back(elapsed(), cost);
        if (std::abs(rel) <= params.refine_relative_tolerance) refined = true;
        break;
      }
      if (refined) break;
    }
    converged = refined;
    summary.message = refined ? "refined to relative cost change below refine_relative_tolerance"
                              : "refinement reached max_refine_steps";
  }

  // Gather the team's estimate (the anchor stays at the identity).
  poses->assign(graph.NumVariables(), Pose3());
  for (auto& a : team.agents()) {
    for (size_t v = 0; v < a->own_keys().size(); ++v) {
      (*poses)[graph.IndexOf(a->own_keys()[v])] = a->own_poses()[v];
    }
  }
  summary.final_cost = ChordalCost(graph, *poses);
  summary.converged = converged;
  summary.robots = team.stats();
  for (const auto& s : summary.robots) {
    summary.messages += s.messages_sent;
    summary.bytes_sent += s.bytes_sent;
    summary.payload_min_bytes += s.payload_bytes;
  }
  summary.wall_time_s = elapsed();
  return summary;
}

std::vector<Pose3> TwoStageCentralized(const PoseGraph& graph) {
  // Stage one is exactly the chordal relaxation's rotation part; stage two is one Gauss-Newton
  // step of the full objective from (R, t = 0).
  std::vector<Pose3> poses = ChordalInitialization(graph);
  for (auto& p : poses) p.t.setZero();
  SolverParams params;
  params.max_iterations = 1;
  params.exact_hessian = false;
  params.relative_cost_tolerance = 0;
  SolveCentralized(graph, &poses, params);
  return poses;
}

}  // namespace rendezvous::optimizer
