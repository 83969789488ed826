// The scene built from keyframe views (what crosses the radio) against the scene built from the
// full depth images, and the model matcher's graph and inputs.
#include "rendezvous/objects/model_matcher.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::objects {
namespace {

constexpr uint32_t kWidth = 64, kHeight = 48;
CameraInfo Camera() { return CameraInfo::Pinhole(kWidth, kHeight, 50.0, 52.0, 31.5, 23.5); }

// A slanted wall with a bump, 1.2-2.4 m away.
frontend::DepthImage Depth(double offset) {
  frontend::DepthImage d(kWidth, kHeight);
  for (int v = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u)
      d.at(u, v) = static_cast<float>(1.2 + offset + 0.015 * u + 0.005 * v +
                                      (std::abs(u - 30) < 6 && std::abs(v - 20) < 6 ? -0.2 : 0));
  return d;
}

// The organised cloud the front-end publishes: every stride-th pixel, NaN where no depth.
discovery::Cloud CloudOf(const frontend::DepthImage& d, const CameraInfo& K, int stride) {
  discovery::Cloud c;
  c.width = (kWidth + stride - 1) / stride;
  c.height = (kHeight + stride - 1) / stride;
  for (int v = 0; v < d.height; v += stride)
    for (int u = 0; u < d.width; u += stride)
      c.points.push_back(K.Backproject(u, v, d.at(u, v)).cast<float>());
  return c;
}

discovery::ModelDescriptor Descriptor(const Pose3& T_odom_object) {
  discovery::ModelDescriptor d;
  d.id = 3;
  d.T_odom_object = T_odom_object;
  d.up_odom = Eigen::Vector3d(0, -1, 0);
  for (const auto& p : BoxSurface({0.3, 0.2, 0.2}, 0.04))
    for (int a = 0; a < 3; ++a) d.xyz_mm.push_back(static_cast<int16_t>(std::lround(p[a] * 1000)));
  d.keyframes = {0, 1, 2};
  return d;
}

Pose3 CameraPose(int k) {
  return Pose3(Eigen::AngleAxisd(0.05 * k, Eigen::Vector3d::UnitY()).toRotationMatrix(),
               Eigen::Vector3d(0.1 * k, 0.0, -0.05 * k));
}

TEST(SceneFromViewsTest, ReadsTheSamePixelsAsBuildSceneOnTheFullImages) {
  const CameraInfo K = Camera();
  const Pose3 T_odom_object(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.1, 1.6));
  const discovery::ModelDescriptor object = Descriptor(T_odom_object);
  // y = 3 (optical y down): a floor far below, so that no point sits at the band.
  const Eigen::Vector4d floor(0, -1, 0, 3.0);
  SceneParams p;
  p.radius_m = 10.0;
  p.voxel_m = 0.001;         // keep every point: compare them one by one
  p.exclude_object_m = 0.0;  // no point at the exclusion distance either
  std::vector<frontend::DepthImage> depths;
  std::vector<discovery::KeyframeView> views;
  std::vector<SceneFrame> frames;
  for (int k = 0; k < 3; ++k) depths.push_back(Depth(0.1 * k));
  for (int k = 0; k < 3; ++k) {
    std::vector<Eigen::Vector3f> segment;
    for (int i = 0; i < 50; ++i) segment.emplace_back(0.01f * i, 0.02f, 1.5f + 0.001f * k);
    discovery::KeyframeView v =
        discovery::MakeKeyframeView(CloudOf(depths[k], K, 2), K, 4, p.frame_max_depth_m, segment);
    v.keyframe = static_cast<uint64_t>(k);
    v.T_odom_camera = CameraPose(k);
    views.push_back(v);
    frames.push_back({CameraPose(k), &depths[k], segment});
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const Points points = discovery::DescriptorPoints(object);
  for (const auto& q : points) centre += q.cast<double>();
  centre = T_odom_object * (centre / static_cast<double>(points.size()));
  const Scene full = BuildScene(points, T_odom_object, centre, floor, K, frames, p);
  const Scene coarse = SceneFromViews(object, floor, views, p);

  ASSERT_EQ(full.views.size(), 3u);
  ASSERT_EQ(coarse.views.size(), 3u);
  EXPECT_EQ(coarse.view_stride * 4, full.view_stride);
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_EQ(coarse.views[k].width, full.views[k].width);
    ASSERT_EQ(coarse.views[k].height, full.views[k].height);
    for (std::size_t i = 0; i < full.views[k].depth_m.size(); ++i)
      EXPECT_NEAR(coarse.views[k].depth_m[i], full.views[k].depth_m[i], 6e-4);  // mm rounding
    EXPECT_TRUE(coarse.T_object_camera[k].R.isApprox(full.T_object_camera[k].R, 1e-12));
    ASSERT_EQ(coarse.frame_points[k].size(), full.frame_points[k].size());
    for (std::size_t i = 0; i < full.frame_points[k].size(); ++i)
      EXPECT_LT((coarse.frame_points[k][i] - full.frame_points[k][i]).norm(), 2e-3);
    ASSERT_EQ(coarse.frame_object[k].size(), full.frame_object[k].size());
  }
  EXPECT_GT(full.points.size(), 100u);
  EXPECT_EQ(coarse.points.size(), full.points.size());
  // The projection both scenes' scores use lands on the same view pixel.
  const Eigen::Vector3d c(0.1, -0.05, 1.7);
  const Eigen::Vector2d a = full.K.Project(c) / full.view_stride;
  const Eigen::Vector2d b = coarse.K.Project(c) / coarse.view_stride;
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-9);
}

TEST(SceneFromViewsTest, RefusesViewsThatDoNotFit) {
  const CameraInfo K = Camera();
  const frontend::DepthImage d = Depth(0);
  discovery::KeyframeView v = discovery::MakeKeyframeView(CloudOf(d, K, 2), K, 4, 6.0, {});
  const discovery::ModelDescriptor object = Descriptor(Pose3());
  EXPECT_THROW(SceneFromViews(object, Eigen::Vector4d(0, -1, 0, 1), {}, {}), ProblemError);
  SceneParams odd;
  odd.frame_points_stride = 6;  // not a multiple of the views' stride 4
  EXPECT_THROW(SceneFromViews(object, Eigen::Vector4d(0, -1, 0, 1), {v}, odd), ProblemError);
  discovery::KeyframeView other = v;
  other.fx *= 2;
  EXPECT_THROW(SceneFromViews(object, Eigen::Vector4d(0, -1, 0, 1), {v, other}, {}), ProblemError);
  // The view's stride must be a multiple of the cloud's.
  EXPECT_THROW(discovery::MakeKeyframeView(CloudOf(d, K, 2), K, 3, 6.0, {}), ValueError);
  EXPECT_THROW(discovery::MakeKeyframeView(CloudOf(d, K, 3), Camera(), 4, 6.0, {}), ValueError);
}

TEST(ModelMatcherTest, GraphHoldsOdometryObjectsAndAlignedObservations) {
  const CameraInfo K = Camera();
  ModelMatcher m(0);
  const Pose3 T_odom_object(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.1, 1.6));
  discovery::ModelList list;
  list.robot = 0;
  list.keyframe = 2;
  list.floor_odom = Eigen::Vector4d(0, -1, 0, 0.8);
  list.objects.push_back(Descriptor(T_odom_object));
  const Points model = discovery::DescriptorPoints(list.objects[0]);
  for (int k = 0; k < 3; ++k) {
    const Pose3 prev = k ? CameraPose(k - 1) : Pose3();
    m.AddKeyframe(static_cast<uint64_t>(k), CameraPose(k), prev.Inverse() * CameraPose(k),
                  Matrix6::Identity() * 100);
    // The segment: the model seen from the camera, exactly.
    std::vector<Eigen::Vector3f> segment;
    for (const auto& q : model)
      segment.push_back(
          (CameraPose(k).Inverse() * (T_odom_object * q.cast<double>())).cast<float>());
    discovery::KeyframeView v =
        discovery::MakeKeyframeView(CloudOf(Depth(0), K, 2), K, 4, 6.0, segment);
    v.robot = 0;
    v.keyframe = static_cast<uint64_t>(k);
    v.model = 3;
    v.T_odom_camera = CameraPose(k);
    m.AddOwnView(v);
  }
  m.SetOwnModels(list);
  const PoseGraph g = m.Graph();
  EXPECT_EQ(g.NumVariables(), 4u);  // three keyframes, one object
  EXPECT_TRUE(g.HasVariable(Key::Object(0, 3)));
  EXPECT_EQ(g.NumFactors(), 2u + 3u);
  EXPECT_EQ(m.num_observation_factors(), 3u);
  for (const auto& f : g.factors()) {
    if (f.to != Key::Object(0, 3)) continue;
    const Pose3 expected = CameraPose(static_cast<int>(f.from.index)).Inverse() * T_odom_object;
    EXPECT_LT((f.T_from_to.t - expected.t).norm(), 0.01);
  }
  // No peer: nothing to match; the views it shares are its first ones.
  EXPECT_TRUE(m.MatchPeer(1).empty());
  EXPECT_EQ(m.ViewsToShare().size(), 3u);
  EXPECT_THROW(m.AddKeyframe(7, Pose3(), Pose3(), Matrix6::Identity()), ValueError);
  discovery::ModelList theirs = list;
  EXPECT_THROW(m.SetPeerModels(theirs), ValueError);  // its own robot id
}

TEST(ModelMatcherTest, ParamsNameTheField) {
  EXPECT_THROW(ModelMatcherParams::FromParams(ParamNode::Parse("min_scor: 0.3\n")), ConfigError);
  try {
    ModelMatcherParams::FromParams(ParamNode::Parse("share_views: 0\n"));
    FAIL() << "share_views 0 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("share_views"), std::string::npos) << e.what();
  }
  const ModelMatcherParams p = ModelMatcherParams::FromParams(ParamNode::Parse("min_ratio: 2\n"));
  EXPECT_EQ(p.match.min_ratio, 2.0);
}

}  // namespace
}  // namespace rendezvous::objects
