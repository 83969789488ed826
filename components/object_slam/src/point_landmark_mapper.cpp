// Point-landmark map of one robot (see point_landmark_mapper.h).
#include "rendezvous/object_slam/point_landmark_mapper.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <charconv>
#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::object_slam {

bool PointMapperParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(association_distance_m > 0)) return fail("association_distance_m must be > 0");
  if (!(rotation_information > 0)) return fail("rotation_information must be > 0");
  if (!(same_landmark_sigma_m > 0)) return fail("same_landmark_sigma_m must be > 0");
  if (min_shared_landmarks < 1) return fail("min_shared_landmarks must be >= 1");
  if (!(min_shared_spread_m >= 0)) return fail("min_shared_spread_m must be >= 0");
  if (!(odometry_rotation_variance_scale > 0) || !std::isfinite(odometry_rotation_variance_scale))
    return fail("odometry_rotation_variance_scale must be finite and > 0");
  std::string noise_why;
  if (!noise_estimation.IsValid(&noise_why)) return fail("noise_estimation: " + noise_why);
  std::string semantic_why;
  if (association != PointAssociation::kNearest && !semantic.IsValid(&semantic_why))
    return fail("semantic: " + semantic_why);
  return true;
}

PointMapperParams PointMapperParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"association", "association_distance_m", "semantic", "rotation_information",
                     "same_landmark_sigma_m", "min_shared_landmarks", "min_shared_spread_m",
                     "odometry_rotation_variance_scale"});
  PointMapperParams p;
  p.association = PointAssociationFromString(n.GetString("association", ToString(p.association)),
                                             n.Where("association"));
  const ParamNode sem = n.Section("semantic");
  sem.RequireOnlyKeys({"solve_every_keyframes", "solve_window_keyframes",
                       "odometry_rotation_variance_scale", "sighting_variance_scale",
                       "clutter_landmark_weight", "slam"});
  p.semantic.solve_every_keyframes =
      static_cast<int>(sem.GetInt("solve_every_keyframes", p.semantic.solve_every_keyframes));
  if (p.semantic.solve_every_keyframes < 1)
    throw ConfigError(sem.Where("solve_every_keyframes"), "must be >= 1");
  p.semantic.solve_window_keyframes =
      static_cast<int>(sem.GetInt("solve_window_keyframes", p.semantic.solve_window_keyframes));
  if (p.semantic.solve_window_keyframes < 0)
    throw ConfigError(sem.Where("solve_window_keyframes"), "must be >= 0");
  p.semantic.odometry_rotation_variance_scale = sem.GetDouble(
      "odometry_rotation_variance_scale", p.semantic.odometry_rotation_variance_scale);
  if (!(p.semantic.odometry_rotation_variance_scale > 0) ||
      !std::isfinite(p.semantic.odometry_rotation_variance_scale))
    throw ConfigError(sem.Where("odometry_rotation_variance_scale"), "must be finite and > 0");
  p.semantic.sighting_variance_scale =
      sem.GetDouble("sighting_variance_scale", p.semantic.sighting_variance_scale);
  if (!(p.semantic.sighting_variance_scale > 0) ||
      !std::isfinite(p.semantic.sighting_variance_scale))
    throw ConfigError(sem.Where("sighting_variance_scale"), "must be finite and > 0");
  p.semantic.clutter_landmark_weight =
      sem.GetDouble("clutter_landmark_weight", p.semantic.clutter_landmark_weight);
  if (!(p.semantic.clutter_landmark_weight >= 0))
    throw ConfigError(sem.Where("clutter_landmark_weight"), "must be >= 0");
  const ParamNode slam = sem.Section("slam");
  if (slam.Has("method"))
    throw ConfigError(slam.Where("method"), "follows mapper.association; set that instead");
  p.semantic.slam = association::SemanticSlamParams::FromParams(slam);
  p.association_distance_m = n.GetDouble("association_distance_m", p.association_distance_m);
  p.rotation_information = n.GetDouble("rotation_information", p.rotation_information);
  p.same_landmark_sigma_m = n.GetDouble("same_landmark_sigma_m", p.same_landmark_sigma_m);
  if (!(p.association_distance_m > 0))
    throw ConfigError(n.Where("association_distance_m"), "must be > 0");
  if (!(p.rotation_information > 0))
    throw ConfigError(n.Where("rotation_information"), "must be > 0");
  if (!(p.same_landmark_sigma_m > 0))
    throw ConfigError(n.Where("same_landmark_sigma_m"), "must be > 0");
  p.min_shared_landmarks =
      static_cast<int>(n.GetInt("min_shared_landmarks", p.min_shared_landmarks));
  if (p.min_shared_landmarks < 1)
    throw ConfigError(n.Where("min_shared_landmarks"), "must be >= 1");
  p.min_shared_spread_m = n.GetDouble("min_shared_spread_m", p.min_shared_spread_m);
  if (!(p.min_shared_spread_m >= 0))
    throw ConfigError(n.Where("min_shared_spread_m"), "must be >= 0");
  // A number, or `auto`: estimated (EstimateNoiseScales).
  if (n.Has("odometry_rotation_variance_scale") &&
      n.GetString("odometry_rotation_variance_scale", "") == "auto") {
    p.estimate_odometry_rotation_variance_scale = true;
  } else {
    p.odometry_rotation_variance_scale =
        n.GetDouble("odometry_rotation_variance_scale", p.odometry_rotation_variance_scale);
  }
  if (!(p.odometry_rotation_variance_scale > 0) ||
      !std::isfinite(p.odometry_rotation_variance_scale))
    throw ConfigError(n.Where("odometry_rotation_variance_scale"),
                      "must be finite and > 0, or auto");
  return p;
}

PointLandmarkMapper::PointLandmarkMapper(uint32_t robot, PointMapperParams params)
    : robot_(robot), params_(params), rotation_scale_(params.odometry_rotation_variance_scale) {
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError("point_landmark_mapper.mapper", why);
  if (params_.association != PointAssociation::kNearest)
    semantic_.emplace(params_.association, params_.semantic);
}

void PointLandmarkMapper::AddKeyframe(uint64_t index, const Pose3& T_prev_this,
                                      const Matrix6& information) {
  if (index != odom_poses_.size()) {
    throw ValueError("keyframe " + std::to_string(index) + " out of order (expected " +
                     std::to_string(odom_poses_.size()) + ")");
  }
  if (index > 0 &&
      (!T_prev_this.t.allFinite() || !T_prev_this.R.allFinite() || !information.allFinite()))
    throw ValueError("keyframe " + std::to_string(index) + ": non-finite odometry");
  if (semantic_) {
    semantic_->AddKeyframe(index, T_prev_this, information);
    if (semantic_->TakeChanged()) RefreshSemantic();
  }
  if (index == 0) {
    odom_poses_.push_back(Pose3());
    return;
  }
  odom_poses_.push_back(odom_poses_.back() * T_prev_this);
  RelativePoseFactor f;
  f.from = Key::Pose(robot_, index - 1);
  f.to = Key::Pose(robot_, index);
  f.T_from_to = T_prev_this;
  f.information = information;  // the log's; Graph() scales the rotation
  f.planar = true;
  f.ComputeIsotropicWeights();
  odometry_.push_back(f);
}

uint64_t PointLandmarkMapper::AddObservation(const PointObservation& o) {
  const std::string where = "observation from keyframe " + std::to_string(o.keyframe);
  if (o.keyframe >= odom_poses_.size()) throw ValueError(where + ": unknown keyframe");
  if (!o.t_robot_landmark.allFinite()) throw ValueError(where + ": non-finite position");
  if (!o.covariance.allFinite() ||
      Eigen::LLT<Eigen::Matrix2d>(o.covariance).info() != Eigen::Success)
    throw ValueError(where + ": covariance is not positive definite");
  const Pose3& T = odom_poses_[o.keyframe];
  const Eigen::Vector2d t_odom =
      (T * Eigen::Vector3d(o.t_robot_landmark.x(), o.t_robot_landmark.y(), 0.0)).head<2>();
  size_t slot = landmarks_.size();
  if (!o.label.empty()) {
    uint64_t id = 0;
    const auto [end, ec] = std::from_chars(o.label.data(), o.label.data() + o.label.size(), id);
    if (ec != std::errc() || end != o.label.data() + o.label.size() ||
        id >= kUnlabelledLandmarkBase)
      throw ValueError(where + ": label '" + o.label + "' is not a landmark id (decimal, < 2^40)");
    for (size_t i = 0; i < landmarks_.size(); ++i) {
      if (landmarks_[i].index == id) slot = i;
    }
    if (slot == landmarks_.size()) landmarks_.push_back({id, t_odom, 0});
  } else if (semantic_) {
    if (o.keyframe + 1 != odom_poses_.size())
      throw ValueError(where + ": em/hard association takes sightings of the last keyframe only");
    const size_t slot_in_keyframe = semantic_->AddObservation(o.t_robot_landmark, o.covariance);
    observations_.push_back({o, kNone, slot_in_keyframe});
    return kNotYetAssociated;
  } else {
    double best = params_.association_distance_m;
    for (size_t i = 0; i < landmarks_.size(); ++i) {
      if (landmarks_[i].index < kUnlabelledLandmarkBase) continue;
      const double d = (landmarks_[i].t_odom - t_odom).norm();
      if (d <= best) {
        best = d;
        slot = i;
      }
    }
    if (slot == landmarks_.size()) {
      uint64_t next = kUnlabelledLandmarkBase;
      for (const auto& l : landmarks_) next += l.index >= kUnlabelledLandmarkBase;
      landmarks_.push_back({next, t_odom, 0});
    }
  }
  PointLandmark& l = landmarks_[slot];
  ++l.observations;
  l.t_odom += (t_odom - l.t_odom) / static_cast<double>(l.observations);
  observations_.push_back({o, slot});
  return l.index;
}

void PointLandmarkMapper::Finish() {
  if (!semantic_) return;
  semantic_->Finish();
  if (semantic_->TakeChanged()) RefreshSemantic();
}

void PointLandmarkMapper::RefreshSemantic() {
  std::vector<PointLandmark> kept;
  std::vector<size_t> old_to_new(landmarks_.size(), kNone);
  for (size_t i = 0; i < landmarks_.size(); ++i) {
    if (landmarks_[i].index >= kUnlabelledLandmarkBase) continue;
    old_to_new[i] = kept.size();
    kept.push_back(landmarks_[i]);
  }
  // SemanticSlam landmark j -> slot in `kept`, created on its first sighting.
  std::vector<size_t> slot_of(semantic_->landmarks().size(), kNone);
  uint64_t next = kUnlabelledLandmarkBase;
  for (auto& s : observations_) {
    if (s.semantic_slot == kNone) {
      s.landmark = old_to_new[s.landmark];
      continue;
    }
    const int j = semantic_->LandmarkOf(s.observation.keyframe, s.semantic_slot);
    s.landmark = kNone;
    if (j < 0 || static_cast<size_t>(j) >= slot_of.size()) continue;
    if (slot_of[j] == kNone) {
      slot_of[j] = kept.size();
      kept.push_back({next++, Eigen::Vector2d::Zero(), 0});
    }
    s.landmark = slot_of[j];
    // The mean of its sightings in the odometry frame, as for nearest: the graph's initial
    // values stay dead reckoning.
    const Pose3& T = odom_poses_[s.observation.keyframe];
    const Eigen::Vector2d t_odom = (T * Eigen::Vector3d(s.observation.t_robot_landmark.x(),
                                                        s.observation.t_robot_landmark.y(), 0.0))
                                       .head<2>();
    PointLandmark& l = kept[s.landmark];
    ++l.observations;
    l.t_odom += (t_odom - l.t_odom) / static_cast<double>(l.observations);
  }
  landmarks_ = std::move(kept);
}

PoseGraph PointLandmarkMapper::Graph() const { return GraphWithScale(rotation_scale_); }

PoseGraph PointLandmarkMapper::GraphWithScale(double rotation_scale) const {
  PoseGraph g;
  for (size_t k = 0; k < odom_poses_.size(); ++k)
    g.AddVariable(Key::Pose(robot_, k), odom_poses_[k]);
  for (const auto& l : landmarks_) {
    g.AddVariable(
        Key::Object(robot_, l.index),
        Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(l.t_odom.x(), l.t_odom.y(), 0)));
  }
  // Sigma' = D Sigma D with D = diag(1, 1, 1, c, c, c), c = sqrt(scale) (tangent order x y z
  // rx ry rz): the rotation variances times scale, the correlations kept; Omega' = D^-1 Omega D^-1.
  const std::vector<double> scales = {rotation_scale};
  for (const auto& f : odometry_) g.AddFactor(ScaleCovariance(f, {-1, -1, -1, 0, 0, 0}, scales));
  for (const auto& s : observations_) {
    if (s.landmark == kNone) continue;  // clutter, or not associated yet
    const PointObservation& o = s.observation;
    RelativePoseFactor f;
    f.from = Key::Pose(robot_, o.keyframe);
    f.to = Key::Object(robot_, landmarks_[s.landmark].index);
    f.T_from_to = Pose3(Eigen::Matrix3d::Identity(),
                        Eigen::Vector3d(o.t_robot_landmark.x(), o.t_robot_landmark.y(), 0.0));
    Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
    info.topLeftCorner<2, 2>() = o.covariance.inverse();
    info(2, 2) = params_.rotation_information;
    f.information = LiftPlanarInformation(info);
    f.planar = true;
    f.ComputeIsotropicWeights();
    g.AddFactor(f);
  }
  return g;
}

PointNoiseScales PointLandmarkMapper::EstimateNoiseScales() {
  if (odometry_.empty() || observations_.empty())
    throw ValueError("robot " + std::to_string(robot_) + ": " + std::to_string(odometry_.size()) +
                     " odometry factors and " + std::to_string(observations_.size()) +
                     " landmark observations: no noise to estimate");
  const PoseGraph g = GraphWithScale(1.0);  // the log's covariances
  // Components in tangent order x y z rx ry rz; z, roll and pitch are the planar lift's, and a
  // landmark's yaw is its free orientation: in no group.
  constexpr int kOdometryT = 0, kOdometryR = 1, kLandmark = 2, kTranslation = 0, kRotation = 1;
  std::vector<ComponentGroups> per_group, pooled;
  for (size_t k = 0; k < g.NumFactors(); ++k) {
    if (k < odometry_.size()) {
      per_group.push_back({kOdometryT, kOdometryT, -1, -1, -1, kOdometryR});
      pooled.push_back({kTranslation, kTranslation, -1, -1, -1, kRotation});
    } else {
      per_group.push_back({kLandmark, kLandmark, -1, -1, -1, -1});
      pooled.push_back({kTranslation, kTranslation, -1, -1, -1, -1});
    }
  }
  PointNoiseScales out;
  out.per_group = EstimateVarianceScales(g, per_group,
                                         {"odometry_translation", "odometry_rotation", "landmark"},
                                         params_.noise_estimation);
  out.pooled = EstimateVarianceScales(g, pooled, {"translation", "odometry_rotation"},
                                      params_.noise_estimation);
  // Without redundancy in the headings there is no estimate to apply.
  if (!out.pooled.groups[kRotation].estimated) return out;
  out.rotation_variance_scale =
      out.pooled.groups[kRotation].scale / out.pooled.groups[kTranslation].scale;
  if (params_.estimate_odometry_rotation_variance_scale) {
    rotation_scale_ = out.rotation_variance_scale;
    out.applied = true;
  }
  return out;
}

std::vector<RelativePoseFactor> PointLandmarkMapper::SameLandmarkConstraints(
    uint32_t peer, const std::vector<uint64_t>& peer_landmarks) const {
  std::vector<RelativePoseFactor> out;
  std::vector<Eigen::Vector2d> where;
  if (peer == robot_) return out;
  const double w = 1.0 / (params_.same_landmark_sigma_m * params_.same_landmark_sigma_m);
  const Eigen::Matrix3d info = Eigen::Vector3d(w, w, params_.rotation_information).asDiagonal();
  for (const auto& l : landmarks_) {
    if (l.index >= kUnlabelledLandmarkBase) continue;
    bool shared = false;
    for (uint64_t p : peer_landmarks) shared = shared || p == l.index;
    if (!shared) continue;
    where.push_back(l.t_odom);
    RelativePoseFactor f;
    f.from = Key::Object(std::min(robot_, peer), l.index);
    f.to = Key::Object(std::max(robot_, peer), l.index);
    f.information = LiftPlanarInformation(info);
    f.planar = true;
    f.ComputeIsotropicWeights();
    out.push_back(f);
  }
  double spread = 0.0;
  for (size_t i = 0; i < where.size(); ++i) {
    for (size_t j = i + 1; j < where.size(); ++j)
      spread = std::max(spread, (where[i] - where[j]).norm());
  }
  if (out.size() < static_cast<size_t>(params_.min_shared_landmarks) ||
      spread < params_.min_shared_spread_m)
    out.clear();
  return out;
}

}  // namespace rendezvous::object_slam
