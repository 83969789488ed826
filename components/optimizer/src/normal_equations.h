// Block-wise assembly of the Gauss-Newton normal equations of a pose graph, shared by the
// centralized solver and the marginal covariances.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "block_matrix.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/optimizer/linearization.h"

namespace rendezvous::optimizer {

// Assembles the Gauss-Newton H = J^T J and g = J^T r of the whitened residuals at `poses`;
// returns the cost |r|^2.
template <int M, typename LinearizeFn>
inline double AssembleFixed(LinearizeFn linearize, const PoseGraph& graph,
                            const std::vector<std::pair<int, int>>& ends,
                            const std::vector<int>& block, const std::vector<Pose3>& poses,
                            BlockSymmetricMatrix* h, Eigen::VectorXd* g) {
  h->SetZero();
  g->setZero();
  FactorLinearization<M> lin;
  double cost = 0.0;
  for (size_t k = 0; k < ends.size(); ++k) {
    const auto [i, j] = ends[k];
    linearize(graph.factors()[k], poses[i], poses[j], &lin);
    cost += lin.r.squaredNorm();
    const int bi = block[i], bj = block[j];
    if (bi >= 0) {
      h->AddDiagonal(bi, (lin.J_i.transpose() * lin.J_i).eval());
      g->segment<6>(6 * bi) += lin.J_i.transpose() * lin.r;
    }
    if (bj >= 0) {
      h->AddDiagonal(bj, (lin.J_j.transpose() * lin.J_j).eval());
      g->segment<6>(6 * bj) += lin.J_j.transpose() * lin.r;
    }
    if (bi >= 0 && bj >= 0 && bi != bj) {
      h->AddOffDiagonal(bi, bj, (lin.J_i.transpose() * lin.J_j).eval());
    }
  }
  return cost;
}

}  // namespace rendezvous::optimizer
