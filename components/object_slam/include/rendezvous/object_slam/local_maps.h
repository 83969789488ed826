// Local maps exchanged between robots in range and aligned robustly through the objects both
// sensed (Lazaro et al., "Multi-robot SLAM using condensed measurements", IROS 2013, Sec. IV-B
// and IV-C): each robot sends its last nodes with what it measured there; the lower id of a
// pair turns every pair of same-class measurements into candidate loop-closure edges, keeps
// them in a CandidatePool across meetings, and the candidates its robust alignments accept
// become inter-robot edges between the two robots' poses.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/object_slam/landmark_mapper.h"
#include "rendezvous/object_slam/symmetry.h"
#include "rendezvous/optimizer/candidate_pool.h"

namespace rendezvous::object_slam {

/// An object measured from one node of a local map (a pose-object factor's measurement).
struct SensedObject {
  uint64_t node = 0;      ///< LocalMapNode::index
  uint64_t landmark = 0;  ///< the owner's landmark it was associated with (Key::Object index)
  uint32_t class_id = 0;
  Pose3 T_node_object;
  Matrix6 information = Matrix6::Identity();  ///< tangent order x y z rx ry rz
};

/// One robot's local map: its last nodes (optimizer::LocalMap) and the objects measured there,
/// in the order the robot measured them at each node.
struct SensedLocalMap {
  uint32_t robot = 0;
  optimizer::LocalMap map;
  std::vector<SensedObject> objects;
};

struct LocalMapExchangeParams {
  int nodes = 20;  ///< keyframes in a local map (the newest ones)
  /// Sigmas added to each measurement's covariance before it is propagated into a candidate
  /// edge: model alignment's information can be far more confident than two robots' views of
  /// one object agree, and a rotation error reaches the edge multiplied by its lever arm.
  double candidate_sigma_t_m = 0.05;
  double candidate_sigma_r_rad = 0.05;
  /// Candidates whose transform tilts the two robots' up axes apart by more than this are not
  /// pooled: both robots drive on the floor (set pi for robots that do not).
  double max_tilt_rad = 0.3;
  /// An accepted alignment must pair at least this many distinct objects of each map: the
  /// candidates of one object pair seen from several nodes agree with each other whether the
  /// pairing is right or not (two chairs taken for one), so only distinct objects confirm a
  /// transform (our addition to the paper's test, whose candidates are scan matches).
  int min_objects = 3;
  /// Consistency test, pool and refinement (optimizer::AlignLocalMaps, CandidatePool);
  /// default max_hypotheses 200 here: a meeting pools thousands of candidates.
  optimizer::LocalMapAlignmentParams alignment = DefaultAlignment();

  static optimizer::LocalMapAlignmentParams DefaultAlignment() {
    optimizer::LocalMapAlignmentParams p;
    p.max_hypotheses = 200;
    return p;
  }

  bool IsValid(std::string* why) const;
  /// Keys as the field names, `alignment` a section of LocalMapAlignmentParams; unknown keys
  /// and invalid values throw ConfigError naming the field.
  static LocalMapExchangeParams FromParams(const ParamNode& node);
};

/// The mapper's last `nodes` keyframes at its current estimates, each with its marginal
/// covariance relative to the newest keyframe (optimizer::LocalMapFromGraph on the mapper's
/// graph), and the object measurements made at them. Empty map for a mapper without keyframes.
SensedLocalMap LastNodes(const LandmarkMapper& mapper, int nodes);

/// Which measurements a candidate pairs: (node, ordinal at that node) in map A and in map B,
/// and the symmetry element k of B's object (rotation by 2 pi k / order about its z).
struct CandidateSource {
  uint64_t a_node = 0, a_ordinal = 0, b_node = 0, b_ordinal = 0;
  int symmetry_element = 0;
  /// The two measurements' landmarks (SensedObject::landmark): given by (node, ordinal), so
  /// not part of the ordering.
  uint64_t a_landmark = 0, b_landmark = 0;
  bool operator<(const CandidateSource& o) const;
};

/// Candidate edges between every pair of same-class measurements of map A and map B: the
/// transform that makes the two measurements one object, T_a_b = T_a_o (T_b_o S_k)^-1 for each
/// element S_k of the class's yaw symmetry group (all but one of them wrong: the robust
/// alignment decides; continuously symmetric classes give no candidate, their yaw is free),
/// with covariance J_a Sigma_a J_a^T + J_b Sigma_b J_b^T propagated from the two measurements
/// (their covariances plus the candidate sigmas; Jacobians of the edge's geodesic error, by
/// central differences).
/// Throws ValueError for a class without a symmetry entry.
std::vector<std::pair<CandidateSource, optimizer::CandidateEdge>> MeasurementCandidates(
    const SensedLocalMap& a, const SensedLocalMap& b,
    const std::vector<YawSymmetry>& symmetry_of_class, const LocalMapExchangeParams& params);

/// The pool of one pair of robots (robot < peer), kept across meetings.
class LocalMapMatcher {
 public:
  /// Throws ConfigError for invalid params.
  LocalMapMatcher(uint32_t robot, uint32_t peer, std::vector<YawSymmetry> symmetry_of_class,
                  const LocalMapExchangeParams& params = {});

  struct Update {
    size_t added = 0;  ///< new candidates pooled
    optimizer::PoolAlignment pool;
    /// Accepted: the pool aligned with inliers on at least min_objects distinct objects of
    /// each map (else nothing was marked and no edge added).
    bool accepted = false;
    size_t objects = 0;  ///< distinct object pairs among the inliers (fewest of the two maps)
    bool edges_changed = false;
  };
  /// Pools the candidates of (mine, theirs) not pooled before and aligns the two maps
  /// (CandidatePool::Align). An accepted alignment makes its inliers accepted candidates.
  Update Align(const SensedLocalMap& mine, const SensedLocalMap& theirs);

  /// Inter-robot edges Key::Pose(robot, a) -> Key::Pose(peer, b) of the accepted candidates
  /// still in the pool, each measurement used by one edge at most (oldest candidates first) so
  /// that no measurement's information is counted twice.
  const std::vector<RelativePoseFactor>& edges() const { return edges_; }
  const optimizer::CandidatePool& pool() const { return pool_; }
  size_t alignments_accepted() const { return accepted_alignments_; }
  size_t alignments_rejected() const { return rejected_alignments_; }

 private:
  void RebuildEdges();

  uint32_t robot_, peer_;
  std::vector<YawSymmetry> symmetry_;
  LocalMapExchangeParams params_;
  optimizer::CandidatePool pool_;
  std::map<CandidateSource, uint64_t> pooled_;  // source -> pool id
  std::map<uint64_t, CandidateSource> source_of_;
  std::set<uint64_t> accepted_;  // ids of candidates an accepted alignment made inliers
  std::vector<RelativePoseFactor> edges_;
  size_t accepted_alignments_ = 0, rejected_alignments_ = 0;
};

}  // namespace rendezvous::object_slam
