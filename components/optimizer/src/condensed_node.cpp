#include "rendezvous/optimizer/condensed_node.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <deque>
#include <set>
#include <string>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/linearization.h"
#include "rendezvous/optimizer/objective.h"

namespace rendezvous::optimizer {

namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const Pose3& EstimateOf(const RobotSolution& s, const Key& k) {
  return s.estimate[s.graph.IndexOf(k)];
}

}  // namespace

void MedianFirst(std::vector<Key>* nodes) {
  if (!nodes->empty()) std::swap((*nodes)[0], (*nodes)[nodes->size() / 2]);
}

std::map<uint32_t, std::vector<Key>> MatchedPeerNodes(const PoseGraph& local, uint32_t robot) {
  std::map<uint32_t, std::set<Key>> sets;
  for (const auto& f : local.factors()) {
    if (!f.IsInterRobot()) continue;
    if (f.from.robot_id == robot) sets[f.to.robot_id].insert(f.to);
    if (f.to.robot_id == robot) sets[f.from.robot_id].insert(f.from);
  }
  std::map<uint32_t, std::vector<Key>> out;
  for (auto& [peer, keys] : sets) {
    if (peer == robot) continue;
    std::vector<Key> v(keys.begin(), keys.end());
    MedianFirst(&v);
    out[peer] = std::move(v);
  }
  return out;
}

PoseGraph OwnPart(const PoseGraph& local, uint32_t robot) {
  PoseGraph own;
  for (size_t v = 0; v < local.NumVariables(); ++v) {
    if (local.KeyAt(v).robot_id == robot) {
      own.AddVariable(local.KeyAt(v), local.HasEstimate(v) ? std::optional<Pose3>(local.Estimate(v))
                                                           : std::nullopt);
    }
  }
  for (const auto& f : local.factors()) {
    if (f.from.robot_id == robot && f.to.robot_id == robot) own.AddFactor(f);
  }
  return own;
}

PoseGraph WithCondensed(const PoseGraph& local, const std::vector<CondensedGraph>& condensed) {
  PoseGraph g = local;
  for (const auto& c : condensed) {
    for (const auto& f : c.factors) {
      g.EnsureVariable(f.from);
      g.EnsureVariable(f.to);
      g.AddFactor(f);
    }
  }
  return g;
}

std::vector<Pose3> OptimiseGraph(const PoseGraph& g, int max_iterations, bool* converged) {
  std::vector<Pose3> x = ChordalInitialization(g);
  SolverParams p;
  p.objective = Objective::kGeodesic;
  p.max_iterations = max_iterations;
  const Summary s = SolveCentralized(g, &x, p);
  if (converged) *converged = s.converged();
  return x;
}

namespace {

// The robots' frames in the common one, refined by Gauss-Newton on the inter-robot edges'
// chi-square with every robot's own poses held where its own optimisation left them:
// min over T_r of sum e_f(T_a x_a, T_b x_b)^T Omega_f e_f (Eq. 2 restricted to the frames; the
// root's frame fixed). Jacobians by central differences: 6 unknowns per robot, dense.
void RefineFrames(const std::vector<RelativePoseFactor>& inter,
                  const std::map<uint32_t, RobotSolution>& robots, uint32_t root,
                  std::map<uint32_t, Pose3>* frame) {
  std::map<uint32_t, int> column;
  for (const auto& [id, r] : robots) {
    if (id != root) column[id] = static_cast<int>(column.size());
  }
  if (column.empty() || inter.empty()) return;
  const int n = 6 * static_cast<int>(column.size());
  auto own = [&](const Key& k) -> const Pose3& { return EstimateOf(robots.at(k.robot_id), k); };
  auto cost_of = [&](const std::map<uint32_t, Pose3>& fr) {
    double c = 0;
    for (const auto& f : inter) {
      c += FactorCost(Objective::kGeodesic, f, fr.at(f.from.robot_id) * own(f.from),
                      fr.at(f.to.robot_id) * own(f.to));
    }
    return c;
  };
  double cost = cost_of(*frame);
  for (int iter = 0; iter < 20; ++iter) {
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    const double eps = 1e-6;
    for (const auto& f : inter) {
      const uint32_t ra = f.from.robot_id, rb = f.to.robot_id;
      const Pose3 &xa = own(f.from), &xb = own(f.to);
      const Pose3 &ta = frame->at(ra), &tb = frame->at(rb);
      const Eigen::VectorXd r0 = Residual(Objective::kGeodesic, f, ta * xa, tb * xb);
      Eigen::Matrix<double, 6, 12> j = Eigen::Matrix<double, 6, 12>::Zero();
      for (int d = 0; d < 6; ++d) {
        Vector6 delta = Vector6::Zero();
        delta(d) = eps;
        if (column.count(ra)) {
          j.col(d) = (Residual(Objective::kGeodesic, f, Retract(ta, delta) * xa, tb * xb) -
                      Residual(Objective::kGeodesic, f, Retract(ta, -delta) * xa, tb * xb)) /
                     (2 * eps);
        }
        if (column.count(rb)) {
          j.col(6 + d) = (Residual(Objective::kGeodesic, f, ta * xa, Retract(tb, delta) * xb) -
                          Residual(Objective::kGeodesic, f, ta * xa, Retract(tb, -delta) * xb)) /
                         (2 * eps);
        }
      }
      const int ca = column.count(ra) ? 6 * column.at(ra) : -1;
      const int cb = column.count(rb) ? 6 * column.at(rb) : -1;
      const auto ja = j.leftCols<6>(), jb = j.rightCols<6>();
      if (ca >= 0) {
        h.block<6, 6>(ca, ca) += ja.transpose() * ja;
        g.segment<6>(ca) += ja.transpose() * r0;
      }
      if (cb >= 0) {
        h.block<6, 6>(cb, cb) += jb.transpose() * jb;
        g.segment<6>(cb) += jb.transpose() * r0;
      }
      if (ca >= 0 && cb >= 0) {
        h.block<6, 6>(ca, cb) += ja.transpose() * jb;
        h.block<6, 6>(cb, ca) += jb.transpose() * ja;
      }
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(h);
    if (ldlt.info() != Eigen::Success) return;
    const Eigen::VectorXd dx = ldlt.solve(-g);
    if (!dx.allFinite()) return;
    std::map<uint32_t, Pose3> next = *frame;
    for (const auto& [id, c] : column) next[id] = Retract(next[id], dx.segment<6>(6 * c));
    const double next_cost = cost_of(next);
    if (!(next_cost < cost)) return;
    const double rel = (cost - next_cost) / std::max(cost, 1e-300);
    *frame = std::move(next);
    cost = next_cost;
    if (rel < 1e-12) return;
  }
}

}  // namespace

std::map<uint32_t, Pose3> FitTeamFrames(const std::vector<RelativePoseFactor>& inter,
                                        const std::map<uint32_t, RobotSolution>& robots) {
  std::map<uint32_t, std::set<uint32_t>> peers;
  for (const auto& f : inter) {
    peers[f.from.robot_id].insert(f.to.robot_id);
    peers[f.to.robot_id].insert(f.from.robot_id);
  }
  std::map<uint32_t, Pose3> frame;
  if (robots.empty()) return frame;
  // Robot A reached from robot P: the rigid motion that best maps the positions of the nodes
  // both hold (P's nodes in A's graph, A's nodes in P's graph) as A estimates them onto P's
  // estimates in the common frame; with fewer than 3 such nodes (or collinear ones),
  // T_common_A = T_common_P x^P(g) x^A(g)^-1 at g, the median of P's nodes in A's graph.
  const uint32_t root = robots.begin()->first;
  frame[root] = Pose3();
  std::deque<uint32_t> todo{root};
  while (!todo.empty()) {
    const uint32_t p = todo.front();
    todo.pop_front();
    const RobotSolution& sp = robots.at(p);
    for (uint32_t a : peers[p]) {
      if (frame.count(a) || !robots.count(a)) continue;
      const RobotSolution& sa = robots.at(a);
      std::vector<Key> shared;  // P's nodes A holds, then A's nodes P holds
      for (const Key& k : sa.graph.keys()) {
        if (k.robot_id == p && sp.graph.HasVariable(k)) shared.push_back(k);
      }
      const size_t of_p = shared.size();
      for (const Key& k : sp.graph.keys()) {
        if (k.robot_id == a && sa.graph.HasVariable(k)) shared.push_back(k);
      }
      if (of_p == 0) continue;  // reached later through another robot, or never
      std::vector<Key> p_nodes(shared.begin(), shared.begin() + of_p);
      std::sort(p_nodes.begin(), p_nodes.end());
      const Key g = p_nodes[p_nodes.size() / 2];
      frame[a] = frame[p] * EstimateOf(sp, g) * EstimateOf(sa, g).Inverse();
      if (shared.size() >= 3) {
        std::vector<Eigen::Vector3d> in_a, in_common;
        for (const Key& k : shared) {
          in_a.push_back(EstimateOf(sa, k).t);
          in_common.push_back(frame[p] * EstimateOf(sp, k).t);
        }
        const se3::RigidFit fit = se3::FitRigid(in_a, in_common);
        if (fit.unique) frame[a] = fit.T_q_p;
      }
      todo.push_back(a);
    }
  }
  for (const auto& [id, s] : robots) {
    if (!frame.count(id)) {
      throw ProblemError("robot " + std::to_string(id) +
                         " shares no node with a robot placed in the common frame");
    }
  }
  RefineFrames(inter, robots, root, &frame);
  return frame;
}

CondensedNode::CondensedNode(uint32_t robot, const PoseGraph& local, int max_iterations)
    : robot_(robot), local_(local), own_(OwnPart(local, robot)), max_iterations_(max_iterations) {
  if (own_.NumVariables() == 0) {
    throw ValueError("condensed node: robot " + std::to_string(robot) + " has no pose");
  }
  matched_ = MatchedPeerNodes(local, robot);
  for (const auto& [peer, keys] : matched_) peers_.push_back(peer);
}

std::vector<MatchedNodesPart> CondensedNode::MatchedRequests() const {
  std::vector<MatchedNodesPart> out;
  for (const auto& [peer, keys] : matched_) {
    const auto it = condensed_.find(peer);
    if (it != condensed_.end() && it->second.complete()) continue;
    for (auto& part : SplitMatchedNodes(robot_, peer, 1, keys)) out.push_back(std::move(part));
  }
  return out;
}

std::vector<CondensedPart> CondensedNode::Receive(const MatchedNodesPart& part) {
  if (part.to_robot != robot_) {
    throw ValueError("matched nodes from robot " + std::to_string(part.from_robot) +
                     " addressed to robot " + std::to_string(part.to_robot));
  }
  if (part.from_robot == robot_) throw ValueError("matched nodes from this robot itself");
  if (!matched_.count(part.from_robot)) {
    throw ValueError("matched nodes from robot " + std::to_string(part.from_robot) +
                     ", which shares no inter-robot edge with robot " + std::to_string(robot_));
  }
  const auto list = requests_[part.from_robot].Add(part);
  if (!list) return {};
  std::vector<Key> keys;
  for (const auto& p : *list) {
    for (const Key& k : p.nodes) {
      if (k.robot_id != robot_ || !own_.HasVariable(k)) {
        throw ValueError("matched nodes from robot " + std::to_string(part.from_robot) + " name " +
                         k.ToString() + ", which robot " + std::to_string(robot_) +
                         " does not have");
      }
      keys.push_back(k);
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (!own_solved_) {
    own_estimate_ = OptimiseGraph(own_, max_iterations_, nullptr);
    own_solved_ = true;
  }
  const CondensedGraph graph = Condense(robot_, own_, own_estimate_, keys);
  condense_time_s_ += SecondsSince(t0);
  ++answered_;
  return SplitCondensed(graph, part.from_robot, ++sent_version_[part.from_robot]);
}

void CondensedNode::Receive(const CondensedPart& part) {
  if (part.to_robot != robot_) {
    throw ValueError("condensed graph from robot " + std::to_string(part.from_robot) +
                     " addressed to robot " + std::to_string(part.to_robot));
  }
  if (!matched_.count(part.from_robot)) {
    throw ValueError("condensed graph from robot " + std::to_string(part.from_robot) +
                     ", which shares no inter-robot edge with robot " + std::to_string(robot_));
  }
  condensed_[part.from_robot].Add(part);
}

bool CondensedNode::ready() const {
  for (uint32_t peer : peers_) {
    const auto it = condensed_.find(peer);
    if (it == condensed_.end() || !it->second.complete()) return false;
  }
  return true;
}

void CondensedNode::Optimise() {
  std::vector<CondensedGraph> graphs;
  for (const auto& [peer, a] : condensed_) {
    if (a.complete()) graphs.push_back(a.latest());
  }
  const auto t0 = std::chrono::steady_clock::now();
  solution_.graph = WithCondensed(local_, graphs);
  solution_.estimate = OptimiseGraph(solution_.graph, max_iterations_, &converged_);
  solve_time_s_ = SecondsSince(t0);
  optimised_ = true;
}

}  // namespace rendezvous::optimizer
