// Per-keyframe object modelling on ray-cast depth: a box standing on a floor, seen by an
// upright camera from two keyframes.
#include "rendezvous/discovery/keyframe_objects.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::discovery {
namespace {

constexpr int kWidth = 160, kHeight = 120;
constexpr double kFloorBelowM = 1.0;  // the floor is y = 1 in the odometry (optical) frame
const Eigen::Vector3d kBoxMin(-0.25, 0.4, 2.0), kBoxMax(0.25, 1.0, 2.5);

CameraInfo TestCamera() { return CameraInfo::Pinhole(kWidth, kHeight, 100, 100, 80, 60); }

// Organised camera-frame cloud of the floor and the box seen from T_odom_camera.
Cloud RayCast(const Pose3& T_odom_camera) {
  const CameraInfo K = TestCamera();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Eigen::Vector3f> pts;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const Eigen::Vector3d dir_c = K.Backproject(u, v, 1.0);
      const Eigen::Vector3d o = T_odom_camera.t, d = T_odom_camera.R * dir_c;
      double best = std::numeric_limits<double>::infinity();
      if (d.y() > 1e-9) best = (kFloorBelowM - o.y()) / d.y();
      double t0 = 0, t1 = best;
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a) {
        if (std::abs(d[a]) < 1e-12) {
          hit = o[a] >= kBoxMin[a] && o[a] <= kBoxMax[a];
          continue;
        }
        double ta = (kBoxMin[a] - o[a]) / d[a], tb = (kBoxMax[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
      if (hit && t0 > 0) best = t0;
      if (std::isfinite(best) && best < 4.0) {
        pts.push_back((dir_c * best).cast<float>());  // camera frame: z = t (dir_c.z() = 1)
      } else {
        pts.emplace_back(nan, nan, nan);
      }
    }
  }
  Cloud c = MakeCloud(std::move(pts));
  c.width = kWidth;
  c.height = kHeight;
  return c;
}

// The box's image box seen from T_odom_camera.
BoxDetection Detect(const Pose3& T_odom_camera, double score = 0.9) {
  const CameraInfo K = TestCamera();
  PixelBox b{1e9, 1e9, -1e9, -1e9};
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p((c & 1) ? kBoxMax.x() : kBoxMin.x(),
                            (c & 2) ? kBoxMax.y() : kBoxMin.y(),
                            (c & 4) ? kBoxMax.z() : kBoxMin.z());
    const Eigen::Vector2d uv = K.Project(T_odom_camera.Inverse() * p);
    b = {std::min(b.u_min, uv.x()), std::min(b.v_min, uv.y()), std::max(b.u_max, uv.x()),
         std::max(b.v_max, uv.y())};
  }
  return {b, score};
}

TEST(KeyframeObjectsParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(KeyframeObjectsParams{}.IsValid(&why)) << why;
  KeyframeObjectsParams bad;
  bad.floor_min_up = 0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_EQ(why.substr(0, why.find(':')), "floor_min_up");
  try {
    KeyframeObjects k(TestCamera(), bad);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "floor_min_up");
  }
}

TEST(KeyframeObjects, ModelsTheBoxOnTheFloorFromTwoKeyframes) {
  KeyframeObjects objects(TestCamera());
  const Pose3 T0, T1(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, 0, 0.2));
  const KeyframeOutcome a = objects.Add(T0, RayCast(T0), {Detect(T0)}, 0);
  ASSERT_TRUE(a.segmented) << a.reason;
  ASSERT_TRUE(objects.floor_odom());
  // Up is -y (optical y down), the odometry origin 1 m above the floor.
  EXPECT_NEAR((*objects.floor_odom())[1], -1.0, 5e-3);
  EXPECT_NEAR((*objects.floor_odom())[3], kFloorBelowM, 5e-3);
  const KeyframeOutcome b = objects.Add(T1, RayCast(T1), {Detect(T1)}, 1);
  ASSERT_TRUE(b.segmented) << b.reason;
  EXPECT_EQ(a.model, b.model);
  ASSERT_EQ(objects.modeler().models().size(), 1u);
  EXPECT_EQ(objects.LargestModel(), 0);
  const ObjectModel& m = objects.modeler().models()[0];
  EXPECT_EQ(m.keyframes(), (std::vector<int>{0, 1}));
  // Every modelled point lies on the box, none on the floor.
  for (const auto& p : m.Points()) {
    const Eigen::Vector3d q = m.T_world_object() * p.cast<double>();
    EXPECT_TRUE((q.array() >= kBoxMin.array() - 0.02).all() &&
                (q.array() <= kBoxMax.array() + 0.02).all())
        << q.transpose();
    EXPECT_LT(q.y(), kFloorBelowM - 0.02);
  }
}

TEST(KeyframeObjects, TheBestScoringDetectionIsSegmented) {
  KeyframeObjects objects(TestCamera());
  const Pose3 T0;
  const BoxDetection nothing{{0, 0, 10, 10}, 0.2};
  const KeyframeOutcome o = objects.Add(T0, RayCast(T0), {nothing, Detect(T0, 0.8)}, 0);
  EXPECT_TRUE(o.segmented) << o.reason;
}

TEST(KeyframeObjects, SaysWhyAKeyframeGaveNoSegment) {
  KeyframeObjects objects(TestCamera());
  const Pose3 T0;
  Cloud no_depth = RayCast(T0);
  for (auto& p : no_depth.points) p.setConstant(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(objects.Add(T0, no_depth, {Detect(T0)}, 0).reason, "no floor found yet");
  const KeyframeOutcome none = objects.Add(T0, RayCast(T0), {}, 1);
  EXPECT_FALSE(none.segmented);
  EXPECT_EQ(none.reason, "no detection");
  EXPECT_TRUE(none.floor_camera.has_value());
  const KeyframeOutcome empty = objects.Add(T0, RayCast(T0), {{{0, 0, 3, 3}, 1.0}}, 2);
  EXPECT_FALSE(empty.segmented);
  EXPECT_FALSE(empty.reason.empty());
  EXPECT_TRUE(objects.modeler().models().empty());
  EXPECT_EQ(objects.LargestModel(), -1);
  EXPECT_EQ(objects.keyframes(), 3u);
}

TEST(PlaneHelpers, TransformAndRefitKeepThePlane) {
  const PlaneCoefficients p = OrientedPlane(Eigen::Vector3d(0, -2, 0), 2.0);
  EXPECT_TRUE(p.isApprox(PlaneCoefficients(0, -1, 0, 1)));
  EXPECT_TRUE(OrientedPlane(Eigen::Vector3d(0, 1, 0), -1.0).isApprox(p));
  const Pose3 T(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0.5, 0));
  // The camera 0.5 m lower: the floor is 0.5 m below the new origin.
  EXPECT_NEAR(TransformPlane(T.Inverse(), p)[3], 0.5, 1e-12);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) pts.emplace_back(0.05f * i, 1.01f, 0.05f * j);
  const PlaneCoefficients r = RefitPlane(pts, p, 0.05);
  EXPECT_NEAR(r[3], 1.01, 1e-4);
  EXPECT_TRUE(RefitPlane(pts, p, 0.05, 5000).isApprox(p));  // too few points: unchanged
}

}  // namespace
}  // namespace rendezvous::discovery
