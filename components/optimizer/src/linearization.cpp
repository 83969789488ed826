#include "rendezvous/optimizer/linearization.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace rendezvous::optimizer {

using Eigen::Matrix3d;
using Eigen::Vector3d;

int ResidualDim(Objective objective) { return objective == Objective::kChordal ? 12 : 6; }

Pose3 Retract(const Pose3& pose, const Vector6& delta) {
  return Pose3(pose.R * so3::Exp(delta.tail<3>()), pose.t + delta.head<3>());
}

namespace {

// vec() stacks columns, as Eigen's column-major storage does.
void ChordalResidual(const RelativePoseFactor& f, const Pose3& a, const Pose3& b,
                     Eigen::VectorXd* r) {
  const double sk = std::sqrt(f.kappa), st = std::sqrt(f.tau);
  const Matrix3d dR = b.R - a.R * f.T_from_to.R;
  r->resize(12);
  r->head<9>() = sk * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dR.data());
  r->tail<3>() = st * (b.t - a.t - a.R * f.T_from_to.t);
}

// Geodesic error e (unwhitened) and rotation error vector.
Vector6 GeodesicError(const RelativePoseFactor& f, const Pose3& a, const Pose3& b) {
  const Matrix3d& Rij = f.T_from_to.R;
  Vector6 e;
  e.head<3>() = Rij.transpose() * (a.R.transpose() * (b.t - a.t) - f.T_from_to.t);
  e.tail<3>() = so3::Log(Rij.transpose() * a.R.transpose() * b.R);
  return e;
}

Matrix6 SqrtInformationTransposed(const Matrix6& omega) {
  Eigen::LLT<Matrix6> llt(omega);
  return llt.matrixL().transpose();  // Omega = L L^T, |L^T e|^2 = e^T Omega e
}

}  // namespace

Eigen::VectorXd Residual(Objective objective, const RelativePoseFactor& f, const Pose3& a,
                         const Pose3& b) {
  Eigen::VectorXd r;
  if (objective == Objective::kChordal) {
    ChordalResidual(f, a, b, &r);
  } else {
    r = SqrtInformationTransposed(f.information) * GeodesicError(f, a, b);
  }
  return r;
}

double FactorCost(Objective objective, const RelativePoseFactor& f, const Pose3& a,
                  const Pose3& b) {
  if (objective == Objective::kChordal) {
    return f.kappa * (b.R - a.R * f.T_from_to.R).squaredNorm() +
           f.tau * (b.t - a.t - a.R * f.T_from_to.t).squaredNorm();
  }
  const Vector6 e = GeodesicError(f, a, b);
  return e.dot(f.information * e);
}

void LinearizeChordal(const RelativePoseFactor& f, const Pose3& a, const Pose3& b,
                      FactorLinearization<12>* out) {
  const Matrix3d& Rij = f.T_from_to.R;
  const double sk = std::sqrt(f.kappa), st = std::sqrt(f.tau);
  const Matrix3d dR = b.R - a.R * Rij;
  out->r.head<9>() = sk * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dR.data());
  out->r.tail<3>() = st * (b.t - a.t - a.R * f.T_from_to.t);
  out->J_i.setZero();
  out->J_j.setZero();
  for (int k = 0; k < 3; ++k) {
    const Matrix3d Ek = so3::Hat(Vector3d::Unit(k));
    // d(R_j)/dtheta_j,k = R_j [e_k]x ; d(R_i R_ij)/dtheta_i,k = R_i [e_k]x R_ij.
    const Matrix3d dj = sk * b.R * Ek;
    const Matrix3d di = -sk * a.R * Ek * Rij;
    out->J_j.block<9, 1>(0, 3 + k) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dj.data());
    out->J_i.block<9, 1>(0, 3 + k) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(di.data());
  }
  out->J_j.block<3, 3>(9, 0) = st * Matrix3d::Identity();
  out->J_i.block<3, 3>(9, 0) = -st * Matrix3d::Identity();
  // -R_i [d]x t_ij = R_i [t_ij]x d.
  out->J_i.block<3, 3>(9, 3) = st * a.R * so3::Hat(f.T_from_to.t);
}

void LinearizeGeodesic(const RelativePoseFactor& f, const Pose3& a, const Pose3& b,
                       FactorLinearization<6>* out) {
  const Matrix3d& Rij = f.T_from_to.R;
  const Vector6 e = GeodesicError(f, a, b);
  const Matrix3d JrInv = so3::RightJacobianInverse(e.tail<3>());
  Matrix6 Ji = Matrix6::Zero(), Jj = Matrix6::Zero();
  const Matrix3d RijT_RiT = Rij.transpose() * a.R.transpose();
  Jj.block<3, 3>(0, 0) = RijT_RiT;
  Ji.block<3, 3>(0, 0) = -RijT_RiT;
  Ji.block<3, 3>(0, 3) = Rij.transpose() * so3::Hat(a.R.transpose() * (b.t - a.t));
  Jj.block<3, 3>(3, 3) = JrInv;
  Ji.block<3, 3>(3, 3) = -JrInv * b.R.transpose() * a.R;
  const Matrix6 Lt = SqrtInformationTransposed(f.information);
  out->r = Lt * e;
  out->J_i = Lt * Ji;
  out->J_j = Lt * Jj;
}

void Linearize(Objective objective, const RelativePoseFactor& f, const Pose3& a, const Pose3& b,
               Eigen::VectorXd* r, Eigen::MatrixXd* J_i, Eigen::MatrixXd* J_j) {
  if (objective == Objective::kChordal) {
    FactorLinearization<12> lin;
    LinearizeChordal(f, a, b, &lin);
    *r = lin.r;
    *J_i = lin.J_i;
    *J_j = lin.J_j;
  } else {
    FactorLinearization<6> lin;
    LinearizeGeodesic(f, a, b, &lin);
    *r = lin.r;
    *J_i = lin.J_i;
    *J_j = lin.J_j;
  }
}

void AccumulateChordalRotationGradient(const RelativePoseFactor& f, const Pose3& a, const Pose3& b,
                                       Matrix3d* E_i, Matrix3d* E_j) {
  const Matrix3d dR = b.R - a.R * f.T_from_to.R;
  const Vector3d dt = b.t - a.t - a.R * f.T_from_to.t;
  *E_j += f.kappa * dR;
  *E_i -= f.kappa * dR * f.T_from_to.R.transpose() + f.tau * dt * f.T_from_to.t.transpose();
}

Matrix3d ChordalCurvature(const Matrix3d& R, const Matrix3d& E) {
  const Matrix3d M = R.transpose() * E;
  return 0.5 * (M + M.transpose()) - M.trace() * Matrix3d::Identity();
}

}  // namespace rendezvous::optimizer
