// The sim_frontend component over in-process DDS: its conversions, what it publishes, that full
// clouds arrive in bursts, and (when the object mapper is linked) what the mapper makes of
// hostile front-end samples.
#include <gtest/gtest.h>
#include <rendezvous/msg/camera_infoPubSubTypes.h>
#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "frontend_messages.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/idl/camera_info_conversions.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/simulator/sim_frontend_component.h"
#ifdef RENDEZVOUS_HAS_OBJECT_MAPPER
#include "rendezvous/objects/catalogue.h"
#endif

namespace rendezvous::simulator {
namespace {

using CameraType = msg::dds_::CameraInfo_PubSubType;
using CloudType = msg::dds_::PointCloud_PubSubType;
using DetectionType = msg::dds_::ObjectDetection_PubSubType;
using KeyframeType = msg::dds_::Keyframe_PubSubType;

constexpr uint32_t kDomain = 87;

// A one-robot world small enough to build in a second.
const char* kWorldYaml = R"(
  simulator:
    num_robots: 1
    room_x_m: 12
    room_y_m: 12
    hub_visits: 0
    objects_per_class: 1
)";

ParamNode Section(const std::string& name, const std::string& extra) {
  return ParamNode::Parse(name + ":" + kWorldYaml + extra).Section(name);
}

std::unique_ptr<dds::Participant> MakeParticipant() {
  dds::ParticipantOptions o;
  o.domain_id = kDomain;
  o.partitions = {"sim_frontend_test_" + std::to_string(::getpid())};
  return std::make_unique<dds::Participant>(o);
}

// The lockstep clock for the components under test, in this process.
std::unique_ptr<Component> MakeClock(dds::Participant* p, const std::string& consumer,
                                     double step_s, double end_s, double speedup) {
  ComponentOptions o;
  o.name = "clock";
  o.participant = p;
  o.output_dir = ::testing::TempDir();
  o.params = ParamNode::Parse(
      "step_s: " + std::to_string(step_s) + "\nend_s: " + std::to_string(end_s) +
      "\nspeedup: " + std::to_string(speedup) + "\nconsumers: [" + consumer + "]\n");
  return ComponentRegistry::Create("clock", o);
}

ObjectWorld SmallWorld() {
  return MakeObjectWorld(SimFrontendParams::FromParams(Section("sim_frontend", "")).world);
}

TEST(SimFrontendParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(SimFrontendParams().IsValid(&why)) << why;
}

TEST(SimFrontendParams, MalformedFieldsAreNamed) {
  try {
    SimFrontendParams::FromParams(Section("sim_frontend", "  expect_readers: -1\n"));
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("expect_readers"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SimFrontendParams::FromParams(Section("sim_frontend", "  ground_truth: true\n")),
               ConfigError);
}

TEST(FrontendMessages, KeyframeCarriesOdometryInformationAndDetectionCount) {
  Keyframe kf;
  kf.stamp_s = 12.5;
  kf.T_prev_this = Pose3::FromQuaternion(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(0.4, -0.1, 0.02));
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) kf.information(i, j) = i == j ? 100.0 + i : 0.5;
  }
  kf.detections.resize(3);
  const Pose3 T_odom(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 0));
  const msg::dds_::Keyframe_ m = ToKeyframeIdl(4, 7, kf, T_odom);
  EXPECT_EQ(m.robot_id(), 4u);
  EXPECT_EQ(m.index(), 7u);
  EXPECT_EQ(m.stamp_ns(), 12500000000ull);
  EXPECT_EQ(m.num_detections(), 3u);
  const auto& q = m.odometry().quaternion();
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  EXPECT_LT((quat.toRotationMatrix() - kf.T_prev_this.R).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(m.odometry().position()[0], 0.4);
  EXPECT_DOUBLE_EQ(m.pose().position()[1], 2.0);
  EXPECT_DOUBLE_EQ(m.information()[0], 100.0);   // (0, 0)
  EXPECT_DOUBLE_EQ(m.information()[1], 0.5);     // (0, 1)
  EXPECT_DOUBLE_EQ(m.information()[6], 101.0);   // (1, 1)
  EXPECT_DOUBLE_EQ(m.information()[20], 105.0);  // (5, 5)
}

TEST(FrontendMessages, DetectionCovarianceShrinksWithPointsAndLeavesGroundTruthOut) {
  CameraParams cam;
  Detection d;
  d.class_id = 2;
  d.score = 0.8;
  d.box = {1, 2, 10, 20};
  d.centroid_camera = Eigen::Vector3d(0.1, 0.2, 3.0);
  d.num_points = 100;
  d.object_id = 5;
  const msg::dds_::ObjectDetection_ m = ToDetectionIdl(0, 3, d, "table", cam);
  EXPECT_EQ(m.class_name(), "table");
  EXPECT_EQ(m.box()[2], 10.0);
  EXPECT_DOUBLE_EQ(m.position()[2], 3.0);
  EXPECT_NEAR(m.covariance()[0], cam.range_sigma_m * cam.range_sigma_m / 100, 1e-12);
  EXPECT_EQ(m.covariance()[1], 0.0);
  d.num_points = 0;  // a false positive on empty space: the whole depth range
  EXPECT_GT(DetectionCovariance(d, cam)(2, 2), 1.0);
}

// Collects what the front-end publishes, in arrival order.
struct Collector {
  std::mutex mutex;
  std::vector<std::string> events;  // "camera", "cloud k", "detection k", "keyframe k"
  std::vector<msg::dds_::CameraInfo_> cameras;
  std::map<uint64_t, msg::dds_::PointCloud_> clouds;
  std::map<uint64_t, size_t> detections;
  std::map<uint64_t, msg::dds_::Keyframe_> keyframes;
  dds::Reader<CameraType> camera_reader;
  dds::Reader<CloudType> cloud_reader;
  dds::Reader<DetectionType> detection_reader;
  dds::Reader<KeyframeType> keyframe_reader;

  explicit Collector(const dds::Participant& p)
      : camera_reader(p, dds::kCameraInfoTopic,
                      [this](const msg::dds_::CameraInfo_& s) {
                        std::lock_guard<std::mutex> lock(mutex);
                        events.push_back("camera");
                        cameras.push_back(s);
                      }),
        cloud_reader(p, dds::kPointCloudTopic,
                     [this](const msg::dds_::PointCloud_& s) {
                       std::lock_guard<std::mutex> lock(mutex);
                       events.push_back("cloud " + std::to_string(s.keyframe()));
                       clouds[s.keyframe()] = s;
                     }),
        detection_reader(p, dds::kDetectionsTopic,
                         [this](const msg::dds_::ObjectDetection_& s) {
                           std::lock_guard<std::mutex> lock(mutex);
                           events.push_back("detection " + std::to_string(s.keyframe()));
                           ++detections[s.keyframe()];
                         }),
        keyframe_reader(p, dds::kKeyframesTopic, [this](const msg::dds_::Keyframe_& s) {
          std::lock_guard<std::mutex> lock(mutex);
          events.push_back("keyframe " + std::to_string(s.index()));
          keyframes[s.index()] = s;
        }) {}
};

TEST(SimFrontend, PublishesEveryKeyframeCloudFirstKeyframeLastInOneProcess) {
  const ObjectWorld world = SmallWorld();
  const RobotRun& run = world.robots[0];
  auto participant = MakeParticipant();
  Collector got(*participant);
  ComponentOptions o;
  o.robot_id = 0;
  o.name = "sim_frontend";
  o.params = Section("sim_frontend", "");
  o.participant = participant.get();
  auto frontend = ComponentRegistry::Create("sim_frontend", o);
  // The whole mission as fast as the acknowledgements allow.
  auto clock =
      MakeClock(participant.get(), "0/sim_frontend", 0.5, run.keyframes.back().stamp_s, 0.0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline && !frontend->Done()) {
    clock->Spin();
    frontend->Spin();
    { std::lock_guard<std::mutex> lock(got.mutex); }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(frontend->Done()) << frontend->Status();
  std::lock_guard<std::mutex> lock(got.mutex);
  ASSERT_EQ(got.keyframes.size(), run.keyframes.size());
  ASSERT_EQ(got.clouds.size(), run.keyframes.size());
  size_t largest = 0;
  Pose3 T_odom;
  for (size_t k = 0; k < run.keyframes.size(); ++k) {
    const Keyframe& kf = run.keyframes[k];
    const auto& cloud = got.clouds.at(k).xyz();
    ASSERT_EQ(cloud.size(), 3 * kf.points.size()) << k;
    for (size_t i = 0; i < kf.points.size(); ++i) ASSERT_EQ(cloud[3 * i + 2], kf.points[i].z());
    largest = std::max(largest, kf.points.size());
    const auto& m = got.keyframes.at(k);
    EXPECT_EQ(m.num_detections(), kf.detections.size());
    EXPECT_EQ(got.detections[k], kf.detections.size()) << k;
    T_odom = T_odom * kf.T_prev_this;  // dead reckoning, not ground truth
    EXPECT_NEAR(m.pose().position()[0], T_odom.t.x(), 1e-9);
  }
  // Far beyond the 100 elements fastddsgen sizes an unbounded sequence at.
  EXPECT_GT(largest, 1000u);
  // The camera before anything else, always the world's camera.
  ASSERT_FALSE(got.cameras.empty());
  EXPECT_EQ(got.events.front(), "camera");
  const msg::dds_::CameraInfo_ want = idl::ToIdl(0, world.camera);
  for (const auto& c : got.cameras) EXPECT_TRUE(c == want);
  EXPECT_EQ(idl::CheckedCameraInfo(got.cameras.front(), "camera").width, world.camera.width);
  // Per keyframe: its cloud first, its keyframe last.
  std::map<uint64_t, size_t> first_event, keyframe_event;
  for (size_t i = 0; i < got.events.size(); ++i) {
    if (got.events[i] == "camera") continue;
    std::istringstream in(got.events[i]);
    std::string kind;
    uint64_t k = 0;
    in >> kind >> k;
    if (!first_event.count(k)) first_event[k] = i;
    if (kind == "keyframe") keyframe_event[k] = i;
    if (kind == "cloud") {
      EXPECT_EQ(first_event[k], i) << got.events[i];
    }
  }
  for (const auto& [k, i] : keyframe_event)
    EXPECT_EQ(i, first_event[k] + 1 + got.detections[k]) << k;
}

TEST(PointCloudTopic, DeliversBurstsOfFullFramesInOneProcess) {
  auto participant = MakeParticipant();
  constexpr size_t kClouds = 1500, kPoints = 64 * 48;  // a full 64 x 48 frame: 37 kB
  std::mutex mutex;
  std::vector<uint64_t> sizes;
  dds::Reader<CloudType> reader(*participant, dds::kPointCloudTopic,
                                [&](const msg::dds_::PointCloud_& s) {
                                  std::lock_guard<std::mutex> lock(mutex);
                                  sizes.push_back(s.xyz().size());
                                });
  dds::Writer<CloudType> writer(*participant, dds::kPointCloudTopic);
  EXPECT_EQ(writer.profile(), dds::kPointCloudTopic);
  msg::dds_::PointCloud_ m;
  m.xyz().assign(3 * kPoints, 1.5f);
  for (size_t k = 0; k < kClouds; ++k) {
    m.keyframe(k);
    ASSERT_TRUE(writer.Write(m)) << k;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (sizes.size() == kClouds) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(sizes.size(), kClouds);
  EXPECT_TRUE(std::all_of(sizes.begin(), sizes.end(), [](uint64_t n) { return n == 3 * kPoints; }));
  EXPECT_GT(writer.bytes_sent(), kClouds * 3 * kPoints * sizeof(float));
}

#ifdef RENDEZVOUS_HAS_OBJECT_MAPPER
// The object mapper as the consumer: hostile samples are counted, the map goes on.
TEST(ObjectMapperInput, RejectsHostileFrontendSamplesAndKeepsMapping) {
  const ObjectWorld world = SmallWorld();
  const std::string out =
      (std::filesystem::temp_directory_path() / ("sim_frontend_test_" + std::to_string(::getpid())))
          .string();
  std::filesystem::create_directories(out);
  // The robot's catalogue: the world's classes (symmetry does not matter here).
  objects::ObjectCatalogue catalogue;
  for (const ObjectClass& c : world.classes)
    catalogue.classes.push_back({c.name, c.extent, 1, c.model_points});
  objects::WriteCatalogue(catalogue, out + "/catalogue");
  auto participant = MakeParticipant();
  ComponentOptions o;
  o.robot_id = 0;
  o.name = "object_mapper";
  o.params =
      ParamNode::Parse("object_mapper:\n  expect_readers: 0\n  catalogue: " + out + "/catalogue\n")
          .Section("object_mapper");
  o.participant = participant.get();
  o.output_dir = out;
  auto mapper = ComponentRegistry::Create("object_mapper", o);
  // The camera: one that is not a camera (refused), one of another robot (refused), the
  // world's (taken), another one (refused: the first stays).
  dds::Writer<CameraType> cameras(*participant, dds::kCameraInfoTopic);
  const CameraInfo& camera = world.camera;
  auto write_camera = [&](const msg::dds_::CameraInfo_& m) {
    ASSERT_TRUE(cameras.Write(m));
    ASSERT_TRUE(cameras.WaitForAcknowledgments(std::chrono::seconds(5)));
    std::this_thread::sleep_for(
        std::chrono::milliseconds(50));  // the mapper's reader keeps the latest only
  };
  msg::dds_::CameraInfo_ bad_camera = idl::ToIdl(0, camera);
  bad_camera.k()[0] = -1.0;
  write_camera(bad_camera);
  write_camera(idl::ToIdl(5, camera));
  write_camera(idl::ToIdl(0, camera));
  write_camera(idl::ToIdl(0, camera));  // a repeat: expected, not a rejection
  CameraInfo other = camera;
  other.width /= 2;
  write_camera(idl::ToIdl(0, other));
  dds::Writer<CloudType> clouds(*participant, dds::kPointCloudTopic);
  dds::Writer<DetectionType> detections(*participant, dds::kDetectionsTopic);
  dds::Writer<KeyframeType> keyframes(*participant, dds::kKeyframesTopic);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  // Keyframe 0: a cloud with a NaN (refused: the keyframe goes on without points), one good
  // and two bad detections and one too many, then a keyframe announcing 3 and a duplicate.
  const Keyframe& kf0 = world.robots[0].keyframes[0];
  msg::dds_::PointCloud_ c = ToPointCloudIdl(0, 0, kf0);
  c.xyz()[4] = std::numeric_limits<float>::quiet_NaN();
  clouds.Write(c);
  Detection d;
  d.class_id = 1;
  d.score = 0.9;
  d.box = {2, 3, 20, 30};
  d.num_points = 50;
  detections.Write(ToDetectionIdl(0, 0, d, world.classes[1].name, world.params.camera));
  auto bad = ToDetectionIdl(0, 0, d, world.classes[1].name, world.params.camera);
  bad.class_id(99);  // unknown class
  detections.Write(bad);
  bad = ToDetectionIdl(0, 0, d, "not_a_class", world.params.camera);  // name and id disagree
  detections.Write(bad);
  detections.Write(ToDetectionIdl(0, 0, d, world.classes[1].name, world.params.camera));
  msg::dds_::Keyframe_ k0 = ToKeyframeIdl(0, 0, Keyframe{}, Pose3());
  k0.num_detections(3);
  keyframes.Write(k0);
  keyframes.Write(ToKeyframeIdl(0, 0, Keyframe{}, Pose3()));
  // Keyframe 1: a cloud of 7 floats (refused), a keyframe with a non-unit quaternion (refused:
  // keyframe 1 never completes), one from another robot, one far ahead.
  c.xyz().resize(7);
  c.keyframe(1);
  clouds.Write(c);
  Keyframe kf1 = world.robots[0].keyframes[1];
  msg::dds_::Keyframe_ k1 = ToKeyframeIdl(0, 1, kf1, kf1.T_prev_this);
  k1.odometry().quaternion()[3] = 2.0;
  keyframes.Write(k1);
  k1 = ToKeyframeIdl(5, 1, kf1, kf1.T_prev_this);
  keyframes.Write(k1);
  k1 = ToKeyframeIdl(0, 1000000, kf1, kf1.T_prev_this);
  keyframes.Write(k1);
  k1 = ToKeyframeIdl(0, 2, kf1, kf1.T_prev_this);
  k1.information()[0] = nan;
  keyframes.Write(k1);

  // Ticks every 0.5 s of wall time to t = 2 s: keyframe 0 is processed at the first.
  auto clock = MakeClock(participant.get(), "0/object_mapper", 0.5, 2.0, 1.0);
  testing::internal::CaptureStderr();
  for (int i = 0; i < 3000 && !mapper->Done() &&
                  mapper->Status().find(": 1 keyframes processed") == std::string::npos;
       ++i) {
    clock->Spin();
    mapper->Spin();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  // Keyframe 0 again, after it was processed.
  keyframes.Write(k0);
  for (int i = 0; i < 5000 && !mapper->Done(); ++i) {
    clock->Spin();
    mapper->Spin();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(mapper->Done()) << mapper->Status();
  mapper->Shutdown();
  for (const char* why :
       {"CameraInfo_.k[0] (fx)", "CameraInfo_: from robot 5",
        "CameraInfo_: differs from the camera received first",
        "PointCloud_ 0: xyz: point 1 is not finite", "class_id: unknown class 99",
        "class_name 'not_a_class'", "more detections than Keyframe_.num_detections 3",
        "Keyframe_ 0: duplicate", "PointCloud_ 1: xyz has 7 floats",
        "Keyframe_ 1: odometry.quaternion", "from robot 5", "keyframes ahead",
        "Keyframe_ 2: information: non-finite", "Keyframe_ 0: keyframe already processed"}) {
    EXPECT_NE(err.find(why), std::string::npos) << why << "\n" << err;
  }
  EXPECT_NE(err.find("never completed"), std::string::npos) << err;
  const Json mission = ReadJsonFile(out + "/mission.json");
  EXPECT_EQ(mission["keyframes"], 1);  // keyframe 0 only
  EXPECT_EQ(mission["rejected_samples"], 14) << err;
  // The final local optimisation, of one keyframe and no factor: logged in one line, kept.
  EXPECT_NE(err.find("local optimisation over 1 keyframes: convergence after 0 iterations"),
            std::string::npos)
      << err;
  const Json& optimizations = mission.at("local_optimizations");
  EXPECT_EQ(optimizations.at("count"), 1);
  EXPECT_EQ(optimizations.at("not_converged"), 0);
  EXPECT_EQ(optimizations.at("last").at("message"), "nothing to optimise");
  std::filesystem::remove_all(out);
}

// The mapper's config errors name the field: a missing catalogue, one that cannot be read.
TEST(ObjectMapperParams, CatalogueIsRequiredAndNamed) {
  auto participant = MakeParticipant();
  ComponentOptions o;
  o.name = "object_mapper";
  o.participant = participant.get();
  o.output_dir = ::testing::TempDir();
  for (const std::string& yaml :
       {std::string("object_mapper:\n  expect_readers: 0\n"),
        std::string("object_mapper:\n  catalogue: /nonexistent/catalogue\n"),
        std::string("object_mapper:\n  catalogue: \"\"\n")}) {
    o.params = ParamNode::Parse(yaml).Section("object_mapper");
    try {
      ComponentRegistry::Create("object_mapper", o);
      ADD_FAILURE() << "no exception for " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("object_mapper.catalogue"), std::string::npos)
          << e.what();
    }
  }
  o.params = ParamNode::Parse("object_mapper:\n  catalogue: x\n  simulator: {}\n")
                 .Section("object_mapper");
  EXPECT_THROW(ComponentRegistry::Create("object_mapper", o),
               ConfigError);  // no simulator any more
}

// Without a camera no keyframe can be checked: the mapper processes none and says why.
TEST(ObjectMapperInput, WaitsForTheCamera) {
  const ObjectWorld world = SmallWorld();
  const std::string out = (std::filesystem::temp_directory_path() /
                           ("sim_frontend_test_cam_" + std::to_string(::getpid())))
                              .string();
  objects::ObjectCatalogue catalogue;
  for (const ObjectClass& c : world.classes)
    catalogue.classes.push_back({c.name, c.extent, 1, c.model_points});
  objects::WriteCatalogue(catalogue, out + "/catalogue");
  auto participant = MakeParticipant();
  ComponentOptions o;
  o.name = "object_mapper";
  o.params = ParamNode::Parse("object_mapper:\n  expect_readers: 0\n  catalogue: " + out +
                              "/catalogue/catalogue.yaml\n")
                 .Section("object_mapper");
  o.participant = participant.get();
  o.output_dir = out;
  auto mapper = ComponentRegistry::Create("object_mapper", o);
  dds::Writer<CloudType> clouds(*participant, dds::kPointCloudTopic);
  dds::Writer<KeyframeType> keyframes(*participant, dds::kKeyframesTopic);
  clouds.Write(ToPointCloudIdl(0, 0, world.robots[0].keyframes[0]));
  keyframes.Write(ToKeyframeIdl(0, 0, Keyframe{}, Pose3()));
  auto clock = MakeClock(participant.get(), "0/object_mapper", 0.5, 1.0, 0.0);
  testing::internal::CaptureStderr();
  for (int i = 0; i < 5000 && !mapper->Done(); ++i) {
    clock->Spin();
    mapper->Spin();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(mapper->Done()) << mapper->Status();
  EXPECT_NE(mapper->Status().find("waiting for the camera info"), std::string::npos)
      << mapper->Status();
  mapper->Shutdown();
  EXPECT_NE(err.find("no valid CameraInfo_ received"), std::string::npos) << err;
  EXPECT_EQ(ReadJsonFile(out + "/mission.json")["keyframes"], 0);
  std::filesystem::remove_all(out);
}
#endif  // RENDEZVOUS_HAS_OBJECT_MAPPER

}  // namespace
}  // namespace rendezvous::simulator
