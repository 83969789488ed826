// SegmentDetection: the object's points without the floor and the background.
#include "rendezvous/objects/segmentation.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::objects {
namespace {

using Points = std::vector<Eigen::Vector3f>;
using ST = SegmentationTermination;

// Camera frame (y down): a floor at y = 0.5, a 0.3 m cube standing on it at z = 2, a wall at
// z = 4. Object points come first.
Points TableScene(int* n_object) {
  Points p;
  for (double x = -0.15; x <= 0.15; x += 0.02)
    for (double y = 0.2; y <= 0.5; y += 0.02) p.emplace_back(x, y, 1.85);  // front face
  *n_object = static_cast<int>(p.size());
  for (double x = -1; x <= 1; x += 0.03)
    for (double z = 1; z <= 4; z += 0.03) p.emplace_back(x, 0.5, z);  // floor
  for (double x = -2; x <= 2; x += 0.04)
    for (double y = -1; y <= 0.5; y += 0.04) p.emplace_back(x, y, 4.0);  // wall
  return p;
}

const CameraInfo kCamera = CameraInfo::Pinhole(100, 100, 100, 100, 50, 50);

TEST(SegmentParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(SegmentParams().IsValid(&why)) << why;
}

TEST(SegmentDetection, KeepsTheObjectWithoutFloorAndWall) {
  int n_object = 0;
  const Points p = TableScene(&n_object);
  // The cube's front face projects to u in [42, 58], v in [60, 77]; a generous box.
  SegmentParams params;
  params.up_camera = Eigen::Vector3d(0, -1, 0);
  const Segment s = SegmentDetection(p, {38, 55, 62, 82}, kCamera, params);
  ASSERT_EQ(s.termination, ST::kSegmented) << s.message;
  int object = 0;
  for (int i : s.indices) object += i < n_object;
  EXPECT_EQ(object, static_cast<int>(s.indices.size())) << "background kept";
  EXPECT_GE(object, n_object * 8 / 10);
  EXPECT_GT(s.plane_points, 0);
  EXPECT_NEAR(s.centroid_camera.z(), 1.85, 0.02);
}

TEST(SegmentDetection, TooFewPointsInTheBox) {
  EXPECT_EQ(SegmentDetection({}, {0, 0, 10, 10}, kCamera).termination, ST::kTooFewBoxPoints);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Segment s =
      SegmentDetection(Points(100, Eigen::Vector3f(nan, 0, 1)), {0, 0, 100, 100}, kCamera);
  EXPECT_EQ(s.termination, ST::kTooFewBoxPoints);
  EXPECT_EQ(s.message, "too few points in the box (0 < 10)");
}

TEST(SegmentDetection, EmptyBoxAndInvalidCamera) {
  int n = 0;
  const Points p = TableScene(&n);
  EXPECT_EQ(SegmentDetection(p, {10, 10, 5, 5}, kCamera).termination, ST::kInvalidBox);
  const Segment no_camera = SegmentDetection(p, {0, 0, 10, 10}, CameraInfo{});
  EXPECT_EQ(no_camera.termination, ST::kInvalidCamera);
  EXPECT_NE(no_camera.message.find("invalid camera: width"), std::string::npos)
      << no_camera.message;
}

TEST(SegmentDetection, BoxOnTheFloorOnlyLeavesTooFewOffPlanePoints) {
  int n = 0;
  const Points p = TableScene(&n);
  // v >= 85: the floor nearer than 1.43 m, below the cube and the wall.
  const Segment s = SegmentDetection(p, {0, 85, 100, 100}, kCamera);
  EXPECT_EQ(s.termination, ST::kTooFewOffPlanePoints) << s.message;
  EXPECT_GT(s.plane_points, 0);
}

TEST(SegmentDetection, ScatteredPointsFormNoCluster) {
  // Isolated points, no plane among them, far apart compared with the cluster distance.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> x(-0.9f, 0.9f), z(2.0f, 4.0f);
  Points p;
  for (int k = 0; k < 60; ++k) p.emplace_back(x(rng), x(rng), z(rng));
  SegmentParams params;
  params.cluster_tolerance_m = 0.02;
  const Segment s = SegmentDetection(p, {0, 0, 100, 100}, kCamera, params);
  EXPECT_EQ(s.termination, ST::kNoCluster) << s.message;
  EXPECT_EQ(s.message, "no cluster of at least 10 points");
}

TEST(SegmentDetection, InvalidParamsThrowConfigError) {
  int n = 0;
  const Points p = TableScene(&n);
  SegmentParams bad;
  bad.plane_distance_m = 0;
  EXPECT_THROW(SegmentDetection(p, {0, 0, 10, 10}, kCamera, bad), ConfigError);
}

TEST(SegmentDetection, TerminationNames) {
  EXPECT_EQ(ToString(ST::kSegmented), "segmented");
  EXPECT_EQ(ToString(ST::kNoCluster), "no_cluster");
}

TEST(SegmentScene, FindsTheClusters) {
  int n = 0;
  const Points p = TableScene(&n);
  const std::vector<Segment> c = SegmentScene(p);
  ASSERT_FALSE(c.empty());
  for (const Segment& s : c) EXPECT_EQ(s.termination, ST::kSegmented);
}

}  // namespace
}  // namespace rendezvous::objects
