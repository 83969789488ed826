// Whitened residuals and Jacobians of a relative-pose factor for both objectives. Tangent of a
// pose is (dt, dtheta) with the retraction t <- t + dt, R <- R Exp(dtheta).
#pragma once

#include <Eigen/Core>

#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/optimizer/objective.h"

namespace rendezvous::optimizer {

/// Residual dimension of the objective: 12 for chordal (9 rotation + 3 translation), 6 for
/// geodesic.
int ResidualDim(Objective objective);

/// Whitened residual r (cost of the factor = |r|^2) and Jacobians wrt the tangents of the
/// `from` (i) and `to` (j) poses. Buffers are resized to ResidualDim x 6.
/// Chordal (Rosen et al. IJRR 2019 Eq. 11): r = (sqrt(kappa) vec(R_j - R_i R_ij),
///   sqrt(tau) (t_j - t_i - R_i t_ij)).
/// Geodesic: r = L^T e with Omega = L L^T, e = (R_ij^T (R_i^T (t_j - t_i) - t_ij),
///   Log(R_ij^T R_i^T R_j)).
void Linearize(Objective objective, const RelativePoseFactor& factor, const Pose3& pose_i,
               const Pose3& pose_j, Eigen::VectorXd* residual, Eigen::MatrixXd* J_i,
               Eigen::MatrixXd* J_j);

/// Fixed-size linearisation for the solvers' hot loops (no heap allocation).
template <int M>
struct FactorLinearization {
  Eigen::Matrix<double, M, 1> r;
  Eigen::Matrix<double, M, 6> J_i;
  Eigen::Matrix<double, M, 6> J_j;
};
void LinearizeChordal(const RelativePoseFactor& factor, const Pose3& pose_i, const Pose3& pose_j,
                      FactorLinearization<12>* out);
void LinearizeGeodesic(const RelativePoseFactor& factor, const Pose3& pose_i, const Pose3& pose_j,
                       FactorLinearization<6>* out);

/// Second-order term of the chordal objective through the retraction R Exp(d), for Newton's
/// method: with E_i = sum over factors of (dr/dR_i)^* r (the Euclidean gradient of F/2 in R_i),
/// F(R_i Exp(d)) has the extra curvature d^T (sym(R_i^T E_i) - tr(R_i^T E_i) I) d, because
/// Exp(d) = I + [d]x + [d]x^2 / 2 + O(|d|^3) and [d]x^2 = d d^T - |d|^2 I.
/// Adds this factor's contributions to E_i and E_j.
void AccumulateChordalRotationGradient(const RelativePoseFactor& factor, const Pose3& pose_i,
                                       const Pose3& pose_j, Eigen::Matrix3d* E_i,
                                       Eigen::Matrix3d* E_j);
/// The 3x3 curvature block sym(R^T E) - tr(R^T E) I from an accumulated E.
Eigen::Matrix3d ChordalCurvature(const Eigen::Matrix3d& R, const Eigen::Matrix3d& E);

/// Cost |r|^2 of one factor, without Jacobians.
double FactorCost(Objective objective, const RelativePoseFactor& factor, const Pose3& pose_i,
                  const Pose3& pose_j);

/// Residual only.
Eigen::VectorXd Residual(Objective objective, const RelativePoseFactor& factor, const Pose3& pose_i,
                         const Pose3& pose_j);

/// The retraction of the tangent convention above.
Pose3 Retract(const Pose3& pose, const Vector6& delta);

}  // namespace rendezvous::optimizer
