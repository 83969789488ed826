#include "rendezvous/association/permanent.h"

#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include "rendezvous/interfaces/assignment.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::association {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void CheckFinite(const Eigen::MatrixXd& a, const char* what) {
  if (!a.allFinite()) throw ValueError(std::string(what) + ": entries must be finite");
  if ((a.array() < 0).any()) throw ValueError(std::string(what) + ": entries must be >= 0");
}

// `limit_columns`: the exact 2^L sums need L <= kMaxPermanentColumns; the K-best sums do not.
void CheckShape(const Eigen::MatrixXd& a, const Eigen::VectorXd& c, bool limit_columns = true) {
  if (c.size() != a.rows()) {
    throw ValueError("private columns: c has " + std::to_string(c.size()) + " entries for " +
                     std::to_string(a.rows()) + " rows");
  }
  if (limit_columns && a.cols() > kMaxPermanentColumns) {
    throw ValueError("permanent: " + std::to_string(a.cols()) + " columns, at most " +
                     std::to_string(kMaxPermanentColumns));
  }
  CheckFinite(a, "permanent matrix");
  CheckFinite(c, "private column likelihoods");
}

// Binomial coefficients C(i, j) for i, j <= n, as doubles.
std::vector<std::vector<double>> Binomials(int n) {
  std::vector<std::vector<double>> b(n + 1, std::vector<double>(n + 1, 0.0));
  for (int i = 0; i <= n; ++i) {
    b[i][0] = 1.0;
    for (int j = 1; j <= i; ++j) b[i][j] = b[i - 1][j - 1] + (j <= i - 1 ? b[i - 1][j] : 0.0);
  }
  return b;
}

// Ryser's coefficient of a subset of s columns out of m, for n rows (zero for s > n).
std::vector<double> RyserCoefficients(int n, int m) {
  const auto binom = Binomials(m);
  std::vector<double> coef(m + 1, 0.0);
  for (int s = 0; s <= std::min(n, m); ++s) {
    coef[s] = ((n - s) % 2 == 0 ? 1.0 : -1.0) * binom[m - s][n - s];
  }
  return coef;
}

int CountTrailingZeros(uint64_t x) { return __builtin_ctzll(x); }
int PopCount(uint64_t x) { return __builtin_popcountll(x); }

// PermanentWithPrivateColumns without the checks.
double PrivateColumnsPermanent(const Eigen::MatrixXd& a, const Eigen::VectorXd& c) {
  const int n = static_cast<int>(a.rows());
  const int l = static_cast<int>(a.cols());
  if (n == 0) return 1.0;
  const std::vector<double> coef = RyserCoefficients(n, l + n);
  std::vector<double> rho(n, 0.0);
  std::vector<double> q(n + 1);
  // For a subset S_L of A's columns (row sums rho_i), the private columns taken are a subset
  // S_C of the rows; row i's sum is rho_i + c_i when i is in S_C, so the sum over all S_C of
  // size t of prod_i r_i is the coefficient of y^t in prod_i (rho_i + y (rho_i + c_i)).
  auto accumulate = [&](int s_l) {
    if (s_l > n) return 0.0;
    q.assign(n + 1, 0.0);
    q[0] = 1.0;
    for (int i = 0; i < n; ++i) {
      const double stay = rho[i], take = rho[i] + c[i];
      for (int t = i + 1; t >= 1; --t) q[t] = q[t] * stay + q[t - 1] * take;
      q[0] *= stay;
    }
    double sum = 0.0;
    for (int t = 0; s_l + t <= n; ++t) sum += coef[s_l + t] * q[t];
    return sum;
  };
  double total = accumulate(0);
  const uint64_t subsets = uint64_t{1} << l;
  for (uint64_t g = 1; g < subsets; ++g) {
    const int j = CountTrailingZeros(g);
    const uint64_t gray = g ^ (g >> 1);
    const double sign = (gray >> j) & 1 ? 1.0 : -1.0;
    for (int i = 0; i < n; ++i) rho[i] += sign * a(i, j);
    total += accumulate(PopCount(gray));
  }
  return total;
}

Eigen::MatrixXd WithoutRow(const Eigen::MatrixXd& a, int row) {
  Eigen::MatrixXd out(a.rows() - 1, a.cols());
  for (int i = 0, r = 0; i < a.rows(); ++i) {
    if (i != row) out.row(r++) = a.row(i);
  }
  return out;
}

Eigen::MatrixXd WithoutColumn(const Eigen::MatrixXd& a, int col) {
  Eigen::MatrixXd out(a.rows(), a.cols() - 1);
  for (int j = 0, r = 0; j < a.cols(); ++j) {
    if (j != col) out.col(r++) = a.col(j);
  }
  return out;
}

Eigen::VectorXd WithoutEntry(const Eigen::VectorXd& c, int k) {
  Eigen::VectorXd out(c.size() - 1);
  for (int i = 0, r = 0; i < c.size(); ++i) {
    if (i != k) out[r++] = c[i];
  }
  return out;
}

// Rows scaled to a largest entry (over A and c) of 1.
void NormaliseRows(Eigen::MatrixXd* a, Eigen::VectorXd* c) {
  for (int k = 0; k < a->rows(); ++k) {
    double top = (*c)[k];
    if (a->cols() > 0) top = std::max(top, a->row(k).maxCoeff());
    a->row(k) /= top;
    (*c)[k] /= top;
  }
}

void CheckMarginalInput(const Eigen::MatrixXd& a, const Eigen::VectorXd& c,
                        bool limit_columns = true) {
  CheckShape(a, c, limit_columns);
  if (c.size() > 0 && !(c.array() > 0).all()) {
    throw ValueError("association marginals: every new/clutter likelihood c(k) must be > 0");
  }
}

// Rows of non-negative weights scaled to sum 1 (round-off of the alternating sums removed).
void NormaliseWeights(Eigen::MatrixXd* w) {
  *w = w->cwiseMax(0.0);
  for (int k = 0; k < w->rows(); ++k) {
    const double sum = w->row(k).sum();
    if (sum > 0) w->row(k) /= sum;
  }
}

}  // namespace

double Permanent(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  if (n > m) {
    throw ValueError("permanent: " + std::to_string(n) + " rows > " + std::to_string(m) +
                     " columns (needs rows <= columns)");
  }
  if (m > kMaxPermanentColumns) {
    throw ValueError("permanent: " + std::to_string(m) + " columns, at most " +
                     std::to_string(kMaxPermanentColumns));
  }
  if (!a.allFinite()) throw ValueError("permanent matrix: entries must be finite");
  if (n == 0) return 1.0;
  const std::vector<double> coef = RyserCoefficients(n, m);
  std::vector<double> row_sum(n, 0.0);
  double total = 0.0;
  const uint64_t subsets = uint64_t{1} << m;
  for (uint64_t g = 1; g < subsets; ++g) {
    const int j = CountTrailingZeros(g);
    const uint64_t gray = g ^ (g >> 1);
    const double sign = (gray >> j) & 1 ? 1.0 : -1.0;
    for (int i = 0; i < n; ++i) row_sum[i] += sign * a(i, j);
    const int s = PopCount(gray);
    if (s > n) continue;
    double prod = coef[s];
    for (int i = 0; i < n; ++i) prod *= row_sum[i];
    total += prod;
  }
  return total;
}

double PermanentWithPrivateColumns(const Eigen::MatrixXd& a, const Eigen::VectorXd& c) {
  CheckShape(a, c);
  return PrivateColumnsPermanent(a, c);
}

Eigen::MatrixXd AssociationMarginals(const Eigen::MatrixXd& a_in, const Eigen::VectorXd& c_in) {
  CheckMarginalInput(a_in, c_in);
  Eigen::MatrixXd a = a_in;
  Eigen::VectorXd c = c_in;
  NormaliseRows(&a, &c);
  const int n = static_cast<int>(a.rows());
  const int l = static_cast<int>(a.cols());
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, l + 1);
  const double total = PrivateColumnsPermanent(a, c);
  for (int k = 0; k < n; ++k) {
    // Removing row k empties its private column, which then drops out of the minor.
    const Eigen::MatrixXd a_k = WithoutRow(a, k);
    const Eigen::VectorXd c_k = WithoutEntry(c, k);
    w(k, l) = c[k] * PrivateColumnsPermanent(a_k, c_k) / total;
    for (int j = 0; j < l; ++j) {
      if (a(k, j) == 0.0) continue;
      w(k, j) = a(k, j) * PrivateColumnsPermanent(WithoutColumn(a_k, j), c_k) / total;
    }
  }
  NormaliseWeights(&w);
  return w;
}

Eigen::MatrixXd KBestAssociationMarginals(const Eigen::MatrixXd& a_in, const Eigen::VectorXd& c_in,
                                          int k_best, int* num_found) {
  CheckMarginalInput(a_in, c_in, /*limit_columns=*/false);
  if (k_best < 1) throw ValueError("K-best associations: k must be >= 1");
  Eigen::MatrixXd a = a_in;
  Eigen::VectorXd c = c_in;
  NormaliseRows(&a, &c);
  const int n = static_cast<int>(a.rows());
  const int l = static_cast<int>(a.cols());
  // Costs -log likelihood over [A | diag(c)]; impossible pairs are infinite.
  Eigen::MatrixXd root = Eigen::MatrixXd::Constant(n, l + n, kInf);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < l; ++j) {
      if (a(i, j) > 0) root(i, j) = -std::log(a(i, j));
    }
    root(i, l + i) = -std::log(c[i]);
  }
  struct Node {
    Eigen::MatrixXd cost;
    std::vector<int> col_of_row;
    double total = 0.0;
  };
  auto solve = [n](Eigen::MatrixXd cost, Node* node) {
    const Assignment as = SolveAssignment(cost);
    if (static_cast<int>(as.pairs.size()) < n) return false;
    node->cost = std::move(cost);
    node->col_of_row = as.col_of_row;
    node->total = as.total_cost;
    return true;
  };
  auto worse = [](const Node& x, const Node& y) { return x.total > y.total; };
  std::priority_queue<Node, std::vector<Node>, decltype(worse)> queue(worse);
  Node first;
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, l + 1);
  int found = 0;
  if (n == 0 || solve(root, &first)) queue.push(std::move(first));
  double best_total = 0.0;
  while (found < k_best && !queue.empty()) {
    Node node = queue.top();
    queue.pop();
    if (found == 0) best_total = node.total;
    const double p = std::exp(-(node.total - best_total));
    for (int i = 0; i < n; ++i) {
      const int col = node.col_of_row[i];
      w(i, col < l ? col : l) += p;
    }
    ++found;
    // Murty's partition: subproblem i keeps the first i pairs and forbids the (i+1)-th.
    Eigen::MatrixXd base = node.cost;
    for (int i = 0; i < n; ++i) {
      const int col = node.col_of_row[i];
      Eigen::MatrixXd sub = base;
      sub(i, col) = kInf;
      Node child;
      if (solve(std::move(sub), &child)) queue.push(std::move(child));
      const double keep = base(i, col);
      base.row(i).setConstant(kInf);
      base.col(col).setConstant(kInf);
      base(i, col) = keep;
    }
  }
  if (num_found != nullptr) *num_found = found;
  NormaliseWeights(&w);
  return w;
}

}  // namespace rendezvous::association
