// Thin RAII wrapper of CHOLMOD (SuiteSparse) for a fixed sparsity pattern refactorised many
// times: the symbolic analysis (fill-reducing ordering) runs once.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace rendezvous::optimizer {

/// Symmetric positive definite matrix in compressed-column form, upper triangle only.
struct UpperCsc {
  int n = 0;
  std::vector<int> col_ptr;  ///< n + 1 entries
  std::vector<int> row_idx;  ///< sorted within each column, rows <= column
  std::vector<double> values;
};

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Symbolic analysis of the pattern of `a` (values are ignored).
  void Analyze(const UpperCsc& a);
  /// Numeric factorisation of `a` (same pattern as analysed). False if `a` is not positive
  /// definite.
  bool Factorize(const UpperCsc& a);
  /// After a successful Factorize: true when every pivot is positive. CHOLMOD's simplicial
  /// LDL^T (its choice for small or very sparse matrices) completes on some indefinite matrices
  /// with negative entries in D; a supernodal or LL^T factor is positive definite already.
  bool FactorIsPositiveDefinite() const;
  /// Solves A X = B for the factorised A; B is n x k, column-major.
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& b) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::optimizer
