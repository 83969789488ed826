#include "rendezvous/optimizer/certificate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/objective.h"
#include "rendezvous/test_support/data.h"

namespace rendezvous::optimizer {
namespace {

// A noisy 3D grid (odometry along a snake, loop closures to the neighbours below).
PoseGraph CertificateGrid(int side, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::vector<Pose3> truth;
  PoseGraph g;
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        truth.push_back(Pose3(so3::Exp(Eigen::Vector3d(0.1 * z, 0.05 * y, 0.3 * (x + y + z))),
                              Eigen::Vector3d(x, y, z)));
        g.AddVariable(Key::Pose(0, truth.size() - 1));
      }
  auto add = [&](int i, int j) {
    RelativePoseFactor f;
    f.from = Key::Pose(0, i);
    f.to = Key::Pose(0, j);
    const Pose3 rel = truth[i].Inverse() * truth[j];
    Vector6 d;
    for (int k = 0; k < 6; ++k) d[k] = gauss(rng);
    f.T_from_to = Pose3(rel.R * so3::Exp(d.tail<3>()), rel.t + d.head<3>());
    f.information = Matrix6::Identity() / (noise * noise);
    f.ComputeIsotropicWeights();
    g.AddFactor(f);
  };
  const int n = side * side * side;
  for (int i = 0; i + 1 < n; ++i) add(i, i + 1);
  for (int i = 0; i + side < n; ++i) add(i, i + side);
  for (int i = 0; i + side * side < n; ++i) add(i, i + side * side);
  return g;
}

// A planar graph: a square loop of 2 x 6 poses in a g2o text (EDGE_SE2, lifted to 3D).
PoseGraph CertificatePlanarLoop() {
  std::ostringstream text;
  const double step_noise[12] = {0.01,  -0.02,  0.015, 0.0,    -0.01, 0.02,
                                 0.005, -0.015, 0.01,  -0.005, 0.02,  -0.01};
  for (int i = 0; i < 12; ++i) {
    const int j = (i + 1) % 12;
    const double dth = (i % 3 == 2 ? M_PI / 2 : 0.0) + step_noise[i];
    text << "EDGE_SE2 " << i << " " << j << " " << 1.0 + 0.5 * step_noise[(i + 5) % 12] << " "
         << step_noise[(i + 3) % 12] << " " << dth << " 100 0 0 100 0 400\n";
  }
  return ReadG2oText(text.str(), "planar_loop");
}

// Odometry initial guess: compose the factors i -> i + 1 from pose 0 (a deliberately
// non-optimal point; loop closures are ignored).
std::vector<Pose3> CertificateOdometry(const PoseGraph& g) {
  std::vector<Pose3> poses(g.NumVariables());
  std::vector<bool> set(g.NumVariables(), false);
  set[0] = true;
  for (size_t k = 1; k < g.NumVariables(); ++k) {
    for (const auto& f : g.factors()) {
      if (g.IndexOf(f.to) == k && g.IndexOf(f.from) == k - 1) {
        poses[k] = poses[k - 1] * f.T_from_to;
        set[k] = true;
        break;
      }
    }
    if (!set[k]) ADD_FAILURE() << "no odometry factor into pose " << k;
  }
  return poses;
}

TEST(CertificateParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(CertificateParams().IsValid(&why)) << why;
  CertificateParams bad;
  bad.lanczos_vectors = 2;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("lanczos_vectors"), std::string::npos);
}

TEST(Certificate, CertifiesTheOptimumOfANoisyGrid) {
  const PoseGraph g = CertificateGrid(4, 0.05, 3);
  auto poses = ChordalInitialization(g);
  ASSERT_TRUE(SolveCentralized(g, &poses).converged());
  const double cost = ChordalCost(g, poses);
  const Certificate c = VerifyGlobalOptimality(g, poses, cost);
  EXPECT_EQ(c.dimension, 3);
  EXPECT_TRUE(c.lanczos_converged) << c.message;
  EXPECT_TRUE(c.certified) << c.message << " lambda_min " << c.min_eigenvalue << " eta " << c.eta;
  EXPECT_TRUE(c.positive_definite_shift) << c.message;
  // S R^T = 0 at a critical point, so lambda_min is 0 (not positive): a wrong Q or Lambda would
  // leave R^T outside the kernel and move lambda_min away from 0.
  EXPECT_LT(std::abs(c.min_eigenvalue), 1e-8 * c.max_eigenvalue) << c.min_eigenvalue;
  // With optimal translations, tr(Q R^T R) is F itself.
  EXPECT_NEAR(c.reduced_cost, cost, 1e-9 * cost);
  EXPECT_LT(c.suboptimality_bound, 1e-6 * cost);
  EXPECT_GT(c.lanczos_iterations, 0);
}

TEST(Certificate, RejectsTheOdometryGuessWithAValidBound) {
  const PoseGraph g = CertificateGrid(4, 0.05, 3);
  auto optimum = ChordalInitialization(g);
  ASSERT_TRUE(SolveCentralized(g, &optimum).converged());
  const double f_opt = ChordalCost(g, optimum);
  const auto guess = CertificateOdometry(g);
  const double cost = ChordalCost(g, guess);
  ASSERT_GT(cost, 1.5 * f_opt);
  const Certificate c = VerifyGlobalOptimality(g, guess, cost);
  EXPECT_TRUE(c.lanczos_converged) << c.message;
  EXPECT_FALSE(c.certified);
  EXPECT_LT(c.min_eigenvalue, -c.eta);
  // The bound holds: F(x) - f* <= bound, and the dual bound is below the optimum.
  EXPECT_GE(c.suboptimality_bound, cost - f_opt);
  EXPECT_LE(c.dual_bound, f_opt * (1 + 1e-9));
}

TEST(Certificate, LanczosMatchesTheDenseSpectrum) {
  // Same point, once through Lanczos and once densely (a Krylov size above d n): the minimum
  // eigenvalues agree.
  const PoseGraph g = CertificateGrid(3, 0.1, 5);  // 27 poses, d n = 81
  auto optimum = ChordalInitialization(g);
  ASSERT_TRUE(SolveCentralized(g, &optimum).converged());
  for (const auto& poses : {CertificateOdometry(g), optimum}) {
    const double cost = ChordalCost(g, poses);
    const Certificate lanczos = VerifyGlobalOptimality(g, poses, cost);
    CertificateParams dense_params;
    dense_params.lanczos_vectors = 100;
    const Certificate dense = VerifyGlobalOptimality(g, poses, cost, dense_params);
    EXPECT_EQ(dense.lanczos_iterations, 0);
    EXPECT_NEAR(lanczos.min_eigenvalue, dense.min_eigenvalue, 1e-6 * dense.max_eigenvalue);
    EXPECT_NEAR(lanczos.max_eigenvalue, dense.max_eigenvalue, 1e-6 * dense.max_eigenvalue);
    EXPECT_EQ(lanczos.certified, dense.certified);
  }
}

TEST(Certificate, PlanarGraphIsCertifiedIn2D) {
  const PoseGraph g = CertificatePlanarLoop();
  auto poses = ChordalInitialization(g);
  ASSERT_TRUE(SolveCentralized(g, &poses).converged());
  const double cost = ChordalCost(g, poses);
  const Certificate c = VerifyGlobalOptimality(g, poses, cost);
  EXPECT_EQ(c.dimension, 2);
  EXPECT_TRUE(c.certified) << c.message << " lambda_min " << c.min_eigenvalue;
  EXPECT_LT(c.suboptimality_bound, 1e-6 * cost);
  // A 90-degree error on one rotation is far from optimal and is not certified.
  auto bad = poses;
  bad[6].R = so3::Exp(Eigen::Vector3d(0, 0, M_PI / 2)) * bad[6].R;
  const double bad_cost = ChordalCost(g, bad);
  const Certificate b = VerifyGlobalOptimality(g, bad, bad_cost);
  EXPECT_EQ(b.dimension, 2);
  EXPECT_FALSE(b.certified);
  EXPECT_GE(b.suboptimality_bound, bad_cost - cost);
}

TEST(Certificate, DisconnectedGraphIsAProblemError) {
  PoseGraph g;
  for (int i = 0; i < 4; ++i) g.AddVariable(Key::Pose(0, i));
  RelativePoseFactor f;
  f.from = Key::Pose(0, 0);
  f.to = Key::Pose(0, 1);
  g.AddFactor(f);
  f.from = Key::Pose(0, 2);
  f.to = Key::Pose(0, 3);
  g.AddFactor(f);
  const std::vector<Pose3> poses(4);
  EXPECT_THROW(VerifyGlobalOptimality(g, poses, 0.0), ProblemError);
  EXPECT_THROW(VerifyGlobalOptimality(g, std::vector<Pose3>(3), 0.0), ProblemError);
}

struct CertificateCase {
  const char* file;
  double f_star;
  int dimension;
};

class CertificateOnSharedGraph : public ::testing::TestWithParam<CertificateCase> {};

// At the solver's optimum the shared graph is certified; its odometry guess is not, and the
// bound there is at least its true gap to SE-Sync's F* (data README).
TEST_P(CertificateOnSharedGraph, CertifiesOptimumAndBoundsOdometry) {
  const CertificateCase c = GetParam();
  const std::string rel = std::string("pose_graphs/") + c.file + ".g2o";
  RENDEZVOUS_REQUIRE_DATA(rel);
  const PoseGraph g = ReadG2o(DataPath(rel));
  auto poses = ChordalInitialization(g);
  ASSERT_TRUE(SolveCentralized(g, &poses).converged());
  const double cost = ChordalCost(g, poses);
  const Certificate opt = VerifyGlobalOptimality(g, poses, cost);
  EXPECT_EQ(opt.dimension, c.dimension);
  EXPECT_TRUE(opt.certified) << opt.message << " lambda_min " << opt.min_eigenvalue;
  EXPECT_LT(opt.suboptimality_bound, 1e-6 * c.f_star);
  EXPECT_LE(opt.dual_bound, c.f_star * (1 + 1e-6));

  const auto guess = CertificateOdometry(g);
  const double guess_cost = ChordalCost(g, guess);
  const Certificate odo = VerifyGlobalOptimality(g, guess, guess_cost);
  EXPECT_FALSE(odo.certified);
  EXPECT_TRUE(odo.lanczos_converged) << odo.message;
  EXPECT_GE(odo.suboptimality_bound, guess_cost - c.f_star);

  // Close to the optimum (one Newton step from chordal initialisation) lambda_min is a small
  // negative number that the shifted problem alone estimated 2.4 times too small on torus3D
  // (bound 4.14 for a gap of 4.24); the bound must still hold.
  auto near = ChordalInitialization(g);
  SolverParams one;
  one.max_iterations = 1;
  SolveCentralized(g, &near, one);
  const double near_cost = ChordalCost(g, near);
  const Certificate n1 = VerifyGlobalOptimality(g, near, near_cost);
  if (near_cost > c.f_star * (1 + 1e-6)) {
    EXPECT_FALSE(n1.certified);
    EXPECT_TRUE(n1.lanczos_converged) << n1.message;
  }
  EXPECT_GE(n1.suboptimality_bound, near_cost - c.f_star * (1 + 1e-8));
}

// From random rotations (all translations 0) the solver converges on tinyGrid3D sometimes to
// SE-Sync's optimum and sometimes to a local minimum (e.g. F = 320.88 against F* = 18.52):
// the certificate must tell which is which, on converged stationary points.
TEST(Certificate, SeparatesLocalMinimaFromTheOptimum) {
  const std::string rel = "pose_graphs/tinyGrid3D.g2o";
  RENDEZVOUS_REQUIRE_DATA(rel);
  const PoseGraph g = ReadG2o(DataPath(rel));
  const double f_star = 18.51936646;
  int local_minima = 0, optima = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss(0.0, 3.0);
    std::vector<Pose3> poses(g.NumVariables());
    for (size_t k = 1; k < poses.size(); ++k) {
      poses[k].R = so3::Exp(Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)));
    }
    SolverParams sp;
    sp.max_iterations = 300;
    if (!SolveCentralized(g, &poses, sp).converged()) continue;
    const double cost = ChordalCost(g, poses);
    const Certificate c = VerifyGlobalOptimality(g, poses, cost);
    const bool optimal = cost < f_star * (1 + 1e-6);
    (optimal ? optima : local_minima) += 1;
    EXPECT_EQ(c.certified, optimal) << "seed " << seed << " F = " << cost;
    EXPECT_GE(c.suboptimality_bound, cost - f_star * (1 + 1e-8)) << "seed " << seed;
    if (!optimal) {
      EXPECT_LT(c.min_eigenvalue, -c.eta) << "seed " << seed;
    }
  }
  EXPECT_GE(local_minima, 1);
  EXPECT_GE(optima, 1);
}

INSTANTIATE_TEST_SUITE_P(SeSyncBenchmarks, CertificateOnSharedGraph,
                         ::testing::Values(CertificateCase{"tinyGrid3D", 18.51936646, 3},
                                           CertificateCase{"smallGrid3D", 1025.398056, 3},
                                           CertificateCase{"torus3D", 24227.04558, 3},
                                           CertificateCase{"intel", 52.34822759, 2}),
                         [](const auto& info) { return std::string(info.param.file); });

}  // namespace
}  // namespace rendezvous::optimizer
