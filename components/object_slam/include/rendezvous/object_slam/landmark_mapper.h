// One robot's object-level map: keyframes chained by odometry, 6-DoF object landmarks of known
// classes, and pose-object factors from model alignment (Choudhary et al., ISER 2016 /
// IJRR 2017 Sec. 5: objects with known models as landmarks). DDS-free and PCL-free: the
// measurements come from objects_core's model alignment, the graph goes to the optimizer.
// (frontend::CentroidLandmarkMap is the position-only map for objects without known models.)
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/object_slam/object_semantic_association.h"
#include "rendezvous/object_slam/symmetry.h"
#include "rendezvous/optimizer/centralized_solver.h"

namespace rendezvous::object_slam {

struct ObjectClassInfo {
  std::string name;
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  ///< bounding box of the model, metres
  YawSymmetry symmetry;
};

struct MapperParams {
  /// `association`: nearest (each measurement to the nearest landmark of its class within
  /// association_distance_m, else a new one), or em / hard: every detection of a keyframe (its
  /// box, class, score and depth) goes to SemanticSlam (ObjectSemanticAssociation), and each
  /// model-aligned measurement's factor to its detection's most likely landmark.
  PointAssociation association = PointAssociation::kNearest;
  /// em / hard: YAML section `semantic` (ObjectSemanticParams).
  ObjectSemanticParams semantic;
  double association_distance_m = 1.0;  ///< a measurement this close to a landmark of its class
                                        ///< (in the odometry frame) is that landmark
  int min_observations = 2;             ///< a landmark is confirmed (exported, shared, in the
                                        ///< graph) after this many measurements
  double min_sigma_t_m = 0.03;          ///< floor of a pose-object factor's translation sigma
  double min_sigma_r_rad = 0.05;        ///< floor of its rotation sigma
  /// Rotation information of a pose-object factor of a continuously symmetric class (yaw
  /// unobservable) is scaled by this.
  double continuous_rotation_scale = 1e-3;
  /// Model alignment sometimes lands on a wrong yaw (a chair seen from one side fits turned by
  /// 90 degrees). A measurement whose rotation is farther than this from the landmark's
  /// consensus rotation keeps its position but loses its rotation information (scaled by
  /// continuous_rotation_scale).
  double rotation_gate_rad = 0.35;
  int solver_max_iterations = 20;  ///< Gauss-Newton / LM iterations of each Optimize(), >= 1

  bool IsValid(std::string* why) const;
  /// Reads the `mapper` fields above by name; errors name the field.
  static MapperParams FromParams(const ParamNode& node);
};

/// A measurement of an object in one keyframe: the aligned model's pose in the robot frame.
struct ObjectObservation {
  uint64_t keyframe = 0;
  uint32_t class_id = 0;
  Pose3 T_robot_object;
  Matrix6 information = Matrix6::Identity();  ///< tangent order x y z rx ry rz
  double score = 0.0;
  /// The detection it was aligned from: its slot in the keyframe (AddDetection's answer).
  /// Required under em / hard; under nearest only recorded.
  size_t detection = kNoDetection;
  static constexpr size_t kNoDetection = ~size_t{0};
};

/// What a mapper decided for one detection (for its associations record): the landmark index,
/// or -1 (no measurement, clutter, not yet associated).
struct DetectionAssociation {
  uint64_t keyframe = 0;
  size_t slot = 0;  ///< in its keyframe, in the order AddDetection received them
  BoxDetection detection;
  int64_t landmark = -1;
  bool measured = false;  ///< a model-aligned measurement (pose-object factor) came from it
};

/// AddObservation's answer under em / hard: the landmark is decided at the next solve.
inline constexpr uint64_t kObjectNotYetAssociated = ~uint64_t{0};

struct Landmark {
  uint64_t index = 0;  ///< Key::Object(robot, index)
  uint32_t class_id = 0;
  Pose3 T_odom_object;  ///< running estimate in the robot's odometry frame
  Matrix6 covariance = Matrix6::Identity();
  int observations = 0;
  std::vector<uint64_t> keyframes;
  bool confirmed = false;
};

class LandmarkMapper {
 public:
  LandmarkMapper(uint32_t robot, std::vector<ObjectClassInfo> classes, MapperParams params = {});

  /// Keyframe `index` with odometry from keyframe index - 1 (ignored for the first keyframe,
  /// which defines the odometry frame). Keyframes must come in order without gaps. Throws
  /// ValueError for a keyframe out of order or non-finite odometry.
  /// Under em / hard, SetCamera must come first (else ConfigError).
  void AddKeyframe(uint64_t index, const Pose3& T_prev_this, const Matrix6& information);
  /// em / hard: the camera the boxes are in (starts SemanticSlam; once). No-op for nearest.
  /// Throws ConfigError for an invalid camera.
  void SetCamera(const CameraInfo& camera);
  /// A detection of the last keyframe (before its measurements); returns its slot. Throws
  /// ValueError for an unknown class or a detection of another keyframe.
  size_t AddDetection(uint64_t keyframe, const BoxDetection& detection);
  /// nearest: associates the measurement to a landmark (nearest of its class within the gate)
  /// or starts a new one; returns the landmark index. em / hard: stores it with its detection
  /// (observation.detection, of the last keyframe) and returns kObjectNotYetAssociated; the
  /// next solve gives it its detection's most likely landmark. Throws ValueError for an unknown
  /// keyframe, class or detection, or a non-finite measurement.
  uint64_t AddObservation(const ObjectObservation& observation);
  /// em / hard: hands the last keyframe to SemanticSlam, solves over all keyframes and rebuilds
  /// the landmarks from its associations. Call before the final Graph(). No-op for nearest.
  void Finish();
  /// Every detection so far with what the mapper made of it.
  const std::vector<DetectionAssociation>& detections() const { return detections_; }
  /// em / hard: the SemanticSlam state (nullptr for nearest or before SetCamera).
  const ObjectSemanticAssociation* semantic() const { return semantic_ ? &*semantic_ : nullptr; }

  uint32_t robot() const { return robot_; }
  size_t num_keyframes() const { return odom_poses_.size(); }
  const std::vector<Landmark>& landmarks() const { return landmarks_; }
  const std::vector<ObjectClassInfo>& classes() const { return classes_; }
  std::vector<Landmark> ConfirmedLandmarks() const;
  /// Dead-reckoned pose of a keyframe in the odometry frame.
  const Pose3& OdomPose(uint64_t keyframe) const { return odom_poses_.at(keyframe); }
  /// A measurement and the landmark (index) it was associated with.
  struct AssociatedObservation {
    ObjectObservation observation;  ///< rotation snapped to the landmark's equivalence class
    uint64_t landmark = 0;
  };
  /// The measurements made at `keyframe`, in the order they were added. Empty for an unknown
  /// keyframe.
  std::vector<AssociatedObservation> ObservationsAt(uint64_t keyframe) const;
  /// Poses, confirmed landmarks, odometry and pose-object factors, with estimates.
  PoseGraph Graph() const;
  /// Replaces the running estimates with an optimised graph's (same keys).
  void UpdateEstimates(const PoseGraph& optimized);
  /// Solves the local graph (Gauss-Newton / LM from the current estimates, at most
  /// solver_max_iterations) and takes the result: re-sighted objects close loops, so later
  /// associations see less drift. The summary says how the solver ended: kConvergence (also
  /// "nothing to optimise" for a graph without factors), kNoConvergence when the iterations ran
  /// out (the estimates are still taken: they are no worse), kFailure when the result is not
  /// finite (the estimates then stay).
  optimizer::Summary Optimize();

 private:
  RelativePoseFactor ObservationFactor(size_t observation) const;
  /// Adds stored observation `i` to landmark slot `l`: the rotation snapped to the landmark's
  /// equivalence class, the running estimate recomputed.
  void Attach(size_t i, size_t l);
  /// em / hard: landmarks and associations from SemanticSlam's latest results.
  void RefreshSemantic();

  uint32_t robot_;
  std::vector<ObjectClassInfo> classes_;
  MapperParams params_;
  std::vector<Pose3> odom_poses_;
  std::vector<RelativePoseFactor> odometry_;
  std::vector<Landmark> landmarks_;
  using Stored = AssociatedObservation;
  std::vector<Stored> observations_;  // landmark kUnassociated: em / hard, not (yet) associated
  static constexpr uint64_t kUnassociated = ~uint64_t{0};
  std::vector<DetectionAssociation> detections_;
  std::optional<ObjectSemanticAssociation> semantic_;  // em / hard, after SetCamera
};

}  // namespace rendezvous::object_slam
