#include "rendezvous/interfaces/se3.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous {

Pose3 Pose3::FromPlanar(double x, double y, double theta) {
  return Pose3(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
               Eigen::Vector3d(x, y, 0.0));
}

double Pose3::Yaw() const { return std::atan2(R(1, 0), R(0, 0)); }

Eigen::Matrix4d Pose3::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = R;
  m.topRightCorner<3, 1>() = t;
  return m;
}

namespace se3 {
namespace {
// V(phi) = Jl(phi) = Jr(-phi): translation part of the SE(3) exponential.
Eigen::Matrix3d LeftJacobian(const Eigen::Vector3d& phi) { return so3::RightJacobian(-phi); }
}  // namespace

Pose3 Exp(const Vector6& xi) {
  const Eigen::Vector3d rho = xi.head<3>(), phi = xi.tail<3>();
  return Pose3(so3::Exp(phi), LeftJacobian(phi) * rho);
}

Vector6 Log(const Pose3& T) {
  const Eigen::Vector3d phi = so3::Log(T.R);
  Vector6 xi;
  xi.head<3>() = LeftJacobian(phi).inverse() * T.t;
  xi.tail<3>() = phi;
  return xi;
}

Matrix6 Adjoint(const Pose3& T) {
  Matrix6 ad = Matrix6::Zero();
  ad.topLeftCorner<3, 3>() = T.R;
  ad.topRightCorner<3, 3>() = so3::Hat(T.t) * T.R;
  ad.bottomRightCorner<3, 3>() = T.R;
  return ad;
}

RigidFit FitRigid(const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& q, bool with_scale) {
  if (p.cols() != q.cols()) {
    throw ProblemError("FitRigid: " + std::to_string(p.cols()) + " points paired with " +
                       std::to_string(q.cols()));
  }
  const Eigen::Index n = p.cols();
  if (n < 3) {
    throw ProblemError("FitRigid needs at least 3 point pairs, got " + std::to_string(n));
  }
  const Eigen::Matrix4d T = Eigen::umeyama(p, q, with_scale);
  RigidFit fit;
  fit.scale = with_scale ? T.topLeftCorner<3, 3>().col(0).norm() : 1.0;
  fit.T_q_p = Pose3(T.topLeftCorner<3, 3>() / fit.scale, T.topRightCorner<3, 1>());
  // Umeyama Sec. III: the rotation is unique iff rank(Sigma_pq) >= m - 1 = 2 (m = 3).
  const Eigen::Matrix3Xd p0 = p.colwise() - p.rowwise().mean();
  const Eigen::Matrix3Xd q0 = q.colwise() - q.rowwise().mean();
  const Eigen::Vector3d d = Eigen::JacobiSVD<Eigen::Matrix3d>(q0 * p0.transpose()).singularValues();
  fit.unique = d(1) > 1e-12 * d(0);
  return fit;
}

RigidFit FitRigid(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& q,
                  bool with_scale) {
  const auto matrix = [](const std::vector<Eigen::Vector3d>& v) {
    Eigen::Matrix3Xd m(3, static_cast<Eigen::Index>(v.size()));
    for (size_t i = 0; i < v.size(); ++i) m.col(static_cast<Eigen::Index>(i)) = v[i];
    return m;
  };
  return FitRigid(matrix(p), matrix(q), with_scale);
}

}  // namespace se3
}  // namespace rendezvous
