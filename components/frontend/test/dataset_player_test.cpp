#include "rendezvous/frontend/dataset_player.h"

#include <gtest/gtest.h>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/test_support/data.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous::frontend {
namespace {

/// Expects `fn` to throw ParseError whose message names `file_suffix:line`.
template <typename Fn>
void ExpectParseError(Fn fn, const std::string& file_suffix, int line, const std::string& part) {
  try {
    fn();
    FAIL() << "no ParseError";
  } catch (const ParseError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.line(), line) << what;
    EXPECT_NE(what.find(file_suffix + ":" + std::to_string(line) + ":"), std::string::npos) << what;
    EXPECT_NE(what.find(part), std::string::npos) << what;
  }
}

using DatasetPlayerFiles = TempDirTest;

TEST(DatasetParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(DatasetParams().IsValid(&why)) << why;
  DatasetParams p;
  p.depth_units_per_m = 0;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("depth_units_per_m"), std::string::npos);
  p = DatasetParams();
  p.camera.k[0] = -1;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("camera.k[0] (fx)"), std::string::npos) << why;
  p = DatasetParams();
  p.camera.d[0] = 0.1;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("camera.d"), std::string::npos) << why;
}

TEST(DatasetParams, LayoutRoundTrips) {
  for (auto l : {DatasetLayout::kAuto, DatasetLayout::kKeyframes, DatasetLayout::kTum}) {
    EXPECT_EQ(DatasetLayoutFromString(ToString(l), "layout"), l);
  }
  EXPECT_THROW(DatasetLayoutFromString("kitti", "dataset.layout"), ConfigError);
}

TEST_F(DatasetPlayerFiles, DetectionsAreOneBasedBoxes) {
  const auto path = Write("d.txt", "# x1 y1 w h score\n175\t24\t385\t373\t0.42\n\n1 1 10 20 1\n");
  const auto d = ReadDetections(path, "cabinet");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].class_name, "cabinet");
  EXPECT_DOUBLE_EQ(d[0].box.u_min, 174.0);
  EXPECT_DOUBLE_EQ(d[0].box.v_min, 23.0);
  EXPECT_DOUBLE_EQ(d[0].box.u_max, 559.0);
  EXPECT_DOUBLE_EQ(d[0].box.v_max, 396.0);
  EXPECT_DOUBLE_EQ(d[0].score, 0.42);
  EXPECT_DOUBLE_EQ(d[1].box.Width(), 10.0);
}

TEST_F(DatasetPlayerFiles, MalformedDetectionNamesFileAndLine) {
  const auto cols = Write("a_yolo.txt", "1 2 3 4 0.5\n1 2 3 4\n");
  ExpectParseError([&] { ReadDetections(cols, "c"); }, "a_yolo.txt", 2, "expected 5 columns");
  const auto nan = Write("b.txt", "\n1 2 x 4 0.5\n");
  ExpectParseError([&] { ReadDetections(nan, "c"); }, "b.txt", 2, "w is not a finite number");
  const auto size = Write("c.txt", "1 2 0 4 0.5\n");
  ExpectParseError([&] { ReadDetections(size, "c"); }, "c.txt", 1, "width and height");
  const auto score = Write("e.txt", "1 2 3 4 1.5\n");
  ExpectParseError([&] { ReadDetections(score, "c"); }, "e.txt", 1, "score");
  EXPECT_THROW(ReadDetections(Path("missing.txt"), "c"), IoError);
}

TEST_F(DatasetPlayerFiles, MalformedPoseNamesFileAndLine) {
  const auto good = "1.0 1 2 3 0 0 0 1\n";
  const auto cols = Write("truth.txt", std::string(good) + good + "3.0 1 2 3 0 0 1\n");
  ExpectParseError([&] { ReadCameraPoses(cols); }, "truth.txt", 3, "expected 8 columns");
  const auto quat = Write("q.txt", "# c\n1.0 1 2 3 0 0 0 2\n");
  ExpectParseError([&] { ReadCameraPoses(quat); }, "q.txt", 2, "quaternion");
  const auto inf = Write("i.txt", "1.0 inf 2 3 0 0 0 1\n");
  ExpectParseError([&] { ReadCameraPoses(inf); }, "i.txt", 1, "tx");
  const auto poses = ReadCameraPoses(Write("ok.txt", "5.5 1 2 3 0 0 0.7071068 0.7071068\n"));
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_DOUBLE_EQ(poses[0].stamp, 5.5);
  EXPECT_NEAR(poses[0].T_world_camera.R(0, 1), -1.0, 1e-6);
}

TEST_F(DatasetPlayerFiles, MalformedFileListNamesFileAndLine) {
  const auto list = Write("rgb.txt", "# timestamp filename\n1.0 rgb/1.png\n2.0\n");
  ExpectParseError([&] { ReadFileList(list); }, "rgb.txt", 3, "expected 2 columns");
}

TEST_F(DatasetPlayerFiles, MissingFolderAndFilesAreIoErrors) {
  EXPECT_THROW(DatasetPlayer::Open(Path("nope")), IoError);
  EXPECT_THROW(DatasetPlayer::Open(dir_.string()), IoError);  // neither layout
  // Keyframe layout with an rgb image whose depth image is missing: the path is named.
  SaveGrayImage(GrayImage(8, 6, 100), Write("raw_imgs/0000_rgb_raw.jpg", ""));
  std::filesystem::create_directories(dir_ / "depth_imgs");
  try {
    DatasetPlayer::Open(dir_.string());
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("0000_depth_raw.png"), std::string::npos) << e.what();
  }
}

TEST_F(DatasetPlayerFiles, ReadsKeyframeLayout) {
  for (const std::string n : {"0000", "0001", "0002"}) {
    SaveGrayImage(GrayImage(8, 6, 100), Write("raw_imgs/" + n + "_rgb_raw.jpg", ""));
    SaveDepthImage(DepthImage(8, 6, 1.5f), 5000, Write("depth_imgs/" + n + "_depth_raw.png", ""));
  }
  Write("filter_2d_obj_txts/0000_yolo2_0.15.txt", "1 1 4 4 0.9\n2 2 3 3 0.1\n");
  Write("filter_2d_obj_txts/0001_yolo2_0.15.txt", "");
  Write("truth_cam_poses.txt", "10 0 0 0 0 0 0 1\n11 1 0 0 0 0 0 1\n12 2 0 0 0 0 0 1\n");
  DatasetParams params;
  params.min_detection_score = 0.15;
  const auto player = DatasetPlayer::Open(dir_.string(), params);
  EXPECT_EQ(player.layout(), DatasetLayout::kKeyframes);
  ASSERT_EQ(player.size(), 3u);
  EXPECT_TRUE(player.HasGroundTruth());
  EXPECT_DOUBLE_EQ(player.frame(1).stamp, 11.0);
  EXPECT_DOUBLE_EQ(player.frame(2).T_world_camera->t.x(), 2.0);
  EXPECT_EQ(player.frame(0).detections.size(), 1u);  // the 0.1 box is below the threshold
  EXPECT_TRUE(player.frame(1).has_detections_file);
  EXPECT_TRUE(player.frame(1).detections.empty());
  EXPECT_FALSE(player.frame(2).has_detections_file);
  const DepthImage depth = player.LoadDepth(0);
  ASSERT_EQ(depth.width, 8);
  EXPECT_FLOAT_EQ(depth.at(3, 3), 1.5f);
  EXPECT_EQ(player.LoadGray(0).height, 6);
}

TEST_F(DatasetPlayerFiles, TruthWithWrongPoseCountIsParseError) {
  SaveGrayImage(GrayImage(8, 6, 100), Write("raw_imgs/0000_rgb_raw.jpg", ""));
  SaveDepthImage(DepthImage(8, 6, 1.5f), 5000, Write("depth_imgs/0000_depth_raw.png", ""));
  Write("truth_cam_poses.txt", "10 0 0 0 0 0 0 1\n11 1 0 0 0 0 0 1\n");
  try {
    DatasetPlayer::Open(dir_.string());
    FAIL() << "no ParseError";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("truth_cam_poses.txt"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("one pose per frame"), std::string::npos);
  }
}

TEST_F(DatasetPlayerFiles, CorruptImageIsIoErrorNamingIt) {
  SaveGrayImage(GrayImage(8, 6, 100), Write("raw_imgs/0000_rgb_raw.jpg", ""));
  Write("depth_imgs/0000_depth_raw.png", "not a png");
  const auto player = DatasetPlayer::Open(dir_.string());
  try {
    player.LoadDepth(0);
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("0000_depth_raw.png"), std::string::npos) << e.what();
  }
  // An 8-bit PNG is not a depth image.
  SaveGrayImage(GrayImage(8, 6, 100), Path("depth_imgs/0000_depth_raw.png"));
  EXPECT_THROW(player.LoadDepth(0), IoError);
}

TEST_F(DatasetPlayerFiles, ReadsTumLayoutByNearestStamp) {
  for (const std::string n : {"1.00", "2.00"}) {
    SaveGrayImage(GrayImage(8, 6, 100), Write("rgb/" + n + ".png", ""));
    SaveDepthImage(DepthImage(8, 6, 2.0f), 5000, Write("depth/" + n + ".png", ""));
  }
  Write("rgb.txt", "# color images\n1.00 rgb/1.00.png\n2.00 rgb/2.00.png\n3.00 rgb/2.00.png\n");
  Write("depth.txt", "1.01 depth/1.00.png\n2.015 depth/2.00.png\n");
  Write("groundtruth.txt", "0.995 0 0 0 0 0 0 1\n1.5 1 0 0 0 0 0 1\n2.01 2 0 0 0 0 0 1\n");
  const auto player = DatasetPlayer::Open(dir_.string());
  EXPECT_EQ(player.layout(), DatasetLayout::kTum);
  ASSERT_EQ(player.size(), 2u);  // rgb 3.00 has no depth within 0.02 s
  EXPECT_DOUBLE_EQ(player.frame(1).stamp, 2.0);
  ASSERT_TRUE(player.frame(1).T_world_camera.has_value());
  EXPECT_DOUBLE_EQ(player.frame(1).T_world_camera->t.x(), 2.0);
  EXPECT_NE(player.frame(1).depth_path.find("depth/2.00.png"), std::string::npos);
}

TEST(DatasetPlayerData, OpensFr3Cabinet) {
  RENDEZVOUS_REQUIRE_DATA("rgbd/tum_fr3_cabinet");
  const auto player = DatasetPlayer::Open(DataPath("rgbd/tum_fr3_cabinet"));
  EXPECT_EQ(player.layout(), DatasetLayout::kKeyframes);
  ASSERT_EQ(player.size(), 58u);
  EXPECT_TRUE(player.HasGroundTruth());
  int with_boxes = 0;
  for (const Frame& f : player.frames()) with_boxes += f.detections.empty() ? 0 : 1;
  EXPECT_EQ(with_boxes, 51);
  EXPECT_NEAR(player.frame(0).stamp, 1341841278.8427, 1e-4);
  ASSERT_EQ(player.frame(0).detections.size(), 1u);
  EXPECT_DOUBLE_EQ(player.frame(0).detections[0].box.u_min, 174.0);
  const DepthImage depth = player.LoadDepth(0);
  EXPECT_EQ(depth.width, 640);
  EXPECT_EQ(depth.height, 480);
}

}  // namespace
}  // namespace rendezvous::frontend
