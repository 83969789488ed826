// The RGB-D player core on small self-made folders: frame ranges, camera files, and malformed
// input that must stop with the file and line named.
#include "rendezvous/frontend/rgbd_player.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous::frontend {
namespace {

constexpr char kCamera[] = R"(image_width: 64
image_height: 48
camera_name: test
camera_matrix:
  rows: 3
  cols: 3
  data: [50.0, 0.0, 32.0, 0.0, 50.0, 24.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0, 0, 0, 0, 0]
)";

class RgbdPlayerFiles : public TempDirTest {
 protected:
  // A TUM folder of n 64 x 48 frames at 1 m depth, stamps 1, 2, ...
  void WriteTum(int n) const {
    std::string rgb, depth;
    for (int i = 1; i <= n; ++i) {
      const std::string s = std::to_string(i) + ".0";
      SaveGrayImage(GrayImage(64, 48, static_cast<uint8_t>(40 * i)),
                    Write("rgb/" + s + ".png", ""));
      SaveDepthImage(DepthImage(64, 48, 1.0f), 5000, Write("depth/" + s + ".png", ""));
      rgb += s + " rgb/" + s + ".png\n";
      depth += s + " depth/" + s + ".png\n";
    }
    Write("rgb.txt", "# timestamp filename\n" + rgb);
    Write("depth.txt", depth);
    Write("camera.yaml", kCamera);
  }
};

// Expects `fn` to throw E whose message contains every part.
template <typename E, typename Fn>
void ExpectError(Fn fn, const std::vector<std::string>& parts) {
  try {
    fn();
    FAIL() << "no exception";
  } catch (const E& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << e.what() << " lacks '" << p << "'";
  }
}

RgbdPlayerParams Params(const std::string& dir) {
  RgbdPlayerParams p;
  p.dataset = dir;
  return p;
}

TEST(RgbdPlayerParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(Params("somewhere").IsValid(&why)) << why;
  EXPECT_FALSE(RgbdPlayerParams().IsValid(&why));
  EXPECT_NE(why.find("dataset"), std::string::npos);
}

TEST(RgbdPlayerParams, FromParamsNamesTheField) {
  ExpectError<ConfigError>(
      [] {
        RgbdPlayerParams::FromParams(ParamNode::Parse("dataset: x\nfirst_fram: 2\n", "p.yaml"));
      },
      {"first_fram"});
  ExpectError<ConfigError>(
      [] {
        RgbdPlayerParams::FromParams(
            ParamNode::Parse("dataset: x\nfirst_frame: 5\nlast_frame: 2\n", "p.yaml"));
      },
      {"p.yaml:3", "last_frame"});
  ExpectError<ConfigError>(
      [] {
        RgbdPlayerParams::FromParams(ParamNode::Parse("dataset: x\nlayout: kitti\n", "p.yaml"));
      },
      {"layout", "kitti"});
}

TEST_F(RgbdPlayerFiles, ReadsCameraFile) {
  const CameraInfo c = ReadCameraFile(Write("camera.yaml", kCamera));
  EXPECT_EQ(c.width, 64u);
  EXPECT_EQ(c.height, 48u);
  EXPECT_DOUBLE_EQ(c.fx(), 50.0);
  EXPECT_DOUBLE_EQ(c.cy(), 24.0);
  EXPECT_FALSE(c.HasDistortion());
}

TEST_F(RgbdPlayerFiles, MalformedCameraFileNamesFileAndField) {
  ExpectError<IoError>([&] { ReadCameraFile(Path("none.yaml")); }, {"none.yaml"});
  ExpectError<ConfigError>(
      [&] { ReadCameraFile(Write("a.yaml", "image_width: 64\nimage_height: 48\n")); },
      {"a.yaml", "camera_matrix"});
  std::string short_k = kCamera;
  short_k.replace(short_k.find("0.0, 0.0, 1.0]"), 14, "0.0]");
  ExpectError<ConfigError>([&] { ReadCameraFile(Write("b.yaml", short_k)); },
                           {"b.yaml:7", "data", "7 numbers"});
  std::string distorted = kCamera;
  distorted.replace(distorted.find("[0, 0, 0, 0, 0]"), 15, "[0.1, 0, 0, 0, 0]");
  ExpectError<ConfigError>([&] { ReadCameraFile(Write("c.yaml", distorted)); },
                           {"c.yaml", "distortion"});
  std::string nan_k = kCamera;
  nan_k.replace(nan_k.find("50.0, 0.0, 32.0"), 4, ".nan");
  EXPECT_THROW(ReadCameraFile(Write("d.yaml", nan_k)), ConfigError);
}

TEST_F(RgbdPlayerFiles, PlaysItsFrameRangeWithOdometryNotGroundTruth) {
  WriteTum(4);
  // Ground truth far from the identity: the player must not use it.
  Write("groundtruth.txt",
        "1.0 5 5 5 0 0 0 1\n2.0 6 5 5 0 0 0 1\n3.0 7 5 5 0 0 0 1\n4.0 8 5 5 0 0 0 1\n");
  RgbdPlayerParams p = Params(dir_.string());
  p.first_frame = 1;
  p.last_frame = 2;
  p.frame_period_s = 0.5;
  p.start_s = 1.0;
  RgbdPlayer player(p);
  EXPECT_EQ(player.camera().width, 64u);  // camera.yaml of the folder
  ASSERT_EQ(player.size(), 2u);
  const PlayedKeyframe k0 = player.Next();
  EXPECT_EQ(k0.index, 0u);
  EXPECT_EQ(k0.frame, 1u);
  EXPECT_DOUBLE_EQ(k0.stamp_s, 1.0);
  EXPECT_LT(k0.T_odom_camera.t.norm(), 1e-12);
  EXPECT_EQ(k0.cloud_width, 32u);
  EXPECT_EQ(k0.cloud_height, 24u);
  ASSERT_EQ(k0.cloud.size(), 32u * 24u);
  EXPECT_NEAR(k0.cloud[0].z(), 1.0f, 1e-3);
  const PlayedKeyframe k1 = player.Next();
  EXPECT_EQ(k1.frame, 2u);
  EXPECT_DOUBLE_EQ(k1.stamp_s, 1.5);
  EXPECT_LT(k1.T_odom_camera.t.norm(), 1.0);
  EXPECT_TRUE(player.done());
  EXPECT_THROW(player.Next(), ProblemError);
  // Dataset stamps instead of a fixed period.
  p.frame_period_s = 0.0;
  RgbdPlayer stamped(p);
  EXPECT_DOUBLE_EQ(stamped.StampOf(1), 2.0);
}

TEST_F(RgbdPlayerFiles, FrameRangeBeyondTheDatasetIsAConfigError) {
  WriteTum(2);
  RgbdPlayerParams p = Params(dir_.string());
  p.first_frame = 2;
  ExpectError<ConfigError>([&] { RgbdPlayer player(p); }, {"first_frame", "2 frames"});
  p.first_frame = 0;
  p.last_frame = 7;
  ExpectError<ConfigError>([&] { RgbdPlayer player(p); }, {"last_frame"});
}

TEST_F(RgbdPlayerFiles, TruncatedListLineNamesFileAndLine) {
  WriteTum(2);
  Write("rgb.txt", "1.0 rgb/1.0.png\n2.0\n");
  ExpectError<ParseError>([&] { RgbdPlayer player(Params(dir_.string())); },
                          {"rgb.txt:2:", "columns"});
}

TEST_F(RgbdPlayerFiles, NanInGroundTruthNamesFileAndLine) {
  WriteTum(2);
  Write("groundtruth.txt", "1.0 0 0 0 0 0 0 1\n2.0 nan 0 0 0 0 0 1\n");
  ExpectError<ParseError>([&] { RgbdPlayer player(Params(dir_.string())); },
                          {"groundtruth.txt:2:", "tx", "finite"});
  Write("groundtruth.txt", "1.0 0 0 0 0 0 0 1\n");
  Write("depth.txt", "1.0 depth/1.0.png\ninf depth/2.0.png\n");
  ExpectError<ParseError>([&] { RgbdPlayer player(Params(dir_.string())); },
                          {"depth.txt:2:", "stamp"});
}

TEST_F(RgbdPlayerFiles, MissingImageNamesListAndLine) {
  WriteTum(2);
  std::filesystem::remove(Path("rgb/2.0.png"));
  ExpectError<IoError>([&] { RgbdPlayer player(Params(dir_.string())); },
                       {"rgb.txt:3:", "rgb/2.0.png"});
}

TEST_F(RgbdPlayerFiles, CorruptImageStopsPlayingNamingIt) {
  WriteTum(2);
  Write("depth/2.0.png", "not a png");
  RgbdPlayer player(Params(dir_.string()));
  player.Next();
  ExpectError<IoError>([&] { player.Next(); }, {"depth/2.0.png"});
}

TEST_F(RgbdPlayerFiles, KeyframeLayoutBoxesBecomeDetectionsWithCentroids) {
  for (const char* n : {"0000", "0001"}) {
    SaveGrayImage(GrayImage(64, 48, 90), Write(std::string("raw_imgs/") + n + "_rgb_raw.jpg", ""));
    SaveDepthImage(DepthImage(64, 48, 2.0f), 5000,
                   Write(std::string("depth_imgs/") + n + "_depth_raw.png", ""));
  }
  Write("filter_2d_obj_txts/0001_yolo2_0.15.txt", "11 11 20 20 0.9\n");
  Write("camera.yaml", kCamera);
  RgbdPlayer player(Params(dir_.string()));
  const PlayedKeyframe k0 = player.Next();
  EXPECT_FALSE(k0.has_detections_file);
  EXPECT_TRUE(k0.detections.empty());
  const PlayedKeyframe k1 = player.Next();
  EXPECT_TRUE(k1.has_detections_file);
  ASSERT_EQ(k1.detections.size(), 1u);
  EXPECT_EQ(k1.detections[0].class_name, "cabinet");
  ASSERT_EQ(k1.centroids.size(), 1u);
  EXPECT_GT(k1.centroid_points[0], 0);
  EXPECT_NEAR(k1.centroids[0].z(), 2.0, 1e-3);
  // A box line with a missing column stops the player with file and line.
  Write("filter_2d_obj_txts/0000_yolo2_0.15.txt", "1 1 5 5 0.5\n3 3 4\n");
  ExpectError<ParseError>([&] { RgbdPlayer p(Params(dir_.string())); },
                          {"0000_yolo2_0.15.txt:2:", "columns"});
}

}  // namespace
}  // namespace rendezvous::frontend
