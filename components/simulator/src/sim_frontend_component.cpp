// DDS adapter of the simulator front-end (see sim_frontend_component.h): the world is built once
// at construction; Spin() publishes every keyframe whose simulated time has come.
#include "rendezvous/simulator/sim_frontend_component.h"

#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>

#include <chrono>
#include <cstdio>

#include "frontend_messages.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::simulator {

using CloudType = msg::dds_::PointCloud_PubSubType;
using DetectionType = msg::dds_::ObjectDetection_PubSubType;
using KeyframeType = msg::dds_::Keyframe_PubSubType;
using Clock = std::chrono::steady_clock;

bool SimFrontendParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(speedup > 0)) return fail("speedup must be > 0");
  if (!(epoch_unix_s >= 0)) return fail("epoch_unix_s must be >= 0");
  if (!(linger_s >= 0)) return fail("linger_s must be >= 0");
  return world.IsValid(why);
}

SimFrontendParams SimFrontendParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"simulator", "seed", "robots", "speedup", "epoch_unix_s", "linger_s"});
  SimFrontendParams p;
  p.world = ObjectWorldParams::FromParams(n.Section("simulator"));
  // The experiment runner's overrides (rendezvous run --seed / --robots).
  p.world.seed = static_cast<uint64_t>(n.GetInt("seed", static_cast<long>(p.world.seed)));
  p.world.num_robots = static_cast<int>(n.GetInt("robots", p.world.num_robots));
  p.speedup = n.GetDouble("speedup", p.speedup);
  p.epoch_unix_s = n.GetDouble("epoch_unix_s", p.epoch_unix_s);
  p.linger_s = n.GetDouble("linger_s", p.linger_s);
  if (!(p.speedup > 0)) throw ConfigError(n.Where("speedup"), "must be > 0");
  if (!(p.epoch_unix_s >= 0)) throw ConfigError(n.Where("epoch_unix_s"), "must be >= 0");
  if (!(p.linger_s >= 0)) throw ConfigError(n.Where("linger_s"), "must be >= 0");
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where("simulator"), why);
  return p;
}

struct SimFrontendComponent::Impl {
  uint32_t robot;
  SimFrontendParams params;
  ObjectWorld world;
  const RobotRun* run = nullptr;
  dds::Writer<CloudType> cloud_writer;
  dds::Writer<DetectionType> detection_writer;
  dds::Writer<KeyframeType> keyframe_writer;
  Clock::time_point start = Clock::now();
  size_t next_keyframe = 0;
  Pose3 T_odom_keyframe;  // dead reckoning: the composed odometry
  size_t detections_sent = 0, write_failures = 0;
  bool finished = false;
  Clock::time_point finished_at;

  explicit Impl(const ComponentOptions& o)
      : robot(o.robot_id),
        params(SimFrontendParams::FromParams(o.params)),
        world(MakeObjectWorld(params.world)),
        cloud_writer(*o.participant, kSimFrontendPointCloudTopic),
        detection_writer(*o.participant, kSimFrontendDetectionsTopic),
        keyframe_writer(*o.participant, kSimFrontendKeyframesTopic) {
    if (robot >= world.robots.size()) {
      throw ConfigError("sim_frontend", "robot " + std::to_string(robot) + " is not in a world of " +
                                            std::to_string(world.robots.size()) + " robots");
    }
    run = &world.robots[robot];
  }

  double SimTime() const {
    if (params.epoch_unix_s > 0) {
      const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
      return (now - params.epoch_unix_s) * params.speedup;  // negative until the epoch
    }
    return std::chrono::duration<double>(Clock::now() - start).count() * params.speedup;
  }

  void Check(bool written, const char* what, size_t k) {
    if (written) return;
    if (write_failures++ == 0) {
      std::fprintf(stderr, "[sim_frontend %u] keyframe %zu: DDS refused the %s (history full?)\n", robot, k, what);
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
      Check(detection_writer.Write(ToDetectionIdl(robot, k, d, world.classes[d.class_id].name, world.params.camera)),
            "detection", k);
      ++detections_sent;
    }
    Check(keyframe_writer.Write(ToKeyframeIdl(robot, k, kf, T_odom_keyframe)), "keyframe", k);
  }

  void Spin() {
    if (finished) return;
    const double t = SimTime();
    while (next_keyframe < run->keyframes.size() && run->keyframes[next_keyframe].stamp_s <= t) {
      Publish(next_keyframe++);
    }
    if (next_keyframe == run->keyframes.size()) {
      finished = true;
      finished_at = Clock::now();
    }
  }
};

SimFrontendComponent::SimFrontendComponent(const ComponentOptions& options) {
  if (!options.participant) throw ConfigError("sim_frontend", "needs a DDS participant");
  impl_ = std::make_unique<Impl>(options);
}

SimFrontendComponent::~SimFrontendComponent() = default;

void SimFrontendComponent::Spin() { impl_->Spin(); }

bool SimFrontendComponent::Done() const {
  return impl_->finished &&
         Clock::now() - impl_->finished_at > std::chrono::duration<double>(impl_->params.linger_s);
}

std::string SimFrontendComponent::Status() const {
  char line[200];
  std::snprintf(line, sizeof(line), "sim_frontend robot %u: published keyframe %zu/%zu, %zu detections, %zu write failures",
                impl_->robot, impl_->next_keyframe, impl_->run->keyframes.size(), impl_->detections_sent,
                impl_->write_failures);
  return line;
}

}  // namespace rendezvous::simulator

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::simulator::SimFrontendComponent, "sim_frontend")
