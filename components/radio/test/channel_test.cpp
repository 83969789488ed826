#include "rendezvous/radio/channel.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::radio {
namespace {

std::string TempFile(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("channel_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(Channel, RangeModelOnTruePositionsIsSymmetricAndInterpolates) {
  std::map<uint32_t, PositionTrack> tracks;
  tracks[0] = {{0.0, 10.0}, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 0, 0)}};
  tracks[1] = {{0.0}, {Eigen::Vector3d(10, 0, 0)}};  // stands still
  const Channel c = Channel::FromTracks(tracks, 3.0);
  EXPECT_FALSE(c.Up(0, 1, 0.0));
  EXPECT_FALSE(c.Up(0, 1, 7.0));  // 3 m apart: not closer than the range
  EXPECT_TRUE(c.Up(0, 1, 7.5));
  EXPECT_TRUE(c.Up(1, 0, 20.0));  // held at the last position
  EXPECT_FALSE(c.Up(0, 0, 5.0));
  EXPECT_FALSE(c.Up(0, 2, 9.0));  // unknown robot: no link
}

TEST(Channel, FileRoundTripAndSchedule) {
  std::map<uint32_t, PositionTrack> tracks;
  tracks[0] = {{0.0, 1.0}, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}};
  tracks[3] = {{0.0}, {Eigen::Vector3d(2, 0, 0)}};
  const std::string path = TempFile("tracks.json", "");
  WriteChannelFile(tracks, 1.5, path);
  const Channel c = Channel::FromFile(path);
  EXPECT_DOUBLE_EQ(c.range_m(), 1.5);
  EXPECT_FALSE(c.Up(0, 3, 0.0));
  EXPECT_TRUE(c.Up(0, 3, 1.0));
  EXPECT_FALSE(Channel::FromFile(path, 0.5).Up(0, 3, 1.0));  // range override
  const Channel s = Channel::FromFile(
      TempFile("links.json", R"({"links": [{"robots": [2, 1], "start_s": 5, "end_s": 9}]})"));
  EXPECT_FALSE(s.Up(1, 2, 4.9));
  EXPECT_TRUE(s.Up(1, 2, 5.0));
  EXPECT_FALSE(s.Up(2, 1, 9.0));
}

TEST(Channel, MalformedFilesNameTheField) {
  auto error = [](const std::string& text) {
    try {
      Channel::FromFile(TempFile("bad.json", text));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(R"({"tracks": []})").find("range_m"), std::string::npos);
  EXPECT_NE(
      error(
          R"({"range_m": 3, "tracks": [{"robot": 0, "t_s": [0, 0], "position": [[0,0,0],[1,1,1]]}]})")
          .find("must increase"),
      std::string::npos);
  EXPECT_NE(error(R"({"range_m": 3, "tracks": [{"robot": -1, "t_s": [0], "position": [[0,0,0]]}]})")
                .find("robot"),
            std::string::npos);
  EXPECT_NE(error(R"({"links": [{"robots": [0], "start_s": 0, "end_s": 1}]})").find("robots"),
            std::string::npos);
  EXPECT_NE(error(R"({"links": [{"robots": [0, 1], "start_s": 2, "end_s": 1}]})").find("end_s"),
            std::string::npos);
  EXPECT_NE(error("{").find("bad.json"), std::string::npos);
}

TEST(LinkQueue, DeliversEachSampleOnceItsBytesHaveCrossedAtTheRate) {
  LinkQueue<int> q(1000.0);  // 1 kB/s
  q.Push(1, 500, 0.0);       // done at 0.5 s
  q.Push(2, 1000, 0.2);      // waits for the first: done at 1.5 s
  EXPECT_TRUE(q.Ready(0.4).empty());
  auto r = q.Ready(0.5);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].sample, 1);
  EXPECT_TRUE(q.Ready(1.4).empty());
  EXPECT_EQ(q.Ready(1.5).size(), 1u);
  q.Push(3, 100, 5.0);
  EXPECT_EQ(q.Drop(5.05), 1u);  // link down: lost
  EXPECT_TRUE(q.Ready(10.0).empty());
  LinkQueue<int> unlimited;
  unlimited.Push(7, 1 << 20, 2.0);
  EXPECT_EQ(unlimited.Ready(2.0).size(), 1u);
}

}  // namespace
}  // namespace rendezvous::radio
