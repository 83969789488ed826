#include "rendezvous/optimizer/condensed.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/condensed_messages.h"
#include "rendezvous/optimizer/linearization.h"

namespace rendezvous::optimizer {
namespace {

Pose3 RandomPose(std::mt19937* rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  Vector6 xi;
  for (int k = 0; k < 6; ++k) xi(k) = n(*rng);
  return se3::Exp(xi);
}

Matrix6 RandomInformation(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Matrix6 a;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) a(r, c) = n(*rng);
  return a * a.transpose() + 6.0 * Matrix6::Identity();
}

RelativePoseFactor Factor(const Key& from, const Key& to, const Pose3& T, const Matrix6& info) {
  RelativePoseFactor f;
  f.from = from;
  f.to = to;
  f.T_from_to = T;
  f.information = info;
  f.ComputeIsotropicWeights();
  return f;
}

// A chain of n poses of robot 0 with random motions and informations, solved.
struct Chain {
  PoseGraph graph;
  std::vector<Pose3> estimate;
};

Chain MakeChain(int n, bool loop, uint32_t seed) {
  std::mt19937 rng(seed);
  Chain c;
  std::vector<Pose3> truth{Pose3()};
  for (int i = 0; i < n; ++i) c.graph.AddVariable(Key::Pose(0, i));
  for (int i = 1; i < n; ++i) {
    const Pose3 step = RandomPose(&rng, 0.5);
    truth.push_back(truth.back() * step);
    c.graph.AddFactor(Factor(Key::Pose(0, i - 1), Key::Pose(0, i), step * RandomPose(&rng, 0.02),
                             RandomInformation(&rng)));
  }
  if (loop) {
    c.graph.AddFactor(Factor(Key::Pose(0, 0), Key::Pose(0, n - 1),
                             truth[0].Inverse() * truth[n - 1] * RandomPose(&rng, 0.02),
                             RandomInformation(&rng)));
  }
  c.estimate = ChordalInitialization(c.graph);
  SolverParams p;
  p.objective = Objective::kGeodesic;
  EXPECT_TRUE(SolveCentralized(c.graph, &c.estimate, p).converged());
  return c;
}

TEST(Condensed, RelativePoseJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(4);
  const Pose3 g = RandomPose(&rng, 1.0), i = RandomPose(&rng, 1.0);
  const RelativePoseFactor f =
      Factor(Key::Pose(0, 0), Key::Pose(0, 1), g.Inverse() * i, Matrix6::Identity());
  const Eigen::Matrix<double, 6, 12> j = RelativePoseJacobian(g, i);
  const double h = 1e-6;
  for (int k = 0; k < 12; ++k) {
    Vector6 d = Vector6::Zero();
    d(k % 6) = h;
    const Pose3 gp = k < 6 ? Retract(g, d) : g, ip = k < 6 ? i : Retract(i, d);
    const Pose3 gm = k < 6 ? Retract(g, -d) : g, im = k < 6 ? i : Retract(i, -d);
    const Eigen::VectorXd numeric =
        (Residual(Objective::kGeodesic, f, gp, ip) - Residual(Objective::kGeodesic, f, gm, im)) /
        (2 * h);
    EXPECT_LT((numeric - j.col(k)).norm(), 1e-6) << "column " << k;
  }
}

TEST(Condensed, OneFactorBetweenTwoNodesCondensesToItself) {
  // In a chain, x_1 and x_2 are related only by their factor: the condensed factor between
  // them is that factor, whatever the anchor and the rest of the chain.
  const Chain c = MakeChain(4, false, 7);
  const CondensedGraph out =
      Condense(0, c.graph, c.estimate, {Key::Pose(0, 1), Key::Pose(0, 2), Key::Pose(0, 1)});
  EXPECT_EQ(out.gauge, Key::Pose(0, 1));
  ASSERT_EQ(out.factors.size(), 1u);
  const RelativePoseFactor& got = out.factors[0];
  const RelativePoseFactor& want = c.graph.factors()[1];
  EXPECT_EQ(got.to, Key::Pose(0, 2));
  EXPECT_LT(se3::Log(got.T_from_to.Inverse() * want.T_from_to).norm(), 1e-9);
  EXPECT_LT((got.information - want.information).norm(), 1e-6 * want.information.norm());
}

TEST(Condensed, ChainBetweenDistantNodesCompoundsTheCovariances) {
  // Nodes 0 and 2 of a chain (the anchor and a node two factors away): the condensed factor's
  // covariance is the compounded covariance of both factors, J1 S1 J1^T + J2 S2 J2^T.
  const Chain c = MakeChain(3, false, 11);
  const CondensedGraph out = Condense(0, c.graph, c.estimate, {Key::Pose(0, 0), Key::Pose(0, 2)});
  ASSERT_EQ(out.factors.size(), 1u);
  const Pose3& x0 = c.estimate[0];
  const Pose3& x1 = c.estimate[1];
  const Pose3& x2 = c.estimate[2];
  // e(0->2) as a function of the two factors' errors at the optimum (both zero residual here).
  const Eigen::Matrix<double, 6, 12> j02 = RelativePoseJacobian(x0, x2);
  const Eigen::Matrix<double, 6, 12> j01 = RelativePoseJacobian(x0, x1);
  const Eigen::Matrix<double, 6, 12> j12 = RelativePoseJacobian(x1, x2);
  // Tangent perturbations of x1, x2 given the two factor errors (x0 fixed).
  Eigen::Matrix<double, 12, 12> a = Eigen::Matrix<double, 12, 12>::Zero();
  a.topLeftCorner<6, 6>() = j01.rightCols<6>();
  a.bottomLeftCorner<6, 6>() = j12.leftCols<6>();
  a.bottomRightCorner<6, 6>() = j12.rightCols<6>();
  Eigen::Matrix<double, 12, 12> s = Eigen::Matrix<double, 12, 12>::Zero();
  s.topLeftCorner<6, 6>() = c.graph.factors()[0].information.inverse();
  s.bottomRightCorner<6, 6>() = c.graph.factors()[1].information.inverse();
  const Eigen::Matrix<double, 12, 12> ainv = a.inverse();
  const Eigen::Matrix<double, 12, 12> sigma12 = ainv * s * ainv.transpose();
  const Matrix6 want =
      j02.rightCols<6>() * sigma12.bottomRightCorner<6, 6>() * j02.rightCols<6>().transpose();
  const Matrix6 got = out.factors[0].information.inverse();
  EXPECT_LT((got - want).norm(), 1e-6 * want.norm());
}

TEST(Condensed, MarginalsMatchTheDenseInverse) {
  const Chain c = MakeChain(8, true, 3);
  const MarginalCovariances marginals(c.graph, c.estimate, 0);
  // Dense H from the factors' Jacobians.
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(6 * 7, 6 * 7);
  for (const auto& f : c.graph.factors()) {
    const size_t i = c.graph.IndexOf(f.from), j = c.graph.IndexOf(f.to);
    Eigen::VectorXd r;
    Eigen::MatrixXd ji, jj;
    Linearize(Objective::kGeodesic, f, c.estimate[i], c.estimate[j], &r, &ji, &jj);
    Eigen::MatrixXd jrow = Eigen::MatrixXd::Zero(6, 6 * 7);
    if (i > 0) jrow.middleCols(6 * (i - 1), 6) = ji;
    if (j > 0) jrow.middleCols(6 * (j - 1), 6) = jj;
    h += jrow.transpose() * jrow;
  }
  const Eigen::MatrixXd dense = h.inverse();
  const Eigen::MatrixXd joint = marginals.Joint({5, 0, 2});
  EXPECT_LT((joint.block<6, 6>(0, 0) - dense.block<6, 6>(24, 24)).norm(), 1e-9 * dense.norm());
  EXPECT_LT((joint.block<6, 6>(0, 12) - dense.block<6, 6>(24, 6)).norm(), 1e-9 * dense.norm());
  EXPECT_LT((joint.block<6, 6>(12, 12) - dense.block<6, 6>(6, 6)).norm(), 1e-9 * dense.norm());
  EXPECT_EQ((joint.block<6, 18>(6, 0).norm()), 0.0);  // the anchor has no covariance
}

TEST(Condensed, UnknownMatchedNodeIsAnError) {
  const Chain c = MakeChain(3, false, 1);
  EXPECT_THROW(Condense(0, c.graph, c.estimate, {Key::Pose(0, 1), Key::Pose(0, 9)}), ValueError);
  EXPECT_THROW(MarginalCovariances(c.graph, {Pose3()}, 0), ValueError);
}

TEST(CondensedMessages, PartsFitOneEthernetFrameAndReassembleInAnyOrder) {
  const Chain c = MakeChain(30, true, 5);
  std::vector<Key> keys;
  for (int i = 0; i < 30; i += 2) keys.push_back(Key::Pose(0, i));
  const CondensedGraph g = Condense(0, c.graph, c.estimate, keys);
  ASSERT_EQ(g.factors.size(), 14u);
  const auto parts = SplitCondensed(g, 3, 7);
  ASSERT_GT(parts.size(), 1u);
  size_t total = 0;
  for (const auto& p : parts) {
    EXPECT_LE(EncodedSize(p), kEthernetPayloadBytes);
    EXPECT_EQ(p.parts, parts.size());
    total += p.factors.size();
  }
  EXPECT_EQ(total, 14u);
  CondensedAssembler assembler;
  for (size_t k = parts.size(); k-- > 1;) EXPECT_FALSE(assembler.Add(parts[k]));
  EXPECT_FALSE(assembler.Add(parts[1]));  // duplicate
  EXPECT_TRUE(assembler.Add(parts[0]));
  EXPECT_EQ(assembler.latest_version(), 7u);
  ASSERT_EQ(assembler.latest().factors.size(), 14u);
  EXPECT_EQ(assembler.latest().factors[13].to, g.factors[13].to);
  EXPECT_FALSE(assembler.Add(SplitCondensed(g, 3, 6)[0]));  // older version: dropped
}

TEST(CondensedMessages, HostilePartsAreRejectedByName) {
  const Chain c = MakeChain(5, false, 2);
  const CondensedGraph g = Condense(0, c.graph, c.estimate, {Key::Pose(0, 0), Key::Pose(0, 4)});
  CondensedPart p = SplitCondensed(g, 1, 1)[0];
  CondensedAssembler assembler;
  CondensedPart bad = p;
  bad.part = 3;
  EXPECT_THROW(assembler.Add(bad), ValueError);
  bad = p;
  bad.factors[0].information(2, 2) = std::nan("");
  EXPECT_THROW(assembler.Add(bad), ValueError);
  bad = p;
  bad.factors[0].information = -Matrix6::Identity();
  EXPECT_THROW(assembler.Add(bad), ValueError);
  bad = p;
  bad.factors[0].from = Key::Pose(0, 3);
  try {
    assembler.Add(bad);
    FAIL();
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("factor 0"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(assembler.Add(p));
  EXPECT_THROW(SplitCondensed(g, 1, 1, 100), ValueError);
}

TEST(CondensedMessages, AHostileSenderCannotMakeARobotHoldMore) {
  PartCollector<MatchedNodesPart> collector;
  MatchedNodesPart p;
  p.from_robot = 9;
  p.parts = kMaxParts + 1;
  EXPECT_THROW(collector.Add(p), ValueError);
  p.parts = 2;  // never completed: one part of each of many versions
  for (uint32_t v = 0; v < 100; ++v) {
    p.version = v;
    EXPECT_FALSE(collector.Add(p).has_value());
  }
  EXPECT_EQ(collector.pending_versions(), kMaxPendingVersions);
  p.version = 99;  // the newest versions are the ones kept: this one still completes
  p.part = 1;
  EXPECT_TRUE(collector.Add(p).has_value());
}

TEST(CondensedMessages, MatchedNodesSplitUnderTheBound) {
  std::vector<Key> nodes;
  for (uint64_t k = 0; k < 500; ++k) {
    nodes.push_back(k % 3 ? Key::Pose(2, 3 * k) : Key::Object(2, k));
  }
  const auto parts = SplitMatchedNodes(1, 2, 1, nodes);
  std::vector<Key> back;
  for (const auto& p : parts) {
    EXPECT_LE(EncodedSize(p), kEthernetPayloadBytes);
    back.insert(back.end(), p.nodes.begin(), p.nodes.end());
  }
  EXPECT_EQ(back, nodes);
  EXPECT_EQ(parts.size(), 3u);  // 1400 bytes hold 170 indices of both kinds
}

}  // namespace
}  // namespace rendezvous::optimizer
