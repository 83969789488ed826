#include "rendezvous/optimizer/local_map_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "local_map_fixture.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/linearization.h"

namespace rendezvous::optimizer {
namespace {

using testing::LocalMapScene;
using testing::LocalMapSceneOptions;
using testing::MakeLocalMapScene;

double RotationErrorRad(const Pose3& x, const Pose3& y) {
  return so3::Log(x.R.transpose() * y.R).norm();
}

// Over the scene's candidates: the fraction of the wrong ones the alignment rejected and of the
// right ones it kept.
struct Classification {
  int right = 0, right_kept = 0, wrong = 0, wrong_rejected = 0;
  void Add(const LocalMapScene& s, const LocalMapAlignment& m) {
    std::vector<bool> inlier(s.candidates.size(), false);
    for (size_t k : m.inliers) inlier[k] = true;
    for (size_t k = 0; k < s.candidates.size(); ++k) {
      if (s.right[k]) {
        ++right;
        right_kept += inlier[k];
      } else {
        ++wrong;
        wrong_rejected += !inlier[k];
      }
    }
  }
  double RightKept() const { return static_cast<double>(right_kept) / right; }
  double WrongRejected() const { return static_cast<double>(wrong_rejected) / wrong; }
};

TEST(LocalMapAlignment, RecoversTheFramesFromExactCandidates) {
  LocalMapSceneOptions o;
  o.wrong_candidates = 0;
  o.sigma_t_m = o.sigma_r_rad = 0.0;
  const LocalMapScene s = MakeLocalMapScene(3, o);
  const LocalMapAlignment m = AlignLocalMaps(s.a, s.b, s.candidates);
  ASSERT_EQ(m.termination, LocalMapAlignmentTermination::kAligned) << m.message;
  EXPECT_TRUE(m.message.empty());
  EXPECT_LT((m.T_a_b.t - s.T_a_b.t).norm(), 1e-9);
  EXPECT_LT(RotationErrorRad(m.T_a_b, s.T_a_b), 1e-9);
  EXPECT_EQ(m.inliers.size(), s.candidates.size());
  EXPECT_TRUE(m.outliers.empty());
  EXPECT_LT(m.inlier_chi2, 1e-12);
  EXPECT_EQ(m.hypotheses, static_cast<int>(s.candidates.size()));
}

// Gauss-Newton on T_a_b ends at the least-squares optimum of the inliers' chi-square: no step
// along any of the six tangent directions lowers it (a wrong Jacobian would stall elsewhere).
TEST(LocalMapAlignment, RefinementReachesTheLeastSquaresMinimum) {
  LocalMapSceneOptions o;
  o.wrong_candidates = 0;
  o.sigma_t_m = 0.05;
  o.sigma_r_rad = 0.02;
  const LocalMapScene s = MakeLocalMapScene(8, o);
  const LocalMapAlignment m = AlignLocalMaps(s.a, s.b, s.candidates);
  ASSERT_EQ(m.termination, LocalMapAlignmentTermination::kAligned) << m.message;
  // The fixture numbers each map's nodes consecutively.
  auto x_a = [&](const CandidateEdge& c) {
    return s.a.nodes[c.a - s.a.nodes[0].index].T_odom_node;
  };
  auto x_b = [&](const CandidateEdge& c) {
    return s.b.nodes[c.b - s.b.nodes[0].index].T_odom_node;
  };
  auto cost = [&](const Pose3& T) {
    double sum = 0.0;
    for (size_t k : m.inliers) {
      const CandidateEdge& c = s.candidates[k];
      RelativePoseFactor f;
      f.T_from_to = c.T_a_b;
      f.information = c.information;
      sum += FactorCost(Objective::kGeodesic, f, x_a(c), T * x_b(c));
    }
    return sum;
  };
  const double at_optimum = cost(m.T_a_b);
  EXPECT_NEAR(at_optimum, m.inlier_chi2, 1e-9 * at_optimum);
  // The hypothesis of one noisy candidate is worse than the refined transform.
  const CandidateEdge& c0 = s.candidates[0];
  EXPECT_GT(cost(x_a(c0) * c0.T_a_b * x_b(c0).Inverse()), at_optimum);
  for (int i = 0; i < 6; ++i) {
    for (double h : {-1e-4, 1e-4}) {
      Vector6 d = Vector6::Zero();
      d(i) = h;
      EXPECT_GE(cost(Retract(m.T_a_b, d)), at_optimum - 1e-9) << "direction " << i << " step " << h;
    }
  }
}

// 30 % wrong candidates (half wrong relative poses, half wrong node pairings) on noisy candidates
// and noisy local maps, pooled over seeds.
LocalMapSceneOptions NoisyWithOutliers() {
  LocalMapSceneOptions o;
  o.right_candidates = 14;
  o.wrong_candidates = 6;
  o.sigma_t_m = 0.05;
  o.sigma_r_rad = 0.02;
  o.map_sigma_t_m = 0.02;
  o.map_sigma_r_rad = 0.005;
  return o;
}

TEST(LocalMapAlignment, RejectsInjectedWrongCandidatesOverSeeds) {
  Classification c;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const LocalMapScene s = MakeLocalMapScene(seed, NoisyWithOutliers());
    const LocalMapAlignment m = AlignLocalMaps(s.a, s.b, s.candidates);
    ASSERT_EQ(m.termination, LocalMapAlignmentTermination::kAligned) << "seed " << seed;
    EXPECT_LT((m.T_a_b.t - s.T_a_b.t).norm(), 0.2) << "seed " << seed;
    EXPECT_LT(RotationErrorRad(m.T_a_b, s.T_a_b), 0.02) << "seed " << seed;
    EXPECT_EQ(m.inliers.size() + m.outliers.size(), s.candidates.size());
    c.Add(s, m);
  }
  EXPECT_GE(c.WrongRejected(), 0.95) << c.wrong_rejected << " of " << c.wrong;
  EXPECT_GE(c.RightKept(), 0.95) << c.right_kept << " of " << c.right;
}

// The check above can fail: with a threshold that accepts anything, the wrong candidates stay.
TEST(LocalMapAlignment, AnAbsurdThresholdKeepsTheWrongCandidates) {
  LocalMapAlignmentParams p;
  p.inlier_chi2 = 1e12;
  Classification c;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const LocalMapScene s = MakeLocalMapScene(seed, NoisyWithOutliers());
    c.Add(s, AlignLocalMaps(s.a, s.b, s.candidates, p));
  }
  EXPECT_LT(c.WrongRejected(), 0.5) << c.wrong_rejected << " of " << c.wrong;
}

TEST(LocalMapAlignment, TooFewInliersIsNotAligned) {
  LocalMapSceneOptions o;
  o.right_candidates = 2;
  o.wrong_candidates = 0;
  const LocalMapScene s = MakeLocalMapScene(4, o);
  const LocalMapAlignment m = AlignLocalMaps(s.a, s.b, s.candidates);
  EXPECT_EQ(m.termination, LocalMapAlignmentTermination::kTooFewInliers);
  EXPECT_EQ(m.message, "best hypothesis explains 2 of 2 candidates, 3 needed");
  EXPECT_EQ(m.inliers.size(), 2u);
  LocalMapAlignmentParams p;
  p.min_inliers = 2;
  EXPECT_EQ(AlignLocalMaps(s.a, s.b, s.candidates, p).termination,
            LocalMapAlignmentTermination::kAligned);
}

TEST(LocalMapAlignment, NoCandidates) {
  const LocalMapScene s = MakeLocalMapScene(5);
  const LocalMapAlignment m = AlignLocalMaps(s.a, s.b, {});
  EXPECT_EQ(m.termination, LocalMapAlignmentTermination::kNoCandidates);
  EXPECT_EQ(m.message, "no candidate edges");
  EXPECT_TRUE(m.inliers.empty());
  EXPECT_TRUE(m.outliers.empty());
}

TEST(LocalMapAlignment, TerminationNames) {
  EXPECT_EQ(ToString(LocalMapAlignmentTermination::kAligned), "aligned");
  EXPECT_EQ(ToString(LocalMapAlignmentTermination::kNoCandidates), "no_candidates");
  EXPECT_EQ(ToString(LocalMapAlignmentTermination::kTooFewInliers), "too_few_inliers");
}

TEST(LocalMapAlignment, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(LocalMapAlignmentParams{}.IsValid(&why)) << why;
}

TEST(LocalMapAlignment, ParamsFromYaml) {
  const auto p = LocalMapAlignmentParams::FromParams(ParamNode::Parse(
      "inlier_chi2: 12.5\nmin_inliers: 4\nrefine_iterations: 0\nmax_outlier_marks: 2\n"));
  EXPECT_EQ(p.inlier_chi2, 12.5);
  EXPECT_EQ(p.min_inliers, 4);
  EXPECT_EQ(p.refine_iterations, 0);
  EXPECT_EQ(p.max_outlier_marks, 2);
  EXPECT_EQ(LocalMapAlignmentParams::FromParams(ParamNode()).inlier_chi2, 16.81);
}

TEST(LocalMapAlignment, ParamsRejectUnknownKeysAndBadValues) {
  try {
    LocalMapAlignmentParams::FromParams(ParamNode::Parse("inlier_chi: 3\n", "a.yaml"));
    FAIL() << "no ConfigError thrown";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("inlier_chi"), std::string::npos) << e.what();
  }
  try {
    LocalMapAlignmentParams::FromParams(ParamNode::Parse("max_outlier_marks: 0\n", "a.yaml"));
    FAIL() << "no ConfigError thrown";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_outlier_marks must be >= 1"), std::string::npos)
        << e.what();
  }
  LocalMapAlignmentParams p;
  p.inlier_chi2 = -1;
  EXPECT_THROW(AlignLocalMaps({}, {}, {}, p), ConfigError);
}

// The message of the ValueError AlignLocalMaps throws for the scene after `spoil`.
template <typename Spoil>
std::string ValueErrorOf(Spoil spoil) {
  LocalMapScene s = MakeLocalMapScene(6);
  spoil(&s);
  try {
    AlignLocalMaps(s.a, s.b, s.candidates);
  } catch (const ValueError& e) {
    return e.what();
  }
  return "no ValueError";
}

TEST(LocalMapAlignment, BadInputNamesTheNodeOrCandidate) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) { x->a.nodes[2].T_odom_node.t.x() = kNaN; }),
            "local map a node 102: pose is not finite");
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) { x->b.nodes[1].T_odom_node.R(0, 0) = 3.0; }),
            "local map b node 501: rotation is not orthonormal");
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) { x->b.nodes[3].index = 500; }),
            "local map b node 500: listed twice");
  LocalMapScene s = MakeLocalMapScene(6);
  const std::string c0 = "candidate 0 (a " + std::to_string(s.candidates[0].a) + " -> b " +
                         std::to_string(s.candidates[0].b) + ")";
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) { x->candidates[0].information(3, 3) = kNaN; }),
            c0 + ": information is not finite");
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) { x->candidates[0].information(1, 1) = -1; }),
            c0 + ": information is not symmetric positive definite");
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) { x->candidates[0].T_a_b.R(2, 1) = kNaN; }),
            c0 + ": pose is not finite");
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) { x->candidates[1].a = 7; }),
            "candidate 1 (a 7 -> b " + std::to_string(s.candidates[1].b) +
                "): node 7 is not in local map a");
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) { x->candidates[1].b = 9; }),
            "candidate 1 (a " + std::to_string(s.candidates[1].a) +
                " -> b 9): node 9 is not in local map b");
}

// Local maps that drift by dead reckoning (odometry noise per step), candidates much more
// precise than the drift over the maps' length, 30 % wrong.
LocalMapSceneOptions Drifting(bool map_covariance, bool joint = false) {
  LocalMapSceneOptions o;
  o.nodes = 30;
  o.right_candidates = 14;
  o.wrong_candidates = 6;
  o.sigma_t_m = 0.02;
  o.sigma_r_rad = 0.005;
  o.odometry_sigma_t_m = 0.01;
  o.odometry_sigma_r_rad = 0.005;
  o.map_covariance = map_covariance;
  o.joint_covariance = joint;
  return o;
}

// Without the maps' uncertainty the drift makes right candidates inconsistent with one another;
// with it (the same scenes: the covariance does not change the estimates), per-node marginals
// or the joint, they are kept, and the wrong ones are still rejected.
TEST(LocalMapAlignment, MapCovarianceKeepsRightCandidatesUnderDrift) {
  Classification without, marginal, joint;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const LocalMapScene s0 = MakeLocalMapScene(seed, Drifting(false));
    const LocalMapScene s1 = MakeLocalMapScene(seed, Drifting(true));
    const LocalMapScene s2 = MakeLocalMapScene(seed, Drifting(true, true));
    ASSERT_EQ(s0.a.nodes[5].T_odom_node.t, s1.a.nodes[5].T_odom_node.t);
    ASSERT_TRUE(s0.a.nodes[5].covariance.isZero(0.0));
    ASSERT_FALSE(s1.a.nodes[5].covariance.isZero(0.0));
    ASSERT_EQ(s1.a.joint_covariance.size(), 0);
    ASSERT_EQ(s2.a.joint_covariance.rows(), 6 * 30);
    without.Add(s0, AlignLocalMaps(s0.a, s0.b, s0.candidates));
    for (const auto& [s, c] : {std::pair{&s1, &marginal}, std::pair{&s2, &joint}}) {
      const LocalMapAlignment m = AlignLocalMaps(s->a, s->b, s->candidates);
      EXPECT_EQ(m.termination, LocalMapAlignmentTermination::kAligned) << "seed " << seed;
      c->Add(*s, m);
    }
  }
  EXPECT_LT(without.RightKept(), 0.9) << without.right_kept << " of " << without.right;
  for (const Classification* c : {&marginal, &joint}) {
    EXPECT_GE(c->RightKept(), 0.95) << c->right_kept << " of " << c->right;
    EXPECT_GE(c->WrongRejected(), 0.95) << c->wrong_rejected << " of " << c->wrong;
  }
}

// The joint covariance supersedes the nodes' marginals: with its cross blocks removed it is the
// per-node test again.
TEST(LocalMapAlignment, JointWithoutCrossBlocksIsThePerNodeTest) {
  LocalMapScene s = MakeLocalMapScene(4, Drifting(true, true));
  const LocalMapAlignment joint = AlignLocalMaps(s.a, s.b, s.candidates);
  for (LocalMap* map : {&s.a, &s.b}) {
    for (size_t i = 0; i < map->nodes.size(); ++i) {
      const Eigen::Index r = 6 * static_cast<Eigen::Index>(i);
      map->joint_covariance.middleRows(r, 6).setZero();
      map->joint_covariance.block<6, 6>(r, r) = map->nodes[i].covariance;
      map->nodes[i].covariance.setZero();  // not read
    }
  }
  const LocalMapAlignment block_diagonal = AlignLocalMaps(s.a, s.b, s.candidates);
  LocalMapScene marginal = MakeLocalMapScene(4, Drifting(true));
  const LocalMapAlignment m = AlignLocalMaps(marginal.a, marginal.b, marginal.candidates);
  EXPECT_EQ(block_diagonal.inliers, m.inliers);
  EXPECT_NEAR(block_diagonal.inlier_chi2, m.inlier_chi2, 1e-9 * m.inlier_chi2);
  // The cross blocks matter: relative to their pivot the nodes are better known.
  EXPECT_NE(joint.inlier_chi2, m.inlier_chi2);
}

Pose3 RandomPose(std::mt19937_64& rng, double spread) {
  return se3::Exp(testing::Gaussian6(rng, spread, 1.0));
}

TEST(LocalMapAlignment, PivotedErrorJacobiansMatchFiniteDifferences) {
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 5; ++trial) {
    const Pose3 z_k = RandomPose(rng, 2.0), x_ak = RandomPose(rng, 5.0),
                x_bk = RandomPose(rng, 5.0);
    const Pose3 T = RandomPose(rng, 5.0), x_ac = RandomPose(rng, 5.0), x_bc = RandomPose(rng, 5.0);
    PivotedErrorJacobians J;
    const Vector6 e = PivotedError(z_k, x_ak, x_bk, T, x_ac, x_bc, &J);
    // The pivoted transform follows x_ac and x_bc: T' = x_ac' Z x_bc'^-1.
    const Pose3 Z = x_ac.Inverse() * T * x_bc;
    auto error = [&](int which, const Vector6& d) {
      Pose3 ak = x_ak, bk = x_bk, ac = x_ac, bc = x_bc;
      Pose3* p[] = {&ak, &bk, &ac, &bc};
      *p[which] = Retract(*p[which], d);
      return PivotedError(z_k, ak, bk, ac * Z * bc.Inverse(), ac, bc, nullptr);
    };
    const Matrix6* analytic[] = {&J.J_ak, &J.J_bk, &J.J_ac, &J.J_bc};
    constexpr double h = 1e-6;
    for (int which = 0; which < 4; ++which) {
      EXPECT_LT((error(which, Vector6::Zero()) - e).norm(), 1e-12);
      Matrix6 numeric;
      for (int i = 0; i < 6; ++i) {
        Vector6 d = Vector6::Zero();
        d(i) = h;
        numeric.col(i) = (error(which, d) - error(which, -d)) / (2 * h);
      }
      EXPECT_LT((numeric - *analytic[which]).cwiseAbs().maxCoeff(), 1e-5)
          << "trial " << trial << " node " << which << "\nnumeric\n"
          << numeric << "\nanalytic\n"
          << *analytic[which];
    }
  }
}

// The hypothesis' own candidate, whose nodes are the pivots, is exact whatever the nodes do.
TEST(LocalMapAlignment, PivotedErrorOfThePivotDoesNotDependOnItsNodes) {
  std::mt19937_64 rng(22);
  const Pose3 z = RandomPose(rng, 2.0), x_a = RandomPose(rng, 5.0), x_b = RandomPose(rng, 5.0);
  const Pose3 T = x_a * z * x_b.Inverse();
  PivotedErrorJacobians J;
  EXPECT_LT(PivotedError(z, x_a, x_b, T, x_a, x_b, &J).norm(), 1e-12);
  EXPECT_LT((J.J_ak + J.J_ac).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((J.J_bk + J.J_bc).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(LocalMapAlignment, BadCovarianceNamesTheNode) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) { x->a.nodes[2].covariance(4, 4) = kNaN; }),
            "local map a node 102: covariance is not finite");
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) {
              x->b.nodes[3].covariance = Matrix6::Identity();
              x->b.nodes[3].covariance(0, 1) = 0.5;
            }),
            "local map b node 503: covariance is not symmetric positive semi-definite");
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) {
              x->a.nodes[4].covariance = Matrix6::Identity();
              x->a.nodes[4].covariance(5, 5) = -1e-3;
            }),
            "local map a node 104: covariance is not symmetric positive semi-definite");
  // Semi-definite (a rank-deficient covariance) is fine.
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) {
              x->a.nodes[4].covariance.setZero();
              x->a.nodes[4].covariance(0, 0) = 1e-4;
              x->candidates[0].a = 7;
            }),
            "candidate 0 (a 7 -> b " + std::to_string(MakeLocalMapScene(6).candidates[0].b) +
                "): node 7 is not in local map a");
}

TEST(LocalMapAlignment, BadJointCovarianceNamesTheMapOrNode) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) { x->a.joint_covariance.setZero(12, 12); }),
            "local map a: joint covariance is 12 x 12 for 20 nodes");
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) {
              x->b.joint_covariance.setZero(120, 120);
              x->b.joint_covariance(6 * 3 + 1, 2) = kNaN;
            }),
            "local map b node 503: joint covariance is not finite");
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) {
              x->b.joint_covariance = Eigen::MatrixXd::Identity(120, 120);
              x->b.joint_covariance(0, 6) = x->b.joint_covariance(6, 0) = 2.0;
            }),
            "local map b: joint covariance is not symmetric positive semi-definite");
  EXPECT_EQ(ValueErrorOf([&](LocalMapScene* x) {
              x->a.joint_covariance = Eigen::MatrixXd::Identity(120, 120);
              x->a.joint_covariance(7, 7) = -1;
            }),
            "local map a node 101: covariance is not symmetric positive semi-definite");
}

// Two nodes joined by one odometry factor, the second held fixed: the first's covariance is
// (J_i^T Omega J_i)^-1 of that factor; the anchor's is zero.
TEST(LocalMapFromGraph, CovarianceIsTheMarginalRelativeToTheAnchor) {
  PoseGraph graph;
  const Pose3 x0 = se3::Exp((Vector6() << 1, 2, 0.1, 0.05, -0.02, 0.7).finished());
  const Pose3 x1 = x0 * se3::Exp((Vector6() << 1, 0.2, 0, 0.01, 0.02, 0.3).finished());
  graph.AddVariable(Key::Pose(3, 10), x0);
  graph.AddVariable(Key::Pose(3, 11), x1);
  RelativePoseFactor f;
  f.from = Key::Pose(3, 10);
  f.to = Key::Pose(3, 11);
  f.T_from_to = x0.Inverse() * x1;
  f.information.diagonal() << 100, 200, 300, 400, 500, 600;
  graph.AddFactor(f);
  const LocalMap map = LocalMapFromGraph(graph, graph.estimates(),
                                         {Key::Pose(3, 10), Key::Pose(3, 11)}, Key::Pose(3, 11));
  ASSERT_EQ(map.nodes.size(), 2u);
  EXPECT_EQ(map.nodes[0].index, 10u);
  EXPECT_EQ(map.nodes[1].index, 11u);
  EXPECT_EQ(map.nodes[0].T_odom_node.t, x0.t);
  EXPECT_TRUE(map.nodes[1].covariance.isZero(0.0));
  FactorLinearization<6> lin;
  LinearizeGeodesic(f, x0, x1, &lin);
  const Matrix6 expected = (lin.J_i.transpose() * lin.J_i).inverse();
  EXPECT_LT((map.nodes[0].covariance - expected).cwiseAbs().maxCoeff(),
            1e-9 * expected.cwiseAbs().maxCoeff());
  EXPECT_EQ(map.joint_covariance.size(), 0);
  const LocalMap joint = LocalMapFromGraph(
      graph, graph.estimates(), {Key::Pose(3, 10), Key::Pose(3, 11)}, Key::Pose(3, 11), true);
  ASSERT_EQ(joint.joint_covariance.rows(), 12);
  EXPECT_EQ(Matrix6(joint.joint_covariance.block<6, 6>(0, 0)), map.nodes[0].covariance);
  EXPECT_TRUE(joint.joint_covariance.rightCols<6>().isZero(0.0));
}

TEST(LocalMapFromGraph, BadKeysThrowValueError) {
  PoseGraph graph;
  graph.AddVariable(Key::Pose(0, 0), Pose3());
  graph.AddVariable(Key::Pose(1, 0), Pose3());
  RelativePoseFactor f;
  f.from = Key::Pose(0, 0);
  f.to = Key::Pose(1, 0);
  graph.AddFactor(f);
  auto message = [&](const std::vector<Key>& nodes, const Key& anchor) -> std::string {
    try {
      LocalMapFromGraph(graph, graph.estimates(), nodes, anchor);
    } catch (const ValueError& e) {
      return e.what();
    }
    return "no ValueError";
  };
  EXPECT_EQ(message({Key::Pose(0, 0)}, Key::Pose(0, 5)),
            "LocalMapFromGraph: anchor " + Key::Pose(0, 5).ToString() + " is not in the graph");
  EXPECT_EQ(message({Key::Pose(0, 7)}, Key::Pose(0, 0)),
            "LocalMapFromGraph: node " + Key::Pose(0, 7).ToString() + " is not in the graph");
  EXPECT_EQ(message({Key::Pose(0, 0), Key::Pose(1, 0)}, Key::Pose(0, 0)),
            "LocalMapFromGraph: node " + Key::Pose(1, 0).ToString() + " is not robot 0's");
}

}  // namespace
}  // namespace rendezvous::optimizer
