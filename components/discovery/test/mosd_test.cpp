// Discovery on real mOSD table-top scenes (skipped when the data is missing, failed under CI).
#include <gtest/gtest.h>

#include "rendezvous/discovery/cloud.h"
#include "rendezvous/discovery/discovery.h"
#include "rendezvous/test_support/data.h"
#include "rendezvous/test_support/temp_dir.h"
#include "segment_match.h"

namespace rendezvous::discovery {
namespace {

class Mosd : public ::testing::TestWithParam<const char*> {};

TEST_P(Mosd, EveryObjectFoundAndNoSpuriousSegments) {
  const std::string rel = std::string("point_clouds/mosd/") + GetParam();
  RENDEZVOUS_REQUIRE_DATA(rel);
  const Cloud cloud = ReadPcd(DataPath(rel));
  ASSERT_EQ(cloud.width, 640u);
  ASSERT_EQ(cloud.height, 480u);
  const DiscoveryResult r = Discover(cloud);
  ASSERT_FALSE(r.planes.empty());
  const auto score = eval::MatchSegments(r.segments, eval::MosdObjects(cloud));
  EXPECT_EQ(score.objects_found, score.num_objects);
  EXPECT_EQ(score.segments_matched, score.num_segments);
  // No table point becomes an object point.
  size_t table_points = 0, object_points = 0;
  for (const Segment& s : r.segments) {
    for (uint32_t i : s.indices) table_points += cloud.labels[i] >= 1 && cloud.labels[i] < 10;
    object_points += s.size();
  }
  EXPECT_LT(table_points, object_points / 20);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Mosd,
                         ::testing::Values("test/test0.pcd", "test/test16.pcd", "test/test31.pcd",
                                           "learn/learn0.pcd"));

using MosdIo = ::rendezvous::TempDirTest;

TEST_F(MosdIo, BinaryCompressedRoundTripKeepsEveryPoint) {
  RENDEZVOUS_REQUIRE_DATA("point_clouds/mosd/test/test0.pcd");
  const Cloud cloud = ReadPcd(DataPath("point_clouds/mosd/test/test0.pcd"));
  ASSERT_EQ(cloud.labels.size(), cloud.size());
  WriteLabelledPcd(Path("out.pcd"), cloud, cloud.labels);
  const Cloud back = ReadPcd(Path("out.pcd"));
  ASSERT_EQ(back.size(), cloud.size());
  EXPECT_EQ(back.labels, cloud.labels);
  EXPECT_EQ(back.rgba, cloud.rgba);
  for (size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_EQ(back.points[i].allFinite(), cloud.points[i].allFinite()) << i;
    if (cloud.points[i].allFinite()) {
      ASSERT_EQ(back.points[i], cloud.points[i]) << i;
    }
  }
}

}  // namespace
}  // namespace rendezvous::discovery
