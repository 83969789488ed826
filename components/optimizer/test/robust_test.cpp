#include "rendezvous/optimizer/robust.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/so3.h"
#include "rendezvous/optimizer/robust_solve.h"

namespace rendezvous::optimizer {
namespace {

// Two laps of a circle (poses i and i + lap see the same place): odometry and true loop
// closures with small noise, plus `outliers` loop closures with random measurements between
// random poses. Returns the graph; `outlier` flags the injected factors.
PoseGraph RobustTestGraph(int lap, int outliers, unsigned seed, std::vector<bool>* outlier) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double sigma_t = 0.05, sigma_r = 0.01;  // below the information's 0.1 and 0.026
  auto truth = [&](int i) {
    const double a = 2 * M_PI * (i % lap) / lap;
    return Pose3(so3::Exp(Eigen::Vector3d(0, 0, a + M_PI / 2)),
                 Eigen::Vector3d(10 * std::cos(a), 10 * std::sin(a), 0.02 * i));
  };
  auto noisy = [&](const Pose3& T) {
    Vector6 xi;
    for (int k = 0; k < 3; ++k) xi[k] = sigma_t * noise(rng);
    for (int k = 3; k < 6; ++k) xi[k] = sigma_r * noise(rng);
    return T * se3::Exp(xi);
  };
  PoseGraph g;
  const int n = 2 * lap;
  for (int i = 0; i < n; ++i) g.AddVariable(Key::Pose(0, i));
  auto add = [&](int i, int j, const Pose3& z, bool bad) {
    RelativePoseFactor f;
    f.from = Key::Pose(0, i);
    f.to = Key::Pose(0, j);
    f.T_from_to = z;
    f.information.diagonal() << 100, 100, 100, 1459, 1459, 1459;
    f.ComputeIsotropicWeights();
    g.AddFactor(f);
    outlier->push_back(bad);
  };
  for (int i = 0; i + 1 < n; ++i) add(i, i + 1, noisy(truth(i).Inverse() * truth(i + 1)), false);
  for (int i = 0; i < lap; i += 2)
    add(i, i + lap, noisy(truth(i).Inverse() * truth(i + lap)), false);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < outliers; ++k) {
    int i = pick(rng), j = pick(rng);
    while (std::abs(i - j) < 2) j = pick(rng);
    add(i, j,
        Pose3(so3::Exp(Eigen::Vector3d(u(rng), u(rng), 3 * u(rng))),
              Eigen::Vector3d(8 * u(rng), 8 * u(rng), u(rng))),
        true);
  }
  return g;
}

double RobustTestOptimum(const PoseGraph& g) {
  std::vector<Pose3> poses = ChordalInitialization(g);
  SolveCentralized(g, &poses);
  return ChordalCost(g, poses);
}

TEST(RobustMode, StringRoundTripAndBadValue) {
  for (auto m : {RobustMode::kNone, RobustMode::kPcm, RobustMode::kGnc, RobustMode::kPcmGnc}) {
    EXPECT_EQ(RobustModeFromString(ToString(m)), m);
  }
  try {
    RobustModeFromString("gnc+pcm", "--robust");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--robust: unknown robust mode 'gnc+pcm'"),
              std::string::npos)
        << e.what();
  }
}

TEST(RobustParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(PcmParams().IsValid(&why)) << why;
  EXPECT_TRUE(GncParams().IsValid(&why)) << why;
  GncParams bad;
  bad.mu_factor = 1.0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("mu_factor"), std::string::npos);
}

TEST(Odometry, ConsecutiveIndicesOfOneRobot) {
  RelativePoseFactor f;
  f.from = Key::Pose(1, 4);
  f.to = Key::Pose(1, 5);
  EXPECT_TRUE(IsOdometry(f));
  f.to = Key::Pose(1, 3);
  EXPECT_TRUE(IsOdometry(f));
  f.to = Key::Pose(1, 7);
  EXPECT_FALSE(IsOdometry(f));
  f.to = Key::Pose(2, 5);
  EXPECT_FALSE(IsOdometry(f));
}

// Vertices 1..5 form the unique largest clique; 0, 6, 7 hang off it in triangles.
AdjacencyList KnownCliqueGraph() {
  AdjacencyList adj(8);
  auto edge = [&](int a, int b) {
    adj[a].push_back(b);
    adj[b].push_back(a);
  };
  for (int a = 1; a <= 5; ++a) {
    for (int b = a + 1; b <= 5; ++b) edge(a, b);
  }
  edge(0, 1), edge(0, 2), edge(6, 5), edge(6, 7), edge(7, 5), edge(0, 7);
  return adj;
}

TEST(MaxClique, FindsTheKnownClique) {
  const MaxCliqueResult r = MaxClique(KnownCliqueGraph(), 100000);
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.members, (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(HeuristicMaxClique(KnownCliqueGraph()), (std::vector<int>{1, 2, 3, 4, 5}));
}

TEST(MaxClique, FindsTheCliqueBesideAHighDegreeVertex) {
  // Vertex 0 has the largest degree but lies in triangles only; {1, 2, 3, 4} is the clique.
  AdjacencyList adj(11);
  auto edge = [&](int a, int b) {
    adj[a].push_back(b);
    adj[b].push_back(a);
  };
  for (int v = 5; v <= 10; ++v) edge(0, v);
  edge(5, 6), edge(7, 8), edge(9, 10);
  for (int a = 1; a <= 4; ++a) {
    for (int b = a + 1; b <= 4; ++b) edge(a, b);
  }
  EXPECT_EQ(MaxClique(adj, 100000).members, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_TRUE(MaxClique(adj, 100000).exact);
  EXPECT_FALSE(MaxClique(adj, 0).exact);  // budget exhausted: best so far, flagged
  EXPECT_EQ(MaxClique(adj, 0).members.size(), 4u);
}

TEST(Pcm, ConsistentPairIsSmallInconsistentIsLarge) {
  const Pose3 a_i, a_k(so3::Exp(Eigen::Vector3d(0, 0, 0.3)), Eigen::Vector3d(2, 0, 0));
  const Pose3 b_j(so3::Exp(Eigen::Vector3d(0, 0, 1.0)), Eigen::Vector3d(1, 1, 0));
  const Pose3 b_l(so3::Exp(Eigen::Vector3d(0, 0, 1.2)), Eigen::Vector3d(3, 1, 0));
  const Matrix6 C = 0.01 * Matrix6::Identity();
  const Pose3 z1 = a_i.Inverse() * b_j, z2 = a_k.Inverse() * b_l;
  const Pose3 x_ik = a_i.Inverse() * a_k, x_lj = b_l.Inverse() * b_j;
  EXPECT_LT(PairwiseMahalanobis(z1, C, z2, C, x_ik, C, x_lj, C), 1e-9);
  const Pose3 wrong = z2 * Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.5, 0, 0));
  EXPECT_GT(PairwiseMahalanobis(z1, C, wrong, C, x_ik, C, x_lj, C),
            PcmParams().consistency_threshold);
  // Larger uncertainty makes the same disagreement consistent.
  EXPECT_LT(PairwiseMahalanobis(z1, C, wrong, C, x_ik, 100 * C, x_lj, 100 * C),
            PcmParams().consistency_threshold);
}

TEST(Pcm, RejectsTheInconsistentInterRobotLoopClosures) {
  std::vector<bool> outlier;
  const PoseGraph g = SplitIntoRobots(RobustTestGraph(40, 6, 3, &outlier), 2);
  const PcmSummary s = RunPcm(g);
  size_t wrong_inter = 0, rejected_inliers = 0, kept_inter_outliers = 0;
  for (size_t k = 0; k < g.NumFactors(); ++k) {
    const auto& f = g.factors()[k];
    if (!f.IsInterRobot() || IsOdometry(f)) {
      EXPECT_FALSE(s.rejected[k]) << "PCM judges inter-robot loop closures only";
      continue;
    }
    if (outlier[k]) {
      ++wrong_inter;
      kept_inter_outliers += !s.rejected[k];
    } else {
      rejected_inliers += s.rejected[k];
    }
  }
  ASSERT_GT(wrong_inter, 0u);
  EXPECT_EQ(kept_inter_outliers, 0u);
  EXPECT_EQ(rejected_inliers, 0u);
  ASSERT_EQ(s.pairs.size(), 1u);
  EXPECT_TRUE(s.pairs[0].exact);
  EXPECT_GT(s.bytes_sent, 0u);
}

TEST(Gnc, TlsWeightIsOneInsideZeroOutside) {
  EXPECT_EQ(TlsWeight(1.0, 1.0, 10.0), 1.0);
  EXPECT_EQ(TlsWeight(100.0, 1.0, 10.0), 0.0);
  const double w = TlsWeight(10.0, 1.0, 10.0);
  EXPECT_GT(w, 0.0);
  EXPECT_LT(w, 1.0);
  EXPECT_LT(TlsInitialMu(1.0, 10.0), 0.0);  // every residual inside: nothing to do
  EXPECT_NEAR(TlsInitialMu(10.0, 10.0), 1.0, 1e-12);
}

TEST(Gnc, KeepsEveryEdgeOfACleanGraphAndItsOptimum) {
  std::vector<bool> outlier;
  const PoseGraph g = RobustTestGraph(40, 0, 5, &outlier);
  RobustParams p;
  p.mode = RobustMode::kGnc;
  const RobustResult r = RejectOutliers(g, p);
  for (size_t k = 0; k < g.NumFactors(); ++k) EXPECT_FALSE(r.rejected[k]) << k;
  EXPECT_EQ(r.kept.NumFactors(), g.NumFactors());
  EXPECT_TRUE(r.gnc.converged) << r.gnc.message;
  const double reference = RobustTestOptimum(g);
  EXPECT_NEAR(RobustTestOptimum(r.kept), reference, 1e-9 * reference);
}

TEST(Gnc, RecoversAGraphWithInjectedOutliers) {
  std::vector<bool> outlier;
  const PoseGraph g = RobustTestGraph(40, 8, 7, &outlier);
  RobustParams p;
  p.mode = RobustMode::kGnc;
  const RobustResult r = RejectOutliers(g, p);
  EXPECT_TRUE(r.gnc.converged) << r.gnc.message;
  for (size_t k = 0; k < g.NumFactors(); ++k) EXPECT_EQ(r.rejected[k], outlier[k]) << k;
  // The optimum of the kept graph is the optimum of the inliers alone.
  PoseGraph inliers = WithoutFactors(g, outlier, 1e-6, nullptr);
  const double reference = RobustTestOptimum(inliers);
  EXPECT_NEAR(RobustTestOptimum(r.kept), reference, 1e-6 * reference);
  // Without rejection the outliers drag the estimate far off.
  EXPECT_GT(RobustTestOptimum(g), 10 * reference);
}

TEST(Gnc, DistributedTeamWithOutliersRejectsThemFromExchangedPoses) {
  std::vector<bool> outlier;
  const PoseGraph g = SplitIntoRobots(RobustTestGraph(40, 8, 11, &outlier), 3);
  RobustParams p;
  p.mode = RobustMode::kPcmGnc;
  p.distributed = true;
  p.dgs.refine = true;
  const RobustResult r = RejectOutliers(g, p);
  for (size_t k = 0; k < g.NumFactors(); ++k) EXPECT_EQ(r.rejected[k], outlier[k]) << k;
  EXPECT_GT(r.gnc_inner_solves, 1u);
  EXPECT_GT(r.gnc_solver_messages, 0u);
  EXPECT_GT(r.gnc_weight_bytes, 0u);
  EXPECT_GT(r.pcm.bytes_sent, 0u);
  // The per-robot residuals equal the central ones: the exchanged poses are all it takes.
  std::vector<Pose3> poses = ChordalInitialization(g);
  size_t bytes = 0, messages = 0;
  EXPECT_EQ(FactorChordalCostsByRobot(g, poses, &bytes, &messages), FactorChordalCosts(g, poses));
  EXPECT_GT(messages, 0u);
}

}  // namespace
}  // namespace rendezvous::optimizer
