#include "rendezvous/interfaces/se3.h"

#include <Eigen/SVD>
#include <cmath>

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

}  // namespace se3
Pose3 se3::FitRigid(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& q) {
  Eigen::Vector3d mp = Eigen::Vector3d::Zero(), mq = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < p.size(); ++i) {
    mp += p[i];
    mq += q[i];
  }
  mp /= static_cast<double>(p.size());
  mq /= static_cast<double>(q.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < p.size(); ++i) H += (p[i] - mp) * (q[i] - mq).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  return Pose3(R, mq - R * mp);
}

}  // namespace rendezvous
