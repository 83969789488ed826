// The M step of SemanticSlam (Bowman et al. Eq. 7): Levenberg-Marquardt over keyframe poses and
// landmark positions with the association weights fixed, the normal equations solved by CHOLMOD.
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <utility>

#include "rendezvous/association/semantic_slam.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::association {
namespace {

// Cost of a weighted semantic factor whose landmark falls behind the camera in a trial step:
// large, so Levenberg-Marquardt rejects the step.
constexpr double kBehindCameraCost = 1e6;

using Triplets = std::vector<Eigen::Triplet<double>>;

// Adds J_a^T W J_b (and the transpose block when a != b) at (offset_a, offset_b).
template <typename Ja, typename Jb, typename W>
void AddBlock(Triplets* t, int oa, int ob, const Ja& ja, const W& w, const Jb& jb) {
  const Eigen::MatrixXd block = ja.transpose() * w * jb;
  for (int r = 0; r < block.rows(); ++r) {
    for (int c = 0; c < block.cols(); ++c) {
      t->emplace_back(oa + r, ob + c, block(r, c));
      if (oa != ob) t->emplace_back(ob + c, oa + r, block(r, c));
    }
  }
}

}  // namespace

double SemanticSlam::Evaluate(const std::vector<Pose3>& poses,
                              const std::vector<Eigen::Vector3d>& points, Triplets* h,
                              Eigen::VectorXd* g) const {
  const int np = static_cast<int>(poses.size());
  auto pose_at = [](int i) { return 6 * i; };
  auto point_at = [np](int j) { return 6 * np + 3 * j; };
  double cost = 0.0;
  auto add_gradient = [g](int offset, const Eigen::VectorXd& v) {
    if (g != nullptr) g->segment(offset, v.size()) += v;
  };
  // Gauge: the first pose at its given value.
  {
    const Vector6 e = se3::Log(T_world_first_.Inverse() * poses[0]);
    const double info = 1.0 / (params_.first_pose_sigma * params_.first_pose_sigma);
    cost += info * e.squaredNorm();
    if (h != nullptr) {
      AddBlock(h, 0, 0, Matrix6::Identity(), Matrix6::Identity() * info, Matrix6::Identity());
      add_gradient(0, info * e);
    }
  }
  // Odometry: e = Log(T_ij^-1 T_i^-1 T_j); Jacobians for right perturbations with the inverse
  // right Jacobian of e taken as identity (exact at e = 0): J_i = -Ad(T_j^-1 T_i), J_j = I.
  for (int t = 1; t < np; ++t) {
    const Keyframe& kf = keyframes_[t];
    const Pose3 rel = poses[t - 1].Inverse() * poses[t];
    const Vector6 e = se3::Log(kf.T_prev_this.Inverse() * rel);
    cost += e.dot(kf.information * e);
    if (h != nullptr) {
      const Matrix6 ji = -se3::Adjoint(rel.Inverse());
      const Matrix6 jj = Matrix6::Identity();
      AddBlock(h, pose_at(t - 1), pose_at(t - 1), ji, kf.information, ji);
      AddBlock(h, pose_at(t), pose_at(t), jj, kf.information, jj);
      AddBlock(h, pose_at(t - 1), pose_at(t), ji, kf.information, jj);
      add_gradient(pose_at(t - 1), ji.transpose() * kf.information * e);
      add_gradient(pose_at(t), jj.transpose() * kf.information * e);
    }
  }
  // Semantic factors (Eq. 9-10): w_kj ||z_k - h(x_t, l_j)||^2_R for every visible landmark.
  for (int t = 0; t < np; ++t) {
    const Keyframe& kf = keyframes_[t];
    for (size_t k = 0; k < kf.detections.size(); ++k) {
      const Detection& d = kf.detections[k];
      const Eigen::Matrix2d info = kf.covariance[k].inverse();
      for (size_t q = 0; q < kf.visible.size(); ++q) {
        const double w = kf.w(k, q);
        if (!(w > params_.min_weight)) continue;
        const int j = kf.visible[q];
        if (landmarks_[j].gate_support < params_.min_landmark_support) continue;
        const Prediction pr = Predict(d, camera_, poses[t], points[j]);
        if (!pr.valid) {
          cost += w * kBehindCameraCost;
          continue;
        }
        const Eigen::Vector2d r = Residual(d, pr.h);
        const Eigen::Matrix2d wi = w * info;
        cost += r.dot(wi * r);
        if (h != nullptr) {
          // r = z - h: dr/dx = -J_h.
          const Eigen::Matrix<double, 2, 6> jp = -pr.J_h_pose;
          const Eigen::Matrix<double, 2, 3> jl = -pr.J_h_landmark;
          AddBlock(h, pose_at(t), pose_at(t), jp, wi, jp);
          AddBlock(h, point_at(j), point_at(j), jl, wi, jl);
          AddBlock(h, pose_at(t), point_at(j), jp, wi, jl);
          add_gradient(pose_at(t), jp.transpose() * wi * r);
          add_gradient(point_at(j), jl.transpose() * wi * r);
        }
        if (!HasDepthFactor(d)) continue;
        // The object centre's depth (Detection::depth_sigma_m), weighted like the box centre:
        // our addition for depth cameras, not in Bowman et al. (whose factors are the box
        // centres of Eq. 9-10 alone).
        const DepthPrediction dp = PredictDepth(camera_, poses[t], points[j]);
        if (!dp.valid) {
          cost += w * kBehindCameraCost;
          continue;
        }
        const double rd = d.depth_m - dp.h;
        const double wd = w / (d.depth_sigma_m * d.depth_sigma_m);
        cost += wd * rd * rd;
        if (h != nullptr) {
          const Eigen::Matrix<double, 1, 6> jp = -dp.J_h_pose;
          const Eigen::Matrix<double, 1, 3> jl = -dp.J_h_landmark;
          const Eigen::Matrix<double, 1, 1> wm = Eigen::Matrix<double, 1, 1>::Constant(wd);
          AddBlock(h, pose_at(t), pose_at(t), jp, wm, jp);
          AddBlock(h, point_at(j), point_at(j), jl, wm, jl);
          AddBlock(h, pose_at(t), point_at(j), jp, wm, jl);
          add_gradient(pose_at(t), jp.transpose() * wd * rd);
          add_gradient(point_at(j), jl.transpose() * wd * rd);
        }
      }
    }
  }
  // Landmark priors: weak towards the first estimate; planar landmarks' height at 0.
  const double prior_info = 1.0 / (params_.landmark_prior_sigma_m * params_.landmark_prior_sigma_m);
  const double height_info = 1.0 / (params_.planar_height_sigma_m * params_.planar_height_sigma_m);
  for (size_t j = 0; j < points.size(); ++j) {
    const Landmark& l = landmarks_[j];
    Eigen::Matrix3d info = Eigen::Matrix3d::Identity() * prior_info;
    if (l.planar) info(2, 2) += height_info;
    Eigen::Vector3d e = points[j] - l.prior;
    if (l.planar) {
      // The height prior is on z = 0, the weak one on the first estimate.
      cost += prior_info * e.squaredNorm() + height_info * points[j].z() * points[j].z();
    } else {
      cost += prior_info * e.squaredNorm();
    }
    if (h != nullptr) {
      AddBlock(h, point_at(j), point_at(j), Eigen::Matrix3d::Identity(), info,
               Eigen::Matrix3d::Identity());
      Eigen::Vector3d grad = prior_info * e;
      if (l.planar) grad.z() += height_info * points[j].z();
      add_gradient(point_at(j), grad);
    }
  }
  return cost;
}

double SemanticSlam::MStep() {
  const int np = static_cast<int>(keyframes_.size());
  const int nl = static_cast<int>(landmarks_.size());
  const int dim = 6 * np + 3 * nl;
  std::vector<Pose3> poses(np);
  std::vector<Eigen::Vector3d> points(nl);
  for (int t = 0; t < np; ++t) poses[t] = keyframes_[t].T_world_robot;
  for (int j = 0; j < nl; ++j) points[j] = landmarks_[j].position;
  double cost = Evaluate(poses, points, nullptr, nullptr);
  double lambda = 1e-4;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver;
  for (int it = 0; it < params_.max_solver_iterations; ++it) {
    Triplets triplets;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(dim);
    Evaluate(poses, points, &triplets, &g);
    Eigen::SparseMatrix<double> h(dim, dim);
    h.setFromTriplets(triplets.begin(), triplets.end());
    const Eigen::VectorXd diag = h.diagonal();
    bool accepted = false;
    double step_norm = 0.0;
    for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
      Eigen::SparseMatrix<double> damped = h;
      for (int i = 0; i < dim; ++i) damped.coeffRef(i, i) += lambda * (diag[i] + 1e-9);
      // The pattern can change between iterations (a factor whose landmark fell behind the
      // camera is left out), never between damping attempts.
      if (attempt == 0) solver.analyzePattern(damped);
      solver.factorize(damped);
      if (solver.info() != Eigen::Success) {
        lambda *= 10;
        continue;
      }
      const Eigen::VectorXd delta = solver.solve(-g);
      if (!delta.allFinite()) throw SolverError("semantic SLAM: CHOLMOD gave a non-finite step");
      std::vector<Pose3> trial_poses = poses;
      std::vector<Eigen::Vector3d> trial_points = points;
      for (int t = 0; t < np; ++t) {
        trial_poses[t] = poses[t] * se3::Exp(delta.segment<6>(6 * t));
      }
      for (int j = 0; j < nl; ++j) trial_points[j] += delta.segment<3>(6 * np + 3 * j);
      const double trial = Evaluate(trial_poses, trial_points, nullptr, nullptr);
      if (trial < cost) {
        accepted = true;
        step_norm = delta.lpNorm<Eigen::Infinity>();
        const double decrease = (cost - trial) / std::max(cost, 1e-300);
        poses = std::move(trial_poses);
        points = std::move(trial_points);
        cost = trial;
        lambda = std::max(lambda / 10, 1e-12);
        if (decrease < 1e-10) step_norm = 0.0;
      } else {
        lambda *= 10;
      }
    }
    if (!accepted || step_norm < 1e-2 * params_.state_tolerance_m) break;
  }
  for (int t = 0; t < np; ++t) {
    keyframes_[t].T_world_robot = poses[t];
    keyframes_[t].pose_covariance.setZero();
  }
  for (int j = 0; j < nl; ++j) landmarks_[j].position = points[j];
  return cost;
}

}  // namespace rendezvous::association
