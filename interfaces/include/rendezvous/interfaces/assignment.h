// Minimum-cost one-to-one assignment (Hungarian / Kuhn-Munkres) of rows to columns of a
// rectangular cost matrix, with a gate above which a pair is not assignable.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace rendezvous {

struct AssignmentParams {
  /// Pairs whose cost exceeds this are not assignable (cost <= max_cost is). Infinity: no gate.
  double max_cost = std::numeric_limits<double>::infinity();

  bool IsValid(std::string* why) const;
};

struct Assignment {
  std::vector<int> col_of_row;             ///< per row: its column, or -1 when unassigned
  std::vector<int> row_of_col;             ///< per column: its row, or -1 when unassigned
  std::vector<std::pair<int, int>> pairs;  ///< (row, column) of every assigned pair, by row
  double total_cost = 0.0;                 ///< sum of the assigned pairs' costs
};

/// One-to-one assignment of the rows of `cost` (any shape, including empty) to its columns.
/// Only pairs with cost(i, j) <= params.max_cost may be assigned (infinite entries never are).
/// Among all matchings of assignable pairs it returns one with the most pairs and, among those,
/// the least total cost; a row or column left without an assignable partner stays unassigned.
/// Costs may be negative. Shortest augmenting paths with dual potentials (Kuhn, "The Hungarian
/// method for the assignment problem", 1955; Munkres, 1957; for rectangular matrices
/// Bourgeois & Lassalle, CACM 1971; Burkard, Dell'Amico & Martello, "Assignment Problems",
/// 2009, Sec. 4.4): O(n^2 m) for n = min(rows, cols), m = max(rows, cols).
/// Throws Error for a NaN entry and ConfigError for invalid params.
Assignment SolveAssignment(const Eigen::MatrixXd& cost, const AssignmentParams& params = {});

}  // namespace rendezvous
