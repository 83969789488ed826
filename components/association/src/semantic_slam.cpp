#include "rendezvous/association/semantic_slam.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "rendezvous/interfaces/assignment.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::association {
namespace {

constexpr double kNotAssignable = std::numeric_limits<double>::infinity();

Eigen::VectorXd Softmax(const Eigen::VectorXd& log_p) {
  if (log_p.size() == 0) return log_p;
  const Eigen::VectorXd e = (log_p.array() - log_p.maxCoeff()).exp();
  return e / e.sum();
}

void CheckInformation(const Matrix6& info) {
  if (!info.allFinite() || !info.isApprox(info.transpose(), 1e-9)) {
    throw ValueError("odometry information: must be finite and symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(info);
  if (eig.eigenvalues().minCoeff() < -1e-9 * std::max(1.0, eig.eigenvalues().maxCoeff())) {
    throw ValueError("odometry information: must be positive semi-definite");
  }
}

}  // namespace

SemanticSlam::SemanticSlam(const CameraInfo& camera, DetectorModel model, SemanticSlamParams params,
                           const Pose3& T_world_first)
    : camera_(camera),
      model_(std::move(model)),
      params_(std::move(params)),
      T_world_first_(T_world_first) {
  std::string why;
  if (!params_.IsValid(&why)) {
    throw ConfigError("association." + why.substr(0, why.find(':')), why.substr(why.find(':') + 2));
  }
  if (!camera_.IsValid(&why)) throw ConfigError("camera", why);
  if (!model_.IsValid(&why)) throw ConfigError("detector_model", why);
}

size_t SemanticSlam::AddKeyframe(const Pose3& T_prev_this, const Matrix6& information,
                                 const std::vector<Detection>& detections) {
  for (const auto& d : detections) CheckDetection(d, model_.num_classes());
  Keyframe kf;
  if (keyframes_.empty()) {
    kf.T_world_robot = T_world_first_;
  } else {
    if (!T_prev_this.R.allFinite() || !T_prev_this.t.allFinite()) {
      throw ValueError("odometry T_prev_this: must be finite");
    }
    CheckInformation(information);
    kf.T_prev_this = T_prev_this;
    kf.information = information;
    kf.T_world_robot = keyframes_.back().T_world_robot * T_prev_this;
    // Right-perturbation propagation: T_this Exp(d) = T_prev Exp(d_prev) T_prev_this Exp(n),
    // so d = Ad(T_prev_this^-1) d_prev + n, n ~ N(0, information^-1) (pseudo-inverse).
    const Matrix6 ad = se3::Adjoint(T_prev_this.Inverse());
    const Eigen::SelfAdjointEigenSolver<Matrix6> eig(information);
    Vector6 inv = Vector6::Zero();
    for (int i = 0; i < 6; ++i) {
      const double e = eig.eigenvalues()[i];
      if (e > 1e-12 * std::max(1.0, eig.eigenvalues().maxCoeff())) inv[i] = 1.0 / e;
    }
    kf.pose_covariance = ad * keyframes_.back().pose_covariance * ad.transpose() +
                         eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  }
  kf.detections = detections;
  for (const auto& d : kf.detections) {
    Eigen::Matrix2d cov =
        MeasurementCovariance(d, params_.box_sigma_fraction, params_.min_box_sigma_px);
    const double f = params_.truncated_box_sigma_fraction;
    if (d.kind == MeasurementKind::kBox && f > 0) {
      const Eigen::Vector2d lo = d.z - 0.5 * d.box_size_px, hi = d.z + 0.5 * d.box_size_px;
      const Eigen::Vector2d size(camera_.width, camera_.height);
      for (int a = 0; a < 2; ++a) {
        if (lo[a] <= 1.0 || hi[a] >= size[a] - 1.0) {
          cov(a, a) = std::max(cov(a, a), std::pow(f * d.box_size_px[a], 2));
        }
      }
    }
    kf.covariance.push_back(cov);
  }
  keyframes_.push_back(std::move(kf));
  const size_t t = keyframes_.size() - 1;
  if (params_.method == Method::kHard) {
    AssociateHard(t);
  } else {
    std::vector<bool> started(detections.size(), false);
    for (;;) {
      EStep(t);
      const Keyframe& k = keyframes_[t];
      const int col = static_cast<int>(k.visible.size());
      int best = -1;
      for (size_t i = 0; i < detections.size(); ++i) {
        if (started[i]) continue;
        if (best < 0 || k.w(i, col) > k.w(best, col)) best = static_cast<int>(i);
      }
      if (best < 0 || !(k.w(best, col) > params_.new_landmark_probability)) break;
      started[best] = true;
      StartLandmark(t, best);
    }
  }
  UpdateClassPosteriors();
  return t;
}

int SemanticSlam::StartLandmark(size_t keyframe, size_t detection) {
  const Keyframe& kf = keyframes_[keyframe];
  const Detection& d = kf.detections[detection];
  Landmark l;
  l.position = InitialLandmark(d, camera_, kf.T_world_robot, params_.default_depth_m);
  l.prior = l.position;
  l.planar = d.kind == MeasurementKind::kRangeBearing;
  l.class_log_posterior = model_.ClassLogLikelihoods(d.class_id);
  landmarks_.push_back(std::move(l));
  return static_cast<int>(landmarks_.size()) - 1;
}

std::vector<int> SemanticSlam::VisibleLandmarks(const Keyframe& kf) const {
  std::vector<int> visible;
  bool any_box = false, any_range = false;
  for (const auto& d : kf.detections) {
    (d.kind == MeasurementKind::kBox ? any_box : any_range) = true;
  }
  for (size_t j = 0; j < landmarks_.size(); ++j) {
    const Eigen::Vector3d& p = landmarks_[j].position;
    bool seen = false;
    if (any_box) {
      const Prediction pr = PredictBox(camera_, kf.T_world_robot, p);
      const double mu = params_.visibility_margin_fraction * camera_.width;
      const double mv = params_.visibility_margin_fraction * camera_.height;
      seen = pr.valid && pr.h.x() >= -mu && pr.h.x() < camera_.width + mu && pr.h.y() >= -mv &&
             pr.h.y() < camera_.height + mv;
    }
    if (!seen && any_range) seen = PredictRangeBearing(kf.T_world_robot, p).valid;
    if (seen) visible.push_back(static_cast<int>(j));
  }
  return visible;
}

void SemanticSlam::PairLikelihoods(size_t keyframe, Eigen::MatrixXd* a, Eigen::VectorXd* c) const {
  const Keyframe& kf = keyframes_[keyframe];
  const size_t n = kf.detections.size();
  *a = Eigen::MatrixXd::Zero(n, kf.visible.size());
  *c = Eigen::VectorXd(n);
  const EStepParams& e = params_.e_step;
  for (size_t k = 0; k < n; ++k) {
    const Detection& d = kf.detections[k];
    const Eigen::Matrix2d& cov = kf.covariance[k];
    const double sl2 = params_.landmark_sigma_m * params_.landmark_sigma_m;
    // The new/clutter likelihood: a landmark's density at the new-landmark distance, with the
    // landmark uncertainty at the detection's depth (range-bearing: at its range).
    Eigen::Matrix2d cov_new = cov;
    if (d.kind == MeasurementKind::kBox) {
      const double depth = std::isfinite(d.depth_m) ? d.depth_m : params_.default_depth_m;
      cov_new(0, 0) += sl2 * camera_.fx() * camera_.fx() / (depth * depth);
      cov_new(1, 1) += sl2 * camera_.fy() * camera_.fy() / (depth * depth);
    } else {
      cov_new(0, 0) += sl2;
      cov_new(1, 1) += sl2 / std::max(d.z[0] * d.z[0], 1e-6);
    }
    (*c)[k] = std::exp(-0.5 * e.new_landmark_chi2) / (2 * M_PI * std::sqrt(cov_new.determinant())) *
              model_.ClutterLikelihood(d.score);
    const bool with_depth = HasDepthFactor(d);
    const double depth_var = with_depth ? d.depth_sigma_m * d.depth_sigma_m : 0.0;
    if (with_depth) {
      // The depth's share of the new/clutter likelihood, taken the same way (1 dof).
      (*c)[k] *= std::exp(-0.5 * params_.depth_gate_chi2) / std::sqrt(2 * M_PI * (depth_var + sl2));
    }
    for (size_t q = 0; q < kf.visible.size(); ++q) {
      const Landmark& l = landmarks_[kf.visible[q]];
      const Prediction pr = Predict(d, camera_, kf.T_world_robot, l.position);
      if (!pr.valid) continue;
      double chi2 = 0.0;
      const Eigen::Matrix2d innovation =
          cov +
          sl2 / std::max(1.0, l.gate_support) * pr.J_h_landmark * pr.J_h_landmark.transpose() +
          pr.J_h_pose * kf.pose_covariance * pr.J_h_pose.transpose();
      double g = GaussianDensity2(Residual(d, pr.h), innovation, &chi2);
      if (chi2 > e.gate_chi2) continue;
      if (with_depth) {
        // The object centre's depth (Detection::depth_sigma_m), its innovation variance built
        // like the box's.
        const DepthPrediction dp = PredictDepth(camera_, kf.T_world_robot, l.position);
        if (!dp.valid) continue;
        const double s2 = depth_var +
                          sl2 / std::max(1.0, l.gate_support) * dp.J_h_landmark.squaredNorm() +
                          (dp.J_h_pose * kf.pose_covariance * dp.J_h_pose.transpose())(0, 0);
        const double r = d.depth_m - dp.h;
        if (r * r / s2 > params_.depth_gate_chi2) continue;
        g *= std::exp(-0.5 * r * r / s2) / std::sqrt(2 * M_PI * s2);
      }
      // p(s_k | x_t, l_j) = p(class) p(score | class) p(box | x, l) (Sec. III-C), the latent
      // class summed over its posterior.
      (*a)(k, q) = g * model_.ClassLikelihood(d.class_id, d.score, Softmax(l.class_log_posterior));
    }
  }
}

void SemanticSlam::EStep(size_t keyframe) {
  Keyframe& kf = keyframes_[keyframe];
  kf.visible = VisibleLandmarks(kf);
  Eigen::MatrixXd a;
  Eigen::VectorXd c;
  PairLikelihoods(keyframe, &a, &c);
  const KeyframeWeights w = ComputeKeyframeWeights(a, c, params_.e_step);
  kf.w = w.w;
  ++e_steps_;
  if (w.approximate_blocks > 0) ++approximate_e_steps_;
}

void SemanticSlam::AssociateHard(size_t keyframe) {
  Keyframe& kf = keyframes_[keyframe];
  kf.visible = VisibleLandmarks(kf);
  Eigen::MatrixXd a;
  Eigen::VectorXd c;
  PairLikelihoods(keyframe, &a, &c);
  const int n = static_cast<int>(a.rows()), l = static_cast<int>(a.cols());
  // Maximum likelihood association (Eq. 2a): min sum of -log likelihoods, each detection to a
  // gated landmark or to its own new-landmark column.
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(n, l + n, kNotAssignable);
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < l; ++j) {
      if (a(k, j) > 0) cost(k, j) = -std::log(a(k, j));
    }
    cost(k, l + k) = -std::log(c[k]);
  }
  const Assignment as = SolveAssignment(cost);
  std::vector<int> new_rows;
  for (int k = 0; k < n; ++k) {
    if (as.col_of_row[k] < 0 || as.col_of_row[k] >= l) new_rows.push_back(k);
  }
  for (int k : new_rows) kf.visible.push_back(StartLandmark(keyframe, k));
  kf.w = Eigen::MatrixXd::Zero(n, kf.visible.size() + 1);
  for (int k = 0, fresh = 0; k < n; ++k) {
    const int col = as.col_of_row[k];
    kf.w(k, col >= 0 && col < l ? col : l + fresh++) = 1.0;
  }
}

void SemanticSlam::UpdateClassPosteriors() {
  for (auto& l : landmarks_) {
    l.class_log_posterior.setZero(model_.num_classes());
    l.support = 0.0;
  }
  for (const auto& kf : keyframes_) {
    for (size_t k = 0; k < kf.detections.size(); ++k) {
      const Eigen::VectorXd ll = model_.ClassLogLikelihoods(kf.detections[k].class_id);
      for (size_t q = 0; q < kf.visible.size(); ++q) {
        const double w = kf.w(k, q);
        if (w > 0) {
          landmarks_[kf.visible[q]].class_log_posterior += w * ll;
          landmarks_[kf.visible[q]].support += w;
        }
      }
    }
  }
  for (auto& l : landmarks_) l.gate_support = std::max(l.gate_support, l.support);
}

void SemanticSlam::MergeLandmarks() {
  if (params_.merge_distance_m <= 0 && params_.class_min_separation_m.empty()) return;
  const int n = static_cast<int>(landmarks_.size());
  std::vector<int> target(n);
  for (int j = 0; j < n; ++j) target[j] = j;
  auto class_of = [this](int j) {
    int c = 0;
    landmarks_[j].class_log_posterior.maxCoeff(&c);
    return c;
  };
  bool any = false;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < j && target[j] == j; ++i) {
      if (target[i] != i) continue;
      if (class_of(i) != class_of(j)) continue;
      double limit = params_.merge_distance_m;
      const size_t c = static_cast<size_t>(class_of(i));
      if (c < params_.class_min_separation_m.size()) {
        limit = std::max(limit, params_.class_min_separation_m[c]);
      }
      if ((landmarks_[i].position - landmarks_[j].position).norm() < limit) {
        target[j] = i;
        any = true;
      }
    }
  }
  if (!any) return;
  std::vector<int> index(n, -1);
  std::vector<Landmark> kept;
  for (int j = 0; j < n; ++j) {
    if (target[j] != j) continue;
    index[j] = static_cast<int>(kept.size());
    kept.push_back(landmarks_[j]);
  }
  for (auto& kf : keyframes_) {
    std::vector<int> visible;
    std::vector<int> column_of(kept.size(), -1);
    const int old_cols = static_cast<int>(kf.visible.size());
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(kf.w.rows(), old_cols + 1);
    for (int q = 0; q < old_cols; ++q) {
      const int to = index[target[kf.visible[q]]];
      if (column_of[to] < 0) {
        column_of[to] = static_cast<int>(visible.size());
        visible.push_back(to);
      }
      w.col(column_of[to]) += kf.w.col(q);
    }
    const int cols = static_cast<int>(visible.size());
    Eigen::MatrixXd merged(kf.w.rows(), cols + 1);
    merged.leftCols(cols) = w.leftCols(cols);
    merged.col(cols) = kf.w.col(old_cols);
    kf.w = std::move(merged);
    kf.visible = std::move(visible);
  }
  landmarks_ = std::move(kept);
  UpdateClassPosteriors();
}

SemanticSlamResults SemanticSlam::Solve(size_t window) {
  if (keyframes_.empty()) return Results();
  last_converged_ = false;
  last_iterations_ = 0;
  if (params_.method == Method::kHard) {
    last_cost_ = MStep();
    UpdateClassPosteriors();
    MergeLandmarks();
    last_iterations_ = 1;
    last_converged_ = true;
    return Results();
  }
  const size_t first = window == 0 || window >= keyframes_.size() ? 0 : keyframes_.size() - window;
  for (int it = 1; it <= params_.max_em_iterations; ++it) {
    last_iterations_ = it;
    // E step (Eq. 6) on the window, then the M step (Eq. 7) on everything.
    double weight_change = 0.0;
    for (size_t t = first; t < keyframes_.size(); ++t) {
      Keyframe& kf = keyframes_[t];
      const size_t n = kf.detections.size();
      Eigen::MatrixXd before = Eigen::MatrixXd::Zero(n, landmarks_.size() + 1);
      for (size_t q = 0; q < kf.visible.size(); ++q) before.col(kf.visible[q]) = kf.w.col(q);
      if (n > 0) before.col(landmarks_.size()) = kf.w.col(kf.visible.size());
      EStep(t);
      Eigen::MatrixXd after = Eigen::MatrixXd::Zero(n, landmarks_.size() + 1);
      for (size_t q = 0; q < kf.visible.size(); ++q) after.col(kf.visible[q]) = kf.w.col(q);
      if (n > 0) after.col(landmarks_.size()) = kf.w.col(kf.visible.size());
      if (n > 0) weight_change = std::max(weight_change, (after - before).cwiseAbs().maxCoeff());
    }
    UpdateClassPosteriors();
    std::vector<Eigen::Vector3d> before_points;
    std::vector<Eigen::Vector3d> before_poses;
    for (const auto& l : landmarks_) before_points.push_back(l.position);
    for (const auto& kf : keyframes_) before_poses.push_back(kf.T_world_robot.t);
    last_cost_ = MStep();
    MergeLandmarks();
    // A merge changes the weights: not converged this round.
    if (landmarks_.size() != before_points.size()) {
      weight_change = std::numeric_limits<double>::infinity();
      before_points.clear();
      for (const auto& l : landmarks_) before_points.push_back(l.position);
    }
    double moved = 0.0;
    for (size_t j = 0; j < landmarks_.size(); ++j) {
      moved = std::max(moved, (landmarks_[j].position - before_points[j]).norm());
    }
    for (size_t t = 0; t < keyframes_.size(); ++t) {
      moved = std::max(moved, (keyframes_[t].T_world_robot.t - before_poses[t]).norm());
    }
    if (weight_change < params_.weight_tolerance && moved < params_.state_tolerance_m) {
      last_converged_ = true;
      break;
    }
  }
  return Results();
}

SemanticSlamResults SemanticSlam::Results() const {
  SemanticSlamResults r;
  for (const auto& kf : keyframes_) r.poses.push_back(kf.T_world_robot);
  for (const auto& l : landmarks_) {
    LandmarkEstimate e;
    e.position = l.position;
    e.class_posterior = Softmax(l.class_log_posterior);
    e.class_posterior.maxCoeff(&e.class_id);
    r.landmarks.push_back(std::move(e));
  }
  for (const auto& kf : keyframes_) {
    std::vector<int> best(kf.detections.size(), -1), best_landmark(kf.detections.size(), -1);
    std::vector<double> best_weight(kf.detections.size(), 0.0);
    for (size_t k = 0; k < kf.detections.size(); ++k) {
      int col = 0;
      kf.w.row(k).maxCoeff(&col);
      if (col < static_cast<int>(kf.visible.size())) best[k] = kf.visible[col];
      for (size_t q = 0; q < kf.visible.size(); ++q) {
        if (kf.w(k, q) > best_weight[k]) {
          best_weight[k] = kf.w(k, q);
          best_landmark[k] = kf.visible[q];
        }
      }
      for (size_t q = 0; q < kf.visible.size(); ++q) {
        r.landmarks[kf.visible[q]].support += kf.w(k, q);
      }
      if (best[k] >= 0) ++r.landmarks[best[k]].detections;
    }
    r.most_likely.push_back(std::move(best));
    r.best_landmark.push_back(std::move(best_landmark));
    r.best_landmark_weight.push_back(std::move(best_weight));
  }
  r.em_iterations = last_iterations_;
  r.converged = last_converged_;
  r.e_steps = e_steps_;
  r.approximate_e_steps = approximate_e_steps_;
  r.cost = last_cost_;
  return r;
}

}  // namespace rendezvous::association
