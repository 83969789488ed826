// Condensed measurements (Lazaro et al., IROS 2013): marginals by CHOLMOD, projected through the
// relative-pose measurement function.
#include "rendezvous/optimizer/condensed.h"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <string>
#include <unordered_set>

#include "block_matrix.h"
#include "graph_indexing.h"
#include "normal_equations.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/linearization.h"
#include "sparse_cholesky.h"

namespace rendezvous::optimizer {

namespace {

Eigen::Matrix3d Cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

struct MarginalCovariances::Impl {
  std::vector<int> block;  // free block of each variable, -1 for the anchor
  int free_blocks = 0;
  std::unique_ptr<BlockSymmetricMatrix> h;
  SparseCholesky cholesky;
};

MarginalCovariances::MarginalCovariances(const PoseGraph& graph, const std::vector<Pose3>& poses,
                                         size_t anchor)
    : impl_(new Impl) {
  std::unique_ptr<Impl> guard(impl_);
  const size_t n = graph.NumVariables();
  if (poses.size() != n) {
    throw ValueError("MarginalCovariances: " + std::to_string(poses.size()) + " estimates for " +
                     std::to_string(n) + " variables");
  }
  if (anchor >= n)
    throw ValueError("MarginalCovariances: anchor " + std::to_string(anchor) + " of " +
                     std::to_string(n) + " variables");
  const auto ends = FactorEndpoints(graph);
  if (n > 1) RequireConnected(graph, ends);
  impl_->block = FreeBlockIndex(n, anchor);
  impl_->free_blocks = static_cast<int>(n) - 1;
  if (impl_->free_blocks > 0) {
    impl_->h = std::make_unique<BlockSymmetricMatrix>(impl_->free_blocks, 6,
                                                      FreeCouplings(ends, impl_->block));
    Eigen::VectorXd g(6 * impl_->free_blocks);
    AssembleFixed<6>(LinearizeGeodesic, graph, ends, impl_->block, poses, impl_->h.get(), &g);
    impl_->cholesky.Analyze(impl_->h->csc());
    if (!impl_->cholesky.Factorize(impl_->h->csc())) {
      throw ProblemError(
          "MarginalCovariances: the information matrix is not positive definite "
          "(a variable is unconstrained in some direction)");
    }
  }
  guard.release();
}

MarginalCovariances::~MarginalCovariances() { delete impl_; }

Eigen::MatrixXd MarginalCovariances::Joint(const std::vector<size_t>& variables) const {
  const int k = static_cast<int>(variables.size());
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(6 * k, 6 * k);
  std::vector<int> free;  // position in `variables` of each non-anchor request
  for (int a = 0; a < k; ++a) {
    if (variables[a] >= impl_->block.size()) {
      throw ValueError("MarginalCovariances::Joint: variable " + std::to_string(variables[a]) +
                       " of " + std::to_string(impl_->block.size()));
    }
    if (impl_->block[variables[a]] >= 0) free.push_back(a);
  }
  if (free.empty()) return out;
  // Columns of H^-1 for the requested blocks only: H X = E with E the matching unit columns.
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(6 * impl_->free_blocks, 6 * free.size());
  for (size_t c = 0; c < free.size(); ++c) {
    const int b = impl_->block[variables[free[c]]];
    e.block<6, 6>(6 * b, 6 * c).setIdentity();
  }
  const Eigen::MatrixXd x = impl_->cholesky.Solve(e);
  for (size_t r = 0; r < free.size(); ++r) {
    const int b = impl_->block[variables[free[r]]];
    for (size_t c = 0; c < free.size(); ++c) {
      out.block<6, 6>(6 * free[r], 6 * free[c]) = x.block<6, 6>(6 * b, 6 * c);
    }
  }
  return out;
}

Eigen::Matrix<double, 6, 12> RelativePoseJacobian(const Pose3& x_g, const Pose3& x_i) {
  // z = x_g^-1 x_i: t_z = R_g^T (t_i - t_g), R_z = R_g^T R_i. With t <- t + dt, R <- R Exp(dth):
  // d t_z = -R_g^T dt_g + [t_z]x dth_g + R_g^T dt_i and Log(R_z^T R_z(x)) = -R_z^T dth_g + dth_i;
  // the translation error is rotated into the factor's frame by R_z^T (R_z^T R_g^T = R_i^T).
  const Eigen::Matrix3d Rz = x_g.R.transpose() * x_i.R;
  const Eigen::Vector3d tz = x_g.R.transpose() * (x_i.t - x_g.t);
  Eigen::Matrix<double, 6, 12> j = Eigen::Matrix<double, 6, 12>::Zero();
  j.block<3, 3>(0, 0) = -x_i.R.transpose();
  j.block<3, 3>(0, 3) = Rz.transpose() * Cross(tz);
  j.block<3, 3>(3, 3) = -Rz.transpose();
  j.block<3, 3>(0, 6) = x_i.R.transpose();
  j.block<3, 3>(3, 9) = Eigen::Matrix3d::Identity();
  return j;
}

CondensedGraph Condense(uint32_t robot, const PoseGraph& own, const std::vector<Pose3>& estimate,
                        const std::vector<Key>& matched) {
  CondensedGraph out;
  out.robot = robot;
  std::vector<size_t> nodes;
  std::unordered_set<size_t> seen;
  for (const Key& key : matched) {
    if (!own.HasVariable(key)) {
      throw ValueError("Condense: matched node " + key.ToString() + " is not in robot " +
                       std::to_string(robot) + "'s own graph");
    }
    const size_t i = own.IndexOf(key);
    if (seen.insert(i).second) nodes.push_back(i);
  }
  if (nodes.empty()) return out;
  out.gauge = own.KeyAt(nodes[0]);
  if (nodes.size() == 1) return out;
  const MarginalCovariances marginals(own, estimate, 0);
  const Eigen::MatrixXd joint = marginals.Joint(nodes);  // one solve for every matched node
  const Pose3& x_g = estimate[nodes[0]];
  for (size_t a = 1; a < nodes.size(); ++a) {
    const Pose3& x_i = estimate[nodes[a]];
    Eigen::Matrix<double, 12, 12> sigma_gi;
    sigma_gi.block<6, 6>(0, 0) = joint.block<6, 6>(0, 0);
    sigma_gi.block<6, 6>(0, 6) = joint.block<6, 6>(0, 6 * a);
    sigma_gi.block<6, 6>(6, 0) = joint.block<6, 6>(6 * a, 0);
    sigma_gi.block<6, 6>(6, 6) = joint.block<6, 6>(6 * a, 6 * a);
    const Eigen::Matrix<double, 6, 12> j = RelativePoseJacobian(x_g, x_i);
    Matrix6 sigma_z = j * sigma_gi * j.transpose();
    sigma_z = 0.5 * (sigma_z + sigma_z.transpose()).eval();
    RelativePoseFactor f;
    f.from = out.gauge;
    f.to = own.KeyAt(nodes[a]);
    f.T_from_to = x_g.Inverse() * x_i;
    const Eigen::LDLT<Matrix6> ldlt(sigma_z);
    Matrix6 info = ldlt.solve(Matrix6::Identity());
    info = 0.5 * (info + info.transpose()).eval();
    if (ldlt.info() != Eigen::Success || !info.allFinite()) {
      throw ProblemError("Condense: the marginal covariance of " + f.from.ToString() + " -> " +
                         f.to.ToString() + " is singular");
    }
    f.information = info;
    f.planar = own.IsPlanar();
    f.ComputeIsotropicWeights();
    out.factors.push_back(f);
  }
  return out;
}

}  // namespace rendezvous::optimizer
