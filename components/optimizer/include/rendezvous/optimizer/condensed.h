// Condensed measurements (Lazaro et al., IROS 2013, Sec. III and IV-B): a robot summarises what
// its own graph knows about the nodes another robot matched in a few relative-pose factors from
// one gauge node, with information from the joint marginal covariance of its optimised graph.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::optimizer {

/// Joint marginal covariances of a pose graph's variables at an estimate, from the Gauss-Newton
/// information H = J^T Omega J of the geodesic (g2o chi-square) objective with the `anchor`
/// variable held fixed. H is factorised once by CHOLMOD; each query solves H X = E for the
/// columns E of the requested variables only, so no dense inverse of H is ever formed.
/// Tangent order per variable: (dt, dtheta), the retraction of linearization.h.
class MarginalCovariances {
 public:
  /// Throws ValueError when `poses` does not match the graph or the anchor is out of range,
  /// ProblemError when the graph is disconnected or H is not positive definite.
  MarginalCovariances(const PoseGraph& graph, const std::vector<Pose3>& poses, size_t anchor = 0);
  ~MarginalCovariances();
  MarginalCovariances(const MarginalCovariances&) = delete;
  MarginalCovariances& operator=(const MarginalCovariances&) = delete;

  /// The 6k x 6k joint covariance of `variables` (indices into the graph); rows and columns of
  /// the anchor are zero.
  Eigen::MatrixXd Joint(const std::vector<size_t>& variables) const;

 private:
  struct Impl;
  Impl* impl_;
};

/// The message content of a condensed graph: factors from `gauge` to every other matched node.
struct CondensedGraph {
  uint32_t robot = 0;  ///< whose own graph was condensed
  Key gauge;
  std::vector<RelativePoseFactor> factors;  ///< from == gauge; to: the other matched nodes
};

/// Condenses `own` (a robot's graph from its own sensors only) at `estimate` (its optimum,
/// indexed like own's variables) for the nodes in `matched` (keys of own; duplicates ignored).
/// The gauge is matched's first node, as the paper allows (Fig. 2: "x_g can also be selected
/// from the nodes already seen by A"), so the receiver adds no variable for it. For each other
/// node x_i: mean z = x_g^-1 x_i and covariance Sigma_z = J Sigma_gi J^T, where Sigma_gi is the
/// joint marginal of (x_g, x_i) and J the Jacobian of h(x_g, x_i) = x_g^-1 x_i (Sec. III: "by
/// projecting the marginal covariance Sigma_gi through the measurement function"), taken in the
/// factor's own error coordinates so that information = Sigma_z^-1 plugs into Eq. (1)-(2).
/// The own graph's variable 0 is its gauge. Throws ValueError for a key not in `own`.
CondensedGraph Condense(uint32_t robot, const PoseGraph& own, const std::vector<Pose3>& estimate,
                        const std::vector<Key>& matched);

/// The 6x12 Jacobian [d e / d x_g, d e / d x_i] of the geodesic error of a factor with mean
/// z = x_g^-1 x_i at that mean (exposed for tests): e = (R_z^T (t_z(x) - t_z), Log(R_z^T R_z(x))).
Eigen::Matrix<double, 6, 12> RelativePoseJacobian(const Pose3& x_g, const Pose3& x_i);

}  // namespace rendezvous::optimizer
