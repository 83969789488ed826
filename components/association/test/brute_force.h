// Brute-force enumeration of one-to-one associations: the references the permanent tests use.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace rendezvous::association::testing {

/// Calls f(col_of_row) for every map of rows to columns 0..cols-1 (or -1 when `allow_none`)
/// that uses each column at most once.
inline void ForEachInjective(int rows, int cols, bool allow_none,
                             const std::function<void(const std::vector<int>&)>& f) {
  std::vector<int> map(rows, -1);
  std::vector<bool> used(cols, false);
  std::function<void(int)> rec = [&](int i) {
    if (i == rows) {
      f(map);
      return;
    }
    if (allow_none) {
      map[i] = -1;
      rec(i + 1);
    }
    for (int j = 0; j < cols; ++j) {
      if (used[j]) continue;
      used[j] = true;
      map[i] = j;
      rec(i + 1);
      used[j] = false;
    }
  };
  rec(0);
}

/// Sum over injective maps of prod_i a(i, map(i)).
inline double BrutePermanent(const Eigen::MatrixXd& a) {
  double total = 0.0;
  ForEachInjective(static_cast<int>(a.rows()), static_cast<int>(a.cols()), false,
                   [&](const std::vector<int>& m) {
                     double p = 1.0;
                     for (int i = 0; i < a.rows(); ++i) p *= a(i, m[i]);
                     total += p;
                   });
  return total;
}

/// Marginals of associations to columns of a or to each row's own column c (last column).
inline Eigen::MatrixXd BruteMarginals(const Eigen::MatrixXd& a, const Eigen::VectorXd& c) {
  const int n = static_cast<int>(a.rows()), l = static_cast<int>(a.cols());
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, l + 1);
  double total = 0.0;
  ForEachInjective(n, l, true, [&](const std::vector<int>& m) {
    double p = 1.0;
    for (int i = 0; i < n; ++i) p *= m[i] < 0 ? c[i] : a(i, m[i]);
    total += p;
    for (int i = 0; i < n; ++i) w(i, m[i] < 0 ? l : m[i]) += p;
  });
  return w / total;
}

}  // namespace rendezvous::association::testing
