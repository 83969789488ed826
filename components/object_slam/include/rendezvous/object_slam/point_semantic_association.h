// Association of a planar robot's point-landmark sightings without ids by association_core's
// SemanticSlam (Bowman et al. ICRA 2017): each sighting becomes a range-bearing detection, the
// keyframes and odometry go to the same EM (soft weights, Prop. 2) or hard (Hungarian) solver,
// and every sighting is given its most likely landmark. DDS-free; PointLandmarkMapper uses it.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/association/measurement.h"
#include "rendezvous/association/semantic_slam.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::object_slam {

/// How PointLandmarkMapper associates sightings without an id.
enum class PointAssociation {
  kNearest,  ///< "nearest": the nearest landmark within association_distance_m, else a new one
  kEm,       ///< "em": SemanticSlam's expectation maximisation (soft association weights)
  kHard,     ///< "hard": SemanticSlam's maximum-likelihood baseline (Hungarian per keyframe)
};
std::string ToString(PointAssociation a);
/// Throws ConfigError naming `field` for anything but nearest, em or hard.
PointAssociation PointAssociationFromString(const std::string& text, const std::string& field);

/// A sighting at t_robot_landmark (x, y in the robot frame, covariance in m^2) as a range-bearing
/// detection of the one class: range r = |t|, bearing b = atan2(y, x), covariance J Sigma J^T with
/// J = d(r, b)/d(x, y) = [x/r y/r; -y/r^2 x/r^2] (first order). Throws ValueError at r = 0.
association::Detection RangeBearingFromPoint(const Eigen::Vector2d& t_robot_landmark,
                                             const Eigen::Matrix2d& covariance);

struct PointSemanticParams {
  /// SemanticSlam's params (YAML section `semantic`); its method follows `association`.
  association::SemanticSlamParams slam;
  /// Solve (E and M steps) after every this many keyframes; a last full Solve in Finish().
  int solve_every_keyframes = 10;
  /// The E steps of those solves cover the last this many keyframes (0: all).
  int solve_window_keyframes = 30;
  /// Rotation information of the odometry fed to the solver is divided by this (the log's
  /// heading covariance times it), as odometry_rotation_variance_scale does for the graph.
  double odometry_rotation_variance_scale = 1.0;
  /// The sightings' covariance fed to the solver is multiplied by this: a recalibration of a
  /// log whose declared sighting noise is conservative (MR.CLAM declares 0.5 m per axis).
  double sighting_variance_scale = 1.0;
  /// "em": a sighting whose most likely association is new/clutter still goes to its most
  /// likely landmark when that landmark's weight is at least this (default 0: always, when some
  /// landmark has a weight above 0; above 1: never, the sighting is left out).
  /// Clutter has no factor to carry it, but a real landmark's sighting left out is lost.
  double clutter_landmark_weight = 0.0;

  bool IsValid(std::string* why) const;
};

/// One robot's sightings without ids, associated by SemanticSlam.
class PointSemanticAssociation {
 public:
  /// Throws ConfigError for invalid params.
  PointSemanticAssociation(PointAssociation method, PointSemanticParams params);

  /// Keyframe `index` (0, 1, ... in order) with odometry from the previous one.
  void AddKeyframe(uint64_t index, const Pose3& T_prev_this, const Matrix6& information);
  /// A sighting of the last keyframe; returns its slot in that keyframe (for LandmarkOf).
  size_t AddObservation(const Eigen::Vector2d& t_robot_landmark, const Eigen::Matrix2d& covariance);
  /// Hands the last keyframe to the solver and runs a full Solve. Idempotent until the next
  /// keyframe arrives.
  void Finish();

  /// Whether the estimate changed since the last call (after a periodic or final Solve).
  bool TakeChanged();
  /// Landmark positions in the odometry frame of keyframe 0 (x, y), from the last Solve.
  const std::vector<Eigen::Vector2d>& landmarks() const { return landmarks_; }
  /// The landmark of a sighting (keyframe, slot), or -1: not yet solved, or clutter (see
  /// clutter_landmark_weight).
  int LandmarkOf(uint64_t keyframe, size_t slot) const;
  /// Estimated T_world_robot of a solved keyframe (keyframe 0's frame), or nullptr.
  const Pose3* PoseOf(uint64_t keyframe) const;
  const association::SemanticSlamResults& results() const { return results_; }

 private:
  void Push();
  void Collect(const association::SemanticSlamResults& r);

  PointSemanticParams params_;
  std::optional<association::SemanticSlam> slam_;  // set by the constructor
  bool has_pending_ = false;
  Pose3 pending_T_prev_this_;
  Matrix6 pending_information_ = Matrix6::Zero();
  std::vector<association::Detection> pending_;
  size_t pushed_since_solve_ = 0;
  bool changed_ = false;
  association::SemanticSlamResults results_;
  std::vector<Eigen::Vector2d> landmarks_;
};

}  // namespace rendezvous::object_slam
