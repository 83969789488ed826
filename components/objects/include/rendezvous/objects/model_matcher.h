// One robot's map of objects it modelled itself (no known object models), and the object-object
// match of its models with another robot's, without DDS: what the model_matcher component keeps.
// The robot's graph: its keyframes (odometry), its object models as variables and one
// pose-object factor per keyframe that saw a model (ObservationFactor). A peer's shared models
// and keyframe views (received over the radio) give, through MatchVerified (candidates about
// the floor normal, object gate, verification in both robots' views), the object-object
// constraints between the two robots (thesis defence part 3; Lazaro et al. IROS 2013 Sec. IV-C).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rendezvous/discovery/keyframe_view.h"
#include "rendezvous/discovery/model_descriptor.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/objects/unknown_object_match.h"

namespace rendezvous::objects {

/// The `matcher` YAML section of the model_matcher component. Every key is optional:
///   min_object_overlap 0.45, min_score 0.3, min_ratio 1.5, min_match_overlap (AlignModel's),
///   object_view_frames 10, yaw_hypotheses 24, scene_radius_m 3, align_observations true,
///   observation_sigma_t_m 0.05, observation_sigma_r_rad 0.05, share_views 10, max_objects 3.
struct ModelMatcherParams {
  VerifiedMatchParams match;      ///< MatchVerified's settings
  SceneParams scene;              ///< the scenes built from the views
  ObservationParams observation;  ///< the pose-object factors
  /// The robot's first share_views keyframes' views are what it shares (MatchVerified reads the
  /// first object_view_frames of the robot it matches b, and its own last ones as a).
  int share_views = 10;
  int max_objects = 3;  ///< own and peer models tried per pair (the largest first)

  bool IsValid(std::string* why) const;
  /// Throws ConfigError naming the field (unknown keys included).
  static ModelMatcherParams FromParams(const ParamNode& node);
};

/// The match of one own model (a) with one peer model (b).
struct ModelPairMatch {
  uint32_t peer = 0;
  int own_model = -1, peer_model = -1;
  VerifiedMatch verified;
  RelativePoseFactor factor;  ///< Object(robot, own) -> Object(peer, peer_model), when matched
  bool matched() const { return verified.match.matched(); }
};

class ModelMatcher {
 public:
  /// Throws ConfigError for invalid params.
  ModelMatcher(uint32_t robot, ModelMatcherParams params = {});

  /// Keyframes in order (index 0 first, then consecutive): its pose in the odometry frame and,
  /// from index 1, the relative motion since index - 1 with its information. Throws ValueError
  /// out of order or non-finite.
  void AddKeyframe(uint64_t index, const Pose3& T_odom_keyframe, const Pose3& T_prev_this,
                   const Matrix6& information);
  /// The robot's latest models (each list replaces the earlier one).
  void SetOwnModels(discovery::ModelList list);
  void AddOwnView(discovery::KeyframeView view);
  void SetPeerModels(discovery::ModelList list);
  void AddPeerView(discovery::KeyframeView view);

  /// The views this robot shares: its first share_views keyframes' (fewer while it has fewer).
  std::vector<const discovery::KeyframeView*> ViewsToShare() const;
  const discovery::ModelList* own_models() const;
  std::vector<uint32_t> Peers() const;  ///< robots whose models arrived
  std::size_t PeerViews(uint32_t peer) const;

  /// Every own model against every peer model (max_objects of each), when both robots have
  /// models and views and the peer's first share_views views (or all it has) arrived; empty
  /// otherwise.
  std::vector<ModelPairMatch> MatchPeer(uint32_t peer) const;

  /// The robot's graph: keyframe poses (odometry frame), own models (their frames), odometry
  /// and pose-object factors, and the matched pairs' object-object factors (the peer's object
  /// as a variable at T_odom_own * T_a_b, odometry frame).
  PoseGraph Graph(const std::vector<ModelPairMatch>& matches = {}) const;
  std::size_t num_keyframes() const { return poses_.size(); }
  std::size_t num_observation_factors() const;
  std::size_t aligned_observations() const;

 private:
  uint32_t robot_;
  ModelMatcherParams params_;
  std::vector<Pose3> poses_;
  std::vector<RelativePoseFactor> odometry_;
  std::optional<discovery::ModelList> own_;
  std::map<uint64_t, discovery::KeyframeView> own_views_;
  std::map<uint32_t, discovery::ModelList> peer_models_;
  std::map<uint32_t, std::map<uint64_t, discovery::KeyframeView>> peer_views_;
  // Pose-object factors per (keyframe, model), computed once per model list.
  mutable std::vector<RelativePoseFactor> observations_;
  mutable uint64_t observations_for_ = ~uint64_t(0);  // the list's keyframe they were made for
  mutable std::size_t aligned_ = 0;
  void UpdateObservations() const;
};

}  // namespace rendezvous::objects
