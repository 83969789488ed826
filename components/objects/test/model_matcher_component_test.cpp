// The model_matcher component over in-process DDS on the lockstep clock: the robot's own
// keyframes, models and views as object_discovery and the front-end publish them, a peer's
// shared models and views as the radio hands them in. A peer whose object is not the robot's
// (a flat slab against a tall stepped box) is rejected at the object gate and leaves no
// inter-robot constraint in graph.g2o; a hostile view is refused, named, and the mission goes
// on.
#include <gtest/gtest.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/link_statusPubSubTypes.h>
#include <rendezvous/msg/object_modelsPubSubTypes.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/discovery/model_conversions.h"
#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/objects/unknown_object_match.h"

namespace rendezvous::objects {
namespace {

using KeyframeType = msg::dds_::Keyframe_PubSubType;
using LinkType = msg::dds_::LinkStatus_PubSubType;
using ModelListType = msg::dds_::ObjectModelList_PubSubType;
using ViewType = msg::dds_::ObjectView_PubSubType;

constexpr uint32_t kDomain = 86;

std::unique_ptr<dds::Participant> MakeParticipant() {
  dds::ParticipantOptions o;
  o.domain_id = kDomain;
  o.partitions = {"model_matcher_test_" + std::to_string(::getpid())};
  return std::make_unique<dds::Participant>(o);
}

std::unique_ptr<Component> Make(dds::Participant* p, const std::string& name,
                                const std::string& params, const std::string& dir) {
  ComponentOptions o;
  o.name = name;
  o.participant = p;
  o.output_dir = dir;
  o.params = ParamNode::Parse(params);
  return ComponentRegistry::Create(name, o);
}

discovery::ModelList List(uint32_t robot, const Points& object) {
  discovery::ModelList l;
  l.robot = robot;
  l.keyframe = 2;
  l.stamp_ns = 0;
  l.floor_odom = Eigen::Vector4d(0, -1, 0, 1.0);  // optical y down: the floor 1 m below
  discovery::ModelDescriptor d;
  d.id = 0;
  d.T_odom_object = Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0.5, 2.0));
  d.up_odom = Eigen::Vector3d(0, -1, 0);
  for (const auto& p : object)
    for (int a = 0; a < 3; ++a) d.xyz_mm.push_back(static_cast<int16_t>(std::lround(p[a] * 1000)));
  d.keyframes = {0, 1, 2};
  l.objects.push_back(d);
  return l;
}

discovery::KeyframeView View(uint32_t robot, uint64_t k) {
  discovery::KeyframeView v;
  v.robot = robot;
  v.keyframe = k;
  v.stamp_ns = 0;
  v.model = 0;
  v.T_odom_camera = Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.1 * k, 0, 0));
  v.fx = v.fy = 130;
  v.cx = 79.5;
  v.cy = 59.5;
  v.stride = 4;
  v.width = 160;
  v.height = 120;
  v.depth_mm.assign(160 * 120, 2500);
  for (int i = 0; i < 100; ++i)
    for (int16_t c : {static_cast<int16_t>(i * 3), int16_t{0}, int16_t{2000}})
      v.segment_mm.push_back(c);
  return v;
}

// A tall box with a step (the robot's object), floor at y = 1 in the odometry frame.
Points Stepped() {
  Points out = BoxSurface({0.8, 0.9, 0.5}, 0.03);
  Points step = BoxSurface({0.3, 0.3, 0.3}, 0.03);
  for (auto& p : step) p.x() += 0.55f;
  out.insert(out.end(), step.begin(), step.end());
  return out;
}

TEST(ModelMatcherComponent, RejectsAWrongPeerObjectAndAHostileView) {
  const std::string dir = ::testing::TempDir() + "/model_matcher_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  auto participant = MakeParticipant();
  dds::Writer<KeyframeType> keyframes(*participant, dds::kKeyframesTopic);
  dds::Writer<ModelListType> own_models(*participant, dds::kObjectModelsTopic);
  dds::Writer<ViewType> own_views(*participant, dds::kObjectViewsTopic);
  dds::Writer<ModelListType> peer_models(*participant, dds::kSharedModelsTopic);
  dds::Writer<ViewType> peer_views(*participant, dds::kSharedViewsTopic);
  dds::Writer<LinkType> links(*participant, dds::kLinkStatusTopic);
  auto matcher = Make(participant.get(), "model_matcher",
                      "matcher:\n  yaw_hypotheses: 8\nexpect_readers: 0\n", dir);
  auto clock = Make(participant.get(), "clock",
                    "step_s: 0.5\nend_s: 2.0\nspeedup: 0\nconsumers: [0/model_matcher]\n", dir);
  for (uint64_t k = 0; k < 3; ++k) {
    msg::dds_::Keyframe_ kf;
    kf.robot_id(0);
    kf.index(k);
    const Pose3 T(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.1 * k, 0, 0));
    idl::PutPose(T, &kf.pose());
    idl::PutPose(k ? Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.1, 0, 0)) : Pose3(),
                 &kf.odometry());
    for (int i = 0, c = 0; i < 6; ++i)
      for (int j = i; j < 6; ++j, ++c) kf.information()[c] = i == j ? 100.0 : 0.0;
    ASSERT_TRUE(keyframes.Write(kf));
    ASSERT_TRUE(own_views.Write(discovery::ToIdl(View(0, k))));
    ASSERT_TRUE(peer_views.Write(discovery::ToIdl(View(1, k))));
  }
  ASSERT_TRUE(own_models.Write(discovery::ToIdl(List(0, Stepped()))));
  // The wrong object: a 0.9 x 0.1 x 0.5 m slab.
  ASSERT_TRUE(peer_models.Write(discovery::ToIdl(List(1, BoxSurface({0.9, 0.1, 0.5}, 0.03)))));
  auto hostile = discovery::ToIdl(View(1, 7));
  hostile.depth_mm().resize(10);
  ASSERT_TRUE(peer_views.Write(hostile));
  msg::dds_::LinkStatus_ up;
  up.robot_id(0);
  up.peer(1);
  up.up(true);
  ASSERT_TRUE(links.Write(up));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline && !matcher->Done()) {
    clock->Spin();
    matcher->Spin();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(matcher->Done()) << matcher->Status();
  matcher->Shutdown();

  const Json m = ReadJsonFile(dir + "/mission.json");
  ASSERT_EQ(m["matches"].size(), 1u) << DumpJson(m);
  const Json& match = m["matches"][0];
  EXPECT_FALSE(match["matched"].get<bool>()) << DumpJson(match);
  EXPECT_NE(match["message"].get<std::string>().find("object gate"), std::string::npos)
      << DumpJson(match);
  EXPECT_EQ(m["inter_robot_constraints"].get<int>(), 0);
  EXPECT_EQ(m["keyframes"].get<int>(), 3);
  EXPECT_EQ(m["rejected_samples"].get<int>(), 1);
  EXPECT_EQ(m["peers"][0]["views_received"].get<int>(), 3);
  const PoseGraph g = ReadG2o(dir + "/graph.g2o", {G2oKeyFormat::kGtsamSymbol, 0});
  EXPECT_EQ(g.NumInterRobotFactors(), 0u);
  EXPECT_TRUE(g.HasVariable(Key::Object(0, 0)));
  EXPECT_FALSE(g.HasVariable(Key::Object(1, 0)));
}

}  // namespace
}  // namespace rendezvous::objects
