#include "block_matrix.h"

namespace rendezvous::optimizer {

BlockSymmetricMatrix::BlockSymmetricMatrix(int num_blocks, int block_size,
                                           const std::vector<std::pair<int, int>>& couplings)
    : num_blocks_(num_blocks), bs_(block_size), row_blocks_(num_blocks) {
  for (int c = 0; c < num_blocks; ++c) row_blocks_[c].push_back(c);
  for (auto [i, j] : couplings) {
    if (i == j) continue;
    row_blocks_[std::max(i, j)].push_back(std::min(i, j));
  }
  for (auto& rows : row_blocks_) {
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  }
  csc_.n = num_blocks * bs_;
  csc_.col_ptr.assign(csc_.n + 1, 0);
  for (int c = 0; c < num_blocks; ++c) {
    const int off = static_cast<int>(row_blocks_[c].size()) - 1;  // off-diagonal blocks
    for (int b = 0; b < bs_; ++b) {
      csc_.col_ptr[c * bs_ + b + 1] = csc_.col_ptr[c * bs_ + b] + off * bs_ + b + 1;
    }
  }
  csc_.row_idx.resize(csc_.col_ptr.back());
  csc_.values.assign(csc_.col_ptr.back(), 0.0);
  for (int c = 0; c < num_blocks; ++c) {
    for (int b = 0; b < bs_; ++b) {
      int k = csc_.col_ptr[c * bs_ + b];
      for (int r : row_blocks_[c]) {
        const int rows = (r == c) ? b + 1 : bs_;
        for (int a = 0; a < rows; ++a) csc_.row_idx[k++] = r * bs_ + a;
      }
    }
  }
}

void BlockSymmetricMatrix::AddToDiagonal(const Eigen::VectorXd& d) {
  for (int col = 0; col < csc_.n; ++col) csc_.values[csc_.col_ptr[col + 1] - 1] += d[col];
}

Eigen::VectorXd BlockSymmetricMatrix::Diagonal() const {
  Eigen::VectorXd d(csc_.n);
  for (int col = 0; col < csc_.n; ++col) d[col] = csc_.values[csc_.col_ptr[col + 1] - 1];
  return d;
}

Eigen::VectorXd BlockSymmetricMatrix::Multiply(const Eigen::VectorXd& x) const {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(csc_.n);
  for (int col = 0; col < csc_.n; ++col) {
    for (int k = csc_.col_ptr[col]; k < csc_.col_ptr[col + 1]; ++k) {
      const int row = csc_.row_idx[k];
      const double v = csc_.values[k];
      y[row] += v * x[col];
      if (row != col) y[col] += v * x[row];
    }
  }
  return y;
}

}  // namespace rendezvous::optimizer
