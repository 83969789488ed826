// Umeyama alignment: recovery of known transforms, reflections, degenerate input.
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

TEST(Umeyama, RecoversARigidTransform) {
  const Eigen::Vector3d t(1, -2, 0.5);
  const Sim3 S = UmeyamaAlignment(Points(), Transform(Points(), 1.0, SomeRotation(), t), false);
  EXPECT_LT((S.R - SomeRotation()).norm(), 1e-12);
  EXPECT_LT((S.t - t).norm(), 1e-12);
  EXPECT_EQ(S.s, 1.0);
}

TEST(Umeyama, RecoversASimilarityWithScale) {
  const Eigen::Vector3d t(1, -2, 0.5);
  const Sim3 S = UmeyamaAlignment(Points(), Transform(Points(), 2.5, SomeRotation(), t), true);
  EXPECT_NEAR(S.s, 2.5, 1e-12);
  EXPECT_LT((S.R - SomeRotation()).norm(), 1e-12);
  EXPECT_LT((S.t - t).norm(), 1e-12);
}

TEST(Umeyama, ReturnsARotationForMirroredPoints) {
  // The best orthogonal map is the mirror itself; Eq. 39 must give a proper rotation instead.
  Eigen::Matrix3Xd mirrored = Points();
  mirrored.row(2) *= -1.0;
  const Sim3 S = UmeyamaAlignment(Points(), mirrored, true);
  EXPECT_NEAR(S.R.determinant(), 1.0, 1e-12);
  EXPECT_LT((S.R.transpose() * S.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Umeyama, AgreesWithEigensImplementationOnNoisyPoints) {
  // Eigen::umeyama implements the same paper independently.
  std::srand(7);
  const Eigen::Matrix3Xd from = Eigen::Matrix3Xd::Random(3, 50);
  const Eigen::Matrix3Xd to = Transform(from, 0.8, SomeRotation(), Eigen::Vector3d(3, 2, 1)) +
                              0.05 * Eigen::Matrix3Xd::Random(3, 50);
  const Sim3 S = UmeyamaAlignment(from, to, true);
  const Eigen::Matrix4d T = Eigen::umeyama(from, to, true);
  EXPECT_LT((S.s * S.R - T.topLeftCorner<3, 3>()).norm(), 1e-12);
  EXPECT_LT((S.t - T.topRightCorner<3, 1>()).norm(), 1e-12);
}

TEST(Umeyama, FewerThanThreePointsThrow) {
  const Eigen::Matrix3Xd p = Points().leftCols(2);
  try {
    UmeyamaAlignment(p, p, false);
    FAIL() << "no Error thrown";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Umeyama alignment needs at least 3 point pairs, got 2");
  }
}

TEST(Umeyama, CollinearPointsThrow) {
  Eigen::Matrix3Xd line(3, 4);
  line << 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3;
  EXPECT_THROW(UmeyamaAlignment(line, line, false), Error);
}

TEST(Alignment, StringRoundTrip) {
  for (Alignment a : {Alignment::kNone, Alignment::kSe3, Alignment::kSim3}) {
    EXPECT_EQ(AlignmentFromString(ToString(a), "alignment"), a);
  }
}

TEST(Alignment, UnknownNameThrowsConfigErrorNamingTheField) {
  try {
    AlignmentFromString("affine", "ate.alignment");
    FAIL() << "no ConfigError thrown";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "ate.alignment");
    EXPECT_STREQ(e.what(),
                 "ate.alignment: unknown alignment 'affine' (expected none, se3 or sim3)");
  }
}

}  // namespace
}  // namespace rendezvous::eval
