// Trajectory alignment: the similarity between position sets, degenerate input, and the
// alignment kind's string round trip.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::eval {
namespace {

// Five points that span 3D.
Eigen::Matrix3Xd Points() {
  Eigen::Matrix3Xd p(3, 5);
  p << 0, 1, 0, 0, 2,  //
      0, 0, 1, 0, 1,   //
      0, 0, 0, 1, -1;
  return p;
}

Eigen::Matrix3d SomeRotation() {
  return (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
}

Eigen::Matrix3Xd Transform(const Eigen::Matrix3Xd& p, double s, const Eigen::Matrix3d& R,
                           const Eigen::Vector3d& t) {
  return ((s * R * p).colwise() + t).eval();
}

TEST(AlignPositions, RecoversASimilarityWithScale) {
  const Eigen::Vector3d t(1, -2, 0.5);
  const Sim3 S = AlignPositions(Points(), Transform(Points(), 2.5, SomeRotation(), t), true);
  EXPECT_NEAR(S.s, 2.5, 1e-12);
  EXPECT_LT((S.R - SomeRotation()).norm(), 1e-12);
  EXPECT_LT((S.t - t).norm(), 1e-12);
  EXPECT_EQ(AlignPositions(Points(), Transform(Points(), 2.5, SomeRotation(), t), false).s, 1.0);
}

TEST(AlignPositions, FewerThanThreePointsThrowProblemError) {
  const Eigen::Matrix3Xd p = Points().leftCols(2);
  EXPECT_THROW(AlignPositions(p, p, false), ProblemError);
}

TEST(AlignPositions, CollinearPointsThrowProblemError) {
  Eigen::Matrix3Xd line(3, 4);
  line << 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3;
  try {
    AlignPositions(line, line, false);
    FAIL() << "no ProblemError thrown";
  } catch (const ProblemError& e) {
    EXPECT_STREQ(e.what(),
                 "trajectory alignment: 4 positions are collinear or coincident, so the "
                 "rotation is not unique");
  }
}

TEST(TrajectoryAlignment, StringRoundTrip) {
  for (TrajectoryAlignment a :
       {TrajectoryAlignment::kNone, TrajectoryAlignment::kSe3, TrajectoryAlignment::kSim3}) {
    EXPECT_EQ(TrajectoryAlignmentFromString(ToString(a), "alignment"), a);
  }
}

TEST(TrajectoryAlignment, UnknownNameThrowsConfigErrorNamingTheField) {
  try {
    TrajectoryAlignmentFromString("affine", "ate.alignment");
    FAIL() << "no ConfigError thrown";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "ate.alignment");
    EXPECT_STREQ(e.what(),
                 "ate.alignment: unknown alignment 'affine' (expected none, se3 or sim3)");
  }
}

}  // namespace
}  // namespace rendezvous::eval
