// Centralized reference solver: chordal initialisation, then Gauss-Newton / Levenberg-Marquardt
// on SE(3)^n with CHOLMOD sparse Cholesky.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/optimizer/objective.h"

namespace rendezvous::optimizer {

struct SolverParams {
  Objective objective = Objective::kChordal;  ///< what is minimised
  int max_iterations = 100;                   ///< Gauss-Newton / LM iterations, >= 1
  double relative_cost_tolerance = 1e-12;     ///< stop when |dF| / F falls below this
  double gradient_tolerance = 1e-10;          ///< stop when max |gradient| falls below this
  double step_tolerance = 1e-12;              ///< stop when |dx| / (|x| + eps) falls below this
  double initial_lambda = 0.0;                ///< LM damping to start with (0: undamped)
  /// Chordal objective only: add the exact second-order term of the retraction (Newton's
  /// method) to Gauss-Newton's J^T J; falls back to J^T J where that is not positive definite.
  bool exact_hessian = true;
  /// From the second iteration on, first try the undamped step by conjugate gradients
  /// preconditioned with the previous iteration's Cholesky factor (an inexact Newton step),
  /// with at most this many CG iterations; the matrix is factorised afresh when that fails or
  /// its step does not lower the cost. 0: factorise every iteration.
  int max_lagged_cg_iterations = 15;
  /// Called after each iteration with (iteration, cost); for progress output.
  std::function<void(int, double)> progress;

  bool IsValid(std::string* why) const;
};

enum class TerminationType { kConvergence, kNoConvergence, kFailure };
std::string ToString(TerminationType type);

struct Summary {
  TerminationType termination = TerminationType::kFailure;
  std::string message;
  int iterations = 0;
  int factorizations = 0;        ///< numeric Cholesky factorisations
  int lagged_steps = 0;          ///< steps solved by CG with an earlier factor (no factorisation)
  int lagged_cg_iterations = 0;  ///< CG iterations of those (and of failed attempts)
  /// Iterations whose Newton matrix was not positive definite (then Gauss-Newton's J^T J).
  int gauss_newton_fallbacks = 0;
  double initial_cost = 0.0;  ///< of the optimised objective, at the start
  double final_cost = 0.0;    ///< of the optimised objective, at the end
  double wall_time_s = 0.0;
  /// Where wall_time_s went (seconds): symbolic analysis (ordering) of the sparsity pattern,
  /// building the normal equations, numeric factorisations, triangular solves, cost evaluations.
  struct Timings {
    double analyze_s = 0.0, assemble_s = 0.0, factorize_s = 0.0, linear_solve_s = 0.0, cost_s = 0.0;
  } timings;
  bool converged() const { return termination == TerminationType::kConvergence; }
};

struct ChordalParams {
  /// Index of the variable held at its gauge pose (identity, or its estimate if present).
  size_t anchor = 0;
};

/// Chordal relaxation (Carlone et al. ICRA 2015; Choudhary et al. IJRR 2017 Eq. 9-10):
/// rotations from the linear least squares min sum kappa ||R_j - R_i R_ij||_F^2 with the anchor
/// fixed, projected to SO(3); then translations from min sum tau ||t_j - t_i - R_i t_ij||^2
/// with those rotations. Throws ProblemError when the graph is disconnected.
std::vector<Pose3> ChordalInitialization(const PoseGraph& graph, const ChordalParams& params = {});

/// Minimises params.objective from `poses` (updated in place), keeping variable 0 fixed.
Summary SolveCentralized(const PoseGraph& graph, std::vector<Pose3>* poses,
                         const SolverParams& params = {});

}  // namespace rendezvous::optimizer
