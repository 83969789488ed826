#include "rendezvous/interfaces/so3.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace rendezvous::so3 {

Matrix3 Hat(const Vector3& w) {
  Matrix3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

Vector3 Vee(const Matrix3& m) {
  return 0.5 * Vector3(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

Matrix3 Exp(const Vector3& w) {
  const double theta2 = w.squaredNorm();
  const Matrix3 W = Hat(w);
  double a, b;  // R = I + a W + b W^2
  if (theta2 < 1e-10) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Matrix3::Identity() + a * W + b * W * W;
}

Vector3 Log(const Matrix3& R) {
  const double cos_theta = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const Vector3 v = Vee(R);  // = sin(theta) * axis
  const double sin_theta = v.norm();
  if (cos_theta > 0.0) {
    // Away from pi: theta = atan2(sin, cos) is well conditioned.
    const double theta = std::atan2(sin_theta, cos_theta);
    if (sin_theta < 1e-12) return v * (1.0 + sin_theta * sin_theta / 6.0);
    return v * (theta / sin_theta);
  }
  // Near pi: recover the axis from the symmetric part, R + R^T = 2 cos I + 2 (1 - cos) a a^T.
  const double theta = std::atan2(sin_theta, cos_theta);
  const Matrix3 S = 0.5 * (R + R.transpose()) - cos_theta * Matrix3::Identity();
  int k;
  S.diagonal().maxCoeff(&k);
  Vector3 axis = S.col(k) / std::sqrt(std::max(S(k, k), 1e-300));
  axis.normalize();
  if (axis.dot(v) < 0) axis = -axis;  // sign from the antisymmetric part
  return theta * axis;
}

Matrix3 RightJacobian(const Vector3& w) {
  const double theta2 = w.squaredNorm();
  const Matrix3 W = Hat(w);
  if (theta2 < 1e-10) return Matrix3::Identity() - 0.5 * W + W * W / 6.0;
  const double theta = std::sqrt(theta2);
  return Matrix3::Identity() - (1.0 - std::cos(theta)) / theta2 * W +
         (theta - std::sin(theta)) / (theta2 * theta) * W * W;
}

Matrix3 RightJacobianInverse(const Vector3& w) {
  const double theta2 = w.squaredNorm();
  const Matrix3 W = Hat(w);
  if (theta2 < 1e-10) return Matrix3::Identity() + 0.5 * W + W * W / 12.0;
  const double theta = std::sqrt(theta2);
  const double c = 1.0 / theta2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Matrix3::Identity() + 0.5 * W + c * W * W;
}

Matrix3 Project(const Matrix3& m) {
  Eigen::JacobiSVD<Matrix3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 d = Matrix3::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

double OrthonormalityError(const Matrix3& R) {
  const double ortho = (R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff();
  return std::max(ortho, std::abs(R.determinant() - 1.0));
}

}  // namespace rendezvous::so3
