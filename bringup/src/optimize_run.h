// Runs one optimisation method on a loaded graph and builds its report (shared by the
// optimize and demo commands).
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/optimizer/objective.h"
#include "rendezvous/optimizer/robust_solve.h"

namespace rendezvous::cli {

struct OptimizeOptions {
  std::string method = "centralized";
  optimizer::Objective objective = optimizer::Objective::kChordal;
  int max_iterations = 100;
  bool verbose = true;
  /// centralized: verify the result's global optimality (SE-Sync's certificate); adds
  /// `certified`, `suboptimality_bound` and `certificate` to the report.
  bool certify = true;
  // Distributed Gauss-Seidel (methods dgs and dgs-refine).
  bool jacobi = false;
  double sor_gamma = 1.0;
  int pose_passes = 1;     ///< dgs: Gauss-Newton passes of the pose stage
  double tolerance = 0.1;  ///< dgs: rotation and pose stage tolerance (max |dy| of a round)
  bool flagged_init = true;
  std::vector<uint32_t> order;
  // Condensed measurements (methods condensed and condensed-ideal).
  int steps = 10;  ///< the robots' maps grow and are exchanged in this many steps
  // Outlier loop closures (methods centralized, dgs, dgs-refine).
  /// none, pcm, gnc or pcm+gnc. The default pcm+gnc applies to graphs with inter-robot loop
  /// closures (the first thing that ruins a team's map); a single-robot graph, and the methods
  /// condensed and condensed-ideal (which do not reject), are then solved without. An explicit
  /// mode (robust_explicit) always applies, and is an error with the condensed methods.
  std::string robust = "pcm+gnc";
  bool robust_explicit = false;
  /// Which loop closures GNC judges: "all" (default: intra-robot ones too; a team's wrong
  /// intra-robot closures otherwise pull GNC into rejecting right inter-robot ones) or "inter".
  std::string robust_edges = "all";
  bool g2o_symbol_keys = false;  ///< report rejected edges with GTSAM symbol ids, else indices
};

struct OptimizeResult {
  std::vector<Pose3> poses;
  Json report;
  bool converged = false;
};

/// Throws ConfigError for an unknown method.
OptimizeResult RunOptimization(const PoseGraph& graph, const OptimizeOptions& options);

/// Whether RunOptimization rejects outliers: a mode other than none, a method that can, and at
/// least one loop closure that robust_edges judges. Throws ConfigError for an explicit mode
/// with a method that cannot.
bool UsesRobust(const PoseGraph& graph, const OptimizeOptions& options);
/// "inter" -> true, "all" -> false; ConfigError naming --robust-edges otherwise.
bool RobustEdgesInterOnly(const std::string& edges);

/// --robust other than none: rejects outlier loop closures (PCM and/or GNC-TLS), solves the
/// graph without them with the method, and adds `robust`, `rejected_edges`,
/// `rejected_edges_per_robot_pair`, `rejected_count`, `loop_closures`, `cost_all_edges`, `pcm`,
/// `gnc` to the report. Throws ConfigError for a bad mode or a method without outlier rejection.
OptimizeResult RunRobustOptimization(const PoseGraph& graph, const OptimizeOptions& options);

/// The report fields of an outlier rejection on `graph` (see RunRobustOptimization); rejected
/// edges as [from, to] g2o ids: GTSAM symbols when `symbols`, else the variables' indices.
void AddRobustReport(const PoseGraph& graph, const optimizer::RobustResult& rr,
                     optimizer::RobustMode mode, bool symbols, bool distributed, Json* report);

/// Adds `merged_cost`, `merged_iterations`, `merged_converged`: the SE-Sync optimum of the whole
/// graph reached from `team` (a condensed team's estimate), the paper's final merge.
void AddMergedCost(const PoseGraph& graph, const std::vector<Pose3>& team, int max_iterations,
                   Json* report);

/// Adds `ate_m` (translation RMSE per robot after one SE(3) alignment of the team's map to the
/// ground truth) and `ate_rmse_m` (all poses) to the report.
void AddGroundTruthErrors(const PoseGraph& graph, const std::vector<Pose3>& poses,
                          const std::vector<Pose3>& ground_truth, Json* report);

/// Adds `certified`, `suboptimality_bound` and `certificate` {min_eigenvalue, max_eigenvalue,
/// eta, dimension, dual_bound, lanczos_iterations, lanczos_converged, time_s, message}: SE-Sync's
/// certificate of `poses` on the SE-Sync objective (`cost` = its value).
void AddCertificate(const PoseGraph& graph, const std::vector<Pose3>& poses, double cost,
                    bool verbose, Json* report);

/// A few human-readable lines from a report.
void PrintSummary(const Json& report, std::ostream& out);

}  // namespace rendezvous::cli
