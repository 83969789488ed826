// The object-object match without known models on synthetic models: an asymmetric object
// matched against a moved copy of itself, wrong objects rejected at the overlap gate.
#include "rendezvous/objects/unknown_object_match.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace rendezvous::objects {
namespace {

// A cabinet-like box with a step on one side (no yaw symmetry), floor at z = 0.
Points Stepped() {
  Points out = BoxSurface({0.8, 0.5, 0.9}, 0.05);
  for (auto& p : out) p.z() += 0.45f;
  Points step = BoxSurface({0.3, 0.3, 0.3}, 0.05);
  for (auto& p : step) {
    p.x() += 0.55f;
    p.z() += 0.15f;
  }
  out.insert(out.end(), step.begin(), step.end());
  return out;
}

Points Moved(const Pose3& T, const Points& points) {
  Points out;
  for (const auto& p : points) out.push_back((T * p.cast<double>()).cast<float>());
  return out;
}

// Fewer RANSAC draws and yaws than the defaults: the models are small and noise-free.
UprightMatchParams FastUpright() {
  UprightMatchParams p;
  p.align.ransac_iterations = 2000;
  p.align.global_restarts = 1;
  p.yaw_hypotheses = 12;
  return p;
}
VerifiedMatchParams FastVerified() {
  VerifiedMatchParams p;
  p.align.ransac_iterations = 2000;
  p.align.global_restarts = 1;
  p.yaw_hypotheses = 12;
  return p;
}

Pose3 Yaw(double rad, const Eigen::Vector3d& t) {
  return Pose3(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(), t);
}

double AngleDeg(const Pose3& A, const Pose3& B) {
  return Eigen::AngleAxisd(A.R.transpose() * B.R).angle() * 180.0 / M_PI;
}

TEST(BoxSurface, CoversEverySide) {
  const Points box = BoxSurface({1.0, 0.5, 0.2}, 0.1);
  Eigen::Vector3f lo = box.front(), hi = box.front();
  for (const auto& p : box) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_NEAR(hi.x() - lo.x(), 1.0, 1e-5);
  EXPECT_NEAR(hi.y() - lo.y(), 0.5, 1e-5);
  EXPECT_NEAR(hi.z() - lo.z(), 0.2, 1e-5);
}

TEST(MatchUpright, FindsTheYawOfAMovedCopy) {
  const Points a = Stepped();
  // p_b = T_b_a p_a: b's frame is a's turned by 70 degrees and shifted.
  const Pose3 T_b_a = Yaw(70.0 * M_PI / 180.0, {1.0, -0.5, 0.0});
  const Points b = Moved(T_b_a, a);
  const UprightMatch m =
      MatchUpright(a, Eigen::Vector3d::UnitZ(), b, Eigen::Vector3d::UnitZ(), FastUpright());
  ASSERT_TRUE(m.match.matched()) << ToString(m.match.termination) << ": " << m.match.message;
  EXPECT_LT(AngleDeg(m.match.T_a_b, T_b_a.Inverse()), 3.0);
  EXPECT_LT((m.match.T_a_b.t - T_b_a.Inverse().t).norm(), 0.05);
  EXPECT_LE(m.tilt_rad, 0.2);
}

TEST(MatchVerified, WrongObjectFailsTheOverlapGate) {
  const Points a = Stepped();
  const Points wrong = BoxSurface({1.2, 0.2, 0.2}, 0.05);
  const VerifiedMatch m = MatchVerified(a, Eigen::Vector3d::UnitZ(), Scene{}, wrong,
                                        Eigen::Vector3d::UnitZ(), Scene{}, FastVerified());
  EXPECT_FALSE(m.match.matched());
  EXPECT_EQ(m.match.termination, ObjectMatchTermination::kLowOverlap) << m.match.message;
  EXPECT_NE(m.match.message.find("object gate"), std::string::npos);
}

TEST(MatchVerified, NoSceneIsNotAMatch) {
  const Points a = Stepped();
  const Points b = Moved(Yaw(0.4, {0.2, 0.1, 0.0}), a);
  const VerifiedMatch m = MatchVerified(a, Eigen::Vector3d::UnitZ(), Scene{}, b,
                                        Eigen::Vector3d::UnitZ(), Scene{}, FastVerified());
  EXPECT_EQ(m.match.termination, ObjectMatchTermination::kNoScene) << m.match.message;
  EXPECT_FALSE(m.hypotheses.empty());
}

TEST(MatchVerified, EmptyModelHasNoCandidate) {
  const VerifiedMatch m = MatchVerified(Points{}, Eigen::Vector3d::UnitZ(), Scene{}, Stepped(),
                                        Eigen::Vector3d::UnitZ(), Scene{}, FastVerified());
  EXPECT_FALSE(m.match.matched());
}

}  // namespace
}  // namespace rendezvous::objects
