// A posteriori certificate of global optimality for the SE-Sync objective (Rosen, Carlone,
// Bandeira, Leonard, IJRR 2019): the minimum eigenvalue of the certificate matrix S = Q - Lambda
// and the suboptimality bound it gives.
#pragma once

#include <string>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::optimizer {

struct CertificateParams {
  /// Certified when lambda_min(S) >= -eta, eta = max(relative_suboptimality F / (d n),
  /// relative_eta lambda_max(S)): the first term is the problem's cost scale (a certified
  /// estimate is then within relative_suboptimality F of the optimum, see certificate.cpp), the
  /// second the round-off floor of products with S.
  double relative_suboptimality = 1e-6;
  double relative_eta = 1e-12;
  /// Shift-invert Lanczos converges to a relative accuracy of this on lambda_min + eta.
  double lanczos_tolerance = 1e-6;
  int lanczos_vectors = 20;  ///< Krylov subspace size of each Lanczos run, >= 3
  int max_restarts = 2000;   ///< restarts of each Lanczos run, >= 1
  /// Planar graphs (every factor from a 2D file, every pose in the plane to this tolerance)
  /// are certified as the 2D problem (d = 2), as SE-Sync does; else d = 3.
  double planar_tolerance = 1e-9;

  bool IsValid(std::string* why) const;
};

struct Certificate {
  bool certified = false;       ///< lambda_min >= -eta (and every Lanczos run converged)
  double min_eigenvalue = 0.0;  ///< lambda_min(S)
  double max_eigenvalue = 0.0;  ///< lambda_max(S), the scale of eta
  double eta = 0.0;             ///< the tolerance on lambda_min actually used
  /// f(x) - dual bound, >= f(x) - f*: the dual bound is sum_i tr(Lambda_i) + min(lambda_min, 0)
  /// d n (see certificate.cpp); about 0 when certified.
  double suboptimality_bound = 0.0;
  double dual_bound = 0.0;    ///< lower bound on the global optimum f*
  double reduced_cost = 0.0;  ///< tr(Q R^T R): f with translations optimal for the rotations
  int dimension = 3;          ///< d of the certified problem (2 for planar graphs)
  bool positive_definite_shift = false;  ///< S + eta I factorised by Cholesky (so certified)
  int lanczos_iterations = 0;            ///< operator applications (Lanczos steps) of all runs
  bool lanczos_converged = false;
  double time_s = 0.0;
  std::string message;
};

/// Verifies `poses` (indexed like graph variables) against the SE-Sync objective F of the README
/// (report `cost`, each factor once, no factor 1/2); `cost` is F(poses). Throws ProblemError
/// when the graph is disconnected or a pose count does not match.
Certificate VerifyGlobalOptimality(const PoseGraph& graph, const std::vector<Pose3>& poses,
                                   double cost, const CertificateParams& params = {});

}  // namespace rendezvous::optimizer
