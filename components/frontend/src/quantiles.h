// Internal: per-axis quantile ranges of point sets (extents robust to stray points).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace rendezvous::frontend::internal {

/// Value at quantile q in [0, 1] of `values` (nearest rank; reorders them). Requires non-empty.
inline double Quantile(std::vector<double>* values, double q) {
  const std::size_t k =
      static_cast<std::size_t>(std::lround(q * static_cast<double>(values->size() - 1)));
  std::nth_element(values->begin(), values->begin() + k, values->end());
  return (*values)[k];
}

/// Per axis: quantile(1 - q) - quantile(q). Requires non-empty.
inline Eigen::Vector3d QuantileExtent(const std::vector<Eigen::Vector3d>& points, double q) {
  Eigen::Vector3d extent;
  std::vector<double> axis(points.size());
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < points.size(); ++i) axis[i] = points[i][a];
    const double lo = Quantile(&axis, q);
    const double hi = Quantile(&axis, 1.0 - q);
    extent[a] = hi - lo;
  }
  return extent;
}

}  // namespace rendezvous::frontend::internal
