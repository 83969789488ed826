// Variance component estimation: factors that rescale a graph's declared measurement covariances,
// one per group of factor components, estimated from the residuals of the solved graph itself.
//
// Foerstner (1979), "Ein Verfahren zur Schaetzung von Varianz- und Kovarianzkomponenten";
// Koch, "Parameter Estimation and Hypothesis Testing in Linear Models" (2nd ed. 1999), the
// iterated estimate of variance components.
// With the covariance of group g modelled as s_g Sigma_g, the estimate is
//   s_g = v_g^T P_g v_g / r_g,   r_g = n_g - tr(P_g J_g Sigma_x J_g^T)
// (v: residuals, P = Sigma^-1, J: Jacobian, Sigma_x = H^-1 of the Gauss-Newton system, n_g the
// number of components, r_g the group's redundancy), iterated: re-weight, re-solve, re-estimate.
// Planar point-landmark graphs (point_landmark_mapper.h) use it to recalibrate overconfident
// odometry headings without ground truth. DDS-free.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::object_slam {

struct GroupScale {
  std::string name;
  /// Estimated factor of the group's declared covariance; at min_scale or max_scale: clamped,
  /// the residuals asked for more.
  double scale = 1.0;
  double redundancy = 0.0;        ///< r_g at the last round (degrees of freedom)
  double weighted_squares = 0.0;  ///< v^T P v of the group, declared covariance, last round
  size_t components = 0;          ///< n_g: error components in the group
  bool estimated = false;         ///< false: redundancy below min_redundancy, scale 1
};

struct NoiseEstimationParams {
  /// Rounds of re-weight, re-solve and re-estimate, >= 1. A scale whose group has little
  /// redundancy moves a few percent per round near its fixed point.
  int max_iterations = 20;
  /// Converged when no estimated scale changes by more than this fraction in a round.
  double relative_tolerance = 0.01;
  /// A group with less redundancy (degrees of freedom) than this where the scales settle keeps
  /// its declared covariance (scale 1, `estimated` false; the other groups are estimated again
  /// without it): too few residuals for an estimate worth applying.
  double min_redundancy = 10.0;
  /// Estimates are clamped into [min_scale, max_scale] (a group whose residuals all vanish
  /// would otherwise get infinite information).
  double min_scale = 1e-4;
  double max_scale = 1e4;
  /// Gauss-Newton iterations of each solve (geodesic objective: the declared information in
  /// full, the statistical model the scales belong to).
  int max_solver_iterations = 50;
  /// Called after each round with (round, the groups' scales so far); for progress output.
  std::function<void(int, const std::vector<GroupScale>&)> progress;

  bool IsValid(std::string* why) const;
};

/// The variance group of each of a factor's six error components (tangent order x y z rx ry rz
/// of the geodesic error, linearization.h); -1: in no group (its covariance stays declared).
using ComponentGroups = std::array<int, 6>;
inline constexpr ComponentGroups kNoGroups = {-1, -1, -1, -1, -1, -1};

struct NoiseEstimate {
  std::vector<GroupScale> groups;  ///< in the order of the names given
  int iterations = 0;
  bool converged = false;
  std::string message;
  std::vector<Pose3> poses;  ///< the solution with the estimated scales, like graph variables
};

/// The factor with the covariance of each component in group g times scales[g]:
/// Sigma' = D Sigma D, D = diag(sqrt(scale of each component)), so Omega' = D^-1 Omega D^-1
/// (correlations kept); tau and kappa recomputed. Components in no group keep their rows.
RelativePoseFactor ScaleCovariance(const RelativePoseFactor& factor, const ComponentGroups& groups,
                                   const std::vector<double>& scales);

/// Estimates one variance scale per name in `names`; groups[k] assigns factor k's components.
/// Starts from the graph's estimates and holds variable 0 fixed (gauge). Throws ValueError for a
/// graph without factors or variables, sizes that disagree, a group index out of range, a group
/// without components, or a non-finite measurement, information, estimate or residual (naming
/// the factor); ProblemError for a disconnected graph; SolverError when the normal equations
/// are not positive definite.
///
/// Redundancy with correlated components: the group's share of the diagonal of the redundancy
/// matrix Q_vv P = I - J Sigma_x J^T P (Foerstner's redundancy numbers), and of v^T P v the sum
/// of v_a (P v)_a over the group's components; both equal the formula above when P is block
/// diagonal over the groups, and the groups' shares always add up to the factor's total.
NoiseEstimate EstimateVarianceScales(const PoseGraph& graph,
                                     const std::vector<ComponentGroups>& groups,
                                     const std::vector<std::string>& names,
                                     const NoiseEstimationParams& params = {});

}  // namespace rendezvous::object_slam
