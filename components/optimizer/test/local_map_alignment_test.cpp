#include "rendezvous/optimizer/local_map_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace rendezvous::optimizer
