#include "rendezvous/optimizer/centralized_solver.h"

#include <gtest/gtest.h>

#include <random>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/test_support/data.h"

namespace rendezvous::optimizer {
namespace {

// A noisy 3D grid graph (odometry along a snake plus loop closures to neighbours below).
PoseGraph NoisyGrid(int side, double noise, unsigned seed, std::vector<Pose3>* truth) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  PoseGraph g;
  truth->clear();
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const double yaw = 0.3 * (x + y + z);
        truth->push_back(
            Pose3(so3::Exp(Eigen::Vector3d(0.1 * z, 0.05 * y, yaw)), Eigen::Vector3d(x, y, z)));
        g.AddVariable(Key::Pose(0, truth->size() - 1));
      }
  auto add = [&](int i, int j) {
    RelativePoseFactor f;
    f.from = Key::Pose(0, i);
    f.to = Key::Pose(0, j);
    const Pose3 rel = (*truth)[i].Inverse() * (*truth)[j];
    Vector6 d;
    for (int k = 0; k < 6; ++k) d[k] = n(rng);
    f.T_from_to = Pose3(rel.R * so3::Exp(d.tail<3>()), rel.t + d.head<3>());
    f.information = Matrix6::Identity() * (noise > 0 ? 1.0 / (noise * noise) : 1.0);
    f.ComputeIsotropicWeights();
    g.AddFactor(f);
  };
  const int n_all = side * side * side;
  for (int i = 0; i + 1 < n_all; ++i) add(i, i + 1);
  for (int i = 0; i + side < n_all; ++i) add(i, i + side);
  for (int i = 0; i + side * side < n_all; ++i) add(i, i + side * side);
  return g;
}

TEST(ChordalInitialization, RecoversNoiseFreeGraphExactly) {
  std::vector<Pose3> truth;
  const PoseGraph g = NoisyGrid(3, 0.0, 1, &truth);
  const auto init = ChordalInitialization(g);
  for (size_t i = 0; i < truth.size(); ++i) {
    const Pose3 expected = truth[0].Inverse() * truth[i];  // anchor at identity
    EXPECT_LT((init[i].Matrix() - expected.Matrix()).norm(), 1e-9) << i;
  }
  EXPECT_LT(ChordalCost(g, init), 1e-18);
}

TEST(ChordalInitialization, DisconnectedGraphIsRejected) {
  PoseGraph g;
  RelativePoseFactor f;
  f.from = Key::Pose(0, 0);
  f.to = Key::Pose(0, 1);
  g.AddFactor(f);
  f.from = Key::Pose(0, 2);
  f.to = Key::Pose(0, 3);
  g.AddFactor(f);
  try {
    ChordalInitialization(g);
    FAIL() << "expected ProblemError";
  } catch (const ProblemError& e) {
    EXPECT_NE(std::string(e.what()).find("disconnected"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("2 of 4"), std::string::npos);
  }
}

TEST(ChordalInitialization, AnchorOutOfRangeIsAConfigError) {
  std::vector<Pose3> truth;
  const PoseGraph g = NoisyGrid(2, 0.0, 1, &truth);
  ChordalParams params;
  params.anchor = 8;
  try {
    ChordalInitialization(g, params);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "anchor");
    EXPECT_NE(std::string(e.what()).find("index 8 out of range for 8 variables"),
              std::string::npos);
  }
}

TEST(CentralizedSolver, EstimateCountMismatchIsAValueError) {
  std::vector<Pose3> truth;
  const PoseGraph g = NoisyGrid(2, 0.0, 1, &truth);
  std::vector<Pose3> poses(3);
  try {
    SolveCentralized(g, &poses);
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("3 estimates for 8 variables"), std::string::npos);
  }
}

TEST(CentralizedSolver, ReducesCostOnNoisyGrid) {
  for (Objective obj : {Objective::kChordal, Objective::kGeodesic}) {
    std::vector<Pose3> truth;
    const PoseGraph g = NoisyGrid(4, 0.05, 2, &truth);
    auto poses = ChordalInitialization(g);
    SolverParams p;
    p.objective = obj;
    const Summary s = SolveCentralized(g, &poses, p);
    EXPECT_TRUE(s.converged()) << s.message;
    EXPECT_LT(s.final_cost, s.initial_cost);
    EXPECT_GT(s.iterations, 0);
    // At the optimum the gradient vanishes: a further run cannot decrease the cost noticeably.
    auto again = poses;
    const Summary s2 = SolveCentralized(g, &again, p);
    EXPECT_NEAR(s2.final_cost, s.final_cost, 1e-9 * s.final_cost);
  }
}

TEST(CentralizedSolver, ConvergesFromPerturbedStartWithDamping) {
  std::vector<Pose3> truth;
  const PoseGraph g = NoisyGrid(3, 0.01, 4, &truth);
  auto ref = ChordalInitialization(g);
  SolverParams p;
  SolveCentralized(g, &ref, p);
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 0.3);
  auto poses = ref;
  for (size_t i = 1; i < poses.size(); ++i) {
    Vector6 d;
    for (int k = 0; k < 6; ++k) d[k] = n(rng);
    poses[i] = Pose3(poses[i].R * so3::Exp(d.tail<3>()), poses[i].t + d.head<3>());
  }
  p.initial_lambda = 1e-3;
  const Summary s = SolveCentralized(g, &poses, p);
  EXPECT_TRUE(s.converged());
  EXPECT_NEAR(s.final_cost, ChordalCost(g, ref), 1e-6 * ChordalCost(g, ref));
}

// Steps solved by CG with the previous iteration's factor reach the optimum that factorising
// every iteration reaches, with fewer factorisations.
TEST(CentralizedSolver, LaggedFactorStepsReachTheSameOptimumWithFewerFactorisations) {
  std::vector<Pose3> truth;
  const PoseGraph g = NoisyGrid(5, 0.05, 7, &truth);
  const auto start = ChordalInitialization(g);
  SolverParams every;
  every.max_lagged_cg_iterations = 0;
  auto reference = start;
  const Summary s_every = SolveCentralized(g, &reference, every);
  auto lagged = start;
  const Summary s_lagged = SolveCentralized(g, &lagged, SolverParams());
  ASSERT_TRUE(s_every.converged()) << s_every.message;
  ASSERT_TRUE(s_lagged.converged()) << s_lagged.message;
  EXPECT_EQ(s_every.lagged_steps, 0);
  EXPECT_EQ(s_every.factorizations, s_every.iterations);
  EXPECT_GT(s_lagged.lagged_steps, 0);
  EXPECT_GT(s_lagged.lagged_cg_iterations, 0);
  EXPECT_LT(s_lagged.factorizations, s_every.factorizations);
  EXPECT_NEAR(s_lagged.final_cost, s_every.final_cost, 1e-10 * s_every.final_cost);
  for (size_t i = 0; i < lagged.size(); ++i) {
    EXPECT_LT((lagged[i].t - reference[i].t).norm(), 1e-6) << "pose " << i;
  }
}

TEST(SolverParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(SolverParams().IsValid(&why)) << why;
  SolverParams bad;
  bad.max_iterations = 0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("max_iterations"), std::string::npos);
  SolverParams negative;
  negative.max_lagged_cg_iterations = -1;
  EXPECT_FALSE(negative.IsValid(&why));
  EXPECT_NE(why.find("max_lagged_cg_iterations"), std::string::npos);
}

struct Certified {
  const char* file;
  double f_star;
  double tolerance;
};

class CertifiedOptimum : public ::testing::TestWithParam<Certified> {};

// From chordal initialisation the chordal objective reaches SE-Sync's certified optimum
// (values from the data README).
TEST_P(CertifiedOptimum, ReachesFStar) {
  const Certified c = GetParam();
  const std::string rel = std::string("pose_graphs/") + c.file + ".g2o";
  RENDEZVOUS_REQUIRE_DATA(rel);
  const PoseGraph g = ReadG2o(DataPath(rel));
  auto poses = ChordalInitialization(g);
  const Summary s = SolveCentralized(g, &poses);
  EXPECT_TRUE(s.converged()) << s.message;
  const double gap = (s.final_cost - c.f_star) / c.f_star;
  // One-sided above: nothing can beat a certified optimum, and on parking-garage we land
  // 1.02e-6 *below* the listed F* (the listed value is SE-Sync's solution evaluated after being
  // written out with finite precision). Below, a small slack still catches lost edges.
  EXPECT_LT(gap, c.tolerance) << c.file << ": F = " << s.final_cost << " F* = " << c.f_star;
  EXPECT_GT(gap, -1e-5) << c.file << ": F = " << s.final_cost << " F* = " << c.f_star;
  RecordProperty("relative_gap", std::to_string(gap));
}

INSTANTIATE_TEST_SUITE_P(
    SeSyncBenchmarks, CertifiedOptimum,
    ::testing::Values(
        Certified{"tinyGrid3D", 18.51936646, 1e-6}, Certified{"smallGrid3D", 1025.398056, 1e-6},
        Certified{"sphere2500", 1687.005822, 1e-6}, Certified{"torus3D", 24227.04558, 1e-6},
        Certified{"parking-garage", 1.262525713, 1e-6}, Certified{"cubicle", 717.1259948, 1e-6},
        Certified{"CSAIL", 31.70371599, 5e-5}, Certified{"intel", 52.34822759, 5e-5},
        Certified{"MIT", 61.15411609, 5e-5}, Certified{"manhattan", 6431.39139, 5e-5},
        Certified{"kitti_00", 125.6935145, 5e-5}, Certified{"city10000", 638.6246219, 5e-5}),
    [](const auto& info) {
      std::string n = info.param.file;
      for (auto& ch : n)
        if (!isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

}  // namespace
}  // namespace rendezvous::optimizer
