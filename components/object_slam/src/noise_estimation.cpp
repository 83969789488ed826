// Variance component estimation (see noise_estimation.h).
#include "rendezvous/object_slam/noise_estimation.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/linearization.h"

namespace rendezvous::object_slam {

bool NoiseEstimationParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(relative_tolerance > 0)) return fail("relative_tolerance must be > 0");
  if (!(min_redundancy > 0)) return fail("min_redundancy must be > 0");
  if (!(min_scale > 0) || !(max_scale >= min_scale) || !std::isfinite(max_scale))
    return fail("need 0 < min_scale <= max_scale < inf");
  if (max_solver_iterations < 1) return fail("max_solver_iterations must be >= 1");
  return true;
}

RelativePoseFactor ScaleCovariance(const RelativePoseFactor& factor, const ComponentGroups& groups,
                                   const std::vector<double>& scales) {
  Vector6 d_inv = Vector6::Ones();
  for (int a = 0; a < 6; ++a) {
    if (groups[a] >= 0) d_inv(a) = 1.0 / std::sqrt(scales.at(static_cast<size_t>(groups[a])));
  }
  RelativePoseFactor f = factor;
  f.information = d_inv.asDiagonal() * factor.information * d_inv.asDiagonal();
  f.ComputeIsotropicWeights();
  return f;
}

namespace {

struct GroupSums {
  std::vector<double> weighted_squares, redundancy;
  std::vector<size_t> components;
};

std::string FactorName(const RelativePoseFactor& f, size_t k) {
  return "factor " + std::to_string(k) + " (" + f.from.ToString() + " -> " + f.to.ToString() + ")";
}

// The entries of H^-1 on the pattern of the factor of P H P^T = L D L^T (which holds the pattern
// of H: every block the redundancies need), by Takahashi's recurrence (Takahashi, Fagan and Chen
// 1973; Erisman and Tinney 1975): Z = D^-1 L^-1 + (I - L^T) Z gives, from the last column on,
//   Z(i, j) = -sum_{k > j} Z(i, k) L(k, j) for i > j in the pattern of L(:, j),
//   Z(j, j) = 1 / D(j) - sum_{k > j} L(k, j) Z(k, j),
// where the pattern of L is closed under the products needed. O(sum_j nnz(L(:, j))^2).
class SparseInverseSubset {
 public:
  explicit SparseInverseSubset(const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& ldlt)
      : l_(ldlt.matrixL().nestedExpression()), perm_(ldlt.permutationP().indices()) {
    l_.makeCompressed();
    const Eigen::Index n = l_.cols();
    const Eigen::VectorXd d = ldlt.vectorD();
    const int* outer = l_.outerIndexPtr();
    const int* inner = l_.innerIndexPtr();
    const double* value = l_.valuePtr();
    z_.assign(static_cast<size_t>(l_.nonZeros()), 0.0);
    z_diag_.assign(static_cast<size_t>(n), 0.0);
    for (Eigen::Index j = n - 1; j >= 0; --j) {
      for (int p = outer[j]; p < outer[j + 1]; ++p) {
        double sum = 0.0;
        for (int q = outer[j]; q < outer[j + 1]; ++q)
          sum += value[q] * Permuted(inner[p], inner[q]);
        z_[static_cast<size_t>(p)] = -sum;
      }
      double sum = 0.0;
      for (int p = outer[j]; p < outer[j + 1]; ++p) sum += value[p] * z_[static_cast<size_t>(p)];
      z_diag_[static_cast<size_t>(j)] = 1.0 / d(j) - sum;
    }
  }
  /// H^-1 (a, b) in the original order; (a, b) must be in the pattern of H.
  double operator()(Eigen::Index a, Eigen::Index b) const { return Permuted(perm_(a), perm_(b)); }

 private:
  double Permuted(int i, int j) const {
    if (i == j) return z_diag_[static_cast<size_t>(i)];
    if (i < j) std::swap(i, j);
    const int* begin = l_.innerIndexPtr() + l_.outerIndexPtr()[j];
    const int* end = l_.innerIndexPtr() + l_.outerIndexPtr()[j + 1];
    const int* it = std::lower_bound(begin, end, i);
    if (it == end || *it != i)
      throw SolverError("EstimateVarianceScales: covariance entry outside the factor's pattern");
    return z_[static_cast<size_t>(it - l_.innerIndexPtr())];
  }

  Eigen::SparseMatrix<double> l_;  // strictly lower part of the unit L, rows sorted per column
  Eigen::VectorXi perm_;
  std::vector<double> z_, z_diag_;
};

// v^T P v and r_g per group at `poses` (a solution of `graph`), exactly: Sigma_x = H^-1 with
// H = sum J^T P J (Gauss-Newton, variable 0 fixed) from a sparse LDL^T factorisation, and the
// blocks of Sigma_x each factor needs (its two variables and their cross block) from the
// sparse inverse subset.
GroupSums Sums(const PoseGraph& graph, const std::vector<ComponentGroups>& groups, size_t n_groups,
               const std::vector<Pose3>& poses) {
  const size_t n_vars = graph.NumVariables(), n_factors = graph.NumFactors();
  const Eigen::Index dim = 6 * static_cast<Eigen::Index>(n_vars - 1);
  auto block_of = [](size_t v) { return static_cast<Eigen::Index>(v) - 1; };  // -1: fixed
  std::vector<std::pair<size_t, size_t>> ends(n_factors);
  std::vector<optimizer::FactorLinearization<6>> lin(n_factors);
  std::vector<Eigen::Triplet<double>> triplets;
  for (size_t k = 0; k < n_factors; ++k) {
    const RelativePoseFactor& f = graph.factors()[k];
    ends[k] = {graph.IndexOf(f.from), graph.IndexOf(f.to)};
    // Unit information: the unwhitened error e and its Jacobians.
    RelativePoseFactor unit = f;
    unit.information = Matrix6::Identity();
    optimizer::LinearizeGeodesic(unit, poses[ends[k].first], poses[ends[k].second], &lin[k]);
    if (!lin[k].r.allFinite() || !lin[k].J_i.allFinite() || !lin[k].J_j.allFinite())
      throw ValueError("EstimateVarianceScales: non-finite residual at " + FactorName(f, k));
    const Eigen::Index b[2] = {block_of(ends[k].first), block_of(ends[k].second)};
    const Eigen::Matrix<double, 6, 6>* J[2] = {&lin[k].J_i, &lin[k].J_j};
    for (int x = 0; x < 2; ++x) {
      for (int y = 0; y < 2; ++y) {
        if (b[x] < 0 || b[y] < 0) continue;
        const Matrix6 h = J[x]->transpose() * f.information * *J[y];
        for (int r = 0; r < 6; ++r) {
          for (int c = 0; c < 6; ++c) triplets.emplace_back(6 * b[x] + r, 6 * b[y] + c, h(r, c));
        }
      }
    }
  }
  Eigen::SparseMatrix<double> H(dim, dim);
  H.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(H);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0))
    throw SolverError("EstimateVarianceScales: the normal equations are not positive definite");

  const SparseInverseSubset sigma(ldlt);
  auto sigma_block = [&](size_t a, size_t b) {
    Matrix6 out = Matrix6::Zero();
    if (block_of(a) < 0 || block_of(b) < 0) return out;  // the fixed variable: no covariance
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) out(r, c) = sigma(6 * block_of(a) + r, 6 * block_of(b) + c);
    }
    return out;
  };
  std::vector<Matrix6> diag(n_vars), cross(n_factors);
  for (size_t v = 0; v < n_vars; ++v) diag[v] = sigma_block(v, v);
  for (size_t k = 0; k < n_factors; ++k) cross[k] = sigma_block(ends[k].first, ends[k].second);

  GroupSums s;
  s.weighted_squares.assign(n_groups, 0.0);
  s.redundancy.assign(n_groups, 0.0);
  s.components.assign(n_groups, 0);
  for (size_t k = 0; k < n_factors; ++k) {
    const RelativePoseFactor& f = graph.factors()[k];
    const auto& L = lin[k];
    const Matrix6 ji_cross_jj = L.J_i * cross[k] * L.J_j.transpose();
    // Covariance of the predicted error: J Sigma_x J^T over the factor's two variables.
    const Matrix6 C = L.J_i * diag[ends[k].first] * L.J_i.transpose() +
                      L.J_j * diag[ends[k].second] * L.J_j.transpose() + ji_cross_jj +
                      ji_cross_jj.transpose();
    const Matrix6 CP = C * f.information;
    const Vector6 Pv = f.information * L.r;
    for (int a = 0; a < 6; ++a) {
      const int g = groups[k][a];
      // A component without information is no measurement.
      if (g < 0 || f.information.row(a).isZero(0.0)) continue;
      s.weighted_squares[g] += L.r(a) * Pv(a);
      s.redundancy[g] += 1.0 - CP(a, a);
      s.components[g] += 1;
    }
  }
  return s;
}

void CheckInput(const PoseGraph& graph, const std::vector<ComponentGroups>& groups,
                size_t n_groups) {
  const std::string where = "EstimateVarianceScales: ";
  if (graph.NumVariables() < 2 || graph.NumFactors() == 0)
    throw ValueError(where + "empty graph (" + std::to_string(graph.NumVariables()) +
                     " variables, " + std::to_string(graph.NumFactors()) + " factors)");
  if (n_groups == 0) throw ValueError(where + "no groups");
  if (groups.size() != graph.NumFactors())
    throw ValueError(where + std::to_string(groups.size()) + " group assignments for " +
                     std::to_string(graph.NumFactors()) + " factors");
  std::vector<bool> used(n_groups, false);
  for (size_t k = 0; k < graph.NumFactors(); ++k) {
    const RelativePoseFactor& f = graph.factors()[k];
    if (!f.T_from_to.R.allFinite() || !f.T_from_to.t.allFinite() || !f.information.allFinite())
      throw ValueError(where + "non-finite measurement or information at " + FactorName(f, k));
    if (!graph.HasVariable(f.from) || !graph.HasVariable(f.to))
      throw ValueError(where + FactorName(f, k) + " names a missing variable");
    for (int g : groups[k]) {
      if (g >= static_cast<int>(n_groups))
        throw ValueError(where + "group " + std::to_string(g) + " out of range at " +
                         FactorName(f, k));
      if (g >= 0) used[static_cast<size_t>(g)] = true;
    }
  }
  for (size_t g = 0; g < n_groups; ++g) {
    if (!used[g]) throw ValueError(where + "group " + std::to_string(g) + " has no components");
  }
  for (size_t i = 0; i < graph.NumVariables(); ++i) {
    if (!graph.Estimate(i).R.allFinite() || !graph.Estimate(i).t.allFinite())
      throw ValueError(where + "non-finite estimate of " + graph.KeyAt(i).ToString());
  }
}

}  // namespace

NoiseEstimate EstimateVarianceScales(const PoseGraph& graph,
                                     const std::vector<ComponentGroups>& groups,
                                     const std::vector<std::string>& names,
                                     const NoiseEstimationParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("noise_estimation", why);
  CheckInput(graph, groups, names.size());
  optimizer::SolverParams solver;
  solver.objective = optimizer::Objective::kGeodesic;
  solver.max_iterations = params.max_solver_iterations;

  NoiseEstimate out;
  out.groups.resize(names.size());
  for (size_t g = 0; g < names.size(); ++g) out.groups[g].name = names[g];
  std::vector<double> scales(names.size(), 1.0);
  std::vector<Pose3> poses;
  auto scaled_graph = [&] {
    PoseGraph s = graph;
    for (size_t k = 0; k < s.NumFactors(); ++k)
      s.mutable_factors()[k] = ScaleCovariance(graph.factors()[k], groups[k], scales);
    return s;
  };
  // A group's redundancy depends on the weights (an understated covariance starts with little),
  // so it is judged where the scales settle. A group that ends below min_redundancy keeps its
  // declared covariance and the others are estimated again without it.
  std::vector<bool> fixed(names.size(), false);
  for (bool refit = true; refit;) {
    std::fill(scales.begin(), scales.end(), 1.0);
    poses = graph.estimates();
    out.converged = false;
    out.message = "reached max_iterations";
    for (int iter = 1; iter <= params.max_iterations; ++iter) {
      const PoseGraph s = scaled_graph();
      optimizer::SolveCentralized(s, &poses, solver);
      const GroupSums sums = Sums(s, groups, names.size(), poses);
      out.iterations = iter;
      double change = 0.0;
      for (size_t g = 0; g < names.size(); ++g) {
        GroupScale& gs = out.groups[g];
        gs.redundancy = sums.redundancy[g];
        gs.components = sums.components[g];
        gs.weighted_squares = sums.weighted_squares[g] * scales[g];  // declared covariance
        if (!std::isfinite(sums.weighted_squares[g]) || !std::isfinite(sums.redundancy[g]))
          throw ValueError("EstimateVarianceScales: non-finite residuals in group " + names[g]);
        if (fixed[g] || !(sums.redundancy[g] > 0) || !(sums.weighted_squares[g] > 0)) continue;
        // Foerstner's estimate with the current weights, s_hat = v^T P v / r, rescales the
        // current covariance, Sigma_g <- s_hat s_g Sigma_g, iterated until s_hat = 1
        // (Foerstner 1979; Koch 1999, iterated estimates of variance components).
        const double s_hat = sums.weighted_squares[g] / sums.redundancy[g];
        const double next = std::clamp(scales[g] * s_hat, params.min_scale, params.max_scale);
        change = std::max(change, std::abs(next / scales[g] - 1.0));
        scales[g] = next;
      }
      for (size_t g = 0; g < names.size(); ++g) out.groups[g].scale = scales[g];
      if (params.progress) params.progress(iter, out.groups);
      if (change < params.relative_tolerance) {
        out.converged = true;
        out.message = "scales changed by less than relative_tolerance";
        break;
      }
    }
    refit = false;
    for (size_t g = 0; g < names.size(); ++g) {
      if (!fixed[g] && out.groups[g].redundancy < params.min_redundancy) fixed[g] = refit = true;
    }
  }
  for (size_t g = 0; g < names.size(); ++g) out.groups[g].estimated = !fixed[g];
  // The solution with the final scales.
  optimizer::SolveCentralized(scaled_graph(), &poses, solver);
  out.poses = std::move(poses);
  return out;
}

}  // namespace rendezvous::object_slam
