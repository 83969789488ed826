// ATE and RPE on small trajectories whose errors are worked out by hand.
#include "rendezvous/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::eval {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

Eigen::Matrix3d Rz(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// Six poses on the axes at +-1 (stamps 0..5), with differing orientations.
Trajectory Star() {
  const std::vector<Eigen::Vector3d> p = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                          {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  Trajectory trajectory;
  for (std::size_t k = 0; k < p.size(); ++k) {
    trajectory.push_back({static_cast<double>(k), Pose3(Rz(0.2 * k), p[k])});
  }
  return trajectory;
}

// Four poses 1 m apart along x, identity orientation (stamps 0..3).
Trajectory Line() {
  Trajectory trajectory;
  for (int k = 0; k < 4; ++k) {
    trajectory.push_back(
        {static_cast<double>(k), Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(k, 0, 0))});
  }
  return trajectory;
}

Trajectory Transformed(const Trajectory& trajectory, const Pose3& T, double scale = 1.0) {
  Trajectory out = trajectory;
  for (auto& p : out) p.pose = T * Pose3(p.pose.R, scale * p.pose.t);
  return out;
}

AteParams AteWith(TrajectoryAlignment alignment) {
  AteParams params;
  params.alignment = alignment;
  return params;
}

RpeParams RpeWithDelta(std::size_t delta) {
  RpeParams params;
  params.delta = delta;
  return params;
}

const Pose3 kSomeTransform(
    Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix(),
    Eigen::Vector3d(5, -3, 2));

// ---- statistics and params ----

TEST(ErrorStats, OfFourKnownErrors) {
  const ErrorStats s = ComputeStats({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);  // mean of the middle two
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
}

TEST(ErrorStats, MedianOfAnOddCountIsTheMiddleValue) {
  EXPECT_EQ(ComputeStats({5.0, 0.0, 1.0}).median, 1.0);
}

TEST(AteParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(AteParams().IsValid(&why)) << why;
}

TEST(RpeParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(RpeParams().IsValid(&why)) << why;
}

TEST(RpeParams, ZeroDeltaIsInvalid) {
  std::string why;
  EXPECT_FALSE(RpeWithDelta(0).IsValid(&why));
  EXPECT_EQ(why, "delta must be >= 1 (frames)");
}

// ---- ATE ----

TEST(Ate, IsZeroForARigidlyMovedCopyAndRecoversTheTransform) {
  // estimate = T^-1 * reference, so S_ref_est must be T.
  const AteResult ate = ComputeAte(Star(), Transformed(Star(), kSomeTransform.Inverse()));
  EXPECT_LT(ate.translation.rmse, 1e-12);
  EXPECT_LT((ate.S_ref_est.R - kSomeTransform.R).norm(), 1e-12);
  EXPECT_LT((ate.S_ref_est.t - kSomeTransform.t).norm(), 1e-12);
  EXPECT_EQ(ate.S_ref_est.s, 1.0);
  EXPECT_EQ(ate.pairs.size(), 6u);
}

TEST(Ate, WithoutAlignmentOneDisplacedPoseGivesItsDistance) {
  // Pose 2 is off by (0.3, 0.4, 0): errors {0, 0, 0.5, 0, 0, 0}.
  Trajectory estimate = Star();
  estimate[2].pose.t += Eigen::Vector3d(0.3, 0.4, 0.0);
  const ErrorStats s =
      ComputeAte(Star(), estimate, AteWith(TrajectoryAlignment::kNone)).translation;
  EXPECT_NEAR(s.rmse, std::sqrt(0.25 / 6.0), 1e-15);
  EXPECT_NEAR(s.mean, 0.5 / 6.0, 1e-15);
  EXPECT_EQ(s.median, 0.0);
  EXPECT_NEAR(s.max, 0.5, 1e-15);
}

TEST(Ate, AlignmentSpreadsOneDisplacedPoseOverAll) {
  // Pose 0 at (1,0,0) is pushed out to (1+d,0,0). Cross-covariance (Umeyama Eq. 38) is
  // diag(2+d, 2, 2)/6, so R = I and t = -(d/6, 0, 0): errors 5d/6 on pose 0 and d/6 on the
  // other five. RMSE = sqrt((25 + 5) d^2 / 36 / 6) = d sqrt(5) / 6.
  const double d = 0.6;
  Trajectory estimate = Star();
  estimate[0].pose.t.x() += d;
  const AteResult ate = ComputeAte(Star(), estimate);
  EXPECT_NEAR(ate.translation.rmse, d * std::sqrt(5.0) / 6.0, 1e-12);
  EXPECT_NEAR(ate.translation.mean, (5 * d / 6 + 5 * d / 6) / 6, 1e-12);
  EXPECT_NEAR(ate.translation.median, d / 6, 1e-12);
  EXPECT_NEAR(ate.translation.max, 5 * d / 6, 1e-12);
  EXPECT_LT((ate.S_ref_est.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT((ate.S_ref_est.t - Eigen::Vector3d(-d / 6, 0, 0)).norm(), 1e-12);
}

TEST(Ate, Sim3RecoversScaleWhereSe3CannotAlign) {
  // A monocular-like estimate: moved and shrunk to 40 %.
  const Trajectory estimate = Transformed(Star(), kSomeTransform, 0.4);
  const AteResult sim3 = ComputeAte(Star(), estimate, AteWith(TrajectoryAlignment::kSim3));
  EXPECT_LT(sim3.translation.rmse, 1e-12);
  EXPECT_NEAR(sim3.S_ref_est.s, 2.5, 1e-12);
  // Rigidly aligned, each point stays 0.6 m short of its unit-distance reference.
  EXPECT_NEAR(ComputeAte(Star(), estimate).translation.rmse, 0.6, 1e-12);
}

TEST(Ate, AssociatesByStampWithOffset) {
  Trajectory estimate = Transformed(Star(), kSomeTransform);
  for (auto& p : estimate) p.stamp -= 100.0;
  AteParams params;
  params.association.offset = 100.0;
  EXPECT_LT(ComputeAte(Star(), estimate, params).translation.rmse, 1e-12);
}

TEST(Ate, TooFewAssociatedPosesThrowsWithCounts) {
  Trajectory estimate = Star();
  for (std::size_t k = 2; k < estimate.size(); ++k) estimate[k].stamp += 0.5;
  try {
    ComputeAte(Star(), estimate);
    FAIL() << "no Error thrown";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "ATE: 2 poses associated, need at least 3 (reference 6 poses, estimate 6, "
                 "max_dt 0.01 s, offset 0 s)");
  }
}

TEST(Ate, WithoutAlignmentOnePoseIsEnough) {
  const Trajectory star = Star();
  const Trajectory one(star.begin(), star.begin() + 1);
  EXPECT_EQ(ComputeAte(one, one, AteWith(TrajectoryAlignment::kNone)).translation.count, 1u);
}

TEST(Ate, InvalidParamsThrowConfigError) {
  AteParams params;
  params.association.max_dt = std::nan("");
  EXPECT_THROW(ComputeAte(Star(), Star(), params), ConfigError);
}

// ---- RPE ----

TEST(Rpe, IsZeroForARigidlyMovedCopy) {
  const RpeResult rpe = ComputeRpe(Star(), Transformed(Star(), kSomeTransform));
  EXPECT_LT(rpe.translation.rmse, 1e-12);
  EXPECT_LT(rpe.rotation_deg.rmse, 1e-9);
  EXPECT_EQ(rpe.translation.count, 5u);
}

TEST(Rpe, DisplacedPoseShowsInBothAdjacentSteps) {
  // Pose 2 of the line off by 0.1 in y: E = 0 for step 0-1, 0.1 for 1-2 and 2-3.
  Trajectory estimate = Line();
  estimate[2].pose.t.y() += 0.1;
  const RpeResult rpe = ComputeRpe(Line(), estimate);
  EXPECT_NEAR(rpe.translation.rmse, std::sqrt(0.02 / 3.0), 1e-15);
  EXPECT_NEAR(rpe.translation.max, 0.1, 1e-15);
  EXPECT_EQ(rpe.rotation_deg.rmse, 0.0);
}

TEST(Rpe, RotatedPoseGivesItsAngleAndTheLeverArm) {
  // Pose 2 turned by 3 degrees about z. Step 1-2: E = (Rz(3 deg), 0). Step 2-3: E =
  // (Rz(-3 deg), Rz(-3 deg) e_x - e_x), a translation of 2 sin(1.5 deg).
  const double angle = 3.0;
  Trajectory estimate = Line();
  estimate[2].pose.R = Rz(angle * kDegToRad);
  const RpeResult rpe = ComputeRpe(Line(), estimate);
  EXPECT_NEAR(rpe.rotation_deg.rmse, angle * std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(rpe.rotation_deg.max, angle, 1e-12);
  EXPECT_NEAR(rpe.translation.rmse, 2.0 * std::sin(0.5 * angle * kDegToRad) / std::sqrt(3.0),
              1e-15);
}

TEST(Rpe, DeltaComparesPosesThatManyFramesApart) {
  // Same displaced pose 2 with delta 2: steps 0-2 (error 0.1) and 1-3 (error 0).
  Trajectory estimate = Line();
  estimate[2].pose.t.y() += 0.1;
  const RpeResult rpe = ComputeRpe(Line(), estimate, RpeWithDelta(2));
  EXPECT_EQ(rpe.translation.count, 2u);
  EXPECT_NEAR(rpe.translation.rmse, std::sqrt(0.01 / 2.0), 1e-15);
}

TEST(Rpe, CorrectScaleRemovesAGlobalScale) {
  const Trajectory estimate = Transformed(Star(), kSomeTransform, 0.5);
  EXPECT_GT(ComputeRpe(Star(), estimate).translation.rmse, 0.1);
  RpeParams params;
  params.correct_scale = true;
  const RpeResult rpe = ComputeRpe(Star(), estimate, params);
  EXPECT_NEAR(rpe.scale, 2.0, 1e-12);
  EXPECT_LT(rpe.translation.rmse, 1e-12);
}

TEST(Rpe, TooFewAssociatedPosesThrowsWithCounts) {
  try {
    ComputeRpe(Line(), Line(), RpeWithDelta(4));
    FAIL() << "no Error thrown";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "RPE: 4 poses associated, need at least 5 (reference 4 poses, estimate 4, "
                 "max_dt 0.01 s, offset 0 s)");
  }
}

}  // namespace
}  // namespace rendezvous::eval
