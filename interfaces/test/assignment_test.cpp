#include "rendezvous/interfaces/assignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Every partial matching of assignable pairs, by recursion over rows: the best has the most
// pairs, then the least cost.
void BruteForce(const Eigen::MatrixXd& c, double gate, int row, std::vector<bool>* used, int n,
                double sum, int* best_n, double* best_sum) {
  if (row == c.rows()) {
    if (n > *best_n || (n == *best_n && sum < *best_sum)) {
      *best_n = n;
      *best_sum = sum;
    }
    return;
  }
  BruteForce(c, gate, row + 1, used, n, sum, best_n, best_sum);
  for (int j = 0; j < c.cols(); ++j) {
    if ((*used)[j] || !(c(row, j) <= gate) || std::isinf(c(row, j))) continue;
    (*used)[j] = true;
    BruteForce(c, gate, row + 1, used, n + 1, sum + c(row, j), best_n, best_sum);
    (*used)[j] = false;
  }
}

// The returned assignment is one-to-one, uses only assignable pairs and adds up.
void ExpectConsistent(const Eigen::MatrixXd& c, double gate, const Assignment& a) {
  ASSERT_EQ(a.col_of_row.size(), static_cast<size_t>(c.rows()));
  ASSERT_EQ(a.row_of_col.size(), static_cast<size_t>(c.cols()));
  double sum = 0.0;
  for (const auto& [r, j] : a.pairs) {
    EXPECT_EQ(a.col_of_row[r], j);
    EXPECT_EQ(a.row_of_col[j], r);
    EXPECT_LE(c(r, j), gate);
    sum += c(r, j);
  }
  int assigned_rows = 0, assigned_cols = 0;
  for (int j : a.col_of_row) assigned_rows += j >= 0;
  for (int r : a.row_of_col) assigned_cols += r >= 0;
  EXPECT_EQ(assigned_rows, static_cast<int>(a.pairs.size()));
  EXPECT_EQ(assigned_cols, static_cast<int>(a.pairs.size()));
  EXPECT_NEAR(a.total_cost, sum, 1e-12);
}

TEST(AssignmentParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(AssignmentParams{}.IsValid(&why)) << why;
}

TEST(AssignmentParams, NanGateIsInvalid) {
  AssignmentParams p;
  p.max_cost = std::nan("");
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("max_cost"), std::string::npos) << why;
  EXPECT_THROW(SolveAssignment(Eigen::MatrixXd::Zero(2, 2), p), ConfigError);
}

TEST(Assignment, KnownSquareOptimum) {
  Eigen::MatrixXd c(3, 3);
  c << 4, 1, 3, 2, 0, 5, 3, 2, 2;
  const Assignment a = SolveAssignment(c);
  EXPECT_EQ(a.col_of_row, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(a.total_cost, 5.0);
}

TEST(Assignment, EmptyMatricesAssignNothing) {
  for (const auto& [r, c] : {std::pair<int, int>{0, 0}, {0, 3}, {4, 0}}) {
    const Assignment a = SolveAssignment(Eigen::MatrixXd::Zero(r, c));
    EXPECT_TRUE(a.pairs.empty());
    EXPECT_EQ(a.col_of_row, std::vector<int>(r, -1));
    EXPECT_EQ(a.row_of_col, std::vector<int>(c, -1));
    EXPECT_EQ(a.total_cost, 0.0);
  }
}

TEST(Assignment, WideAndTallMatricesAssignTheShortSide) {
  Eigen::MatrixXd wide(2, 4);
  wide << 9, 1, 9, 9, 9, 2, 3, 9;
  const Assignment w = SolveAssignment(wide);
  EXPECT_EQ(w.col_of_row, (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(w.total_cost, 4.0);
  const Assignment t = SolveAssignment(wide.transpose());
  EXPECT_EQ(t.row_of_col, (std::vector<int>{1, 2}));
  EXPECT_EQ(t.col_of_row, (std::vector<int>{-1, 0, 1, -1}));
  EXPECT_DOUBLE_EQ(t.total_cost, 4.0);
}

TEST(Assignment, GatedPairsAreNeverAssigned) {
  Eigen::MatrixXd c(3, 3);
  c << 0.2, 5.0, 5.0, 0.1, 5.0, 5.0, 5.0, 5.0, 0.9;
  AssignmentParams p;
  p.max_cost = 1.0;
  const Assignment a = SolveAssignment(c, p);
  EXPECT_EQ(a.col_of_row, (std::vector<int>{-1, 0, 2}));  // the cheaper claimant wins column 0
  EXPECT_EQ(a.row_of_col, (std::vector<int>{1, -1, 2}));
  EXPECT_DOUBLE_EQ(a.total_cost, 1.0);
  p.max_cost = 0.05;
  EXPECT_TRUE(SolveAssignment(c, p).pairs.empty());
}

TEST(Assignment, CostAtTheGateIsAssignable) {
  AssignmentParams p;
  p.max_cost = 1.0;
  EXPECT_EQ(SolveAssignment(Eigen::MatrixXd::Constant(1, 1, 1.0), p).pairs.size(), 1u);
}

TEST(Assignment, PrefersMorePairsOverLowerCost) {
  // Row 0 alone to column 0 costs 0, but then row 1 has nobody: two pairs at cost 2 win.
  Eigen::MatrixXd c(2, 2);
  c << 0.0, 1.0, 1.0, kInf;
  const Assignment a = SolveAssignment(c);
  EXPECT_EQ(a.col_of_row, (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(a.total_cost, 2.0);
}

TEST(Assignment, NanCostThrowsNamingTheEntry) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 3);
  c(1, 2) = std::nan("");
  try {
    SolveAssignment(c);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cost(1, 2)"), std::string::npos) << e.what();
  }
}

TEST(Assignment, MatchesBruteForceOnRandomGatedMatrices) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> size(0, 5);
  std::uniform_real_distribution<double> value(-1.0, 3.0);
  std::uniform_int_distribution<int> coin(0, 9);
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::MatrixXd c(size(rng), size(rng));
    for (int i = 0; i < c.rows(); ++i) {
      for (int j = 0; j < c.cols(); ++j) {
        c(i, j) = coin(rng) == 0 ? kInf : value(rng);
        if (coin(rng) == 1) c(i, j) = 1.0;  // ties
      }
    }
    AssignmentParams p;
    p.max_cost = trial % 3 == 0 ? kInf : std::uniform_real_distribution<double>(-0.5, 3.0)(rng);
    const Assignment a = SolveAssignment(c, p);
    ExpectConsistent(c, p.max_cost, a);
    std::vector<bool> used(c.cols(), false);
    int best_n = -1;
    double best_sum = 0.0;
    BruteForce(c, p.max_cost, 0, &used, 0, 0.0, &best_n, &best_sum);
    ASSERT_EQ(static_cast<int>(a.pairs.size()), best_n) << "trial " << trial << "\n" << c;
    ASSERT_NEAR(a.total_cost, best_sum, 1e-9) << "trial " << trial << "\n" << c;
  }
}

}  // namespace
}  // namespace rendezvous
