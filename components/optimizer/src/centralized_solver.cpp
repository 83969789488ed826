// Centralized Gauss-Newton / Levenberg-Marquardt on SE(3)^n with CHOLMOD. Variable 0 is held
// fixed (gauge); the normal equations J^T J dx = -J^T r are assembled block-wise in place.
#include "rendezvous/optimizer/centralized_solver.h"

#include <algorithm>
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
  if (max_lagged_cg_iterations < 0) return fail("max_lagged_cg_iterations must be >= 0");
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

// Inexact Newton step (Dembo, Eisenstat & Steihaug, SIAM J. Numer. Anal. 1982): conjugate
// gradients on H dx = -g, preconditioned with the Cholesky factor of an earlier iteration's
// matrix, stopped at ||H dx + g|| <= eta ||g||. Near the optimum H changes little between
// iterations, so a few triangular solves replace a numeric factorisation (87 % of the solve
// time on the 3D benchmarks). False when CG meets curvature <= 0 or does not get there within
// `max_iterations`; the caller then factorises H afresh.
bool LaggedNewtonStep(const BlockSymmetricMatrix& h, const SparseCholesky& factor,
                      const Eigen::VectorXd& g, double eta, int max_iterations, Eigen::VectorXd* dx,
                      int* iterations) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(g.size());
  Eigen::VectorXd r = -g;
  Eigen::VectorXd z = factor.Solve(r);
  Eigen::VectorXd p = z;
  double rz = r.dot(z);
  const double target = eta * g.norm();
  for (int k = 1; k <= max_iterations && rz > 0; ++k) {
    const Eigen::VectorXd q = h.Multiply(p);
    const double pq = p.dot(q);
    if (!(pq > 0)) return false;
    const double alpha = rz / pq;
    x += alpha * p;
    r -= alpha * q;
    ++*iterations;
    if (r.norm() <= target) {
      *dx = std::move(x);
      return true;
    }
    z = factor.Solve(r);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  return false;
}

// Adds the seconds from construction to destruction to `*total`.
class SolverPhaseTimer {
 public:
  explicit SolverPhaseTimer(double* total)
      : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~SolverPhaseTimer() {
    *total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double* total_;
  std::chrono::steady_clock::time_point start_;
};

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
  auto& t = summary.timings;
  {
    SolverPhaseTimer timer(&t.analyze_s);
    cholesky.Analyze(h.csc());
  }
  Eigen::VectorXd g(6 * m);

  double lambda = params.initial_lambda;
  double cost = summary.initial_cost;
  bool have_factor = false;  // `cholesky` holds a factor of an earlier iteration's matrix
  double first_gradient_norm = 0.0;
  summary.termination = TerminationType::kNoConvergence;
  summary.message = "reached max_iterations";
  for (int iter = 1; iter <= params.max_iterations; ++iter) {
    {
      SolverPhaseTimer timer(&t.assemble_s);
      cost = Assemble(objective, graph, ends, block, *poses, &h, &g);
    }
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
    if (newton) {
      SolverPhaseTimer timer(&t.assemble_s);
      AddChordalCurvature(graph, ends, block, *poses, &h);
    }
    const Eigen::VectorXd diag = h.Diagonal();
    const double gradient_norm = g.norm();
    if (first_gradient_norm == 0.0) first_gradient_norm = gradient_norm;
    bool accepted = false, done = false, lagged = false;
    for (int attempt = 0; attempt < 20 && !accepted; ++attempt) {
      Eigen::VectorXd dx;
      // An undamped step first from the last factor. Forcing term eta = |g| / |g_1|, clamped to
      // [1e-10, 1e-2]: eta -> 0 keeps the outer iteration superlinear (Dembo et al. 1982).
      lagged = params.max_lagged_cg_iterations > 0 && have_factor && attempt == 0 && lambda == 0;
      if (lagged) {
        const double eta = std::clamp(gradient_norm / first_gradient_norm, 1e-10, 1e-2);
        SolverPhaseTimer timer(&t.linear_solve_s);
        lagged = LaggedNewtonStep(h, cholesky, g, eta, params.max_lagged_cg_iterations, &dx,
                                  &summary.lagged_cg_iterations);
        summary.lagged_steps += lagged ? 1 : 0;
      }
      if (!lagged) {
        // Marquardt's scaling: damp each direction by its own curvature.
        if (lambda > 0) h.AddToDiagonal(lambda * diag.cwiseMax(1e-12));
        bool ok = false;
        {
          SolverPhaseTimer timer(&t.factorize_s);
          ok = cholesky.Factorize(h.csc());
          ++summary.factorizations;
        }
        have_factor = ok;
        if (lambda > 0) h.AddToDiagonal(-lambda * diag.cwiseMax(1e-12));
        if (!ok) {
          if (newton) {
            newton = false;  // retry this iteration with the Gauss-Newton matrix
            ++summary.gauss_newton_fallbacks;
            SolverPhaseTimer timer(&t.assemble_s);
            Assemble(objective, graph, ends, block, *poses, &h, &g);
          } else {
            lambda = lambda > 0 ? lambda * 10 : 1e-6;
          }
          continue;
        }
        SolverPhaseTimer timer(&t.linear_solve_s);
        dx = cholesky.Solve(-g);
      }
      std::vector<Pose3> candidate;
      double new_cost = 0.0;
      {
        SolverPhaseTimer timer(&t.cost_s);
        candidate = Step(*poses, block, dx);
        new_cost = TotalCost(objective, graph, ends, candidate);
        // Backtracking along an undamped Newton step that overshoots (the chordal cost is not
        // quadratic far from the optimum; Nocedal & Wright, Numerical Optimization, Alg. 3.1 with
        // simple decrease) before Levenberg-Marquardt damping, which needs new factorisations:
        // sphere2500 then takes 2 factorisations instead of 6.
        for (double step = 0.5; lambda == 0 && step >= 0.25 && !(new_cost <= cost); step *= 0.5) {
          candidate = Step(*poses, block, step * dx);
          new_cost = TotalCost(objective, graph, ends, candidate);
        }
      }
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
      } else if (!lagged) {
        lambda = lambda > 0 ? lambda * 10 : 1e-6;
      }  // a rejected lagged step is retried with a fresh factor, undamped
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
