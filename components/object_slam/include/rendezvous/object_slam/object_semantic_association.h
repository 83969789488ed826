// Association of a robot's object detections (camera boxes of known classes) by association_core's
// SemanticSlam (Bowman et al. ICRA 2017): each keyframe's boxes with their depth become box-centre
// detections (Sec. III-C) with a depth factor through the class's extent model
// (association::ObjectCentreDepth), the keyframes and odometry go to the same EM (soft weights,
// Prop. 2) or hard (Hungarian) solver, and every detection gets its most likely landmark.
// DDS-free; LandmarkMapper uses it for `association: em | hard`.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/association/semantic_slam.h"
#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pixel_box.h"
#include "rendezvous/object_slam/point_semantic_association.h"

namespace rendezvous::object_slam {

/// A camera detection of the last keyframe as the front-end reported it.
struct BoxDetection {
  uint32_t class_id = 0;
  double score = 1.0;  ///< detector confidence in [0, 1]
  PixelBox box;        ///< undistorted pixels
  /// Depth of the box's points along the optical axis (their mean), metres; NaN: unknown.
  double surface_depth_m = std::numeric_limits<double>::quiet_NaN();
};

struct ObjectSemanticParams {
  /// SemanticSlam's params (YAML section `semantic.slam`, without `method`: it follows
  /// `mapper.association`). Empty class_min_separation_m with extent_model: the smaller
  /// footprint side of each class (two solid objects of a class cannot stand closer).
  association::SemanticSlamParams slam;
  /// Solve (E and M steps) after every this many keyframes; a last full Solve in Finish().
  int solve_every_keyframes = 10;
  /// The E steps of those solves cover the last this many keyframes (0: all).
  int solve_window_keyframes = 30;
  /// The detector model: each class detected as itself with this probability, as each other
  /// with the rest shared equally (association::DetectorModel::Uniform).
  double class_correct = 0.9;
  bool use_score = true;  ///< the detector's score model (DetectorModel::use_score)
  /// The extent model: a box's surface depth is moved to the object centre by its class's size
  /// and kept as a depth factor (ObjectCentreDepth). false: the depth only places new landmarks.
  bool extent_model = true;
  double depth_sigma_fraction = 0.02;  ///< extent model: the sensor's depth sigma / depth
  /// "em": a detection whose most likely association is new/clutter still goes to its most
  /// likely landmark when that landmark's weight is at least this (default 0: always, when some
  /// landmark has a weight above 0; above 1: never, its factor is left out).
  double clutter_landmark_weight = 0.0;

  bool IsValid(std::string* why) const;
  /// The fields above by name, `slam` a section; throws ConfigError naming the field.
  static ObjectSemanticParams FromParams(const ParamNode& node);
};

/// One robot's box detections, associated by SemanticSlam in keyframe 0's odometry frame.
class ObjectSemanticAssociation {
 public:
  /// `class_extents`: full size (x, y, z) per class id, metres. Throws ConfigError for invalid
  /// params or camera, and for `nearest`.
  ObjectSemanticAssociation(PointAssociation method, ObjectSemanticParams params,
                            const CameraInfo& camera, std::vector<Eigen::Vector3d> class_extents);

  /// Keyframe `index` (0, 1, ... in order) with odometry from the previous one; hands the
  /// previous keyframe to the solver, and solves every solve_every_keyframes.
  void AddKeyframe(uint64_t index, const Pose3& T_prev_this, const Matrix6& information);
  /// A detection of the last keyframe; returns its slot in that keyframe (for LandmarkOf).
  /// Throws ValueError for an unknown class, a bad score or an empty box.
  size_t AddDetection(const BoxDetection& detection);
  /// Hands the last keyframe to the solver and runs a full Solve. Idempotent until the next
  /// keyframe arrives.
  void Finish();

  /// Whether the associations changed since the last call (after a periodic or final Solve).
  bool TakeChanged();
  /// The SemanticSlam landmark of a detection (keyframe, slot), or -1: not yet solved, or
  /// clutter (see clutter_landmark_weight).
  int LandmarkOf(uint64_t keyframe, size_t slot) const;
  const association::SemanticSlamResults& results() const { return results_; }
  const ObjectSemanticParams& params() const { return params_; }

 private:
  void Push();

  ObjectSemanticParams params_;
  CameraInfo camera_;
  std::vector<Eigen::Vector3d> extents_;
  std::optional<association::SemanticSlam> slam_;  // set by the constructor
  bool has_pending_ = false;
  Pose3 pending_T_prev_this_;
  Matrix6 pending_information_ = Matrix6::Zero();
  std::vector<association::Detection> pending_;
  size_t pushed_since_solve_ = 0;
  bool changed_ = false;
  association::SemanticSlamResults results_;
};

}  // namespace rendezvous::object_slam
