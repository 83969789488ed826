// DDS adapter of the simulator front-end (see sim_frontend_component.h): the world is built once
// at construction; at each sense tick it publishes the camera (first tick and every tick with
// keyframes) and every keyframe whose time has come, and acknowledges the tick once the
// readers have everything.
#include "rendezvous/simulator/sim_frontend_component.h"

#include <rendezvous/msg/camera_infoPubSubTypes.h>
#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "frontend_messages.h"
#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/idl/camera_info_conversions.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::simulator {

using CameraType = msg::dds_::CameraInfo_PubSubType;
using CloudType = msg::dds_::PointCloud_PubSubType;
using DetectionType = msg::dds_::ObjectDetection_PubSubType;
using KeyframeType = msg::dds_::Keyframe_PubSubType;

bool SimFrontendParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (expect_readers < 0) return fail("expect_readers must be >= 0");
  return world.IsValid(why);
}

SimFrontendParams SimFrontendParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"simulator", "seed", "robots", "expect_readers"});
  SimFrontendParams p;
  p.world = ObjectWorldParams::FromParams(n.Section("simulator"));
  // The experiment runner's overrides (rendezvous run --seed / --robots).
  p.world.seed = static_cast<uint64_t>(n.GetInt("seed", static_cast<long>(p.world.seed)));
  p.world.num_robots = static_cast<int>(n.GetInt("robots", p.world.num_robots));
  p.expect_readers = static_cast<int>(n.GetInt("expect_readers", p.expect_readers));
  if (p.expect_readers < 0) throw ConfigError(n.Where("expect_readers"), "must be >= 0");
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where("simulator"), why);
  return p;
}

namespace {

class SimFrontendComponent : public Component {
 public:
  uint32_t robot;
  SimFrontendParams params;
  ObjectWorld world;
  const RobotRun* run = nullptr;
  msg::dds_::CameraInfo_ camera;  // the robot's camera, as published
  dds::Writer<CameraType> camera_writer;
  dds::Writer<CloudType> cloud_writer;
  dds::Writer<DetectionType> detection_writer;
  dds::Writer<KeyframeType> keyframe_writer;
  clock::ClockFollower clock;
  size_t next_keyframe = 0;
  size_t camera_sent = 0;
  Pose3 T_odom_keyframe;  // dead reckoning: the composed odometry
  size_t detections_sent = 0, write_failures = 0;

  explicit SimFrontendComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        params(SimFrontendParams::FromParams(o.params)),
        world(MakeObjectWorld(params.world)),
        camera(idl::ToIdl(robot, world.camera)),
        camera_writer(*o.participant, dds::kCameraInfoTopic),
        cloud_writer(*o.participant, dds::kPointCloudTopic),
        detection_writer(*o.participant, dds::kDetectionsTopic),
        keyframe_writer(*o.participant, dds::kKeyframesTopic),
        clock(*o.participant, robot, "sim_frontend", {clock::ClockPhase::kSense}, o.wake) {
    if (robot >= world.robots.size()) {
      throw ConfigError("sim_frontend", "robot " + std::to_string(robot) +
                                            " is not in a world of " +
                                            std::to_string(world.robots.size()) + " robots");
    }
    run = &world.robots[robot];
  }

  void Check(bool written, const char* what, size_t k) {
    if (written) return;
    if (write_failures++ == 0) {
      std::fprintf(stderr, "[sim_frontend %u] keyframe %zu: DDS refused the %s (history full?)\n",
                   robot, k, what);
    }
  }

  // Cloud and detections first, the keyframe last: the mapper takes a keyframe as announced
  // once its Keyframe_ is in, and complete once the rest is too.
  void Publish(size_t k) {
    const Keyframe& kf = run->keyframes[k];
    T_odom_keyframe = k == 0 ? Pose3() : T_odom_keyframe * kf.T_prev_this;
    Check(cloud_writer.Write(ToPointCloudIdl(robot, k, kf)), "point cloud", k);
    for (const Detection& d : kf.detections) {
      // Detection::object_id (ground truth) stays here.
      Check(detection_writer.Write(
                ToDetectionIdl(robot, k, d, world.classes[d.class_id].name, world.params.camera)),
            "detection", k);
      ++detections_sent;
    }
    Check(keyframe_writer.Write(ToKeyframeIdl(robot, k, kf, T_odom_keyframe)), "keyframe", k);
  }

  bool Matched() const {
    const size_t n = static_cast<size_t>(params.expect_readers);
    return camera_writer.matched_readers() >= n && cloud_writer.matched_readers() >= n &&
           detection_writer.matched_readers() >= n && keyframe_writer.matched_readers() >= n;
  }

  void Spin() override {
    const auto tick = clock.PendingWhenReady([this] { return Matched(); });
    if (!tick) return;
    const bool keyframes_due = next_keyframe < run->keyframes.size() &&
                               tick->Reached(run->keyframes[next_keyframe].stamp_s);
    // The camera before any keyframe, and again with each tick's keyframes: transient-local
    // history alone does not always reach a reader that matched late (Fast DDS 2.9, readers on
    // another participant in the same process).
    if (camera_sent == 0 || keyframes_due) {
      Check(camera_writer.Write(camera), "camera info", next_keyframe);
      ++camera_sent;
    }
    while (next_keyframe < run->keyframes.size() &&
           tick->Reached(run->keyframes[next_keyframe].stamp_s)) {
      Publish(next_keyframe++);
    }
    // The mapper acts on this tick's keyframes in the next phase: they must be in its queues.
    constexpr auto kTimeout = std::chrono::seconds(60);
    if (!dds::AllAcknowledged(kTimeout, camera_writer, cloud_writer, detection_writer,
                              keyframe_writer)) {
      throw Error("sim_frontend " + std::to_string(robot) +
                  ": the readers did not acknowledge within 60 s");
    }
    clock.Ack(*tick);
  }

  bool Done() const override { return clock.finished(); }

  std::string Status() const override {
    char line[200];
    std::snprintf(line, sizeof(line),
                  "sim_frontend robot %u: published keyframe %zu/%zu, %zu detections, camera info "
                  "%zu times, %zu write failures",
                  robot, next_keyframe, run->keyframes.size(), detections_sent, camera_sent,
                  write_failures);
    return line;
  }
};

}  // namespace

}  // namespace rendezvous::simulator

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::simulator::SimFrontendComponent, "sim_frontend")
