// Chordal relaxation initialisation (Carlone et al. ICRA 2015 Sec. IV; Choudhary et al. IJRR
// 2017 Eq. 9 for rotations, Eq. 10 for translations).
#include <stdexcept>

#include "block_matrix.h"
#include "graph_indexing.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/centralized_solver.h"

namespace rendezvous::optimizer {

using Eigen::Matrix3d;

namespace {

// Solves the SPD system with the anchor's contribution already moved to the right side.
Eigen::MatrixXd SolveSpd(const BlockSymmetricMatrix& h, const Eigen::MatrixXd& b,
                         const char* what) {
  SparseCholesky cholesky;
  cholesky.Analyze(h.csc());
  if (!cholesky.Factorize(h.csc())) {
    throw ProblemError(std::string("chordal initialisation: the ") + what +
                       " system is not positive definite (zero weights?)");
  }
  return cholesky.Solve(b);
}

}  // namespace

std::vector<Pose3> ChordalInitialization(const PoseGraph& graph, const ChordalParams& params) {
  const size_t n = graph.NumVariables();
  if (n == 0) return {};
  if (params.anchor >= n) {
    throw ConfigError("anchor", "index " + std::to_string(params.anchor) + " out of range for " +
                                    std::to_string(n) + " variables");
  }
  const auto ends = FactorEndpoints(graph);
  RequireConnected(graph, ends);
  const Pose3 anchor_pose =
      graph.HasEstimate(params.anchor) ? graph.Estimate(params.anchor) : Pose3();
  std::vector<Pose3> poses(n);
  poses[params.anchor] = anchor_pose;
  if (n == 1) return poses;
  const auto block = FreeBlockIndex(n, params.anchor);
  const auto couplings = FreeCouplings(ends, block);
  const int m = static_cast<int>(n) - 1;

  // Rotations. Row r of R_j - R_i R_ij = 0 reads x_j - R_ij^T x_i = 0 with x = R[r,:]^T, so the
  // 9n unknowns split into three problems with one 3x3-block matrix and three right sides.
  BlockSymmetricMatrix hr(m, 3, couplings);
  Eigen::MatrixXd br = Eigen::MatrixXd::Zero(3 * m, 3);
  const Matrix3d Ra_rows = anchor_pose.R.transpose();  // column r = x_anchor for row r
  for (size_t k = 0; k < ends.size(); ++k) {
    const auto& f = graph.factors()[k];
    const auto [i, j] = ends[k];
    const int bi = block[i], bj = block[j];
    const double w = f.kappa;
    const Matrix3d& Rij = f.T_from_to.R;
    // Residual x_j - R_ij^T x_i: Jacobian blocks A_j = I, A_i = -R_ij^T.
    if (bi >= 0) hr.AddDiagonal(bi, w * Matrix3d::Identity());
    if (bj >= 0) hr.AddDiagonal(bj, w * Matrix3d::Identity());
    if (bi >= 0 && bj >= 0) {
      hr.AddOffDiagonal(bi, bj, -w * Rij);
    } else if (bi >= 0) {  // j is the anchor: -A_i^T A_j x_j moves to the right side
      br.middleRows<3>(3 * bi) += w * Rij * Ra_rows;
    } else if (bj >= 0) {  // i is the anchor
      br.middleRows<3>(3 * bj) += w * Rij.transpose() * Ra_rows;
    }
  }
  const Eigen::MatrixXd xr = SolveSpd(hr, br, "rotation");
  for (size_t v = 0; v < n; ++v) {
    if (block[v] < 0) continue;
    // Column r of the solution block is row r of the relaxed rotation.
    poses[v].R = so3::Project(xr.middleRows<3>(3 * block[v]).transpose());
  }

  // Translations: t_j - t_i = R_i t_ij, a weighted graph Laplacian with three right sides.
  BlockSymmetricMatrix ht(m, 1, couplings);
  Eigen::MatrixXd bt = Eigen::MatrixXd::Zero(m, 3);
  for (size_t k = 0; k < ends.size(); ++k) {
    const auto& f = graph.factors()[k];
    const auto [i, j] = ends[k];
    const int bi = block[i], bj = block[j];
    const double w = f.tau;
    const Eigen::RowVector3d d = (poses[i].R * f.T_from_to.t).transpose();
    if (bi >= 0) {
      ht.AddDiagonal(bi, Eigen::Matrix<double, 1, 1>(w));
      bt.row(bi) -= w * d;
    }
    if (bj >= 0) {
      ht.AddDiagonal(bj, Eigen::Matrix<double, 1, 1>(w));
      bt.row(bj) += w * d;
    }
    if (bi >= 0 && bj >= 0) {
      ht.AddOffDiagonal(bi, bj, Eigen::Matrix<double, 1, 1>(-w));
    } else if (bi >= 0) {
      bt.row(bi) += w * anchor_pose.t.transpose();
    } else if (bj >= 0) {
      bt.row(bj) += w * anchor_pose.t.transpose();
    }
  }
  const Eigen::MatrixXd xt = SolveSpd(ht, bt, "translation");
  for (size_t v = 0; v < n; ++v) {
    if (block[v] >= 0) poses[v].t = xt.row(block[v]).transpose();
  }
  return poses;
}

}  // namespace rendezvous::optimizer
