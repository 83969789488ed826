#include "rendezvous/frontend/backprojection.h"

#include <gtest/gtest.h>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::frontend {
namespace {

TEST(BackprojectionParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(CloudParams().IsValid(&why)) << why;
  EXPECT_TRUE(BoxPointsParams().IsValid(&why)) << why;
  CloudParams c;
  c.stride = 0;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("stride"), std::string::npos);
  EXPECT_THROW(DepthToCloud(DepthImage(4, 4, 1.0f), TumFreiburg3Camera(), c), ConfigError);
}

TEST(DepthToCloud, SubsamplesAndBackprojects) {
  DepthImage depth(64, 48, 2.0f);
  depth.at(0, 0) = 0.0f;  // hole
  depth.at(4, 0) = 9.0f;  // beyond max_depth_m
  const CameraInfo K = TumFreiburg3Camera();
  CloudParams p;
  p.stride = 4;
  const auto cloud = DepthToCloud(depth, K, p);
  EXPECT_EQ(cloud.size(), 16u * 12u - 2u);
  for (const auto& q : cloud) {
    EXPECT_FLOAT_EQ(q.z(), 2.0f);
    const Eigen::Vector2d uv = K.Project(q.cast<double>());
    EXPECT_NEAR(uv.x() / 4.0, std::round(uv.x() / 4.0), 1e-5);
  }
  EXPECT_TRUE(DepthToCloud(DepthImage(), K).empty());
}

/// A 1 m wide box face at 2 m in front of a wall at 4 m, boxed by a loose detection.
DepthImage BoxScene(const CameraInfo& K, PixelBox* face) {
  DepthImage depth(640, 480, 4.0f);
  const Eigen::Vector2d lo = K.Project({-0.5, -0.4, 2.0});
  const Eigen::Vector2d hi = K.Project({0.5, 0.4, 2.0});
  *face = {lo.x(), lo.y(), hi.x(), hi.y()};
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      if (u >= lo.x() && u < hi.x() && v >= lo.y() && v < hi.y()) depth.at(u, v) = 2.0f;
    }
  }
  return depth;
}

TEST(ObserveObject, MedianDepthGateDropsBackground) {
  const CameraInfo K = TumFreiburg3Camera();
  PixelBox face;
  const DepthImage depth = BoxScene(K, &face);
  Detection d;
  d.class_name = "cabinet";
  d.score = 0.7;
  // Loose box: 40 px larger on every side, so the wall shows inside it.
  d.box = {face.u_min - 40, face.v_min - 40, face.u_max + 40, face.v_max + 40};
  BoxPointsParams p;
  p.shrink_fraction = 0.0;
  std::string why;
  const auto obs = ObserveObject(depth, K, d, p, &why);
  ASSERT_TRUE(obs.has_value()) << why;
  EXPECT_EQ(obs->class_name, "cabinet");
  EXPECT_DOUBLE_EQ(obs->score, 0.7);
  EXPECT_NEAR(obs->median_depth_m, 2.0, 1e-6);
  EXPECT_NEAR(obs->centroid_camera.x(), 0.0, 0.01);
  EXPECT_NEAR(obs->centroid_camera.y(), 0.0, 0.01);
  EXPECT_NEAR(obs->centroid_camera.z(), 2.0, 1e-6);
  EXPECT_NEAR(obs->extent_camera_m.x(), 1.0 * (1 - 2 * p.extent_quantile), 0.03);
  EXPECT_NEAR(obs->extent_camera_m.y(), 0.8 * (1 - 2 * p.extent_quantile), 0.03);
  EXPECT_NEAR(obs->extent_camera_m.z(), 0.0, 1e-6);
  EXPECT_LE(obs->points_camera.size(), p.max_points);
  EXPECT_GT(obs->num_points, 1000);
}

TEST(ObserveObject, MissingDepthOrBoxGivesNoObservation) {
  const CameraInfo K = TumFreiburg3Camera();
  Detection d;
  d.box = {100, 100, 200, 200};
  std::string why;
  EXPECT_FALSE(ObserveObject(DepthImage(640, 480, 0.0f), K, d, {}, &why).has_value());
  EXPECT_NE(why.find("too few"), std::string::npos) << why;
  EXPECT_FALSE(ObserveObject(DepthImage(), K, d, {}, &why).has_value());
  d.box = {700, 100, 800, 200};
  EXPECT_FALSE(ObserveObject(DepthImage(640, 480, 2.0f), K, d, {}, &why).has_value());
  EXPECT_NE(why.find("outside"), std::string::npos) << why;
}

}  // namespace
}  // namespace rendezvous::frontend
