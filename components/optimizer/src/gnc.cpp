// Graduated non-convexity with a truncated least-squares loss (Yang et al. RA-L 2020) around
// any weighted pose-graph solver, and the robust mode's string round trip.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/union_find.h"
#include "rendezvous/optimizer/linearization.h"
#include "rendezvous/optimizer/robust.h"

namespace rendezvous::optimizer {

std::string ToString(RobustMode mode) {
  switch (mode) {
    case RobustMode::kNone:
      return "none";
    case RobustMode::kPcm:
      return "pcm";
    case RobustMode::kGnc:
      return "gnc";
    case RobustMode::kPcmGnc:
      return "pcm+gnc";
  }
  return "none";
}

RobustMode RobustModeFromString(const std::string& text, const std::string& field) {
  if (text == "none") return RobustMode::kNone;
  if (text == "pcm") return RobustMode::kPcm;
  if (text == "gnc") return RobustMode::kGnc;
  if (text == "pcm+gnc") return RobustMode::kPcmGnc;
  throw ConfigError(field,
                    "unknown robust mode '" + text + "' (expected none, pcm, gnc or pcm+gnc)");
}

bool GncParams::IsValid(std::string* why) const {
  std::ostringstream s;
  if (!(noise_bound_sq > 0)) s << "noise_bound_sq must be > 0; ";
  if (!(mu_factor > 1)) s << "mu_factor must be > 1; ";
  if (max_outer_iterations < 1) s << "max_outer_iterations must be >= 1; ";
  if (!(cost_tolerance >= 0)) s << "cost_tolerance must be >= 0; ";
  if (!(weight_tolerance >= 0 && weight_tolerance < 0.5)) s << "weight_tolerance in [0, 0.5); ";
  if (!(solve_weight_floor > 0 && solve_weight_floor < 1)) s << "solve_weight_floor in (0, 1); ";
  if (why) *why = s.str();
  return s.str().empty();
}

double TlsWeight(double r_sq, double mu, double c_sq) {
  // Yang et al. RA-L 2020, GNC-TLS weight update (see robust.h on the citation): the closed-form
  // minimiser over w in [0, 1] of the Black-Rangarajan surrogate w r^2 + mu (1 - w) c^2 / (mu + w).
  if (r_sq <= mu / (mu + 1.0) * c_sq) return 1.0;
  if (r_sq >= (mu + 1.0) / mu * c_sq) return 0.0;
  return std::sqrt(c_sq) * std::sqrt(mu * (mu + 1.0)) / std::sqrt(r_sq) - mu;
}

double TlsInitialMu(double r_max_sq, double c_sq) {
  // Yang et al. RA-L 2020, GNC-TLS initialisation: mu_0 = c^2 / (2 r_max^2 - c^2) makes the
  // surrogate convex for the residuals of the initial (all weights 1) solution.
  const double den = 2.0 * r_max_sq - c_sq;
  return den > 0 ? c_sq / den : -1.0;
}

PoseGraph WeightedGraph(const PoseGraph& graph, const std::vector<double>& weights, double floor) {
  PoseGraph out = graph;
  auto& factors = out.mutable_factors();
  for (size_t k = 0; k < factors.size(); ++k) {
    const double w = std::max(weights[k], floor);
    if (w == 1.0) continue;
    factors[k].information *= w;
    factors[k].tau *= w;
    factors[k].kappa *= w;
  }
  return out;
}

std::vector<double> FactorChordalCosts(const PoseGraph& graph, const std::vector<Pose3>& poses) {
  std::vector<double> cost;
  cost.reserve(graph.NumFactors());
  for (const auto& f : graph.factors()) {
    cost.push_back(FactorCost(Objective::kChordal, f, poses[graph.IndexOf(f.from)],
                              poses[graph.IndexOf(f.to)]));
  }
  return cost;
}

std::vector<double> FactorChordalCostsByRobot(const PoseGraph& graph,
                                              const std::vector<Pose3>& poses, size_t* bytes,
                                              size_t* messages) {
  // Each robot's view: its own variables, plus the separator poses its neighbours send it
  // (one message per neighbour: 16-byte header, 4-byte index and 12 doubles per pose).
  std::map<uint32_t, std::unordered_map<Key, Pose3, KeyHash>> view;
  for (size_t v = 0; v < graph.NumVariables(); ++v) {
    view[graph.KeyAt(v).robot_id][graph.KeyAt(v)] = poses[v];
  }
  std::map<std::pair<uint32_t, uint32_t>, std::set<Key>> wanted;  // (sender, receiver)
  for (const auto& f : graph.factors()) {
    if (f.IsInterRobot()) wanted[{f.to.robot_id, f.from.robot_id}].insert(f.to);
  }
  for (const auto& [link, keys] : wanted) {
    auto& receiver = view[link.second];
    const auto& sender = view[link.first];
    for (const Key& k : keys) receiver[k] = sender.at(k);
    if (bytes) *bytes += 16 + keys.size() * (4 + 12 * sizeof(double));
    if (messages) *messages += 1;
  }
  std::vector<double> cost;
  cost.reserve(graph.NumFactors());
  for (const auto& f : graph.factors()) {  // owned by the robot of `from`
    const auto& mine = view.at(f.from.robot_id);
    cost.push_back(FactorCost(Objective::kChordal, f, mine.at(f.from), mine.at(f.to)));
  }
  return cost;
}

GncSummary RunGnc(const PoseGraph& graph, const std::vector<bool>& judged, const GncParams& params,
                  const WeightedSolveFn& solve, const ResidualsFn& residuals,
                  std::vector<Pose3>* poses) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("gnc", why);
  const size_t n = graph.NumFactors();
  if (judged.size() != n) throw ValueError("RunGnc: judged has the wrong size");
  GncSummary s;
  s.weights.assign(n, 1.0);
  const double c_sq = params.noise_bound_sq;

  // Yang et al. RA-L 2020, Alg. 1: start from the non-robust solution (all weights 1).
  solve(graph, poses);
  std::vector<double> r_sq = residuals(*poses);
  double r_max_sq = 0.0;
  for (size_t k = 0; k < n; ++k) {
    if (judged[k]) r_max_sq = std::max(r_max_sq, r_sq[k]);
  }
  double mu = TlsInitialMu(r_max_sq, c_sq);
  if (mu <= 0) {
    s.converged = true;
    s.message = "every loop-closure residual is inside the noise bound";
    s.rejected.assign(n, false);
    return s;
  }
  double previous = std::numeric_limits<double>::infinity();
  for (int it = 1; it <= params.max_outer_iterations; ++it) {
    for (size_t k = 0; k < n; ++k) {
      if (judged[k]) s.weights[k] = TlsWeight(r_sq[k], mu, c_sq);
    }
    solve(WeightedGraph(graph, s.weights, params.solve_weight_floor), poses);
    r_sq = residuals(*poses);
    s.outer_iterations = it;
    s.final_mu = mu;
    double weighted = 0.0;
    bool binary = true;
    for (size_t k = 0; k < n; ++k) {
      weighted += s.weights[k] * r_sq[k];
      if (judged[k] && s.weights[k] > params.weight_tolerance &&
          s.weights[k] < 1.0 - params.weight_tolerance) {
        binary = false;
      }
    }
    if (binary) {
      s.converged = true;
      s.message = "weights binary";
      break;
    }
    if (std::isfinite(previous) &&
        std::abs(weighted - previous) <= params.cost_tolerance * std::max(previous, 1e-300)) {
      s.converged = true;
      s.message = "weighted cost converged";
      break;
    }
    previous = weighted;
    mu *= params.mu_factor;
  }
  if (!s.converged) s.message = "outer iteration limit reached";
  s.rejected.assign(n, false);
  for (size_t k = 0; k < n; ++k) s.rejected[k] = judged[k] && s.weights[k] < 0.5;
  return s;
}

PoseGraph WithoutFactors(const PoseGraph& graph, const std::vector<bool>& drop, double floor,
                         bool* kept_with_floor) {
  UnionFind uf(graph.NumVariables());
  for (size_t k = 0; k < graph.NumFactors(); ++k) {
    if (drop[k]) continue;
    const auto& f = graph.factors()[k];
    uf.Union(graph.IndexOf(f.from), graph.IndexOf(f.to));
  }
  const bool connected = uf.NumSets() <= 1;
  if (kept_with_floor) *kept_with_floor = !connected;
  if (!connected) {
    std::vector<double> w(graph.NumFactors(), 1.0);
    for (size_t k = 0; k < w.size(); ++k) {
      if (drop[k]) w[k] = floor;
    }
    return WeightedGraph(graph, w, floor);
  }
  PoseGraph out;
  for (size_t v = 0; v < graph.NumVariables(); ++v) {
    out.AddVariable(graph.KeyAt(v),
                    graph.HasEstimate(v) ? std::optional<Pose3>(graph.Estimate(v)) : std::nullopt);
  }
  for (size_t k = 0; k < graph.NumFactors(); ++k) {
    if (!drop[k]) out.AddFactor(graph.factors()[k]);
  }
  return out;
}

}  // namespace rendezvous::optimizer
