// Centralized Gauss-Newton / Levenberg-Marquardt on SE(3)^n with CHOLMOD. Variable 0 is held
// fixed (gauge); the normal equations J^T J dx = -J^T r are assembled block-wise in place.
#include "rendezvous/optimizer/centralized_solver.h"

#include <chrono>
#include <cmath>

#include "block_matrix.h"
#include "graph_indexing.h"
#include "normal_equations.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/linearization.h"

namespace rendezvous::optimizer {

bool SolverParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(relative_cost_tolerance >= 0)) return fail("relative_cost_tolerance must be >= 0");
  if (!(gradient_tolerance >= 0)) return fail("gradient_tolerance must be >= 0");
  if (!(step_tolerance >= 0)) return fail("step_tolerance must be >= 0");
  if (!(initial_lambda >= 0)) return fail("initial_lambda must be >= 0");
  return true;
}

std::string ToString(TerminationType type) {
  switch (type) {
    case TerminationType::kConvergence:
      return "convergence";
    case TerminationType::kNoConvergence:
      return "no_convergence";
    case TerminationType::kFailure:
      return "failure";
  }
  return "failure";
}

namespace {

double Assemble(Objective objective, const PoseGraph& graph,
                const std::vector<std::pair<int, int>>& ends, const std::vector<int>& block,
                const std::vector<Pose3>& poses, BlockSymmetricMatrix* h, Eigen::VectorXd* g) {
  if (objective == Objective::kChordal) {
    return AssembleFixed<12>(LinearizeChordal, graph, ends, block, poses, h, g);
  }
  return AssembleFixed<6>(LinearizeGeodesic, graph, ends, block, poses, h, g);
}

// Newton's second-order term of the chordal objective (see ChordalCurvature), per pose.
void AddChordalCurvature(const PoseGraph& graph, const std::vector<std::pair<int, int>>& ends,
                         const std::vector<int>& block, const std::vector<Pose3>& poses,
                         BlockSymmetricMatrix* h) {
  std::vector<Eigen::Matrix3d> E(poses.size(), Eigen::Matrix3d::Zero());
  for (size_t k = 0; k < ends.size(); ++k) {
    const auto [i, j] = ends[k];
    AccumulateChordalRotationGradient(graph.factors()[k], poses[i], poses[j], &E[i], &E[j]);
  }
  Matrix6 block6 = Matrix6::Zero();
  for (size_t v = 0; v < poses.size(); ++v) {
    if (block[v] < 0) continue;
    block6.bottomRightCorner<3, 3>() = ChordalCurvature(poses[v].R, E[v]);
    h->AddDiagonal(block[v], block6);
  }
}

double TotalCost(Objective objective, const PoseGraph& graph,
                 const std::vector<std::pair<int, int>>& ends, const std::vector<Pose3>& poses) {
  double cost = 0.0;
  for (size_t k = 0; k < ends.size(); ++k) {
    cost += FactorCost(objective, graph.factors()[k], poses[ends[k].first], poses[ends[k].second]);
  }
  return cost;
}

std::vector<Pose3> Step(const std::vector<Pose3>& poses, const std::vector<int>& block,
                        const Eigen::VectorXd& dx) {
  std::vector<Pose3> out = poses;
  for (size_t v = 0; v < poses.size(); ++v) {
    if (block[v] >= 0) out[v] = Retract(poses[v], dx.segment<6>(6 * block[v]));
  }
  return out;
}

}  // namespace

Summary SolveCentralized(const PoseGraph& graph, std::vector<Pose3>* poses,
                         const SolverParams& params) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  Summary summary;
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("solver", why);
  if (poses->size() != graph.NumVariables()) {
    throw ValueError("SolveCentralized: " + std::to_string(poses->size()) + " estimates for " +
                     std::to_string(graph.NumVariables()) + " variables");
  }
  const auto ends = FactorEndpoints(graph);
  const Objective objective = params.objective;
  summary.initial_cost = summary.final_cost = TotalCost(objective, graph, ends, *poses);
  if (graph.NumVariables() < 2 || ends.empty()) {
    summary.termination = TerminationType::kConvergence;
    summary.message = "nothing to optimise";
    summary.wall_time_s = elapsed();
    return summary;
  }
  RequireConnected(graph, ends);
  const auto block = FreeBlockIndex(graph.NumVariables(), 0);
  const int m = static_cast<int>(graph.NumVariables()) - 1;
  BlockSymmetricMatrix h(m, 6, FreeCouplings(ends, block));
  SparseCholesky cholesky;
  cholesky.Analyze(h.csc());
  Eigen::VectorXd g(6 * m);

  double lambda = params.initial_lambda;
  double cost = summary.initial_cost;
  summary.termination = TerminationType::kNoConvergence;
  summary.message = "reached max_iterations";
  for (int iter = 1; iter <= params.max_iterations; ++iter) {
    cost = Assemble(objective, graph, ends, block, *poses, &h, &g);
    summary.iterations = iter;
    if (g.lpNorm<Eigen::Infinity>() <= params.gradient_tolerance) {
      summary.termination = TerminationType::kConvergence;
      summary.message = "gradient below gradient_tolerance";
      break;
    }
    // Newton's exact curvature for the chordal objective gives quadratic convergence on these
    // large-residual problems, where Gauss-Newton alone converges only linearly. When it makes
    // the model indefinite (far from a minimum) we fall back to Gauss-Newton.
    bool newton = params.exact_hessian && objective == Objective::kChordal;
    if (newton) AddChordalCurvature(graph, ends, block, *poses, &h);
    const Eigen::VectorXd diag = h.Diagonal();
    bool accepted = false, done = false;
    for (int attempt = 0; attempt < 20 && !accepted; ++attempt) {
      // Marquardt's scaling: damp each direction by its own curvature.
      if (lambda > 0) h.AddToDiagonal(lambda * diag.cwiseMax(1e-12));
      const bool ok = cholesky.Factorize(h.csc());
      if (lambda > 0) h.AddToDiagonal(-lambda * diag.cwiseMax(1e-12));
      if (!ok) {
        if (newton) {
          newton = false;  // retry this iteration with the Gauss-Newton matrix
          Assemble(objective, graph, ends, block, *poses, &h, &g);
        } else {
          lambda = lambda > 0 ? lambda * 10 : 1e-6;
        }
        continue;
      }
      const Eigen::VectorXd dx = cholesky.Solve(-g);
      std::vector<Pose3> candidate = Step(*poses, block, dx);
      const double new_cost = TotalCost(objective, graph, ends, candidate);
      if (new_cost <= cost || new_cost - cost <= 1e-14 * cost) {
        const double rel = (cost - new_cost) / std::max(cost, 1e-300);
        *poses = std::move(candidate);
        accepted = true;
        if (lambda > 0) lambda = lambda > 1e-9 ? lambda / 10 : 0.0;
        if (rel <= params.relative_cost_tolerance) {
          done = true;
          summary.message = "relative cost change below relative_cost_tolerance";
        } else if (dx.norm() <= params.step_tolerance * (1.0 + std::sqrt(2.0 * m))) {
          done = true;
          summary.message = "step below step_tolerance";
        }
        cost = new_cost;
      } else {
        lambda = lambda > 0 ? lambda * 10 : 1e-6;
      }
    }
    if (params.progress) params.progress(iter, cost);
    if (!accepted) {
      summary.termination = TerminationType::kConvergence;
      summary.message = "no decrease possible (local minimum to numerical precision)";
      break;
    }
    if (done) {
      summary.termination = TerminationType::kConvergence;
      break;
    }
  }
  summary.final_cost = TotalCost(objective, graph, ends, *poses);
  summary.wall_time_s = elapsed();
  return summary;
}

}  // namespace rendezvous::optimizer
