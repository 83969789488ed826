// Robust alignment of two robots' local maps through a pool of candidate loop-closure edges
// (Lazaro et al., "Multi-robot SLAM using condensed measurements", IROS 2013, Sec. IV-B/C).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::optimizer {

/// One node of a local map: a pose of the robot's graph, estimated in its odometry frame.
struct LocalMapNode {
  uint64_t index = 0;  ///< Key::Pose(robot, index)
  Pose3 T_odom_node;
};

/// The last nodes of one robot's pose graph (indices unique).
struct LocalMap {
  std::vector<LocalMapNode> nodes;
};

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

/// Lazaro et al. Sec. IV-C: each candidate c, made exact, gives T_a_b = x_a * z_c * x_b^-1; every
/// candidate k then has the geodesic error of z_k against x_ak^-1 * T_a_b * x_bk (the g2o error
/// of Objective::kGeodesic) and is an inlier when its chi-square is at most inlier_chi2. The
/// hypothesis with the most inliers wins (ties: lower summed chi-square), is refined by
/// Gauss-Newton on the 6-dof T_a_b over its inliers, and the inliers are collected again.
/// Throws ConfigError for invalid params, ValueError naming the node or candidate for a
/// non-finite pose, a non-rotation, a duplicate node, an information that is not finite and
/// positive definite, or a candidate naming a node missing from its map.
LocalMapAlignment AlignLocalMaps(const LocalMap& a, const LocalMap& b,
                                 const std::vector<CandidateEdge>& candidates,
                                 const LocalMapAlignmentParams& params = {});

}  // namespace rendezvous::optimizer
