// Symmetric block-sparse matrix with a fixed pattern, assembled in place into CHOLMOD's
// upper-triangular compressed-column layout (no triplets, no sorting per iteration).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <utility>
#include <vector>

#include "sparse_cholesky.h"

namespace rendezvous::optimizer {

class BlockSymmetricMatrix {
 public:
  /// `couplings` lists pairs of block indices (in [0, num_blocks)) with a non-zero
  /// off-diagonal block; duplicates and self-pairs are allowed and ignored.
  BlockSymmetricMatrix(int num_blocks, int block_size,
                       const std::vector<std::pair<int, int>>& couplings);

  int num_blocks() const { return num_blocks_; }
  int block_size() const { return bs_; }
  void SetZero() { std::fill(csc_.values.begin(), csc_.values.end(), 0.0); }
  const UpperCsc& csc() const { return csc_; }
  std::vector<double>& mutable_values() { return csc_.values; }

  /// Adds `m` (block_size square, symmetric) to diagonal block i; reads its upper triangle.
  template <typename Derived>
  void AddDiagonal(int i, const Eigen::MatrixBase<Derived>& m) {
    const int base = Position(i, i);
    for (int b = 0; b < bs_; ++b) {
      double* col = &csc_.values[csc_.col_ptr[i * bs_ + b] + base];
      for (int a = 0; a <= b; ++a) col[a] += m(a, b);
    }
  }
  /// Adds `m` to block (i, j) (and so its transpose to block (j, i)); i != j.
  template <typename Derived>
  void AddOffDiagonal(int i, int j, const Eigen::MatrixBase<Derived>& m) {
    if (i < j) {
      const int base = Position(i, j);
      for (int b = 0; b < bs_; ++b) {
        double* col = &csc_.values[csc_.col_ptr[j * bs_ + b] + base];
        for (int a = 0; a < bs_; ++a) col[a] += m(a, b);
      }
    } else {
      const int base = Position(j, i);
      for (int b = 0; b < bs_; ++b) {
        double* col = &csc_.values[csc_.col_ptr[i * bs_ + b] + base];
        for (int a = 0; a < bs_; ++a) col[a] += m(b, a);
      }
    }
  }
  /// Adds lambda to every diagonal entry (Levenberg-Marquardt damping).
  void AddToDiagonal(const Eigen::VectorXd& d);
  /// Extracts the diagonal.
  Eigen::VectorXd Diagonal() const;
  /// y = A x (A symmetric, from the stored upper triangle).
  Eigen::VectorXd Multiply(const Eigen::VectorXd& x) const;

 private:
  // Offset of block (r, c), r <= c, inside each scalar column of block column c.
  int Position(int r, int c) const {
    const auto& rows = row_blocks_[c];
    const int pos = static_cast<int>(std::lower_bound(rows.begin(), rows.end(), r) - rows.begin());
    return pos * bs_;
  }

  int num_blocks_;
  int bs_;
  std::vector<std::vector<int>> row_blocks_;  // per block column, sorted row blocks <= column
  UpperCsc csc_;
};

}  // namespace rendezvous::optimizer
