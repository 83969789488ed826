// SE(3) poses: compose, inverse, exp/log with Jacobians. T_a_b maps points in frame b to frame a.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "rendezvous/interfaces/so3.h"

namespace rendezvous {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

/// A rigid transform T_a_b = (R_a_b, t_a_b): p_a = R p_b + t. Tangent vectors are ordered
/// (translation, rotation), matching g2o's information ordering x y z rx ry rz.
struct Pose3 {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  Pose3() = default;
  Pose3(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
      : R(rotation), t(translation) {}
  static Pose3 FromQuaternion(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
    return Pose3(q.normalized().toRotationMatrix(), t);
  }
  /// Planar pose (x, y, theta) lifted to 3D: rotation about z.
  static Pose3 FromPlanar(double x, double y, double theta);

  Pose3 operator*(const Pose3& other) const { return Pose3(R * other.R, R * other.t + t); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return R * p + t; }
  Pose3 Inverse() const { return Pose3(R.transpose(), -(R.transpose() * t)); }
  Eigen::Quaterniond Quaternion() const { return Eigen::Quaterniond(R); }
  /// Yaw of the rotation (for planar output).
  double Yaw() const;
  Eigen::Matrix4d Matrix() const;
};

namespace se3 {
/// Exponential map of xi = (rho, phi): rotation Exp(phi), translation V(phi) rho.
Pose3 Exp(const Vector6& xi);
/// Inverse of Exp.
Vector6 Log(const Pose3& T);
/// Adjoint: T Exp(xi) T^-1 = Exp(Ad(T) xi).
Matrix6 Adjoint(const Pose3& T);
/// The least-squares transform q_i ~ scale * R p_i + t of FitRigid. T_q_p maps points of p's
/// frame into q's: q = scale * (T_q_p.R p) + T_q_p.t.
struct RigidFit {
  Pose3 T_q_p;
  double scale = 1.0;  ///< 1 unless estimated
  /// False when the rotation is not determined by the points: p or q collinear or coincident
  /// (rank of the cross-covariance below 2, Umeyama Sec. III). T_q_p is then one minimiser
  /// among many (any extra rotation about the points' line fits as well).
  bool unique = true;
};

/// Least-squares rigid motion (or similarity, with_scale) minimising
/// sum_i |q_i - (s R p_i + t)|^2 with det R = +1: Umeyama, "Least-squares estimation of
/// transformation parameters between two point patterns", PAMI 1991, Eqs. 40-42 (a
/// reflection is never returned, Eq. 43), computed by Eigen::umeyama. Throws ProblemError
/// when p and q differ in size or hold fewer than 3 points.
RigidFit FitRigid(const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& q, bool with_scale = false);
/// As above, for points held in vectors.
RigidFit FitRigid(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& q,
                  bool with_scale = false);
}  // namespace se3

}  // namespace rendezvous
