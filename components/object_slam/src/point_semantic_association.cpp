// Point-landmark sightings associated by SemanticSlam (see point_semantic_association.h).
#include "rendezvous/object_slam/point_semantic_association.h"

#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::object_slam {

std::string ToString(PointAssociation a) {
  switch (a) {
    case PointAssociation::kNearest:
      return "nearest";
    case PointAssociation::kEm:
      return "em";
    case PointAssociation::kHard:
      return "hard";
  }
  return "?";
}

PointAssociation PointAssociationFromString(const std::string& text, const std::string& field) {
  if (text == "nearest") return PointAssociation::kNearest;
  if (text == "em") return PointAssociation::kEm;
  if (text == "hard") return PointAssociation::kHard;
  throw ConfigError(field, "must be nearest, em or hard, got '" + text + "'");
}

association::Detection RangeBearingFromPoint(const Eigen::Vector2d& t, const Eigen::Matrix2d& cov) {
  const double r = t.norm();
  if (!(r > 0) || !std::isfinite(r))
    throw ValueError("a sighting at the robot (or non-finite) has no bearing");
  Eigen::Matrix2d J;
  J << t.x() / r, t.y() / r, -t.y() / (r * r), t.x() / (r * r);
  association::Detection d;
  d.kind = association::MeasurementKind::kRangeBearing;
  d.class_id = 0;
  d.score = 1.0;
  d.z = Eigen::Vector2d(r, std::atan2(t.y(), t.x()));
  d.covariance = J * cov * J.transpose();
  d.covariance = 0.5 * (d.covariance + d.covariance.transpose());
  return d;
}

bool PointSemanticParams::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  std::string inner;
  if (!slam.IsValid(&inner)) return fail("semantic." + inner);
  if (solve_every_keyframes < 1) return fail("solve_every_keyframes must be >= 1");
  if (solve_window_keyframes < 0) return fail("solve_window_keyframes must be >= 0");
  if (!(odometry_rotation_variance_scale > 0) || !std::isfinite(odometry_rotation_variance_scale))
    return fail("odometry_rotation_variance_scale must be finite and > 0");
  if (!(sighting_variance_scale > 0) || !std::isfinite(sighting_variance_scale))
    return fail("sighting_variance_scale must be finite and > 0");
  if (!(clutter_landmark_weight >= 0)) return fail("clutter_landmark_weight must be >= 0");
  return true;
}

namespace {
// Range-bearing detections never use the camera; SemanticSlam still wants a valid one.
CameraInfo UnusedCamera() { return CameraInfo::Pinhole(640, 480, 500, 500, 320, 240); }
// One class, always detected as itself, the score ignored: only geometry associates.
association::DetectorModel OneClass() {
  association::DetectorModel m;
  m.confusion = Eigen::MatrixXd::Ones(1, 1);
  m.use_score = false;
  return m;
}
}  // namespace

PointSemanticAssociation::PointSemanticAssociation(PointAssociation method,
                                                   PointSemanticParams params)
    : params_(std::move(params)) {
  if (method == PointAssociation::kNearest)
    throw ConfigError("association", "nearest does not use SemanticSlam");
  params_.slam.method =
      method == PointAssociation::kEm ? association::Method::kEm : association::Method::kHard;
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError("point_landmark_mapper.mapper", why);
  slam_.emplace(UnusedCamera(), OneClass(), params_.slam);
}

void PointSemanticAssociation::Push() {
  if (!has_pending_) return;
  slam_->AddKeyframe(pending_T_prev_this_, pending_information_, pending_);
  has_pending_ = false;
  pending_.clear();
  ++pushed_since_solve_;
}

void PointSemanticAssociation::AddKeyframe(uint64_t index, const Pose3& T_prev_this,
                                           const Matrix6& information) {
  const uint64_t expected = slam_->num_keyframes() + (has_pending_ ? 1 : 0);
  if (index != expected)
    throw ValueError("keyframe " + std::to_string(index) + " out of order (expected " +
                     std::to_string(expected) + ")");
  Push();
  if (pushed_since_solve_ >= static_cast<size_t>(params_.solve_every_keyframes)) {
    Collect(slam_->Solve(static_cast<size_t>(params_.solve_window_keyframes)));
    pushed_since_solve_ = 0;
  }
  // Sigma_rot * scale: the information's rotation rows and columns over sqrt(scale).
  Matrix6 info = information;
  const double c = 1.0 / std::sqrt(params_.odometry_rotation_variance_scale);
  info.block<3, 6>(3, 0) *= c;
  info.block<6, 3>(0, 3) *= c;
  has_pending_ = true;
  pending_T_prev_this_ = index == 0 ? Pose3() : T_prev_this;
  pending_information_ = index == 0 ? Matrix6::Identity() : info;
}

size_t PointSemanticAssociation::AddObservation(const Eigen::Vector2d& t_robot_landmark,
                                                const Eigen::Matrix2d& covariance) {
  if (!has_pending_) throw ValueError("a sighting before any keyframe");
  association::Detection d =
      RangeBearingFromPoint(t_robot_landmark, covariance * params_.sighting_variance_scale);
  association::CheckDetection(d, 1);
  pending_.push_back(d);
  return pending_.size() - 1;
}

void PointSemanticAssociation::Finish() {
  if (!has_pending_ && pushed_since_solve_ == 0) return;
  Push();
  Collect(slam_->Solve(0));
  pushed_since_solve_ = 0;
}

void PointSemanticAssociation::Collect(const association::SemanticSlamResults& r) {
  results_ = r;
  landmarks_.clear();
  for (const auto& l : r.landmarks) landmarks_.push_back(l.position.head<2>());
  changed_ = true;
}

bool PointSemanticAssociation::TakeChanged() {
  const bool c = changed_;
  changed_ = false;
  return c;
}

int PointSemanticAssociation::LandmarkOf(uint64_t keyframe, size_t slot) const {
  if (keyframe >= results_.most_likely.size() || slot >= results_.most_likely[keyframe].size())
    return -1;
  const int j = results_.most_likely[keyframe][slot];
  if (j >= 0 || results_.best_landmark[keyframe][slot] < 0) return j;
  return results_.best_landmark_weight[keyframe][slot] >= params_.clutter_landmark_weight
             ? results_.best_landmark[keyframe][slot]
             : -1;
}

const Pose3* PointSemanticAssociation::PoseOf(uint64_t keyframe) const {
  return keyframe < results_.poses.size() ? &results_.poses[keyframe] : nullptr;
}

}  // namespace rendezvous::object_slam
