#include "real_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <sstream>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::bench::real {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ReadYoloBoxes, BoxCentreFromTopLeftCorner) {
  std::istringstream in("56 446 140 148 203 0.765860\n\n# comment\n0 0 0 1 1 1\n");
  const auto d = ReadYoloBoxes(in, "a.txt", 80);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].class_id, 56);
  EXPECT_DOUBLE_EQ(d[0].z.x(), 446 + 147 / 2.0);
  EXPECT_DOUBLE_EQ(d[0].z.y(), 140 + 202 / 2.0);
  EXPECT_DOUBLE_EQ(d[0].box_size_px.x(), 148);
  EXPECT_DOUBLE_EQ(d[0].score, 0.765860);
  EXPECT_TRUE(std::isnan(d[0].depth_m));
  EXPECT_DOUBLE_EQ(d[1].z.x(), 0.0);  // a one-pixel box is centred on that pixel
}

TEST(ReadYoloBoxes, MalformedLinesNameFileAndLine) {
  const auto read = [](const std::string& text) {
    return ErrorOf([&] {
      std::istringstream in(text);
      ReadYoloBoxes(in, "a.txt", 80);
    });
  };
  EXPECT_EQ(read("1 2 3 4 5\n"), "a.txt:1: expected 6 columns (class x y w h score), got 5");
  EXPECT_EQ(read("\n80 1 1 4 4 0.5\n"), "a.txt:2: class 80 outside 0..79");
  EXPECT_EQ(read("1 x 1 4 4 0.5\n"), "a.txt:1: x 'x' is not a finite number");
  EXPECT_EQ(read("1 1 1 0 4 0.5\n"), "a.txt:1: box size must be > 0");
  EXPECT_EQ(read("1 1 1 4 4 1.5\n"), "a.txt:1: score outside [0, 1]");
  EXPECT_EQ(read("1.5 1 1 4 4 0.5\n"), "a.txt:1: class '1.5' is not an integer");
}

constexpr const char* kLabels =
    "0 -1 DontCare -1 -1 -10 219.31 188.49 245.5 218.56 -1000 -1000 -1000 -10 -1 -1 -1\n"
    "0 3 Car 0 0 -1.79 296.7 161.7 455.2 292.3 2.0 1.8 4.4 -4.5 1.8 13.4 -2.1\n"
    "1 3 Car 0 1 -1.79 296.7 161.7 455.2 292.3 2.0 1.8 4.4 -4.5 1.8 12.4 -2.1\n"
    "0 4 Car 0 0 -1.79 296.7 161.7 455.2 292.3 2.0 1.8 4.4 1.0 1.8 10.0 -2.1\n"
    "1 4 Car 0 0 -1.79 296.7 161.7 455.2 292.3 2.0 1.8 4.4 1.0 1.8 10.0 -2.1\n"
    "1 5 Car 0 0 -1.79 296.7 161.7 455.2 292.3 2.0 1.8 4.4 1.0 1.8 10.0 -2.1\n";

TEST(ReadKittiLabels, ReadsEveryColumn) {
  std::istringstream in(kLabels);
  const auto l = ReadKittiLabels(in, "0000.txt");
  ASSERT_EQ(l.size(), 6u);
  EXPECT_EQ(l[0].track, -1);
  EXPECT_EQ(l[0].type, "DontCare");
  EXPECT_EQ(l[2].frame, 1);
  EXPECT_EQ(l[2].occluded, 1);
  EXPECT_DOUBLE_EQ(l[1].box[2], 455.2);
  EXPECT_DOUBLE_EQ(l[1].hwl[0], 2.0);
  EXPECT_DOUBLE_EQ(l[1].location.z(), 13.4);
  EXPECT_DOUBLE_EQ(l[1].ry, -2.1);
}

TEST(ReadKittiLabels, MalformedLinesNameFileAndLine) {
  std::istringstream short_line("0 1 Car 0 0\n");
  EXPECT_EQ(ErrorOf([&] { ReadKittiLabels(short_line, "s.txt"); }),
            "s.txt:1: expected 17 columns (frame track type ... ry), got 5");
  std::istringstream bad("0 1 Car 0 0 -1 1 2 3 4 1 1 1 1 1 nan 0\n");
  EXPECT_EQ(ErrorOf([&] { ReadKittiLabels(bad, "s.txt"); }),
            "s.txt:1: location 'nan' is not a finite number");
}

TEST(StillTracks, KeepsTracksThatStayPutInTheWorld) {
  std::istringstream in(kLabels);
  const auto labels = ReadKittiLabels(in, "0000.txt");
  // The camera moves 1 m forward between the frames: track 3 (13.4 m then 12.4 m ahead) stays
  // put in the world, track 4 (10 m ahead in both) moves with the camera; track 5 has one label.
  Trajectory T_world_camera(2);
  T_world_camera[1].pose.t = Eigen::Vector3d(0, 0, 1);
  EXPECT_EQ(StillTracks(labels, T_world_camera, "Car", 0.3, 2), (std::set<int>{3}));
  EXPECT_EQ(StillTracks(labels, T_world_camera, "Car", 0.3, 1), (std::set<int>{3, 5}));
  EXPECT_EQ(StillTracks(labels, T_world_camera, "Van", 0.3, 1), (std::set<int>{}));
  const Eigen::Vector3d c = LabelCentreWorld(labels[1], T_world_camera);
  EXPECT_NEAR(c.y(), 1.8 - 1.0, 1e-12);  // the centre is half the height above the bottom
}

TEST(ScorePairs, CountsPairsOfTheContingencyTable) {
  // Detections 0-2 of track 0, 3-4 of track 1. The method joins 0, 1 and 3, leaves 2 alone
  // and 4 unassociated: predicted pairs (0,1) (0,3) (1,3), true (0,1) (0,2) (1,2) (3,4).
  const PairwiseScores s = ScorePairs({7, 7, 8, 7, -1}, {0, 0, 0, 1, 1});
  EXPECT_DOUBLE_EQ(s.predicted_pairs, 3);
  EXPECT_DOUBLE_EQ(s.true_pairs, 4);
  EXPECT_DOUBLE_EQ(s.correct_pairs, 1);
  EXPECT_DOUBLE_EQ(s.precision, 1.0 / 3);
  EXPECT_DOUBLE_EQ(s.recall, 1.0 / 4);
}

TEST(ScorePairs, NothingPredictedIsPerfectPrecision) {
  const PairwiseScores s = ScorePairs({-1, -1}, {0, 0});
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_DOUBLE_EQ(s.recall, 0.0);
}

TEST(Summarise, MedianMeanAndNearestRankPercentile) {
  std::vector<double> v;
  for (int i = 10; i >= 1; --i) v.push_back(i);
  const Stats s = Summarise(v);
  EXPECT_EQ(s.count, 10);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_DOUBLE_EQ(s.p90, 9.0);
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  EXPECT_EQ(Summarise({}).count, 0);
}

TEST(TopViewSvg, DrawsTrajectoryPointsAndLegend) {
  const std::string svg =
      TopViewSvg("t", {{0, 0, 0}, {1, 1, 0}}, {{{0.5, 0.5, 0}, 3}}, {{3, "cup"}}, 0, 1, false, 1.0);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find(">cup<"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("0 point(s) beyond"), std::string::npos);
}

TEST(TopViewSvg, LeavesOutPointsFarFromTheTrajectory) {
  const std::string svg = TopViewSvg("t", {{0, 0, 0}}, {{{0.5, 0, 0}, 0}, {{50, 0, 0}, 0}},
                                     {{0, "cup"}}, 0, 1, false, 2.0);
  EXPECT_NE(svg.find("1 point(s) beyond 2.0 m"), std::string::npos);
  size_t circles = 0;
  for (size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) {
    ++circles;
  }
  EXPECT_EQ(circles, 2u);  // the near point and the legend's
}

TEST(ExtractTarGz, MissingArchiveThrowsIoError) {
  EXPECT_THROW(ExtractTarGz("/nonexistent/a.tar.gz", ::testing::TempDir() + "/x"), IoError);
}

}  // namespace
}  // namespace rendezvous::bench::real
