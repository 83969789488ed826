// The `pyfg_player` component: one robot's front-end for a recorded PyFG log (MR.CLAM). It reads
// the log once (param `dataset`; a malformed file stops it at construction with the file, line
// and reason) and, at each sense tick of the lockstep clock, publishes on the robot's own domain
// every keyframe whose time has come: its point-landmark observations first
// (rt/rendezvous/detections, class `landmark`, position in the robot frame, which is the
// "camera" frame of this front-end, with the landmark's id as label unless `strip_ids`), then
// the Keyframe_ with odometry (rt/rendezvous/keyframes). It acknowledges the tick once the
// readers have everything, as sim_frontend does. Ground truth stays in the file.
#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/pyfg_io.h"
#include "rendezvous/pyfg_player/playback.h"

namespace rendezvous::pyfg_player {
namespace {

using DetectionType = msg::dds_::ObjectDetection_PubSubType;
using KeyframeType = msg::dds_::Keyframe_PubSubType;

uint64_t StampNs(double t_s) {
  return static_cast<uint64_t>(std::llround(std::max(0.0, t_s) * 1e9));
}

msg::dds_::ObjectDetection_ ToDetectionIdl(uint32_t robot, uint64_t keyframe,
                                           const PlayedObservation& o) {
  msg::dds_::ObjectDetection_ out;
  out.robot_id(robot);
  out.keyframe(keyframe);
  out.class_id(0);
  out.class_name(kLandmarkClass);
  out.score(1.0f);
  out.box({0.0, 0.0, 0.0, 0.0});
  out.position({o.t_robot_landmark.x(), o.t_robot_landmark.y(), 0.0});
  // A 2D log says nothing about z: the mapper reads the x/y block only; zz keeps the matrix
  // positive definite for other readers.
  const Eigen::Matrix2d& c = o.covariance;
  out.covariance({c(0, 0), c(0, 1), 0.0, c(1, 1), 0.0, 0.5 * (c(0, 0) + c(1, 1))});
  out.label(o.label);
  return out;
}

msg::dds_::Keyframe_ ToKeyframeIdl(uint32_t robot, uint64_t index, const PlayedKeyframe& kf,
                                   const Pose3& T_odom_keyframe) {
  msg::dds_::Keyframe_ out;
  out.robot_id(robot);
  out.index(index);
  out.stamp_ns(StampNs(kf.t_s));
  idl::PutPose(T_odom_keyframe, &out.pose());
  idl::PutPose(kf.T_prev_this, &out.odometry());
  idl::PutUpperTriangle(kf.information, &out.information());
  out.num_detections(static_cast<uint32_t>(kf.observations.size()));
  return out;
}

class PyfgPlayerComponent : public Component {
 public:
  uint32_t robot;
  PlayerParams params;
  std::string file;
  std::vector<PlayedKeyframe> keyframes;
  dds::Writer<DetectionType> detection_writer;
  dds::Writer<KeyframeType> keyframe_writer;
  clock::ClockFollower clock;
  size_t next_keyframe = 0;
  Pose3 T_odom_keyframe;  // dead reckoning: the composed odometry
  size_t observations_sent = 0, write_failures = 0;

  explicit PyfgPlayerComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        params(PlayerParams::FromParams(o.params)),
        file(FindPyfgFile(params.dataset)),
        keyframes(MakePlayback(ReadPyfg(file), robot, params.strip_ids)),
        detection_writer(*o.participant, dds::kDetectionsTopic),
        keyframe_writer(*o.participant, dds::kKeyframesTopic),
        clock(*o.participant, robot, "pyfg_player", {clock::ClockPhase::kSense}, o.wake) {
    std::fprintf(stderr, "[pyfg_player %u] %s: %zu keyframes%s\n", robot, file.c_str(),
                 keyframes.size(), params.strip_ids ? ", landmark ids stripped" : "");
  }

  void Check(bool written, const char* what, size_t k) {
    if (written) return;
    if (write_failures++ == 0) {
      std::fprintf(stderr, "[pyfg_player %u] keyframe %zu: DDS refused the %s (history full?)\n",
                   robot, k, what);
    }
  }

  // Observations first, the keyframe last: the mapper takes a keyframe as complete once its
  // Keyframe_ and the announced number of detections are in.
  void Publish(size_t k) {
    const PlayedKeyframe& kf = keyframes[k];
    T_odom_keyframe = k == 0 ? Pose3() : T_odom_keyframe * kf.T_prev_this;
    for (const PlayedObservation& ob : kf.observations) {
      Check(detection_writer.Write(ToDetectionIdl(robot, k, ob)), "observation", k);
      ++observations_sent;
    }
    Check(keyframe_writer.Write(ToKeyframeIdl(robot, k, kf, T_odom_keyframe)), "keyframe", k);
  }

  bool Matched() const {
    const size_t n = static_cast<size_t>(params.expect_readers);
    return detection_writer.matched_readers() >= n && keyframe_writer.matched_readers() >= n;
  }

  void Spin() override {
    const auto tick = clock.PendingWhenReady([this] { return Matched(); });
    if (!tick) return;
    while (next_keyframe < keyframes.size() && tick->Reached(keyframes[next_keyframe].t_s))
      Publish(next_keyframe++);
    constexpr auto kTimeout = std::chrono::seconds(60);
    if (!detection_writer.WaitForAcknowledgments(kTimeout) ||
        !keyframe_writer.WaitForAcknowledgments(kTimeout)) {
      throw Error("pyfg_player " + std::to_string(robot) +
                  ": the readers did not acknowledge within 60 s");
    }
    clock.Ack(*tick);
  }

  bool Done() const override { return clock.finished(); }

  std::string Status() const override {
    char line[200];
    std::snprintf(line, sizeof(line),
                  "pyfg_player robot %u: published keyframe %zu/%zu, %zu observations, %zu write "
                  "failures",
                  robot, next_keyframe, keyframes.size(), observations_sent, write_failures);
    return line;
  }
};

}  // namespace
}  // namespace rendezvous::pyfg_player

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::pyfg_player::PyfgPlayerComponent, "pyfg_player")
