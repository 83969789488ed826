#include "rendezvous/frontend/visual_odometry.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>

#include "rendezvous/frontend/dataset_player.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/test_support/data.h"
#include "synthetic_scene.h"

namespace rendezvous::frontend {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

double AngleDeg(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
}

bool IsSpd(const Matrix6& information) {
  if (!information.allFinite()) return false;
  if (!information.isApprox(information.transpose(), 1e-9)) return false;
  Eigen::SelfAdjointEigenSolver<Matrix6> eig(information);
  return eig.eigenvalues().minCoeff() > 0;
}

struct View {
  GrayImage gray;
  DepthImage depth;
};

/// PnP only, with the stricter feature settings that suit a well-textured scene (the
/// defaults' low FAST threshold and loose ratio test admit wrong matches on the synthetic
/// room's repetitive texture; ICP has its own test).
VoParams PnpOnly() {
  VoParams p;
  p.icp_refine = false;
  p.num_features = 1500;
  p.fast_threshold = 12;
  p.ratio_test = 0.8;
  return p;
}

View Render(const Pose3& T_world_camera, double side_wall_x = -1.8) {
  View v;
  test::RenderRoom(T_world_camera, TumFreiburg3Camera(), kWidth, kHeight, &v.gray, &v.depth,
                   side_wall_x);
  return v;
}

Pose3 Motion(double x, double y, double z, double rx, double ry, double rz) {
  Vector6 xi;
  xi << x, y, z, rx, ry, rz;
  return se3::Exp(xi);
}

TEST(VoParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(VoParams().IsValid(&why)) << why;
}

TEST(VoParams, InvalidFieldIsNamed) {
  VoParams p;
  p.ratio_test = 1.5;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("ratio_test"), std::string::npos);
  EXPECT_THROW(VisualOdometry(p, TumFreiburg3Camera()), ConfigError);
}

TEST(VisualOdometry, RejectsADistortedCamera) {
  CameraInfo camera = TumFreiburg3Camera();
  camera.d[0] = 0.1;
  try {
    VisualOdometry vo(VoParams(), camera);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "camera.d");
  }
}

TEST(VoParams, EnumsRoundTrip) {
  for (auto m : {FallbackMotion::kConstantVelocity, FallbackMotion::kIdentity}) {
    EXPECT_EQ(FallbackMotionFromString(ToString(m), "f"), m);
  }
  EXPECT_THROW(FallbackMotionFromString("bogus", "vo.fallback"), ConfigError);
}

TEST(VisualOdometry, RecoversKnownMotionOfSyntheticRoom) {
  const Pose3 T_world_2 = Motion(0.08, -0.02, 0.10, 0.02, -0.06, 0.01);
  const View a = Render(Pose3());
  const View b = Render(T_world_2);
  VisualOdometry vo{PnpOnly(), TumFreiburg3Camera()};
  const FrameResult r0 = vo.Track(a.gray, a.depth, 0.0);
  EXPECT_EQ(r0.status, TrackingStatus::kFirstFrame);
  EXPECT_TRUE(r0.is_keyframe);
  const FrameResult r1 = vo.Track(b.gray, b.depth, 1.0);
  ASSERT_EQ(r1.status, TrackingStatus::kTracked) << r1.reason;
  const double dt = (r1.T_reference_this.t - T_world_2.t).norm();
  const double dr = AngleDeg(r1.T_reference_this.R.transpose() * T_world_2.R);
  std::cout << "synthetic: inliers " << r1.num_inliers << "/" << r1.num_matches << ", error "
            << dt * 1000 << " mm, " << dr << " deg, rms " << r1.rms_reprojection_px << " px\n";
  EXPECT_LT(dt, 0.01);
  EXPECT_LT(dr, 0.3);
  EXPECT_GE(r1.num_inliers, 100);
  EXPECT_TRUE(IsSpd(r1.information));
  EXPECT_TRUE(r1.T_world_this.t.isApprox(r1.T_reference_this.t));
}

TEST(VisualOdometry, InformationShrinksWithFewerFeatures) {
  // The same motion seen with fewer features is measured with less information.
  const Pose3 T_world_2 = Motion(0.05, 0.0, 0.05, 0.0, 0.03, 0.0);
  const View a = Render(Pose3());
  const View b = Render(T_world_2);
  VoParams few = PnpOnly();
  few.num_features = 300;
  few.keyframe_min_inliers = 20;
  VisualOdometry vo_many{PnpOnly(), TumFreiburg3Camera()};
  VisualOdometry vo_few(few, TumFreiburg3Camera());
  vo_many.Track(a.gray, a.depth, 0);
  vo_few.Track(a.gray, a.depth, 0);
  const FrameResult many = vo_many.Track(b.gray, b.depth, 1);
  const FrameResult f = vo_few.Track(b.gray, b.depth, 1);
  ASSERT_EQ(many.status, TrackingStatus::kTracked) << many.reason;
  ASSERT_EQ(f.status, TrackingStatus::kTracked) << f.reason;
  EXPECT_GT(many.information.trace(), f.information.trace());
}

TEST(VisualOdometry, BlackImageIsLostWithConstantVelocity) {
  const Pose3 step = Motion(0.04, 0.0, 0.03, 0.0, 0.02, 0.0);
  const View a = Render(Pose3());
  const View b = Render(step);
  VisualOdometry vo{VoParams(), TumFreiburg3Camera()};
  vo.Track(a.gray, a.depth, 0);
  const FrameResult r1 = vo.Track(b.gray, b.depth, 1);
  ASSERT_EQ(r1.status, TrackingStatus::kTracked) << r1.reason;
  // Black and without depth: nothing to measure and nothing to keep as a keyframe.
  const FrameResult r2 = vo.Track(GrayImage(kWidth, kHeight, 0), DepthImage(kWidth, kHeight), 2);
  EXPECT_EQ(r2.status, TrackingStatus::kLost);
  EXPECT_FALSE(r2.reason.empty());
  EXPECT_EQ(r2.num_features, 0);
  // Predicted: the last motion repeated.
  const Pose3 expected = r1.T_world_this * (r1.T_world_this);
  EXPECT_LT((r2.T_world_this.t - expected.t).norm(), 1e-9);
  EXPECT_TRUE(IsSpd(r2.information));
  EXPECT_LT(r2.information.maxCoeff(), 1.0);
  // The blank frame is not a keyframe: the next good frame still tracks the old one.
  EXPECT_FALSE(r2.is_keyframe);
  const FrameResult r3 = vo.Track(b.gray, b.depth, 3);
  EXPECT_EQ(r3.status, TrackingStatus::kTracked) << r3.reason;
}

TEST(VisualOdometry, IdentityFallbackKeepsThePose) {
  VoParams p;
  p.fallback = FallbackMotion::kIdentity;
  const View a = Render(Pose3());
  const View b = Render(Motion(0.04, 0, 0, 0, 0, 0));
  VisualOdometry vo(p, TumFreiburg3Camera());
  vo.Track(a.gray, a.depth, 0);
  const FrameResult r1 = vo.Track(b.gray, b.depth, 1);
  const FrameResult r2 = vo.Track(GrayImage(kWidth, kHeight, 128), DepthImage(), 2);
  EXPECT_EQ(r2.status, TrackingStatus::kLost);
  EXPECT_LT((r2.T_world_this.t - r1.T_world_this.t).norm(), 1e-12);
}

TEST(VisualOdometry, EmptyDepthIsFlaggedNotFatal) {
  const View a = Render(Pose3());
  const View b = Render(Motion(0.03, 0, 0.02, 0, 0.01, 0));
  VisualOdometry vo{VoParams(), TumFreiburg3Camera()};
  // A first frame without depth cannot be a keyframe.
  const FrameResult r0 = vo.Track(a.gray, DepthImage(kWidth, kHeight, 0.0f), 0);
  EXPECT_EQ(r0.status, TrackingStatus::kLost);
  EXPECT_FALSE(r0.is_keyframe);
  EXPECT_NE(r0.reason.find("depth"), std::string::npos) << r0.reason;
  // Nothing to track against: lost, but it becomes the keyframe.
  const FrameResult r1 = vo.Track(a.gray, a.depth, 1);
  EXPECT_EQ(r1.status, TrackingStatus::kLost);
  EXPECT_TRUE(r1.is_keyframe);
  const FrameResult r2 = vo.Track(b.gray, b.depth, 2);
  EXPECT_EQ(r2.status, TrackingStatus::kTracked) << r2.reason;
  // A 0x0 depth image and mismatched sizes are lost frames too.
  const FrameResult r3 = vo.Track(b.gray, DepthImage(), 3);
  EXPECT_EQ(r3.status, TrackingStatus::kLost);
  const FrameResult r4 = vo.Track(b.gray, DepthImage(320, 240, 1.0f), 4);
  EXPECT_EQ(r4.status, TrackingStatus::kLost);
  EXPECT_NE(r4.reason.find("sizes"), std::string::npos) << r4.reason;
  const FrameResult r5 = vo.Track(GrayImage(), DepthImage(), 5);
  EXPECT_EQ(r5.status, TrackingStatus::kLost);
  EXPECT_TRUE(IsSpd(r5.information));
  EXPECT_TRUE(r5.T_world_this.t.allFinite());
}

TEST(VisualOdometry, IcpTracksATexturelessRoom) {
  // Blank images: no ORB features, only depth. ICP must carry the motion.
  const Pose3 T_world_2 = Motion(0.03, 0.0, 0.04, 0.0, 0.02, 0.0);
  View a = Render(Pose3(), -1.2);
  View b = Render(T_world_2, -1.2);
  a.gray = GrayImage(kWidth, kHeight, 128);
  b.gray = GrayImage(kWidth, kHeight, 128);
  VisualOdometry vo{VoParams(), TumFreiburg3Camera()};
  EXPECT_TRUE(vo.Track(a.gray, a.depth, 0).is_keyframe);
  const FrameResult r1 = vo.Track(b.gray, b.depth, 1);
  ASSERT_EQ(r1.status, TrackingStatus::kTracked) << r1.reason;
  EXPECT_TRUE(r1.used_icp);
  const double dt = (r1.T_reference_this.t - T_world_2.t).norm();
  const double dr = AngleDeg(r1.T_reference_this.R.transpose() * T_world_2.R);
  std::cout << "synthetic ICP: " << r1.num_icp_correspondences << " correspondences, error "
            << dt * 1000 << " mm, " << dr << " deg\n";
  EXPECT_LT(dt, 0.01);
  EXPECT_LT(dr, 0.3);
  EXPECT_TRUE(IsSpd(r1.information));
}

TEST(VisualOdometry, KeyframeLinksChainTheTrajectory) {
  VisualOdometry vo{VoParams(), TumFreiburg3Camera()};
  Pose3 T_world_this;
  std::vector<FrameResult> results;
  for (int k = 0; k < 6; ++k) {
    const Pose3 T = Motion(0.05 * k, 0.0, 0.03 * k, 0.0, 0.02 * k, 0.0);
    const View v = Render(T);
    results.push_back(vo.Track(v.gray, v.depth, k));
    ASSERT_NE(results.back().status, TrackingStatus::kLost) << results.back().reason;
  }
  ASSERT_FALSE(vo.links().empty());
  Pose3 chained;
  for (const KeyframeLink& link : vo.links()) {
    EXPECT_FALSE(link.flagged);
    chained = chained * link.T_previous_this;
  }
  const FrameResult& last_keyframe = results[vo.links().back().frame_index];
  EXPECT_LT((chained.t - last_keyframe.T_world_this.t).norm(), 1e-9);
  EXPECT_LT((results.back().T_world_this.t - Motion(0.25, 0, 0.15, 0, 0.1, 0).t).norm(), 0.02);
}

TEST(VisualOdometry, TwoCabinetFramesMatchGroundTruthMotion) {
  RENDEZVOUS_REQUIRE_DATA("rgbd/tum_fr3_cabinet");
  const auto player = DatasetPlayer::Open(DataPath("rgbd/tum_fr3_cabinet"));
  VisualOdometry vo(VoParams(), player.params().camera);
  vo.Track(player.LoadGray(0), player.LoadDepth(0), player.frame(0).stamp);
  const FrameResult r = vo.Track(player.LoadGray(1), player.LoadDepth(1), player.frame(1).stamp);
  ASSERT_EQ(r.status, TrackingStatus::kTracked) << r.reason;
  const Pose3 truth = player.frame(0).T_world_camera->Inverse() * *player.frame(1).T_world_camera;
  const double dt = (r.T_reference_this.t - truth.t).norm();
  const double dr = AngleDeg(r.T_reference_this.R.transpose() * truth.R);
  std::cout << "fr3/cabinet frames 0-1: truth moved " << truth.t.norm() * 100 << " cm, "
            << AngleDeg(truth.R) << " deg; VO error " << dt * 100 << " cm, " << dr
            << " deg; inliers " << r.num_inliers << "/" << r.num_matches << "\n";
  EXPECT_LT(dt, 0.03);
  EXPECT_LT(dr, 3.0);
  EXPECT_TRUE(IsSpd(r.information));
}

}  // namespace
}  // namespace rendezvous::frontend
