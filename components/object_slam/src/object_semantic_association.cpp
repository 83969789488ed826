// Box detections associated by SemanticSlam (see object_semantic_association.h).
#include "rendezvous/object_slam/object_semantic_association.h"

#include <algorithm>
#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::object_slam {

bool ObjectSemanticParams::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  std::string inner;
  if (!slam.IsValid(&inner)) return fail("slam." + inner);
  if (solve_every_keyframes < 1) return fail("solve_every_keyframes must be >= 1");
  if (solve_window_keyframes < 0) return fail("solve_window_keyframes must be >= 0");
  if (!(class_correct > 0 && class_correct <= 1)) return fail("class_correct must be in (0, 1]");
  if (!(depth_sigma_fraction >= 0 && depth_sigma_fraction < 1))
    return fail("depth_sigma_fraction must be in [0, 1)");
  if (!(clutter_landmark_weight >= 0)) return fail("clutter_landmark_weight must be >= 0");
  return true;
}

ObjectSemanticParams ObjectSemanticParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"solve_every_keyframes", "solve_window_keyframes", "class_correct",
                     "use_score", "extent_model", "depth_sigma_fraction", "clutter_landmark_weight",
                     "slam"});
  ObjectSemanticParams p;
  p.solve_every_keyframes =
      static_cast<int>(n.GetInt("solve_every_keyframes", p.solve_every_keyframes));
  if (p.solve_every_keyframes < 1)
    throw ConfigError(n.Where("solve_every_keyframes"), "must be >= 1");
  p.solve_window_keyframes =
      static_cast<int>(n.GetInt("solve_window_keyframes", p.solve_window_keyframes));
  if (p.solve_window_keyframes < 0)
    throw ConfigError(n.Where("solve_window_keyframes"), "must be >= 0");
  p.class_correct = n.GetDouble("class_correct", p.class_correct);
  if (!(p.class_correct > 0 && p.class_correct <= 1))
    throw ConfigError(n.Where("class_correct"), "must be in (0, 1]");
  p.use_score = n.GetBool("use_score", p.use_score);
  p.extent_model = n.GetBool("extent_model", p.extent_model);
  p.depth_sigma_fraction = n.GetDouble("depth_sigma_fraction", p.depth_sigma_fraction);
  if (!(p.depth_sigma_fraction >= 0 && p.depth_sigma_fraction < 1))
    throw ConfigError(n.Where("depth_sigma_fraction"), "must be in [0, 1)");
  p.clutter_landmark_weight = n.GetDouble("clutter_landmark_weight", p.clutter_landmark_weight);
  if (!(p.clutter_landmark_weight >= 0))
    throw ConfigError(n.Where("clutter_landmark_weight"), "must be >= 0");
  const ParamNode slam = n.Section("slam");
  if (slam.Has("method"))
    throw ConfigError(slam.Where("method"), "follows mapper.association; set that instead");
  p.slam = association::SemanticSlamParams::FromParams(slam);
  return p;
}

ObjectSemanticAssociation::ObjectSemanticAssociation(PointAssociation method,
                                                     ObjectSemanticParams params,
                                                     const CameraInfo& camera,
                                                     std::vector<Eigen::Vector3d> class_extents)
    : params_(std::move(params)), camera_(camera), extents_(std::move(class_extents)) {
  if (method == PointAssociation::kNearest)
    throw ConfigError("mapper.association", "nearest does not use SemanticSlam");
  if (extents_.empty()) throw ConfigError("mapper.semantic", "no object classes");
  params_.slam.method =
      method == PointAssociation::kEm ? association::Method::kEm : association::Method::kHard;
  if (params_.extent_model && params_.slam.class_min_separation_m.empty()) {
    // Two solid objects of a class stand at least its smaller footprint side apart.
    for (const auto& e : extents_)
      params_.slam.class_min_separation_m.push_back(std::min(e.x(), e.y()));
  }
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError("mapper.semantic", why);
  association::DetectorModel model =
      association::DetectorModel::Uniform(static_cast<int>(extents_.size()), params_.class_correct);
  model.use_score = params_.use_score;
  slam_.emplace(camera_, model, params_.slam);  // throws ConfigError for a bad camera
}

void ObjectSemanticAssociation::Push() {
  if (!has_pending_) return;
  slam_->AddKeyframe(pending_T_prev_this_, pending_information_, pending_);
  has_pending_ = false;
  pending_.clear();
  ++pushed_since_solve_;
}

void ObjectSemanticAssociation::AddKeyframe(uint64_t index, const Pose3& T_prev_this,
                                            const Matrix6& information) {
  const uint64_t expected = slam_->num_keyframes() + (has_pending_ ? 1 : 0);
  if (index != expected)
    throw ValueError("keyframe " + std::to_string(index) + " out of order (expected " +
                     std::to_string(expected) + ")");
  Push();
  if (pushed_since_solve_ >= static_cast<size_t>(params_.solve_every_keyframes)) {
    results_ = slam_->Solve(static_cast<size_t>(params_.solve_window_keyframes));
    changed_ = true;
    pushed_since_solve_ = 0;
  }
  has_pending_ = true;
  pending_T_prev_this_ = index == 0 ? Pose3() : T_prev_this;
  // Keyframe 0 fixes the frame: SemanticSlam ignores its odometry, but wants it well formed.
  pending_information_ = index == 0 ? Matrix6::Identity() : information;
}

size_t ObjectSemanticAssociation::AddDetection(const BoxDetection& in) {
  if (!has_pending_) throw ValueError("a detection before any keyframe");
  if (in.class_id >= extents_.size())
    throw ValueError("detection of unknown class " + std::to_string(in.class_id));
  association::Detection d;
  d.kind = association::MeasurementKind::kBox;
  d.class_id = static_cast<int>(in.class_id);
  d.score = in.score;
  d.z = Eigen::Vector2d(0.5 * (in.box.u_min + in.box.u_max), 0.5 * (in.box.v_min + in.box.v_max));
  d.box_size_px = Eigen::Vector2d(in.box.Width(), in.box.Height());
  if (std::isfinite(in.surface_depth_m) && in.surface_depth_m > 0) {
    d.depth_m = in.surface_depth_m;
    // The box sees the object's near side; the landmark is its centre (the extent model of
    // association::ObjectCentreDepth), measured with the detected class's size.
    if (params_.extent_model) {
      d.depth_m =
          association::ObjectCentreDepth(camera_, d.z, in.surface_depth_m, extents_[in.class_id],
                                         params_.depth_sigma_fraction, &d.depth_sigma_m);
    }
  }
  association::CheckDetection(d, static_cast<int>(extents_.size()));
  pending_.push_back(d);
  return pending_.size() - 1;
}

void ObjectSemanticAssociation::Finish() {
  if (!has_pending_ && pushed_since_solve_ == 0) return;
  Push();
  results_ = slam_->Solve(0);
  changed_ = true;
  pushed_since_solve_ = 0;
}

bool ObjectSemanticAssociation::TakeChanged() {
  const bool c = changed_;
  changed_ = false;
  return c;
}

int ObjectSemanticAssociation::LandmarkOf(uint64_t keyframe, size_t slot) const {
  if (keyframe >= results_.most_likely.size() || slot >= results_.most_likely[keyframe].size())
    return -1;
  const int j = results_.most_likely[keyframe][slot];
  if (j >= 0 || results_.best_landmark[keyframe][slot] < 0) return j;
  return results_.best_landmark_weight[keyframe][slot] >= params_.clutter_landmark_weight
             ? results_.best_landmark[keyframe][slot]
             : -1;
}

}  // namespace rendezvous::object_slam
