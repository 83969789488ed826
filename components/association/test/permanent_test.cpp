#include "rendezvous/association/permanent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "brute_force.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::association {
namespace {

using testing::BruteMarginals;
using testing::BrutePermanent;

Eigen::MatrixXd RandomMatrix(int rows, int cols, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd a(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) a(i, j) = u(*rng) < 0.2 ? 0.0 : u(*rng);
  }
  return a;
}

TEST(Permanent, MatchesBruteForceOnSquareAndRectangular) {
  std::mt19937 rng(7);
  for (int rows = 0; rows <= 5; ++rows) {
    for (int cols = std::max(rows, 1); cols <= 7; ++cols) {
      const Eigen::MatrixXd a = RandomMatrix(rows, cols, &rng);
      const double expected = BrutePermanent(a);
      EXPECT_NEAR(Permanent(a), expected, 1e-10 * std::max(1.0, expected)) << rows << " x " << cols;
    }
  }
}

TEST(Permanent, KnownValues) {
  EXPECT_DOUBLE_EQ(Permanent(Eigen::MatrixXd::Ones(4, 4)), 24.0);  // 4!
  EXPECT_DOUBLE_EQ(Permanent(Eigen::MatrixXd::Ones(2, 4)), 12.0);  // 4 * 3
  Eigen::MatrixXd a(2, 2);
  a << 1, 2, 3, 4;
  EXPECT_DOUBLE_EQ(Permanent(a), 1 * 4 + 2 * 3);
}

TEST(Permanent, PrivateColumnsMatchTheExplicitMatrix) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  for (int n = 0; n <= 5; ++n) {
    for (int l = 0; l <= 5; ++l) {
      const Eigen::MatrixXd a = RandomMatrix(n, l, &rng);
      Eigen::VectorXd c(n);
      for (int i = 0; i < n; ++i) c[i] = u(rng);
      Eigen::MatrixXd full = Eigen::MatrixXd::Zero(n, l + n);
      full.leftCols(l) = a;
      for (int i = 0; i < n; ++i) full(i, l + i) = c[i];
      const double expected = BrutePermanent(full);
      EXPECT_NEAR(PermanentWithPrivateColumns(a, c), expected, 1e-10 * std::max(1.0, expected))
          << n << " x " << l;
      EXPECT_NEAR(Permanent(full), expected, 1e-10 * std::max(1.0, expected));
    }
  }
}

TEST(Permanent, MarginalsMatchBruteForceAndSumToOne) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.01, 1.0);
  for (int n = 1; n <= 5; ++n) {
    for (int l = 0; l <= 5; ++l) {
      const Eigen::MatrixXd a = RandomMatrix(n, l, &rng);
      Eigen::VectorXd c(n);
      for (int i = 0; i < n; ++i) c[i] = u(rng);
      const Eigen::MatrixXd w = AssociationMarginals(a, c);
      const Eigen::MatrixXd expected = BruteMarginals(a, c);
      ASSERT_EQ(w.rows(), n);
      ASSERT_EQ(w.cols(), l + 1);
      EXPECT_LT((w - expected).cwiseAbs().maxCoeff(), 1e-9) << n << " x " << l;
      for (int k = 0; k < n; ++k) EXPECT_NEAR(w.row(k).sum(), 1.0, 1e-12);
    }
  }
}

TEST(Permanent, MarginalsStayAccurateOverAWideDynamicRange) {
  // Two detections that both fit landmark 0 well and everything else poorly: Ryser's
  // alternating sum cancels most here.
  Eigen::MatrixXd a(3, 3);
  a << 1.0, 1e-7, 0.0, 0.9, 0.0, 1e-6, 1e-8, 1e-5, 1.0;
  const Eigen::Vector3d c(1e-4, 2e-4, 1e-3);
  const Eigen::MatrixXd expected = BruteMarginals(a, c);
  const Eigen::MatrixXd w = AssociationMarginals(a, c);
  EXPECT_LT((w - expected).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Permanent, KBestIsExactWhenKCoversEveryAssociation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.01, 1.0);
  const Eigen::MatrixXd a = RandomMatrix(4, 4, &rng);
  Eigen::VectorXd c(4);
  for (int i = 0; i < 4; ++i) c[i] = u(rng);
  int found = 0;
  const Eigen::MatrixXd w = KBestAssociationMarginals(a, c, 100000, &found);
  int count = 0;
  testing::ForEachInjective(4, 4, true, [&](const std::vector<int>& m) {
    bool possible = true;
    for (int i = 0; i < 4; ++i) possible = possible && (m[i] < 0 || a(i, m[i]) > 0);
    count += possible;
  });
  EXPECT_EQ(found, count);
  EXPECT_LT((w - BruteMarginals(a, c)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Permanent, KBestWithFewAssociationsIsClose) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(5, 5);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) a(i, j) = i == j ? 1.0 : 0.02 * u(rng);
  }
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(5, 0.01);
  const Eigen::MatrixXd w = KBestAssociationMarginals(a, c, 50);
  EXPECT_LT((w - BruteMarginals(a, c)).cwiseAbs().maxCoeff(), 0.02);
}

TEST(Permanent, KBestTakesMoreColumnsThanTheExactSums) {
  // 2 detections, 35 landmarks: too many for 2^L, but only 3 associations are possible.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, kMaxPermanentColumns + 5);
  a(0, 3) = 1.0;
  a(1, 34) = 0.5;
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(2, 0.1);
  EXPECT_THROW(AssociationMarginals(a, c), ValueError);
  int found = 0;
  const Eigen::MatrixXd w = KBestAssociationMarginals(a, c, 100, &found);
  EXPECT_EQ(found, 4);  // each detection on its landmark or new, independently
  EXPECT_NEAR(w(0, 3), 1.0 / 1.1, 1e-12);
  EXPECT_NEAR(w(1, 34), 0.5 / 0.6, 1e-12);
  EXPECT_NEAR(w.row(1).sum(), 1.0, 1e-12);
}

TEST(Permanent, BadInputIsAValueError) {
  EXPECT_THROW(Permanent(Eigen::MatrixXd::Ones(3, 2)), ValueError);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Ones(2, 2);
  nan(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Permanent(nan), ValueError);
  EXPECT_THROW(PermanentWithPrivateColumns(Eigen::MatrixXd::Ones(2, 2), Eigen::VectorXd::Ones(3)),
               ValueError);
  EXPECT_THROW(AssociationMarginals(Eigen::MatrixXd::Ones(2, 2), Eigen::Vector2d(1, 0)),
               ValueError);
  EXPECT_THROW(Permanent(Eigen::MatrixXd::Ones(1, 31)), ValueError);
  try {
    AssociationMarginals(nan, Eigen::Vector2d(1, 1));
    FAIL() << "no throw";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rendezvous::association
