// SE-Sync's verification (Rosen, Carlone, Bandeira, Leonard, "SE-Sync: A certifiably correct
// algorithm for synchronization over the special Euclidean group", IJRR 2019). The paper text is
// not in the repository: section and equation numbers below are cited from memory.
//
// Notation (the paper's Sec. 4, Problems 4-7): with R = [R_1 ... R_n] in R^{d x dn}, the
// objective with translations eliminated is f(R) = tr(Q R^T R), Q = L(G~rho) + Q~tau, where
// L(G~rho) is the rotation connection Laplacian (diagonal blocks sum kappa I_d, block (i, j) =
// -kappa R_ij) and Q~tau = Sigma - V^T L(W^tau)^+ V is the Schur complement left after minimising
// over translations (the paper's Eq. 20-24 and Appendix). Our report's `cost` has no factor 1/2:
// F = sum kappa ||R_j - R_i R_ij||_F^2 + tau ||t_j - t_i - R_i t_ij||^2 = tr(Q R^T R) when the
// translations are optimal for R, so every number here is on that scale.
//
// Certificate (the paper's Theorem 7 / Algorithm 2, "post-hoc verification", and Eq. 35-36):
// Lambda = SymBlockDiag_d(Q R^T R), S = Q - Lambda; S >= 0 proves R globally optimal.
// Suboptimality bound (derived here; the paper states the same idea for its rank-restricted
// relaxation): for any Z >= 0 with Z_ii = I_d (the SDP relaxation, which contains every
// feasible R^T R), tr(Q Z) = tr(S Z) + tr(Lambda Z) >= lambda_min(S) tr(Z) + sum_i tr(Lambda_i)
// = lambda_min d n + sum_i tr(Lambda_i). Hence f* >= sum_i tr(Lambda_i) + min(lambda_min, 0) d n
// =: dual bound, valid at any R (not only at critical points). And sum_i tr(Lambda_i) =
// tr(R Q R^T) = f(R) exactly, so the bound reported is F(x) - dual bound, where F(x) - f(R) >= 0
// is what the estimate's own translations lose against the optimal ones.
//
// lambda_min (our choice, after SE-Sync's Lanczos on a matrix-free S): first the largest-
// magnitude eigenvalue of S (Lanczos, Spectra), the scale of S. eta (CertificateEta) is the
// lambda_min deficit whose bound eta d n is relative_suboptimality F, floored at round-off
// (relative_eta lambda_max). Then S + eta I is tested by a
// sparse Cholesky factorisation of M = [L_red V_red; V_red^T L(G~rho)+Sigma-Lambda+eta I], whose
// Schur complement is S + eta I (L_red, the anchored translation Laplacian, is positive
// definite), so M > 0 iff S + eta I > 0 and S is never formed. If it factorises, Lanczos on
// (S + eta I)^-1 (two triangular solves per step) gives lambda_min = 1/theta - eta in a few
// steps; otherwise lambda_min < -eta, Lanczos on the matrix-free S - lambda_lm I (SE-Sync's
// shifted problem) estimates it, and shift-invert Lanczos below that estimate refines it. The
// dual bound takes lambda_min less Lanczos' relative tolerance, as a Ritz value approaches the
// extreme eigenvalue from inside the spectrum.
#include "rendezvous/optimizer/certificate.h"

#include <Spectra/SymEigsSolver.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "rendezvous/interfaces/errors.h"
#include "sparse_cholesky.h"

namespace rendezvous::optimizer {

bool CertificateParams::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(relative_eta > 0.0 && relative_eta < 1.0)) return fail("relative_eta must be in (0, 1)");
  if (!(relative_suboptimality >= 0.0 && relative_suboptimality < 1.0)) {
    return fail("relative_suboptimality must be in [0, 1)");
  }
  if (!(lanczos_tolerance > 0.0 && lanczos_tolerance < 1.0)) {
    return fail("lanczos_tolerance must be in (0, 1)");
  }
  if (lanczos_vectors < 3) return fail("lanczos_vectors must be >= 3");
  if (max_restarts < 1) return fail("max_restarts must be >= 1");
  if (!(planar_tolerance >= 0.0)) return fail("planar_tolerance must be >= 0");
  return true;
}

namespace {

using CertSparse = Eigen::SparseMatrix<double>;
using CertTriplets = std::vector<Eigen::Triplet<double>>;

UpperCsc CertificateUpperCsc(const CertSparse& full) {
  CertSparse upper = full.triangularView<Eigen::Upper>();
  upper.makeCompressed();
  UpperCsc out;
  out.n = static_cast<int>(upper.rows());
  out.col_ptr.assign(upper.outerIndexPtr(), upper.outerIndexPtr() + upper.cols() + 1);
  out.row_idx.assign(upper.innerIndexPtr(), upper.innerIndexPtr() + upper.nonZeros());
  out.values.assign(upper.valuePtr(), upper.valuePtr() + upper.nonZeros());
  return out;
}

// The pieces of S = C - V_red^T L_red^-1 V_red, C = L(G~rho) + Sigma - Lambda.
struct CertificatePieces {
  int d = 3;
  int n = 0;
  CertSparse C;          // dn x dn
  CertSparse V;          // (n - 1) x dn, the anchor's row dropped
  CertSparse laplacian;  // (n - 1) x (n - 1), anchored translation Laplacian
  SparseCholesky laplacian_factor;
  double reduced_cost = 0.0;
};

// y = (S - shift I) x, matrix free (one solve with the anchored Laplacian per product).
class CertificateShiftedOp {
 public:
  using Scalar = double;
  CertificateShiftedOp(const CertificatePieces& p, double shift) : p_(p), shift_(shift) {}
  Eigen::Index rows() const { return p_.C.rows(); }
  Eigen::Index cols() const { return p_.C.rows(); }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    const Eigen::MatrixXd vx = p_.V * x;
    y = p_.C * x - shift_ * x - p_.V.transpose() * p_.laplacian_factor.Solve(vx);
    ++applications_;
  }
  int applications() const { return applications_; }

 private:
  const CertificatePieces& p_;
  double shift_;
  mutable int applications_ = 0;
};

// y = (S + eta I)^-1 x through the factorised M (see the file comment).
class CertificateInverseOp {
 public:
  using Scalar = double;
  CertificateInverseOp(const SparseCholesky& m, int translations, int rotations)
      : m_(m), nt_(translations), nr_(rotations) {}
  Eigen::Index rows() const { return nr_; }
  Eigen::Index cols() const { return nr_; }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nt_ + nr_, 1);
    rhs.col(0).tail(nr_) = Eigen::Map<const Eigen::VectorXd>(x_in, nr_);
    const Eigen::MatrixXd sol = m_.Solve(rhs);
    Eigen::Map<Eigen::VectorXd>(y_out, nr_) = sol.col(0).tail(nr_);
    ++applications_;
  }
  int applications() const { return applications_; }

 private:
  const SparseCholesky& m_;
  int nt_, nr_;
  mutable int applications_ = 0;
};

struct CertificateEigen {
  double value = 0.0;
  bool converged = false;
  int applications = 0;
};

template <typename Op>
CertificateEigen CertificateLanczos(Op& op, Spectra::SortRule rule, const CertificateParams& p) {
  const Eigen::Index n = op.rows();
  const Eigen::Index ncv = std::min<Eigen::Index>(p.lanczos_vectors, n);
  Spectra::SymEigsSolver<Op> eigs(op, 1, ncv);
  // A fixed start vector (Spectra's seeded uniform), so results do not vary between runs.
  eigs.init();
  eigs.compute(rule, p.max_restarts, p.lanczos_tolerance, rule);
  CertificateEigen out;
  out.converged = eigs.info() == Spectra::CompInfo::Successful;
  if (eigs.eigenvalues().size() > 0) out.value = eigs.eigenvalues()(0);
  out.applications = op.applications();
  return out;
}

bool CertificateIsPlanar(const PoseGraph& graph, const std::vector<Pose3>& poses, double tol) {
  if (!graph.IsPlanar()) return false;
  for (const Pose3& x : poses) {
    if (std::abs(x.R(2, 0)) > tol || std::abs(x.R(2, 1)) > tol || std::abs(x.R(0, 2)) > tol ||
        std::abs(x.R(1, 2)) > tol || std::abs(x.R(2, 2) - 1.0) > tol) {
      return false;
    }
  }
  for (const auto& f : graph.factors()) {
    if (std::abs(f.T_from_to.t.z()) > tol || std::abs(f.T_from_to.R(2, 2) - 1.0) > tol) {
      return false;
    }
  }
  return true;
}

void BuildCertificatePieces(const PoseGraph& graph, const std::vector<Pose3>& poses,
                            CertificatePieces* p) {
  const int d = p->d;
  const int n = p->n;
  const int dn = d * n;
  CertTriplets rot, lap, v;
  auto add_block = [&](CertTriplets* t, int r0, int c0, const Eigen::MatrixXd& m) {
    for (int a = 0; a < m.rows(); ++a) {
      for (int b = 0; b < m.cols(); ++b) t->emplace_back(r0 + a, c0 + b, m(a, b));
    }
  };
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(d, d);
  for (const auto& f : graph.factors()) {
    const int i = static_cast<int>(graph.IndexOf(f.from));
    const int j = static_cast<int>(graph.IndexOf(f.to));
    const Eigen::MatrixXd Rij = f.T_from_to.R.topLeftCorner(d, d);
    const Eigen::VectorXd tij = f.T_from_to.t.head(d);
    // L(G~rho): kappa ||R_j - R_i R_ij||_F^2 (the paper's Eq. 13-14).
    add_block(&rot, d * i, d * i, f.kappa * eye);
    add_block(&rot, d * j, d * j, f.kappa * eye);
    add_block(&rot, d * i, d * j, -f.kappa * Rij);
    add_block(&rot, d * j, d * i, -f.kappa * Rij.transpose());
    // tau ||t_j - t_i - R_i t_ij||^2 = tau ||[T R] c_e||^2 with c_e = (e_j - e_i, -t_ij in
    // block i): Sigma (block diagonal), V = sum tau a_e b_e^T and the Laplacian L(W^tau).
    add_block(&rot, d * i, d * i, f.tau * tij * tij.transpose());
    if (i != j) {
      if (j > 0) add_block(&v, j - 1, d * i, -f.tau * tij.transpose());
      if (i > 0) add_block(&v, i - 1, d * i, f.tau * tij.transpose());
      if (i > 0) lap.emplace_back(i - 1, i - 1, f.tau);
      if (j > 0) lap.emplace_back(j - 1, j - 1, f.tau);
      if (i > 0 && j > 0) {
        lap.emplace_back(i - 1, j - 1, -f.tau);
        lap.emplace_back(j - 1, i - 1, -f.tau);
      }
    }
  }
  CertSparse base(dn, dn);
  base.setFromTriplets(rot.begin(), rot.end());
  p->V = CertSparse(n - 1, dn);
  p->V.setFromTriplets(v.begin(), v.end());
  p->laplacian = CertSparse(n - 1, n - 1);
  p->laplacian.setFromTriplets(lap.begin(), lap.end());
  const UpperCsc lap_csc = CertificateUpperCsc(p->laplacian);
  p->laplacian_factor.Analyze(lap_csc);
  if (!p->laplacian_factor.Factorize(lap_csc) || !p->laplacian_factor.FactorIsPositiveDefinite()) {
    throw ProblemError(
        "certificate: the translation Laplacian is singular (the graph is disconnected)");
  }
  // Q R^T (dn x d), the translation part through the factor; Lambda_i = Sym(R_i^T (R Q)_i)
  // with (R Q)_i = ((Q R^T)_i)^T (the paper's Eq. 35).
  Eigen::MatrixXd Rt(dn, d);
  for (int k = 0; k < n; ++k) Rt.block(d * k, 0, d, d) = poses[k].R.topLeftCorner(d, d).transpose();
  const Eigen::MatrixXd VR = p->V * Rt;
  const Eigen::MatrixXd QRt = base * Rt - p->V.transpose() * p->laplacian_factor.Solve(VR);
  CertTriplets lambda;
  p->reduced_cost = 0.0;
  for (int k = 0; k < n; ++k) {
    const Eigen::MatrixXd Y = QRt.block(d * k, 0, d, d);
    const Eigen::MatrixXd Rk = poses[k].R.topLeftCorner(d, d);
    const Eigen::MatrixXd prod = Y * Rk;  // = (R_k^T (R Q)_k)^T
    const Eigen::MatrixXd lam = 0.5 * (prod + prod.transpose());
    p->reduced_cost += lam.trace();
    add_block(&lambda, d * k, d * k, -lam);
  }
  CertSparse minus_lambda(dn, dn);
  minus_lambda.setFromTriplets(lambda.begin(), lambda.end());
  p->C = base + minus_lambda;
}

// M = [L_red V_red; V_red^T C + eta I] (upper triangle), translations first.
UpperCsc CertificateShiftedSystem(const CertificatePieces& p, double eta) {
  const int nt = p.n - 1;
  const int nr = static_cast<int>(p.C.rows());
  CertTriplets t;
  t.reserve(p.laplacian.nonZeros() + 2 * p.V.nonZeros() + p.C.nonZeros() + nr);
  for (int c = 0; c < p.laplacian.outerSize(); ++c) {
    for (CertSparse::InnerIterator it(p.laplacian, c); it; ++it) {
      t.emplace_back(it.row(), it.col(), it.value());
    }
  }
  for (int c = 0; c < p.V.outerSize(); ++c) {
    for (CertSparse::InnerIterator it(p.V, c); it; ++it) {
      t.emplace_back(it.row(), nt + it.col(), it.value());
      t.emplace_back(nt + it.col(), it.row(), it.value());
    }
  }
  for (int c = 0; c < p.C.outerSize(); ++c) {
    for (CertSparse::InnerIterator it(p.C, c); it; ++it) {
      t.emplace_back(nt + it.row(), nt + it.col(), it.value());
    }
  }
  for (int k = 0; k < nr; ++k) t.emplace_back(nt + k, nt + k, eta);
  CertSparse m(nt + nr, nt + nr);
  m.setFromTriplets(t.begin(), t.end());
  return CertificateUpperCsc(m);
}

struct CertificateInverse {
  bool factorised = false;  // S + shift I > 0
  bool converged = false;
  double min_eigenvalue = std::numeric_limits<double>::quiet_NaN();
  double lower_eigenvalue = std::numeric_limits<double>::quiet_NaN();
  int applications = 0;
};

// lambda_min of S by Lanczos on (S + shift I)^-1, when M (S + shift I) factorises.
CertificateInverse CertificateShiftInvert(const CertificatePieces& p, double shift,
                                          const CertificateParams& params) {
  CertificateInverse out;
  SparseCholesky m_factor;
  const UpperCsc m = CertificateShiftedSystem(p, shift);
  m_factor.Analyze(m);
  if (!m_factor.Factorize(m) || !m_factor.FactorIsPositiveDefinite()) return out;
  out.factorised = true;
  CertificateInverseOp op(m_factor, p.n - 1, static_cast<int>(p.C.rows()));
  const CertificateEigen inv = CertificateLanczos(op, Spectra::SortRule::LargestAlge, params);
  out.applications = inv.applications;
  out.converged = inv.converged && inv.value > 0.0;
  if (inv.value > 0.0) {
    // theta = 1 / (lambda_min + shift), to the relative tolerance.
    out.min_eigenvalue = 1.0 / inv.value - shift;
    out.lower_eigenvalue = 1.0 / (inv.value * (1.0 + params.lanczos_tolerance)) - shift;
  }
  return out;
}

// A certified estimate with lambda_min = -eta has a bound of eta d n (plus its translations'
// own slack): eta keeps that below relative_suboptimality F, but not below round-off.
double CertificateEta(const CertificateParams& p, double cost, double dn, double lambda_max) {
  return std::max(
      {p.relative_suboptimality * std::max(cost, 0.0) / dn, p.relative_eta * lambda_max, 1e-300});
}

}  // namespace

Certificate VerifyGlobalOptimality(const PoseGraph& graph, const std::vector<Pose3>& poses,
                                   double cost, const CertificateParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("certificate", why);
  if (poses.size() != graph.NumVariables()) {
    throw ProblemError("certificate: " + std::to_string(poses.size()) + " poses for " +
                       std::to_string(graph.NumVariables()) + " variables");
  }
  const auto t0 = std::chrono::steady_clock::now();
  Certificate out;
  CertificatePieces p;
  p.d = CertificateIsPlanar(graph, poses, params.planar_tolerance) ? 2 : 3;
  p.n = static_cast<int>(graph.NumVariables());
  out.dimension = p.d;
  if (p.n < 2) {
    // One pose: S = 0 (the rotation's own factors cancel in S), the estimate is optimal.
    out.certified = true;
    out.dual_bound = out.reduced_cost = cost;
    out.lanczos_converged = true;
    out.message = "a single pose";
    return out;
  }
  BuildCertificatePieces(graph, poses, &p);
  out.reduced_cost = p.reduced_cost;
  const int dn = p.d * p.n;
  const double dn_d = static_cast<double>(dn);
  // The eigenvalue the dual bound uses: lambda_min less Lanczos' relative tolerance (a Ritz
  // value approaches lambda_min from above).
  double bound_eigenvalue = std::numeric_limits<double>::quiet_NaN();

  if (dn <= params.lanczos_vectors) {
    // Too small for a Krylov subspace of the requested size: the dense S, column by column.
    CertificateShiftedOp op(p, 0.0);
    Eigen::MatrixXd S(dn, dn);
    Eigen::VectorXd e = Eigen::VectorXd::Zero(dn);
    for (int k = 0; k < dn; ++k) {
      e.setZero();
      e(k) = 1.0;
      op.perform_op(e.data(), S.col(k).data());
    }
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
                                   0.5 * (S + S.transpose()), Eigen::EigenvaluesOnly)
                                   .eigenvalues();
    out.min_eigenvalue = ev(0);
    out.max_eigenvalue = std::max(std::abs(ev(0)), std::abs(ev(dn - 1)));
    bound_eigenvalue = out.min_eigenvalue;
    out.lanczos_converged = true;
    out.message = "dense eigendecomposition (small problem)";
  } else {
    // 1. Largest-magnitude eigenvalue of S: its scale.
    CertificateShiftedOp op_lm(p, 0.0);
    const CertificateEigen lm = CertificateLanczos(op_lm, Spectra::SortRule::LargestMagn, params);
    out.lanczos_iterations += lm.applications;
    out.max_eigenvalue = std::abs(lm.value);
    const double eta_try = CertificateEta(params, cost, dn_d, out.max_eigenvalue);
    if (!lm.converged) {
      out.min_eigenvalue = std::numeric_limits<double>::quiet_NaN();
      out.message = "Lanczos did not converge on the largest-magnitude eigenvalue";
    } else if (lm.value < 0.0) {
      // The most negative eigenvalue dominates: it is lambda_min.
      out.min_eigenvalue = lm.value;
      bound_eigenvalue = lm.value * (1.0 + params.lanczos_tolerance);
      out.lanczos_converged = true;
      out.message = "largest-magnitude eigenvalue is negative";
    } else {
      // 2. S + eta I > 0 iff M > 0 (Schur complement); then shift-invert Lanczos.
      CertificateInverse inv = CertificateShiftInvert(p, eta_try, params);
      out.lanczos_iterations += inv.applications;
      if (inv.factorised) {
        out.positive_definite_shift = true;
        out.message = "S + eta I factorised (positive definite); shift-invert Lanczos";
      } else {
        // 3. SE-Sync's shifted problem: S - lambda_lm I <= 0, its largest magnitude is
        // lambda_min - lambda_lm. Its Ritz value is only an estimate (its accuracy is relative
        // to lambda_lm), so lambda_min is then refined by shift-invert below it: the shift
        // doubles until S - sigma I factorises (which proves lambda_min > sigma).
        CertificateParams loose = params;
        loose.lanczos_tolerance = std::max(params.lanczos_tolerance, 1e-4);
        CertificateShiftedOp op_shift(p, lm.value);
        const CertificateEigen sh =
            CertificateLanczos(op_shift, Spectra::SortRule::LargestMagn, loose);
        out.lanczos_iterations += sh.applications;
        const double estimate = std::min(sh.value + lm.value, -eta_try);
        double shift = eta_try - 2.0 * estimate;
        for (int attempt = 0; attempt < 60 && !inv.factorised; ++attempt, shift *= 2.0) {
          inv = CertificateShiftInvert(p, shift, params);
          out.lanczos_iterations += inv.applications;
        }
        out.message =
            "S + eta I is not positive definite; Lanczos on S - lambda_lm I, then shift-invert";
      }
      out.lanczos_converged = inv.factorised && inv.converged;
      out.min_eigenvalue = inv.min_eigenvalue;
      bound_eigenvalue = inv.lower_eigenvalue;
    }
  }
  out.eta = CertificateEta(params, cost, dn_d, out.max_eigenvalue);
  out.certified = out.lanczos_converged && out.min_eigenvalue >= -out.eta;
  if (std::isfinite(out.min_eigenvalue) && std::isfinite(bound_eigenvalue)) {
    out.dual_bound = p.reduced_cost + std::min(bound_eigenvalue, 0.0) * dn_d;
    // Rounding can make F(x) - tr(Q R^T R) a few ulps negative at the optimum: clamp at 0.
    out.suboptimality_bound = std::max(cost - out.dual_bound, 0.0);
  } else {
    out.dual_bound = out.suboptimality_bound = std::numeric_limits<double>::quiet_NaN();
  }
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace rendezvous::optimizer
