// Robust alignment of two robots' local maps through a pool of candidate loop-closure edges
// (Lazaro et al., "Multi-robot SLAM using condensed measurements", IROS 2013, Sec. IV-B/C).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::optimizer {

/// One node of a local map: a pose of the robot's graph, estimated in its odometry frame.
struct LocalMapNode {
  uint64_t index = 0;  ///< Key::Pose(robot, index)
  Pose3 T_odom_node;
  /// Marginal covariance of T_odom_node in its owner's graph with one reference node of the
  /// local map held fixed (e.g. the newest; LocalMapFromGraph), tangent order x y z rx ry rz of
  /// the retraction of linearization.h (t <- t + dt, R <- R Exp(dtheta)). Symmetric positive
  /// semi-definite; zero (the default, and the reference node's own) means the node is taken
  /// as exact relative to the map, which is the test without map uncertainty. Not read when the
  /// map has a joint_covariance.
  Matrix6 covariance = Matrix6::Zero();
};

/// The last nodes of one robot's pose graph (indices unique).
struct LocalMap {
  std::vector<LocalMapNode> nodes;
  /// Optional joint covariance of the nodes, 6n x 6n in node order, same gauge and tangent as
  /// LocalMapNode::covariance. When present (non-empty) it supersedes the nodes' covariances
  /// (its diagonal blocks are used instead) and gives the consistency test the exact relative
  /// uncertainty of two nodes; empty: only the per-node marginals are known.
  Eigen::MatrixXd joint_covariance;
};

/// The local map of `nodes` (pose keys of one robot in `graph`, in that order) at `estimate`
/// (indexed like graph's variables), each node with its marginal covariance from
/// MarginalCovariances (condensed.h) with `anchor` (a key of graph, typically the newest node)
/// held fixed as the gauge; with `joint`, also LocalMap::joint_covariance (36 n^2 doubles).
/// Throws ValueError for a key not in the graph, a non-pose key or keys of different robots,
/// and what MarginalCovariances throws.
LocalMap LocalMapFromGraph(const PoseGraph& graph, const std::vector<Pose3>& estimate,
                           const std::vector<Key>& nodes, const Key& anchor, bool joint = false);

/// A candidate inter-robot edge (e.g. from scan or object matching), convention of
/// RelativePoseFactor: T_a_b is the pose of node b (of map B) in the frame of node a (of map A).
struct CandidateEdge {
  uint64_t a = 0;  ///< node index in map A
  uint64_t b = 0;  ///< node index in map B
  Pose3 T_a_b;
  Matrix6 information = Matrix6::Identity();  ///< tangent order x y z rx ry rz
};

struct LocalMapAlignmentParams {
  /// A candidate agrees with a hypothesis when the chi-square of its geodesic error (6 dof, its
  /// information) is at most this; 16.81 is the 99 % quantile.
  double inlier_chi2 = 16.81;
  int min_inliers = 3;        ///< consistent candidates needed to accept an alignment
  int refine_iterations = 5;  ///< Gauss-Newton steps on T_a_b over the inliers (0: none)
  int max_outlier_marks = 3;  ///< CandidatePool drops a candidate after this many outlier marks
  /// At most this many candidates are made hypotheses (every k-th, k = ceil(n / max), so the
  /// choice is deterministic); each is still scored on all candidates. 0: every candidate, as
  /// in the paper. A cap keeps a pool of thousands of candidates at O(max n) tests.
  int max_hypotheses = 0;

  bool IsValid(std::string* why) const;
  /// Keys as the field names; unknown keys and invalid values throw ConfigError.
  static LocalMapAlignmentParams FromParams(const ParamNode& node);
};

/// How AlignLocalMaps ended.
enum class LocalMapAlignmentTermination {
  kAligned,        ///< at least min_inliers candidates agree on one transform
  kNoCandidates,   ///< no candidate edge to hypothesise from
  kTooFewInliers,  ///< the best hypothesis explains fewer than min_inliers candidates
};
/// "aligned", "no_candidates", "too_few_inliers" (for logs).
std::string ToString(LocalMapAlignmentTermination termination);

struct LocalMapAlignment {
  LocalMapAlignmentTermination termination = LocalMapAlignmentTermination::kNoCandidates;
  std::string message;  ///< the counts behind the termination (empty when aligned)
  Pose3 T_a_b;          ///< map B's odometry frame in map A's (the best hypothesis if not aligned)
  std::vector<size_t> inliers;   ///< indices of the consistent candidates, ascending
  std::vector<size_t> outliers;  ///< all other candidates, ascending
  double inlier_chi2 = 0.0;      ///< summed chi-square of the inliers at T_a_b
  int hypotheses = 0;            ///< hypotheses scored
};

/// Throws ValueError naming `name` when the edge's pose is not finite or not a rotation, or its
/// information is not finite, symmetric and positive definite.
void CheckCandidateEdge(const CandidateEdge& edge, const std::string& name);

/// Throws ValueError naming `name` when the covariance is not finite, or not symmetric positive
/// semi-definite.
void CheckNodeCovariance(const Matrix6& covariance, const std::string& name);

/// Geodesic error of candidate k, e = (R_z^T (t_h - t_z), Log(R_z^T R_h)) for z = z_k and the
/// prediction h = x_ak^-1 T_a_b x_bk, when T_a_b is held rigidly to the pivot nodes of the
/// hypothesis: T_a_b = x_ac Z x_bc^-1 with Z = x_ac^-1 T_a_b x_bc fixed (for the hypothesis of
/// candidate c, Z = z_c). Fills the 6x6 Jacobians of e wrt the tangents of x_ak, x_bk, x_ac and
/// x_bc (retraction of linearization.h), each as if the four nodes were distinct variables
/// (exposed for tests).
struct PivotedErrorJacobians {
  Matrix6 J_ak, J_bk, J_ac, J_bc;
};
Vector6 PivotedError(const Pose3& z_k, const Pose3& x_ak, const Pose3& x_bk, const Pose3& T_a_b,
                     const Pose3& x_ac, const Pose3& x_bc, PivotedErrorJacobians* jacobians);

/// Lazaro et al. Sec. IV-C: each candidate c, made exact, gives T_a_b = x_a * z_c * x_b^-1; every
/// candidate k then has the geodesic error of z_k against x_ak^-1 * T_a_b * x_bk (the g2o error
/// of Objective::kGeodesic) and is an inlier when its chi-square is at most inlier_chi2. The
/// hypothesis with the most inliers wins (ties: lower summed chi-square), is refined by
/// Gauss-Newton on the 6-dof T_a_b over its inliers, and the inliers are collected again.
///
/// Map uncertainty (our addition to the paper's test): when the nodes carry covariances, the
/// chi-square is e^T S^-1 e with the first-order propagation
///   S = Sigma_k + J_a Sigma_{a_k|a_c} J_a^T + J_b Sigma_{b_k|b_c} J_b^T
/// (PivotedError; c is the candidate whose hypothesis won, the pivot of the refined transform
/// too), Sigma_k = information_k^-1, and J_a Sigma_{a_k|a_c} J_a^T = [J_ak J_ac] P [J_ak J_ac]^T
/// with P the joint covariance of (a_k, a_c) from LocalMap::joint_covariance. When only
/// per-node marginals relative to one reference node are known, P's cross blocks are taken as
/// zero: the sum J_ak Sigma_ak J_ak^T + J_ac Sigma_ac J_ac^T of the two marginals. The true
/// cross term subtracts when the two nodes' errors are positively correlated, as for nodes
/// reached from the reference along a shared stretch of odometry, so the sum is a conservative
/// bound there; it is exact when one of them is the reference. A shared node (a_k == a_c) is one
/// variable: its Jacobians add up (zero for k == c). The refinement weighs each inlier by S^-1.
/// Throws ConfigError for invalid params, ValueError naming the node or candidate for a
/// non-finite pose, a non-rotation, a duplicate node, a covariance (or joint covariance) that is
/// not finite and symmetric positive semi-definite or of the wrong size, an information that is not
/// finite and positive definite, or a candidate naming a node missing from its map.
LocalMapAlignment AlignLocalMaps(const LocalMap& a, const LocalMap& b,
                                 const std::vector<CandidateEdge>& candidates,
                                 const LocalMapAlignmentParams& params = {});

}  // namespace rendezvous::optimizer
