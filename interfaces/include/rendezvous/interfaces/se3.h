// SE(3) poses: compose, inverse, exp/log with Jacobians. T_a_b maps points in frame b to frame a.
#pragma once

#include <Eigen/Core>
#include <vector>
#include <Eigen/Geometry>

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
/// Least-squares rigid motion T with q_i ~ T p_i (Horn 1987 / Kabsch via SVD, det +1). Needs
/// p.size() == q.size() >= 3 points that are not collinear for a unique answer.
Pose3 FitRigid(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& q);
}  // namespace se3

}  // namespace rendezvous
