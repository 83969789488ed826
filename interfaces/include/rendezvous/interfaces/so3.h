// SO(3) on Eigen: hat/vee, exp/log with their Jacobians, projection onto the nearest rotation.
#pragma once

#include <Eigen/Core>

namespace rendezvous::so3 {

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;

/// Skew-symmetric matrix with Hat(w) * v = w x v.
Matrix3 Hat(const Vector3& w);
/// Inverse of Hat for a skew-symmetric matrix (takes the antisymmetric part of any matrix).
Vector3 Vee(const Matrix3& m);

/// Rodrigues' formula: rotation by angle |w| about w / |w|.
Matrix3 Exp(const Vector3& w);
/// Rotation vector of R with |w| <= pi; stable near 0 and pi.
Vector3 Log(const Matrix3& R);

/// Right Jacobian Jr(w): Exp(w + d) ~= Exp(w) Exp(Jr(w) d).
Matrix3 RightJacobian(const Vector3& w);
/// Inverse of the right Jacobian: Log(Exp(w) Exp(d)) ~= w + JrInv(w) d.
Matrix3 RightJacobianInverse(const Vector3& w);

/// Nearest rotation (Frobenius norm) to any 3x3 matrix, by SVD with det = +1.
Matrix3 Project(const Matrix3& m);

/// Max-abs deviation of R^T R from I and of det(R) from 1.
double OrthonormalityError(const Matrix3& R);

}  // namespace rendezvous::so3
