#include "rendezvous/object_slam/landmark_mapper.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/landmarks.h"
#include "rendezvous/interfaces/so3.h"

namespace rendezvous::object_slam {
namespace {

bool Finite(const Pose3& T) { return T.R.allFinite() && T.t.allFinite(); }

// Caps the information so that no direction is trusted more than the sigma floors allow.
Matrix6 FloorSigmas(const Matrix6& info, double sigma_t, double sigma_r) {
  Matrix6 out = info;
  const double max_t = 1.0 / (sigma_t * sigma_t), max_r = 1.0 / (sigma_r * sigma_r);
  for (int i = 0; i < 6; ++i) {
    const double cap = i < 3 ? max_t : max_r;
    if (out(i, i) > cap) {
      const double s = std::sqrt(cap / out(i, i));
      out.row(i) *= s;
      out.col(i) *= s;
    }
  }
  return 0.5 * (out + out.transpose());
}

}  // namespace

bool MapperParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(association_distance_m > 0)) return fail("association_distance_m must be > 0");
  if (min_observations < 1) return fail("min_observations must be >= 1");
  if (!(min_sigma_t_m > 0) || !(min_sigma_r_rad > 0)) return fail("sigma floors must be > 0");
  if (!(rotation_gate_rad > 0)) return fail("rotation_gate_rad must be > 0");
  if (solver_max_iterations < 1) return fail("solver_max_iterations must be >= 1");
  if (!(continuous_rotation_scale >= 0 && continuous_rotation_scale <= 1)) {
    return fail("continuous_rotation_scale must be in [0, 1]");
  }
  std::string inner;
  if (association != PointAssociation::kNearest && !semantic.IsValid(&inner))
    return fail("semantic." + inner);
  return true;
}

MapperParams MapperParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"association", "semantic", "association_distance_m", "min_observations",
                     "min_sigma_t_m", "min_sigma_r_rad", "continuous_rotation_scale",
                     "rotation_gate_rad", "solver_max_iterations"});
  MapperParams p;
  p.association = PointAssociationFromString(n.GetString("association", ToString(p.association)),
                                             n.Where("association"));
  p.semantic = ObjectSemanticParams::FromParams(n.Section("semantic"));
  p.association_distance_m = n.GetDouble("association_distance_m", p.association_distance_m);
  p.min_observations = static_cast<int>(n.GetInt("min_observations", p.min_observations));
  p.min_sigma_t_m = n.GetDouble("min_sigma_t_m", p.min_sigma_t_m);
  p.min_sigma_r_rad = n.GetDouble("min_sigma_r_rad", p.min_sigma_r_rad);
  p.continuous_rotation_scale =
      n.GetDouble("continuous_rotation_scale", p.continuous_rotation_scale);
  p.rotation_gate_rad = n.GetDouble("rotation_gate_rad", p.rotation_gate_rad);
  p.solver_max_iterations =
      static_cast<int>(n.GetInt("solver_max_iterations", p.solver_max_iterations));
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where(), why);
  return p;
}

LandmarkMapper::LandmarkMapper(uint32_t robot, std::vector<ObjectClassInfo> classes,
                               MapperParams params)
    : robot_(robot), classes_(std::move(classes)), params_(params) {
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError("mapper", why);
}

void LandmarkMapper::SetCamera(const CameraInfo& camera) {
  if (params_.association == PointAssociation::kNearest || semantic_) return;
  std::vector<Eigen::Vector3d> extents;
  for (const auto& c : classes_) extents.push_back(c.extent);
  semantic_.emplace(params_.association, params_.semantic, camera, std::move(extents));
}

void LandmarkMapper::AddKeyframe(uint64_t index, const Pose3& T_prev_this,
                                 const Matrix6& information) {
  if (index != odom_poses_.size()) {
    throw ValueError("keyframe " + std::to_string(index) + " out of order (expected " +
                     std::to_string(odom_poses_.size()) + ")");
  }
  if (index > 0 && (!Finite(T_prev_this) || !information.allFinite())) {
    throw ValueError("keyframe " + std::to_string(index) + ": non-finite odometry");
  }
  if (params_.association != PointAssociation::kNearest) {
    if (!semantic_)
      throw ConfigError("mapper.association",
                        ToString(params_.association) + " needs the camera (SetCamera) first");
    semantic_->AddKeyframe(index, T_prev_this, information);
    if (semantic_->TakeChanged()) RefreshSemantic();
  }
  if (odom_poses_.empty()) {
    odom_poses_.push_back(Pose3());
    return;
  }
  odom_poses_.push_back(odom_poses_.back() * T_prev_this);
  RelativePoseFactor f;
  f.from = Key::Pose(robot_, index - 1);
  f.to = Key::Pose(robot_, index);
  f.T_from_to = T_prev_this;
  f.information = information;
  f.ComputeIsotropicWeights();
  odometry_.push_back(f);
}

size_t LandmarkMapper::AddDetection(uint64_t keyframe, const BoxDetection& detection) {
  if (odom_poses_.empty() || keyframe + 1 != odom_poses_.size())
    throw ValueError("detection of keyframe " + std::to_string(keyframe) +
                     ": detections belong to the last keyframe");
  if (detection.class_id >= classes_.size())
    throw ValueError("detection of unknown class " + std::to_string(detection.class_id));
  size_t slot = 0;
  for (auto it = detections_.rbegin(); it != detections_.rend() && it->keyframe == keyframe; ++it)
    ++slot;
  if (semantic_) {
    const size_t s = semantic_->AddDetection(detection);
    if (s != slot) throw ValueError("detection slots out of step with SemanticSlam");
  }
  DetectionAssociation d;
  d.keyframe = keyframe;
  d.slot = slot;
  d.detection = detection;
  detections_.push_back(d);
  return slot;
}

uint64_t LandmarkMapper::AddObservation(const ObjectObservation& obs) {
  if (obs.keyframe >= odom_poses_.size()) {
    throw ValueError("observation in unknown keyframe " + std::to_string(obs.keyframe));
  }
  if (obs.class_id >= classes_.size()) {
    throw ValueError("observation of unknown class " + std::to_string(obs.class_id));
  }
  if (!Finite(obs.T_robot_object) || !obs.information.allFinite()) {
    throw ValueError("non-finite object observation in keyframe " + std::to_string(obs.keyframe));
  }
  // Its detection's record, when it names one.
  DetectionAssociation* record = nullptr;
  if (obs.detection != ObjectObservation::kNoDetection) {
    for (auto it = detections_.rbegin(); it != detections_.rend(); ++it) {
      if (it->keyframe == obs.keyframe && it->slot == obs.detection) record = &*it;
      if (record || it->keyframe < obs.keyframe) break;
    }
    if (!record)
      throw ValueError("observation in keyframe " + std::to_string(obs.keyframe) +
                       ": unknown detection " + std::to_string(obs.detection));
    record->measured = true;
  }
  if (params_.association != PointAssociation::kNearest) {
    if (!record)
      throw ValueError("observation in keyframe " + std::to_string(obs.keyframe) +
                       ": em / hard association needs its detection (AddDetection)");
    observations_.push_back({obs, kUnassociated});
    return kObjectNotYetAssociated;
  }
  const Pose3 T_odom_object = odom_poses_[obs.keyframe] * obs.T_robot_object;
  // Nearest landmark of the same class within the association gate. Odometry drifts between
  // sightings: compare with the landmark's estimate and with where it was seen last (only the
  // drift since then separates the two).
  std::vector<Eigen::Vector3d> last(landmarks_.size());
  for (const auto& o : observations_) {
    last[o.landmark] = (odom_poses_[o.observation.keyframe] * o.observation.T_robot_object).t;
  }
  const size_t best =
      NearestWithinGate(landmarks_.size(), params_.association_distance_m, [&](size_t i) {
        const Landmark& l = landmarks_[i];
        if (l.class_id != obs.class_id) return std::numeric_limits<double>::infinity();
        return std::min((l.T_odom_object.t - T_odom_object.t).norm(),
                        (last[i] - T_odom_object.t).norm());
      });
  if (best == landmarks_.size()) {
    Landmark l;
    l.index = landmarks_.size();
    l.class_id = obs.class_id;
    l.T_odom_object = T_odom_object;
    landmarks_.push_back(l);
  }
  observations_.push_back({obs, best});
  Attach(observations_.size() - 1, best);
  if (record) record->landmark = static_cast<int64_t>(landmarks_[best].index);
  return landmarks_[best].index;
}

void LandmarkMapper::Attach(size_t observation, size_t best) {
  Stored& s = observations_[observation];
  s.landmark = best;
  Landmark& l = landmarks_[best];
  const YawSymmetry& sym = classes_[l.class_id].symmetry;
  const Pose3 T_odom_object = odom_poses_[s.observation.keyframe] * s.observation.T_robot_object;
  if (l.observations > 0) {
    // The equivalent rotation of a symmetric object nearest the landmark's (Sec. "objects
    // as landmarks": one frame per object; symmetric classes define it up to their group).
    const Matrix3 R_odom = NearestEquivalent(T_odom_object.R, l.T_odom_object.R, sym);
    s.observation.T_robot_object.R = odom_poses_[s.observation.keyframe].R.transpose() * R_odom;
  } else {
    l.T_odom_object = T_odom_object;
  }

  // Running estimate: mean position; rotation by consensus: the snapped measurement that most
  // others agree with (within rotation_gate_rad), then the chordal mean of those that agree.
  std::vector<Eigen::Vector3d> positions;
  std::vector<Matrix3> rotations;
  l.keyframes.clear();
  for (const auto& o : observations_) {
    if (o.landmark != best) continue;
    const Pose3 T = odom_poses_[o.observation.keyframe] * o.observation.T_robot_object;
    positions.push_back(T.t);
    rotations.push_back(T.R);
    l.keyframes.push_back(o.observation.keyframe);
  }
  const PointStatistics stats = Statistics(positions);
  const double n = static_cast<double>(stats.count);
  l.observations = static_cast<int>(stats.count);
  l.T_odom_object.t = stats.mean;
  size_t medoid = 0;
  int most = -1;
  for (size_t i = 0; i < rotations.size(); ++i) {
    int votes = 0;
    for (const auto& R : rotations) {
      votes += so3::Log(NearestEquivalent(R, rotations[i], sym).transpose() * rotations[i]).norm() <
               params_.rotation_gate_rad;
    }
    if (votes > most) {
      most = votes;
      medoid = i;
    }
  }
  Matrix3 sum_R = Matrix3::Zero();
  for (const auto& R : rotations) {
    const Matrix3 Rs = NearestEquivalent(R, rotations[medoid], sym);
    if (so3::Log(Rs.transpose() * rotations[medoid]).norm() < params_.rotation_gate_rad)
      sum_R += Rs;
  }
  l.T_odom_object.R = so3::Project(sum_R);
  const double st = params_.min_sigma_t_m, sr = params_.min_sigma_r_rad;
  l.covariance.setZero();
  l.covariance.topLeftCorner<3, 3>() =
      (stats.SampleCovariance() + st * st * Matrix3::Identity()) / n;
  l.covariance.bottomRightCorner<3, 3>() =
      (sym.continuous() ? M_PI * M_PI : sr * sr / n) * Matrix3::Identity();
  l.confirmed = l.observations >= params_.min_observations;
}

void LandmarkMapper::Finish() {
  if (!semantic_) return;
  semantic_->Finish();
  if (semantic_->TakeChanged()) RefreshSemantic();
}

void LandmarkMapper::RefreshSemantic() {
  // Each measurement goes to its detection's most likely SemanticSlam landmark (Bowman et al.
  // Sec. IV: the M step weighs every association by w_kj; the pose-object factor, a 6-DoF model
  // alignment, takes the largest). Clutter (most likely new/clutter and no landmark weighted
  // enough, clutter_landmark_weight) and detections on no landmark give no factor. A group of
  // measurements keeps the index most of them had before (one-to-one, largest groups first) so
  // that object lists and inter-robot constraints keep naming the same landmark; a new group
  // takes a fresh index, and an index whose group is gone stays empty (never confirmed, in no
  // graph). Each landmark starts at its measurements' consensus, as for nearest.
  const ObjectSemanticAssociation& sem = *semantic_;
  const size_t num_semantic = sem.results().landmarks.size();
  constexpr size_t kNone = ~size_t{0};
  std::vector<int> group_of(observations_.size(), -1);
  std::vector<std::map<uint64_t, int>> votes(num_semantic);  // old index -> measurements
  std::vector<int> group_size(num_semantic, 0);
  for (size_t i = 0; i < observations_.size(); ++i) {
    const Stored& s = observations_[i];
    const int j = sem.LandmarkOf(s.observation.keyframe, s.observation.detection);
    if (j < 0 || static_cast<size_t>(j) >= num_semantic) continue;
    group_of[i] = j;
    ++group_size[j];
    if (s.landmark != kUnassociated) ++votes[j][landmarks_[s.landmark].index];
  }
  std::vector<size_t> order;
  for (size_t j = 0; j < num_semantic; ++j) {
    if (group_size[j] > 0) order.push_back(j);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return group_size[a] > group_size[b]; });
  std::vector<size_t> slot_of(num_semantic, kNone);
  std::vector<bool> taken(landmarks_.size(), false);
  for (size_t j : order) {
    int most = 0;
    for (const auto& [index, n] : votes[j]) {
      if (index < taken.size() && !taken[index] && n > most) {
        most = n;
        slot_of[j] = index;
      }
    }
    if (slot_of[j] != kNone) taken[slot_of[j]] = true;
  }
  // Fresh indices after every index ever used, in the order of the groups' first measurement.
  uint64_t next = landmarks_.size();
  for (size_t i = 0; i < observations_.size(); ++i) {
    const int j = group_of[i];
    if (j >= 0 && slot_of[j] == kNone) slot_of[j] = next++;
  }
  std::vector<Landmark> fresh(next);
  for (uint64_t k = 0; k < next; ++k) fresh[k].index = k;
  for (size_t j : order) {
    // The landmark's class is the maximum of its class posterior (latent, Sec. III-B).
    const int c = sem.results().landmarks[j].class_id;
    fresh[slot_of[j]].class_id =
        c >= 0 && static_cast<size_t>(c) < classes_.size() ? static_cast<uint32_t>(c) : 0;
  }
  landmarks_ = std::move(fresh);
  for (auto& s : observations_) s.landmark = kUnassociated;
  for (size_t i = 0; i < observations_.size(); ++i) {
    if (group_of[i] >= 0) Attach(i, slot_of[group_of[i]]);
  }
  for (auto& d : detections_) {
    const int j = sem.LandmarkOf(d.keyframe, d.slot);
    d.landmark = j >= 0 && static_cast<size_t>(j) < num_semantic && slot_of[j] != kNone
                     ? static_cast<int64_t>(slot_of[j])
                     : -1;
  }
}

std::vector<Landmark> LandmarkMapper::ConfirmedLandmarks() const {
  std::vector<Landmark> out;
  for (const auto& l : landmarks_) {
    if (l.confirmed) out.push_back(l);
  }
  return out;
}

RelativePoseFactor LandmarkMapper::ObservationFactor(size_t i) const {
  const Stored& s = observations_[i];
  RelativePoseFactor f;
  f.from = Key::Pose(robot_, s.observation.keyframe);
  f.to = Key::Object(robot_, s.landmark);
  f.T_from_to = s.observation.T_robot_object;
  Matrix6 info =
      FloorSigmas(s.observation.information, params_.min_sigma_t_m, params_.min_sigma_r_rad);
  const Landmark& l = landmarks_[s.landmark];
  const YawSymmetry& sym = classes_[l.class_id].symmetry;
  // Rotation consistent with the landmark's consensus (up to the class symmetry, which also
  // fixes the measurement's representative)?
  const Matrix3 R_odom = odom_poses_[s.observation.keyframe].R * f.T_from_to.R;
  const Matrix3 R_snap = NearestEquivalent(R_odom, l.T_odom_object.R, sym);
  f.T_from_to.R = odom_poses_[s.observation.keyframe].R.transpose() * R_snap;
  const bool outlier =
      so3::Log(R_snap.transpose() * l.T_odom_object.R).norm() > params_.rotation_gate_rad;
  if (sym.continuous() || outlier) {
    info.bottomRightCorner<3, 3>() *= params_.continuous_rotation_scale;
    info.topRightCorner<3, 3>() *= std::sqrt(params_.continuous_rotation_scale);
    info.bottomLeftCorner<3, 3>() *= std::sqrt(params_.continuous_rotation_scale);
  }
  f.information = info;
  f.ComputeIsotropicWeights();
  return f;
}

std::vector<LandmarkMapper::AssociatedObservation> LandmarkMapper::ObservationsAt(
    uint64_t keyframe) const {
  std::vector<AssociatedObservation> out;
  for (const auto& o : observations_) {
    if (o.observation.keyframe == keyframe && o.landmark != kUnassociated) out.push_back(o);
  }
  return out;
}

PoseGraph LandmarkMapper::Graph() const {
  PoseGraph g;
  for (size_t k = 0; k < odom_poses_.size(); ++k)
    g.AddVariable(Key::Pose(robot_, k), odom_poses_[k]);
  for (const auto& l : landmarks_) {
    if (l.confirmed) g.AddVariable(Key::Object(robot_, l.index), l.T_odom_object);
  }
  for (const auto& f : odometry_) g.AddFactor(f);
  for (size_t i = 0; i < observations_.size(); ++i) {
    const uint64_t l = observations_[i].landmark;
    if (l != kUnassociated && landmarks_[l].confirmed) g.AddFactor(ObservationFactor(i));
  }
  return g;
}

void LandmarkMapper::UpdateEstimates(const PoseGraph& optimized) {
  for (size_t k = 0; k < odom_poses_.size(); ++k) {
    const Key key = Key::Pose(robot_, k);
    if (optimized.HasVariable(key)) odom_poses_[k] = optimized.Estimate(optimized.IndexOf(key));
  }
  for (auto& l : landmarks_) {
    const Key key = Key::Object(robot_, l.index);
    if (optimized.HasVariable(key)) l.T_odom_object = optimized.Estimate(optimized.IndexOf(key));
  }
}

optimizer::Summary LandmarkMapper::Optimize() {
  PoseGraph g = Graph();
  std::vector<Pose3> poses = g.estimates();
  optimizer::SolverParams sp;
  sp.max_iterations = params_.solver_max_iterations;
  optimizer::Summary summary = optimizer::SolveCentralized(g, &poses, sp);
  for (const auto& p : poses) {
    if (!p.R.allFinite() || !p.t.allFinite()) {
      summary.termination = optimizer::TerminationType::kFailure;
      summary.message = "non-finite estimate after " + std::to_string(summary.iterations) +
                        " iterations (" + summary.message + "); the estimates stay";
      return summary;
    }
  }
  g.SetEstimates(poses);
  UpdateEstimates(g);
  return summary;
}

}  // namespace rendezvous::object_slam
