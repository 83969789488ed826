// Online object modelling on recorded data: the rgbd_player plays the first frames of TUM
// fr3/cabinet on the lockstep clock, object_discovery (mode models) models the cabinet from
// what crossed DDS, and its published model agrees with the same keyframes run through
// KeyframeObjects in process.
#include <gtest/gtest.h>
#include <rendezvous/msg/object_modelsPubSubTypes.h>
#include <unistd.h>

#include <chrono>
#include <mutex>
#include <thread>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/discovery/keyframe_objects.h"
#include "rendezvous/discovery/model_conversions.h"
#include "rendezvous/discovery/model_descriptor.h"
#include "rendezvous/frontend/rgbd_player.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/test_support/data.h"

namespace rendezvous::discovery {
namespace {

constexpr uint32_t kCabinetDomain = 143;
constexpr int kCabinetFrames = 20;

TEST(DiscoveryCabinet, OnlineModelMatchesTheInProcessOne) {
  RENDEZVOUS_REQUIRE_DATA("rgbd/tum_fr3_cabinet");
  const std::string dataset = DataPath("rgbd/tum_fr3_cabinet");
  const std::string player_yaml = "dataset: " + dataset + "\nfirst_frame: 0\nlast_frame: " +
                                  std::to_string(kCabinetFrames - 1) + "\n";

  // In process: the same player core, keyframe by keyframe into KeyframeObjects.
  frontend::RgbdPlayer offline(
      frontend::RgbdPlayerParams::FromParams(ParamNode::Parse(player_yaml)));
  KeyframeObjects reference(offline.camera());
  while (!offline.done()) {
    const frontend::PlayedKeyframe kf = offline.Next();
    Cloud cloud = MakeCloud(kf.cloud);
    cloud.width = kf.cloud_width;
    cloud.height = kf.cloud_height;
    std::vector<BoxDetection> boxes;
    for (const auto& d : kf.detections) boxes.push_back({d.box, static_cast<float>(d.score)});
    reference.Add(kf.T_odom_camera, cloud, boxes, static_cast<int>(kf.index));
  }
  ASSERT_GE(reference.LargestModel(), 0);
  const ObjectModel& want = reference.modeler().models()[reference.LargestModel()];

  // Over DDS on the clock.
  dds::ParticipantOptions po;
  po.domain_id = kCabinetDomain;
  po.partitions = {"discovery_cabinet_test_" + std::to_string(::getpid())};
  dds::Participant participant(po);
  std::mutex mutex;
  std::vector<msg::dds_::ObjectModelList_> got;
  dds::Reader<msg::dds_::ObjectModelList_PubSubType> reader(
      participant, dds::kObjectModelsTopic, [&](const msg::dds_::ObjectModelList_& s) {
        std::lock_guard<std::mutex> lock(mutex);
        got.push_back(s);
      });
  ComponentOptions o;
  o.participant = &participant;
  o.output_dir = ::testing::TempDir();
  o.robot_id = 0;
  o.name = "object_discovery";
  o.params = ParamNode::Parse("mode: models\nclocked: true\n");
  auto discovery = ComponentRegistry::Create("object_discovery", o);
  o.name = "rgbd_player";
  o.params = ParamNode::Parse(player_yaml);
  auto player = ComponentRegistry::Create("rgbd_player", o);
  o.name = "clock";
  o.params = ParamNode::Parse("step_s: 0.5\nend_s: " + std::to_string(kCabinetFrames + 1) +
                              "\nspeedup: 0\nconsumers: [0/rgbd_player, 0/object_discovery]\n");
  auto clock = ComponentRegistry::Create("clock", o);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  const std::string done = std::to_string(kCabinetFrames) + " keyframes modelled";
  while (std::chrono::steady_clock::now() < deadline && !discovery->Done()) {
    clock->Spin();
    player->Spin();
    discovery->Spin();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_NE(discovery->Status().find(done), std::string::npos) << discovery->Status();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_FALSE(got.empty()) << discovery->Status();
  const ModelList list = CheckedModelList(got.back());
  ASSERT_FALSE(list.objects.empty());
  const ModelDescriptor& d = list.objects[0];
  std::vector<uint32_t> want_keyframes;
  for (int k : want.keyframes()) want_keyframes.push_back(static_cast<uint32_t>(k));
  EXPECT_EQ(d.keyframes, want_keyframes);
  EXPECT_EQ(d.num_observations, static_cast<uint32_t>(want.num_observations()));
  const ModelDescriptor w = Describe(want, reference.floor_odom()->head<3>(), d.voxel_m);
  // The pose crosses DDS as a quaternion: a voxel or two may fall differently.
  EXPECT_NEAR(static_cast<double>(d.NumPoints()), static_cast<double>(w.NumPoints()),
              0.01 * w.NumPoints());
  EXPECT_LT((d.T_odom_object.t - w.T_odom_object.t).norm(), 1e-4);
  EXPECT_GT(d.NumPoints(), 500u);
  long long checksum = 0;  // machine-speed independence: the same points on every run
  for (size_t i = 0; i < d.xyz_mm.size(); ++i)
    checksum += (static_cast<long long>(i % 97) + 1) * d.xyz_mm[i];
  std::printf(
      "cabinet model over DDS: %zu points at %.3f m, %zu bytes, %zu keyframes, %zu lists, "
      "origin %.6f %.6f %.6f, checksum %lld\n",
      d.NumPoints(), d.voxel_m, PayloadBytes(d), d.keyframes.size(), got.size(),
      d.T_odom_object.t.x(), d.T_odom_object.t.y(), d.T_odom_object.t.z(), checksum);
}

}  // namespace
}  // namespace rendezvous::discovery
