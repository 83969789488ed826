#include "rendezvous/optimizer/linearization.h"

#include <gtest/gtest.h>

#include <random>

namespace rendezvous::optimizer {
namespace {

Pose3 RandomPose(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return Pose3(so3::Exp(Eigen::Vector3d(n(rng), n(rng), n(rng))),
               Eigen::Vector3d(n(rng), n(rng), n(rng)));
}

RelativePoseFactor RandomFactor(std::mt19937& rng) {
  RelativePoseFactor f;
  f.from = Key::Pose(0, 0);
  f.to = Key::Pose(0, 1);
  f.T_from_to = RandomPose(rng, 0.5);
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Random();
  f.information = a * a.transpose() + 6 * Matrix6::Identity();
  f.ComputeIsotropicWeights();
  return f;
}

// Central differences of the residual along each tangent direction of one pose.
Eigen::MatrixXd NumericJacobian(Objective obj, const RelativePoseFactor& f, const Pose3& a,
                                const Pose3& b, bool wrt_i) {
  const double h = 1e-6;
  Eigen::MatrixXd J(ResidualDim(obj), 6);
  for (int k = 0; k < 6; ++k) {
    Vector6 d = Vector6::Zero();
    d[k] = h;
    const Eigen::VectorXd rp =
        wrt_i ? Residual(obj, f, Retract(a, d), b) : Residual(obj, f, a, Retract(b, d));
    const Eigen::VectorXd rm =
        wrt_i ? Residual(obj, f, Retract(a, -d), b) : Residual(obj, f, a, Retract(b, -d));
    J.col(k) = (rp - rm) / (2 * h);
  }
  return J;
}

void CheckJacobians(Objective obj) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 25; ++trial) {
    const auto f = RandomFactor(rng);
    const Pose3 a = RandomPose(rng, 1.0), b = RandomPose(rng, 1.0);
    Eigen::VectorXd r;
    Eigen::MatrixXd Ji, Jj;
    Linearize(obj, f, a, b, &r, &Ji, &Jj);
    EXPECT_LT((r - Residual(obj, f, a, b)).norm(), 1e-12);
    const double scale = 1.0 + Ji.norm() + Jj.norm();
    EXPECT_LT((Ji - NumericJacobian(obj, f, a, b, true)).norm() / scale, 1e-6) << "trial " << trial;
    EXPECT_LT((Jj - NumericJacobian(obj, f, a, b, false)).norm() / scale, 1e-6)
        << "trial " << trial;
  }
}

TEST(Linearization, ChordalJacobiansMatchNumerical) { CheckJacobians(Objective::kChordal); }

TEST(Linearization, GeodesicJacobiansMatchNumerical) { CheckJacobians(Objective::kGeodesic); }

TEST(Linearization, ExactMeasurementHasZeroResidual) {
  std::mt19937 rng(2);
  auto f = RandomFactor(rng);
  const Pose3 a = RandomPose(rng, 1.0);
  const Pose3 b = a * f.T_from_to;
  EXPECT_LT(Residual(Objective::kChordal, f, a, b).norm(), 1e-12);
  EXPECT_LT(Residual(Objective::kGeodesic, f, a, b).norm(), 1e-7);
}

TEST(Objective, StringRoundTrip) {
  EXPECT_EQ(ObjectiveFromString(ToString(Objective::kChordal)), Objective::kChordal);
  EXPECT_EQ(ObjectiveFromString(ToString(Objective::kGeodesic)), Objective::kGeodesic);
  try {
    ObjectiveFromString("l2", "--objective");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("--objective"), std::string::npos);
  }
}

TEST(Objective, IsotropicWeightsFollowSeSync) {
  RelativePoseFactor f;
  f.information = Matrix6::Zero();
  f.information.diagonal() << 1, 2, 4, 10, 20, 40;
  f.ComputeIsotropicWeights();
  EXPECT_NEAR(f.tau, 3.0 / (1 + 0.5 + 0.25), 1e-12);
  EXPECT_NEAR(f.kappa, 3.0 / (2 * (0.1 + 0.05 + 0.025)), 1e-12);
}

}  // namespace
}  // namespace rendezvous::optimizer
