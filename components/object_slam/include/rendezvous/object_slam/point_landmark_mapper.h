// One robot's map of point landmarks (MR.CLAM-style logs: a landmark's x/y seen from a planar
// robot): keyframes chained by odometry, landmarks keyed by their id when the front-end knows it
// (else associated to the nearest landmark, or by SemanticSlam's EM or hard association: see
// point_semantic_association.h), and the same-landmark constraints that join two robots' copies
// of a landmark both observed. DDS-free; the graph goes to the optimizer.
//
// The pose graph is Pose3, so a point landmark is an object node whose orientation nothing
// observes: a pose-landmark factor T_robot_landmark = (I, [x, y, 0]) has the measurement's x/y
// information, the yaw information `rotation_information` (tiny: the orientation is free), and
// z, roll and pitch from LiftPlanarInformation as the g2o reader lifts EDGE_SE2. With R_ij = I
// the factor's translation error R_i^T (t_j - t_i) - t_ij does not involve R_j, so the
// landmark's free orientation does not bias its position. In the SE-Sync / DGS objective
// (Rosen et al. IJRR 2019 Eq. 11-12; Choudhary et al. IJRR 2017 Eq. 3) its weights are
// tau = 2 / tr(Sigma_xy) and kappa = rotation_information.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/object_slam/noise_estimation.h"
#include "rendezvous/object_slam/point_semantic_association.h"

namespace rendezvous::object_slam {

struct PointMapperParams {
  /// Observations without an id: `nearest` (default) associates each to the nearest landmark
  /// within association_distance_m; `em` and `hard` run SemanticSlam over range-bearing
  /// detections (PointSemanticAssociation) and give each its most likely landmark.
  PointAssociation association = PointAssociation::kNearest;
  /// "nearest": the nearest landmark (in the odometry frame) within this distance is the one
  /// seen, else a new landmark starts. Metres.
  double association_distance_m = 0.5;
  /// "em" / "hard": YAML section `semantic` with solve_every_keyframes, solve_window_keyframes,
  /// odometry_rotation_variance_scale, sighting_variance_scale and `slam` (SemanticSlamParams
  /// without `method`, which follows `association`).
  PointSemanticParams semantic;
  /// Information of a landmark's orientation in its factors (rad^-2): tiny, nothing observes it.
  double rotation_information = 1e-6;
  /// Sigma of a same-landmark constraint between two robots' copies of one landmark id: small,
  /// the two nodes are one landmark. Metres.
  double same_landmark_sigma_m = 0.01;
  /// Same-landmark constraints with a peer only once this many landmark ids are shared: one
  /// shared point leaves the rotation between the two maps free (only the landmarks' tiny
  /// orientation information would fix it).
  int min_shared_landmarks = 3;
  /// ... and only when the shared landmarks span at least this distance (the largest distance
  /// between two of them in this robot's odometry frame): landmarks in one tight cluster leave
  /// the rotation between the maps as poorly fixed as a single point. Metres.
  double min_shared_spread_m = 1.0;
  /// The odometry factors' rotation covariance is multiplied by this (their information's
  /// rotation rows and columns by 1/sqrt of it; translation untouched): a recalibration of the
  /// log's heading noise when it is overconfident. Default 1: the log's covariance.
  double odometry_rotation_variance_scale = 1.0;
  /// YAML `odometry_rotation_variance_scale: auto` (default false): the scale is estimated from
  /// the robot's own graph by variance component estimation (EstimateNoiseScales, at the end of
  /// the mission); until then the graph uses the log's covariance.
  bool estimate_odometry_rotation_variance_scale = false;
  /// The estimator's rounds, tolerance and minimum redundancy (defaults in noise_estimation.h).
  NoiseEstimationParams noise_estimation;

  bool IsValid(std::string* why) const;
  /// Reads the fields above by name; errors name the field.
  static PointMapperParams FromParams(const ParamNode& node);
};

/// A landmark seen from keyframe `keyframe`: its position in the robot frame.
struct PointObservation {
  uint64_t keyframe = 0;
  std::string label;  ///< the landmark's id (decimal digits) or empty: unknown
  Eigen::Vector2d t_robot_landmark = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  ///< m^2
};

struct PointLandmark {
  uint64_t index = 0;  ///< Key::Object(robot, index): the id for labelled landmarks
  Eigen::Vector2d t_odom = Eigen::Vector2d::Zero();  ///< mean of the observations, odom frame
  int observations = 0;
};

/// What EstimateNoiseScales found on the robot's own graph (no inter-robot constraints).
struct PointNoiseScales {
  /// Three groups, each scale of the log's covariance: odometry translation (x, y), odometry
  /// rotation (yaw), landmark observations (x, y). Reported, not applied.
  NoiseEstimate per_group;
  /// Two groups: the translations pooled (odometry and landmark x, y) and the odometry yaw.
  NoiseEstimate pooled;
  /// pooled rotation scale / pooled translation scale: the heading recalibration relative to
  /// the log's translations, which stay as declared (see EstimateNoiseScales). 1 (and not
  /// applied) when the headings have too little redundancy for an estimate.
  double rotation_variance_scale = 1.0;
  bool applied = false;  ///< the graph now uses rotation_variance_scale (params say auto)
};

/// Landmarks without an id get indices from here on; indices below are landmark ids.
inline constexpr uint64_t kUnlabelledLandmarkBase = uint64_t{1} << 40;
/// AddObservation's answer for a sighting whose landmark SemanticSlam has not decided yet.
inline constexpr uint64_t kNotYetAssociated = ~uint64_t{0};

class PointLandmarkMapper {
 public:
  explicit PointLandmarkMapper(uint32_t robot, PointMapperParams params = {});

  /// Keyframe `index` with odometry from keyframe index - 1 (ignored for keyframe 0, which
  /// defines the odometry frame). Keyframes come in order without gaps. Throws ValueError for a
  /// keyframe out of order or non-finite odometry. The factor's information in Graph() is
  /// `information` with its rotation part scaled by odometry_rotation_variance_scale().
  void AddKeyframe(uint64_t index, const Pose3& T_prev_this, const Matrix6& information);
  /// Returns the landmark index, or kNotYetAssociated for a sighting without id under em/hard
  /// (associated at the next solve: see landmarks() and Finish()). Throws ValueError for an unknown
  /// keyframe, a label that is not a decimal id below kUnlabelledLandmarkBase, a non-finite
  /// position or a covariance that is not positive definite.
  uint64_t AddObservation(const PointObservation& observation);

  /// em/hard: hands the last keyframe to SemanticSlam and solves over all keyframes, then
  /// rebuilds the landmarks from its associations. Call before the final Graph(). No-op for
  /// nearest.
  void Finish();

  uint32_t robot() const { return robot_; }
  size_t num_keyframes() const { return odom_poses_.size(); }
  size_t num_observations() const { return observations_.size(); }
  const std::vector<PointLandmark>& landmarks() const { return landmarks_; }
  const Pose3& OdomPose(uint64_t keyframe) const { return odom_poses_.at(keyframe); }

  /// Poses and landmarks (odometry-frame estimates), odometry and pose-landmark factors.
  PoseGraph Graph() const;
  /// The odometry rotation variance scale Graph() applies: the params' number, or the estimate.
  double odometry_rotation_variance_scale() const { return rotation_scale_; }

  /// Variance component estimation (noise_estimation.h) on the graph with the log's covariances:
  /// the three groups of PointNoiseScales::per_group, and the two pooled groups whose ratio is
  /// the rotation scale applied when params say auto. Only the ratio is applied: the solution of
  /// the robot's own graph depends only on the ratios of its noise levels, and the translations
  /// stay the reference in which same_landmark_sigma_m and the peers' graphs are stated; the
  /// landmark and odometry translations keep the log's ratio (their scales are reported). A group
  /// with too little redundancy keeps the log's covariance. Throws ValueError when the graph has
  /// no odometry or no landmark observation (nothing to estimate against), as
  /// EstimateVarianceScales does for bad input.
  PointNoiseScales EstimateNoiseScales();
  /// The same-landmark constraints with a peer's landmark indices: for every landmark id both
  /// robots hold (none when fewer than min_shared_landmarks, or closer together than
  /// min_shared_spread_m), Object(lower robot, id) -> Object(higher robot, id), identity,
  /// translation sigma same_landmark_sigma_m, rotation information rotation_information. The same
  /// factors whichever of the two computes them.
  std::vector<RelativePoseFactor> SameLandmarkConstraints(
      uint32_t peer, const std::vector<uint64_t>& peer_landmarks) const;

 private:
  PoseGraph GraphWithScale(double rotation_scale) const;
  /// em/hard: the unlabelled landmarks and the sightings' landmarks from SemanticSlam's latest
  /// associations; each landmark's position the mean of its sightings in the odometry frame.
  void RefreshSemantic();

  uint32_t robot_;
  PointMapperParams params_;
  double rotation_scale_;
  std::vector<Pose3> odom_poses_;
  std::vector<RelativePoseFactor> odometry_;
  std::vector<PointLandmark> landmarks_;
  static constexpr size_t kNone = ~size_t{0};
  struct Stored {
    PointObservation observation;
    size_t landmark;               // into landmarks_, or kNone: not associated (clutter, pending)
    size_t semantic_slot = kNone;  // the sighting's slot in its keyframe under em/hard
  };
  std::vector<Stored> observations_;
  std::optional<PointSemanticAssociation> semantic_;  // em / hard
};

}  // namespace rendezvous::object_slam
