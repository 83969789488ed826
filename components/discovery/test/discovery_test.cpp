// Discover(): planes removed, boxes found, degenerate clouds handled.
#include "rendezvous/discovery/discovery.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rendezvous/interfaces/errors.h"
#include "synthetic.h"

namespace rendezvous::discovery {
namespace {

using test::Box;
using test::HeightImage;
using test::Square;
using test::TableWithBoxes;

TEST(DiscoveryParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(DiscoveryParams{}.IsValid(&why)) << why;
}

TEST(DiscoveryParams, InvalidValueThrowsConfigError) {
  DiscoveryParams p;
  p.cluster_tolerance_m = 0;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("cluster_tolerance_m"), std::string::npos);
  EXPECT_THROW(Discover(MakeCloud({}), p), ConfigError);
}

TEST(Discover, UnorganisedTableWithBoxesGivesExactlyTheBoxes) {
  std::vector<size_t> begin;
  const Cloud cloud = TableWithBoxes(
      {{{-0.3f, -0.2f, 0.9f}, {-0.2f, -0.1f, 1.f}}, {{0.1f, 0.1f, 0.85f}, {0.25f, 0.2f, 1.f}}},
      &begin);
  const DiscoveryResult r = Discover(cloud);
  ASSERT_EQ(r.planes.size(), 1u);
  EXPECT_NEAR(std::abs(r.planes[0].normal.z()), 1.0, 1e-3);
  ASSERT_EQ(r.segments.size(), 2u);
  // Largest first: the second box. Its points are all off the table plane.
  for (int k = 0; k < 2; ++k) {
    const Segment& s = r.segments[1 - k];
    for (uint32_t i : s.indices) {
      EXPECT_GE(i, begin[k]);
      EXPECT_LT(i, begin[k + 1]);
    }
    EXPECT_GT(s.size(), (begin[k + 1] - begin[k]) / 2);
  }
  EXPECT_NEAR(r.segments[0].centroid.x(), 0.175, 0.02);
  EXPECT_NEAR(r.segments[0].extent().x(), 0.15, 0.01);
}

TEST(Discover, OrganisedHeightImageWithNansGivesTheBoxes) {
  const Cloud cloud = HeightImage({{-0.2f, -0.2f, 0.1f, 0.08f}, {0.05f, 0.05f, 0.12f, 0.05f}}, 7);
  const DiscoveryResult r = Discover(cloud);
  ASSERT_EQ(r.segments.size(), 2u);
  EXPECT_NEAR(r.segments[0].centroid.x(), 0.11, 0.01);
  EXPECT_NEAR(r.segments[0].centroid.z(), 0.95, 0.005);
  EXPECT_NEAR(r.segments[1].centroid.z(), 0.92, 0.005);
  for (const Segment& s : r.segments) {
    for (uint32_t i : s.indices) EXPECT_TRUE(cloud.points[i].allFinite());
  }
}

TEST(Discover, PointsUnderTheTableAreNotObjects) {
  // A box hanging below the table (farther from the sensor) is background.
  const Cloud cloud = TableWithBoxes({{{-0.1f, -0.1f, 1.05f}, {0.0f, 0.0f, 1.15f}}});
  EXPECT_TRUE(Discover(cloud).segments.empty());
}

TEST(Discover, EmptyCloudGivesNothing) {
  const DiscoveryResult r = Discover(MakeCloud({}));
  EXPECT_TRUE(r.segments.empty());
  EXPECT_EQ(r.num_valid, 0u);
}

TEST(Discover, AllNanCloudGivesNothing) {
  Cloud c = HeightImage({});
  for (auto& p : c.points) p.setConstant(NAN);
  const DiscoveryResult r = Discover(c);
  EXPECT_TRUE(r.segments.empty());
  EXPECT_TRUE(r.planes.empty());
}

TEST(Discover, NoPlaneGivesNothing) {
  // Points on a sphere: RANSAC finds no plane holding 10 % of them.
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 20000; ++i) {
    const float a = 0.37f * i, b = std::acos(1.f - 2.f * (i + 0.5f) / 20000.f);
    pts.emplace_back(0.2f * std::sin(b) * std::cos(a), 0.2f * std::sin(b) * std::sin(a),
                     1.f + 0.2f * std::cos(b));
  }
  const DiscoveryResult r = Discover(MakeCloud(pts));
  EXPECT_TRUE(r.planes.empty());
  EXPECT_TRUE(r.segments.empty());
}

TEST(Discover, StackedBoxesAreSplitAtTheSupportingFace) {
  // A wide low box with a narrow tall box standing on it (the wide top face is too small to be
  // removed as a plane: under 10 % of the points).
  Cloud cloud = TableWithBoxes({{{-0.1f, -0.1f, 0.95f}, {0.1f, 0.1f, 1.f}},
                                {{-0.03f, -0.03f, 0.8f}, {0.03f, 0.03f, 0.95f}}});
  const DiscoveryResult r = Discover(cloud);
  ASSERT_EQ(r.segments.size(), 2u);
  const bool first_is_wide = r.segments[0].extent().x() > 0.15f;
  const Segment& wide = r.segments[first_is_wide ? 0 : 1];
  const Segment& tall = r.segments[first_is_wide ? 1 : 0];
  EXPECT_NEAR(wide.extent().x(), 0.20, 0.01);
  EXPECT_LT(wide.bbox_min.z(), 0.96);  // the wide box, up to and with its top face
  EXPECT_NEAR(tall.extent().x(), 0.06, 0.01);
  EXPECT_NEAR(tall.bbox_min.z(), 0.80, 0.005);  // the tall box, above the face
  EXPECT_GT(tall.bbox_max.z(), 0.93);
}

TEST(SegmentLabels, LabelsAreOneBasedAndZeroElsewhere) {
  Segment a, b;
  a.indices = {1, 2};
  b.indices = {4};
  EXPECT_EQ(SegmentLabels({a, b}, 6), (std::vector<uint32_t>{0, 1, 1, 0, 2, 0}));
}

}  // namespace
}  // namespace rendezvous::discovery
