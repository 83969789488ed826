// The rgbd_player component over in-process DDS on the lockstep clock: a small self-made TUM
// folder split between two robots by frame range; per keyframe its cloud, its detections and
// then the keyframe, with the odometry's pose; and a corrupt image stopping it with its name.
#include "rendezvous/frontend/rgbd_player_component.h"

#include <gtest/gtest.h>
#include <rendezvous/msg/camera_infoPubSubTypes.h>
#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <mutex>
#include <thread>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/frontend/image.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous::frontend {
namespace {

using CameraType = msg::dds_::CameraInfo_PubSubType;
using CloudType = msg::dds_::PointCloud_PubSubType;
using DetectionType = msg::dds_::ObjectDetection_PubSubType;
using KeyframeType = msg::dds_::Keyframe_PubSubType;

constexpr uint32_t kDomain = 88;

std::unique_ptr<dds::Participant> MakeParticipant() {
  dds::ParticipantOptions o;
  o.domain_id = kDomain;
  o.partitions = {"rgbd_player_test_" + std::to_string(::getpid())};
  return std::make_unique<dds::Participant>(o);
}

std::unique_ptr<Component> MakeClock(dds::Participant* p, const std::string& consumers,
                                     double end_s) {
  ComponentOptions o;
  o.name = "clock";
  o.participant = p;
  o.output_dir = ::testing::TempDir();
  o.params = ParamNode::Parse("step_s: 0.5\nend_s: " + std::to_string(end_s) +
                              "\nspeedup: 0\nconsumers: [" + consumers + "]\n");
  return ComponentRegistry::Create("clock", o);
}

struct Collector {
  std::mutex mutex;
  std::map<uint32_t, std::vector<std::string>> events;  // per robot, in arrival order
  std::map<uint32_t, std::vector<msg::dds_::Keyframe_>> keyframes;
  std::map<uint32_t, size_t> cameras;
  dds::Reader<CameraType> camera_reader;
  dds::Reader<CloudType> cloud_reader;
  dds::Reader<DetectionType> detection_reader;
  dds::Reader<KeyframeType> keyframe_reader;

  explicit Collector(const dds::Participant& p)
      : camera_reader(p, dds::kCameraInfoTopic,
                      [this](const msg::dds_::CameraInfo_& s) {
                        std::lock_guard<std::mutex> lock(mutex);
                        ++cameras[s.robot_id()];
                      }),
        cloud_reader(p, dds::kPointCloudTopic,
                     [this](const msg::dds_::PointCloud_& s) {
                       std::lock_guard<std::mutex> lock(mutex);
                       events[s.robot_id()].push_back("cloud " + std::to_string(s.keyframe()) +
                                                      " " + std::to_string(s.xyz().size()));
                     }),
        detection_reader(
            p, dds::kDetectionsTopic,
            [this](const msg::dds_::ObjectDetection_& s) {
              std::lock_guard<std::mutex> lock(mutex);
              events[s.robot_id()].push_back("detection " + std::to_string(s.keyframe()));
            }),
        keyframe_reader(p, dds::kKeyframesTopic, [this](const msg::dds_::Keyframe_& s) {
          std::lock_guard<std::mutex> lock(mutex);
          events[s.robot_id()].push_back("keyframe " + std::to_string(s.index()));
          keyframes[s.robot_id()].push_back(s);
        }) {}
};

class RgbdPlayerComponentTest : public TempDirTest {
 protected:
  // Four 64 x 48 frames, a box file for frame 2 (keyframe layout).
  void WriteFolder() const {
    for (int i = 0; i < 4; ++i) {
      const std::string n = "000" + std::to_string(i);
      SaveGrayImage(GrayImage(64, 48, static_cast<uint8_t>(50 + 30 * i)),
                    Write("raw_imgs/" + n + "_rgb_raw.jpg", ""));
      SaveDepthImage(DepthImage(64, 48, 1.5f), 5000,
                     Write("depth_imgs/" + n + "_depth_raw.png", ""));
    }
    Write("filter_2d_obj_txts/0002_yolo2_0.15.txt", "11 11 20 20 0.9\n");
    Write("camera.yaml",
          "image_width: 64\nimage_height: 48\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
          "  data: [50, 0, 32, 0, 50, 24, 0, 0, 1]\n");
  }

  std::unique_ptr<Component> Player(dds::Participant* p, uint32_t robot, int first, int last) {
    ComponentOptions o;
    o.robot_id = robot;
    o.name = "rgbd_player";
    o.participant = p;
    o.params = ParamNode::Parse("dataset: " + dir_.string() +
                                "\nframe_period_s: 1.0\nfirst_frame: " + std::to_string(first) +
                                "\nlast_frame: " + std::to_string(last) + "\n");
    return ComponentRegistry::Create("rgbd_player", o);
  }
};

TEST_F(RgbdPlayerComponentTest, TwoRobotsShareOneSequenceOnTheClock) {
  WriteFolder();
  auto participant = MakeParticipant();
  Collector got(*participant);
  auto r0 = Player(participant.get(), 0, 0, 1);
  auto r1 = Player(participant.get(), 1, 2, 3);
  auto clock = MakeClock(participant.get(), "0/rgbd_player, 1/rgbd_player", 3.0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline && !(r0->Done() && r1->Done())) {
    clock->Spin();
    r0->Spin();
    r1->Spin();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(r0->Done() && r1->Done()) << r0->Status() << "\n" << r1->Status();
  std::lock_guard<std::mutex> lock(got.mutex);
  const size_t cloud = 3 * 32 * 24;  // every second pixel
  EXPECT_EQ(got.events[0],
            (std::vector<std::string>{"cloud 0 " + std::to_string(cloud), "keyframe 0",
                                      "cloud 1 " + std::to_string(cloud), "keyframe 1"}));
  // Robot 1's first keyframe is dataset frame 2, the one with a box: cloud, detection, keyframe.
  EXPECT_EQ(got.events[1], (std::vector<std::string>{
                               "cloud 0 " + std::to_string(cloud), "detection 0", "keyframe 0",
                               "cloud 1 " + std::to_string(cloud), "keyframe 1"}));
  ASSERT_EQ(got.keyframes[1].size(), 2u);
  EXPECT_EQ(got.keyframes[1][0].num_detections(), 1u);
  EXPECT_EQ(got.keyframes[1][1].stamp_ns(), 1000000000ull);
  // Its own odometry frame: the first keyframe at the identity.
  for (int a = 0; a < 3; ++a) EXPECT_EQ(got.keyframes[1][0].pose().position()[a], 0.0);
  EXPECT_GE(got.cameras[0], 1u);
  EXPECT_GE(got.cameras[1], 1u);
}

TEST_F(RgbdPlayerComponentTest, CorruptImageStopsWithItsName) {
  WriteFolder();
  Write("depth_imgs/0001_depth_raw.png", "truncated");
  auto participant = MakeParticipant();
  Collector got(*participant);
  auto r0 = Player(participant.get(), 0, 0, 3);
  auto clock = MakeClock(participant.get(), "0/rgbd_player", 4.0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::string error;
  while (std::chrono::steady_clock::now() < deadline && error.empty() && !r0->Done()) {
    clock->Spin();
    try {
      r0->Spin();
    } catch (const Error& e) {
      error = e.what();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_NE(error.find("0001_depth_raw.png"), std::string::npos) << error;
  EXPECT_NE(error.find("keyframe 1"), std::string::npos) << error;
}

TEST_F(RgbdPlayerComponentTest, BadParamsNameTheField) {
  auto participant = MakeParticipant();
  ComponentOptions o;
  o.name = "rgbd_player";
  o.participant = participant.get();
  o.params = ParamNode::Parse("dataset: " + dir_.string() + "\nfirst_frame: -3\n", "p.yaml");
  try {
    ComponentRegistry::Create("rgbd_player", o);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("first_frame"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rendezvous::frontend
