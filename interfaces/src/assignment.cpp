// Hungarian assignment (see assignment.h).
#include "rendezvous/interfaces/assignment.h"

#include <cmath>
#include <cstdint>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous {
namespace {

// A cost ordered lexicographically: first the number of non-assignable pairs used, then the
// sum of the assignable costs. Assigning every row of the short side in this exactly ordered
// group gives "most assignable pairs, then least cost" without a big-M constant and its rounding.
struct LexCost {
  int64_t forbidden = 0;
  double cost = 0.0;

  LexCost operator+(const LexCost& o) const { return {forbidden + o.forbidden, cost + o.cost}; }
  LexCost operator-(const LexCost& o) const { return {forbidden - o.forbidden, cost - o.cost}; }
  LexCost& operator+=(const LexCost& o) { return *this = *this + o; }
  LexCost& operator-=(const LexCost& o) { return *this = *this - o; }
  bool operator<(const LexCost& o) const {
    return forbidden != o.forbidden ? forbidden < o.forbidden : cost < o.cost;
  }
};

// Larger than any reduced cost: at most n forbidden pairs enter a path of an n-row problem.
const LexCost kInfinite{std::numeric_limits<int64_t>::max() / 4, 0.0};

}  // namespace

bool AssignmentParams::IsValid(std::string* why) const {
  if (std::isnan(max_cost)) {
    if (why) *why = "max_cost is NaN";
    return false;
  }
  return true;
}

Assignment SolveAssignment(const Eigen::MatrixXd& cost, const AssignmentParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("assignment.max_cost", why);
  const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      if (std::isnan(cost(i, j))) {
        throw Error("assignment cost(" + std::to_string(i) + ", " + std::to_string(j) + ") is NaN");
      }
    }
  }
  // The algorithm assigns every one of n <= m "rows"; transpose a tall matrix.
  const bool transposed = rows > cols;
  const int n = transposed ? cols : rows, m = transposed ? rows : cols;
  auto a = [&](int i, int j) -> LexCost {  // 1-based, in the (n x m) orientation
    const double c = transposed ? cost(j - 1, i - 1) : cost(i - 1, j - 1);
    if (!(c <= params.max_cost) || std::isinf(c)) return {1, 0.0};
    return {0, c};
  };
  // u: row potentials, v: column potentials, p[j]: row of column j (0: none; column 0 is the
  // virtual start of each augmenting path), way[j]: previous column on the shortest path.
  std::vector<LexCost> u(n + 1), v(m + 1);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<LexCost> minv(m + 1, kInfinite);
    std::vector<char> used(m + 1, false);
    do {
      used[j0] = true;
      const int i0 = p[j0];
      LexCost delta = kInfinite;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const LexCost reduced = a(i0, j) - u[i0] - v[j];
        if (reduced < minv[j]) {
          minv[j] = reduced;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {  // flip the augmenting path
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  Assignment out;
  out.col_of_row.assign(rows, -1);
  out.row_of_col.assign(cols, -1);
  for (int j = 1; j <= m; ++j) {
    if (p[j] == 0 || a(p[j], j).forbidden) continue;
    const int r = transposed ? j - 1 : p[j] - 1, c = transposed ? p[j] - 1 : j - 1;
    out.col_of_row[r] = c;
    out.row_of_col[c] = r;
  }
  for (int r = 0; r < rows; ++r) {
    if (out.col_of_row[r] < 0) continue;
    out.pairs.emplace_back(r, out.col_of_row[r]);
    out.total_cost += cost(r, out.col_of_row[r]);
  }
  return out;
}

}  // namespace rendezvous
