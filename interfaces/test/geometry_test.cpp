#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/keys.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

std::vector<Vector3d> SampleRotationVectors() {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Vector3d> out = {Vector3d::Zero(), Vector3d(1e-9, 0, 0), Vector3d(0, 0, M_PI - 1e-7),
                               Vector3d(0.3, -0.2, 0.1)};
  for (int k = 0; k < 50; ++k) {
    Vector3d w(n(rng), n(rng), n(rng));
    out.push_back(w.normalized() * std::uniform_real_distribution<double>(0, M_PI - 1e-3)(rng));
  }
  return out;
}

TEST(Se3, FitRigidRecoversTheMotionOfNonCollinearPoints) {
  const Pose3 T = Pose3::FromPlanar(1.5, -2.0, 0.8) *
                  Pose3(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                        Eigen::Vector3d(0, 0, 0.3));
  const std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {1, 1, 1}};
  std::vector<Eigen::Vector3d> q;
  for (const auto& x : p) q.push_back(T * x);
  const se3::RigidFit fit = se3::FitRigid(p, q);
  EXPECT_NEAR((fit.T_q_p.R - T.R).norm(), 0.0, 1e-9);
  EXPECT_NEAR((fit.T_q_p.t - T.t).norm(), 0.0, 1e-9);
  EXPECT_NEAR(fit.T_q_p.R.determinant(), 1.0, 1e-12);
  EXPECT_EQ(fit.scale, 1.0);
  EXPECT_TRUE(fit.unique);
}

// Five points that span 3D, as columns.
Eigen::Matrix3Xd SpanningPoints() {
  Eigen::Matrix3Xd p(3, 5);
  p << 0, 1, 0, 0, 2,  //
      0, 0, 1, 0, 1,   //
      0, 0, 0, 1, -1;
  return p;
}

TEST(Se3, FitRigidWithScaleRecoversASimilarity) {
  const Matrix3d R = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Vector3d t(1, -2, 0.5);
  const Eigen::Matrix3Xd q = ((2.5 * R * SpanningPoints()).colwise() + t).eval();
  const se3::RigidFit fit = se3::FitRigid(SpanningPoints(), q, /*with_scale=*/true);
  EXPECT_NEAR(fit.scale, 2.5, 1e-12);
  EXPECT_LT((fit.T_q_p.R - R).norm(), 1e-12);
  EXPECT_LT((fit.T_q_p.t - t).norm(), 1e-12);
  // Without the scale option the same points give a rotation and scale 1.
  const se3::RigidFit rigid = se3::FitRigid(SpanningPoints(), q);
  EXPECT_EQ(rigid.scale, 1.0);
  EXPECT_LT((rigid.T_q_p.R - R).norm(), 1e-12);
}

TEST(Se3, FitRigidReturnsARotationForMirroredPoints) {
  // The best orthogonal map is the mirror itself (det -1); Umeyama Eq. 43 gives the best
  // proper rotation instead: here the identity with its smallest axis flipped away.
  Eigen::Matrix3Xd mirrored = SpanningPoints();
  mirrored.row(2) *= -1.0;
  const se3::RigidFit fit = se3::FitRigid(SpanningPoints(), mirrored);
  EXPECT_NEAR(fit.T_q_p.R.determinant(), 1.0, 1e-12);
  EXPECT_LT(so3::OrthonormalityError(fit.T_q_p.R), 1e-12);
  EXPECT_TRUE(fit.unique);
  // A proper rotation cannot reproduce a mirror image: the residual stays large.
  double residual = 0;
  for (int i = 0; i < 5; ++i) {
    residual += (mirrored.col(i) - fit.T_q_p * Vector3d(SpanningPoints().col(i))).squaredNorm();
  }
  EXPECT_GT(residual, 0.1);
}

TEST(Se3, FitRigidThrowsProblemErrorForFewerThanThreePoints) {
  const Eigen::Matrix3Xd p = SpanningPoints().leftCols(2);
  try {
    se3::FitRigid(p, p);
    FAIL() << "no ProblemError thrown";
  } catch (const ProblemError& e) {
    EXPECT_STREQ(e.what(), "FitRigid needs at least 3 point pairs, got 2");
  }
}

TEST(Se3, FitRigidThrowsProblemErrorForUnpairedPoints) {
  try {
    se3::FitRigid(SpanningPoints(), SpanningPoints().leftCols(4));
    FAIL() << "no ProblemError thrown";
  } catch (const ProblemError& e) {
    EXPECT_STREQ(e.what(), "FitRigid: 5 points paired with 4");
  }
}

TEST(Se3, FitRigidFlagsCollinearPointsAsNotUnique) {
  Eigen::Matrix3Xd line(3, 4);
  line << 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3;
  const Vector3d t(0.5, 0, -1);
  const se3::RigidFit fit = se3::FitRigid(line, (line.colwise() + t).eval());
  EXPECT_FALSE(fit.unique);
  // Still a minimiser: a proper rotation that maps the line onto its translate.
  EXPECT_LT(so3::OrthonormalityError(fit.T_q_p.R), 1e-12);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT((fit.T_q_p * Vector3d(line.col(i)) - (line.col(i) + t)).norm(), 1e-9);
  }
  const Eigen::Matrix3Xd same = Eigen::Matrix3Xd::Ones(3, 4);
  EXPECT_FALSE(se3::FitRigid(same, same).unique);  // coincident points
}

TEST(So3, ExpLogRoundTrip) {
  for (const auto& w : SampleRotationVectors()) {
    EXPECT_LT((so3::Log(so3::Exp(w)) - w).norm(), 1e-8) << w.transpose();
  }
}

TEST(So3, ExpIsRotation) {
  for (const auto& w : SampleRotationVectors())
    EXPECT_LT(so3::OrthonormalityError(so3::Exp(w)), 1e-12);
}

TEST(So3, LogAtPiRecoversAxis) {
  const Vector3d axis = Vector3d(1, 2, -2).normalized();
  const Matrix3d R = Eigen::AngleAxisd(M_PI, axis).toRotationMatrix();
  const Vector3d w = so3::Log(R);
  EXPECT_NEAR(w.norm(), M_PI, 1e-9);
  EXPECT_LT((so3::Exp(w) - R).norm(), 1e-9);
}

TEST(So3, HatVeeRoundTrip) {
  const Vector3d w(0.1, -2, 3);
  EXPECT_EQ(so3::Vee(so3::Hat(w)), w);
  EXPECT_LT((so3::Hat(w) * Vector3d(1, 2, 3) - w.cross(Vector3d(1, 2, 3))).norm(), 1e-15);
}

TEST(So3, RightJacobianMatchesNumerical) {
  for (const auto& w : SampleRotationVectors()) {
    if (w.norm() > 3.0) continue;
    const Matrix3d Jr = so3::RightJacobian(w);
    Matrix3d numeric;
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const Vector3d d = h * Vector3d::Unit(k);
      const Matrix3d R0 = so3::Exp(w).transpose();
      numeric.col(k) = (so3::Log(R0 * so3::Exp(w + d)) - so3::Log(R0 * so3::Exp(w - d))) / (2 * h);
    }
    EXPECT_LT((Jr - numeric).norm(), 1e-6) << w.transpose();
  }
}

TEST(So3, RightJacobianInverseIsInverse) {
  for (const auto& w : SampleRotationVectors()) {
    if (w.norm() > 3.0) continue;
    EXPECT_LT((so3::RightJacobian(w) * so3::RightJacobianInverse(w) - Matrix3d::Identity()).norm(),
              1e-8);
  }
}

TEST(So3, ProjectGivesNearestRotation) {
  const Matrix3d R = so3::Exp(Vector3d(0.4, 0.1, -0.7));
  Matrix3d noisy = R;
  noisy(0, 1) += 0.01;
  noisy(2, 2) *= 1.02;
  const Matrix3d P = so3::Project(noisy);
  EXPECT_LT(so3::OrthonormalityError(P), 1e-12);
  EXPECT_LT((P - R).norm(), 0.03);
  // A reflection projects to a proper rotation.
  EXPECT_NEAR(so3::Project(-Matrix3d::Identity()).determinant(), 1.0, 1e-12);
}

Pose3 RandomPose(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Pose3(so3::Exp(Vector3d(n(rng), n(rng), n(rng))), Vector3d(n(rng), n(rng), n(rng)));
}

TEST(Se3, GroupAxioms) {
  std::mt19937 rng(3);
  for (int k = 0; k < 20; ++k) {
    const Pose3 a = RandomPose(rng), b = RandomPose(rng), c = RandomPose(rng);
    const Pose3 l = (a * b) * c, r = a * (b * c);
    EXPECT_LT((l.Matrix() - r.Matrix()).norm(), 1e-12);
    EXPECT_LT(((a * a.Inverse()).Matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
    EXPECT_LT(((Pose3() * a).Matrix() - a.Matrix()).norm(), 1e-15);
  }
}

TEST(Se3, ExpLogRoundTrip) {
  std::mt19937 rng(5);
  for (int k = 0; k < 20; ++k) {
    const Pose3 T = RandomPose(rng);
    if (so3::Log(T.R).norm() > 3.0) continue;
    EXPECT_LT((se3::Exp(se3::Log(T)).Matrix() - T.Matrix()).norm(), 1e-9);
  }
}

TEST(Se3, AdjointConjugates) {
  std::mt19937 rng(11);
  const Pose3 T = RandomPose(rng);
  Vector6 xi;
  xi << 0.1, -0.2, 0.3, 0.05, 0.02, -0.04;
  const Pose3 lhs = T * se3::Exp(xi) * T.Inverse();
  const Pose3 rhs = se3::Exp(se3::Adjoint(T) * xi);
  EXPECT_LT((lhs.Matrix() - rhs.Matrix()).norm(), 1e-12);
}

TEST(Se3, PlanarLift) {
  const Pose3 p = Pose3::FromPlanar(1, 2, 0.5);
  EXPECT_NEAR(p.Yaw(), 0.5, 1e-15);
  EXPECT_EQ(p.t.z(), 0.0);
}

TEST(Keys, GtsamSymbolRoundTrip) {
  const Key k = KeyFromGtsamSymbol(6989586621679009792ull);  // 'a' << 56
  EXPECT_EQ(k.robot_id, 0u);
  EXPECT_EQ(k.index, 0u);
  const Key b = KeyFromGtsamSymbol(7061644215716937730ull);  // 'b' << 56 | 2
  EXPECT_EQ(b.robot_id, 1u);
  EXPECT_EQ(b.index, 2u);
  EXPECT_EQ(GtsamSymbolFromKey(b), 7061644215716937730ull);
  EXPECT_EQ(KeyFromGtsamSymbol(42, 3), Key::Pose(3, 42));
}

TEST(Keys, ObjectKeysRoundTripThroughGtsamSymbols) {
  for (const Key& k :
       {Key::Object(0, 0), Key::Object(3, 17), Key::Object(30, 5), Key::Pose(3, 17)}) {
    EXPECT_EQ(KeyFromGtsamSymbol(GtsamSymbolFromKey(k)), k) << k.ToString();
  }
  EXPECT_NE(GtsamSymbolFromKey(Key::Object(1, 2)), GtsamSymbolFromKey(Key::Pose(1, 2)));
  EXPECT_THROW(GtsamSymbolFromKey(Key::Pose(0, kObjectSymbolBit)), ValueError);
}

TEST(Keys, PoseAndObjectKeysDiffer) {
  EXPECT_NE(Key::Pose(0, 1), Key::Object(0, 1));
  EXPECT_NE(KeyHash()(Key::Pose(0, 1)), KeyHash()(Key::Object(0, 1)));
}

TEST(Keys, SymbolWithANonLetterTopByteIsAValueError) {
  EXPECT_THROW(KeyFromGtsamSymbol(uint64_t{'!'} << 56), ValueError);
  EXPECT_THROW(GtsamSymbolFromKey(Key::Pose(52, 0)), ValueError);
}

TEST(PoseGraph, DuplicateOrMissingVariablesAreValueErrors) {
  PoseGraph g;
  g.AddVariable(Key::Pose(0, 0));
  try {
    g.AddVariable(Key::Pose(0, 0));
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate variable"), std::string::npos);
  }
  EXPECT_THROW(g.IndexOf(Key::Pose(1, 0)), ValueError);
  try {
    g.SetEstimates(std::vector<Pose3>(2));
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("2 estimates for 1 variables"), std::string::npos);
  }
}

}  // namespace
}  // namespace rendezvous
