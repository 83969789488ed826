// DDS adapter of the RGB-D player (see rgbd_player_component.h): the dataset is opened at
// construction; at each sense tick every keyframe whose clock time has come is played through
// the odometry and published, and the tick is acknowledged once the readers have everything.
#include "rendezvous/frontend/rgbd_player_component.h"

#include <rendezvous/msg/camera_infoPubSubTypes.h>
#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/idl/camera_info_conversions.h"
#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::frontend {
namespace {

using CameraType = msg::dds_::CameraInfo_PubSubType;
using CloudType = msg::dds_::PointCloud_PubSubType;
using DetectionType = msg::dds_::ObjectDetection_PubSubType;
using KeyframeType = msg::dds_::Keyframe_PubSubType;

uint64_t StampNs(double stamp_s) {
  return static_cast<uint64_t>(std::llround(std::max(0.0, stamp_s) * 1e9));
}

msg::dds_::PointCloud_ ToCloudIdl(uint32_t robot, const PlayedKeyframe& kf) {
  msg::dds_::PointCloud_ out;
  out.robot_id(robot);
  out.keyframe(kf.index);
  out.stamp_ns(StampNs(kf.stamp_s));
  out.width(kf.cloud_width);
  out.height(kf.cloud_height);
  std::vector<float>& xyz = out.xyz();
  xyz.resize(kf.cloud.size() * 3);
  for (size_t i = 0; i < kf.cloud.size(); ++i) {
    for (int a = 0; a < 3; ++a) xyz[3 * i + a] = kf.cloud[i][a];
  }
  return out;
}

msg::dds_::ObjectDetection_ ToDetectionIdl(uint32_t robot, const PlayedKeyframe& kf, size_t i) {
  const Detection& d = kf.detections[i];
  msg::dds_::ObjectDetection_ out;
  out.robot_id(robot);
  out.keyframe(kf.index);
  out.class_id(0);
  out.class_name(d.class_name);
  out.score(static_cast<float>(d.score));
  out.box({d.box.u_min, d.box.v_min, d.box.u_max, d.box.v_max});
  const Eigen::Vector3d& c = kf.centroids[i];
  out.position({c.x(), c.y(), c.z()});
  // The standard error of a centroid of n depth points at ~1 cm noise; no points: unknown.
  const int n = kf.centroid_points[i];
  const double var = n > 0 ? 1e-4 / n : 1e6;
  out.covariance({var, 0.0, 0.0, var, 0.0, var});
  return out;
}

msg::dds_::Keyframe_ ToKeyframeIdl(uint32_t robot, const PlayedKeyframe& kf) {
  msg::dds_::Keyframe_ out;
  out.robot_id(robot);
  out.index(kf.index);
  out.stamp_ns(StampNs(kf.stamp_s));
  idl::PutPose(kf.T_odom_camera, &out.pose());
  idl::PutPose(kf.T_previous_this, &out.odometry());
  idl::PutUpperTriangle(kf.information, &out.information());
  out.num_detections(static_cast<uint32_t>(kf.detections.size()));
  return out;
}

class RgbdPlayerComponent : public Component {
 public:
  uint32_t robot;
  RgbdPlayerParams params;
  RgbdPlayer player;
  msg::dds_::CameraInfo_ camera;
  dds::Writer<CameraType> camera_writer;
  dds::Writer<CloudType> cloud_writer;
  dds::Writer<DetectionType> detection_writer;
  dds::Writer<KeyframeType> keyframe_writer;
  clock::ClockFollower clock;
  size_t camera_sent = 0, detections_sent = 0, lost = 0, write_failures = 0;

  explicit RgbdPlayerComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        params(RgbdPlayerParams::FromParams(o.params)),
        player(params),
        camera(idl::ToIdl(robot, player.camera())),
        camera_writer(*o.participant, dds::kCameraInfoTopic),
        cloud_writer(*o.participant, dds::kPointCloudTopic),
        detection_writer(*o.participant, dds::kDetectionsTopic),
        keyframe_writer(*o.participant, dds::kKeyframesTopic),
        clock(*o.participant, robot, "rgbd_player", {clock::ClockPhase::kSense}, o.wake) {
    std::fprintf(stderr, "[rgbd_player %u] %s: frames %ld..%zu (%zu keyframes)\n", robot,
                 params.dataset.c_str(), params.first_frame,
                 static_cast<size_t>(params.first_frame) + player.size() - 1, player.size());
  }

  void Check(bool written, const char* what, size_t k) {
    if (written) return;
    if (write_failures++ == 0) {
      std::fprintf(stderr, "[rgbd_player %u] keyframe %zu: DDS refused the %s (history full?)\n",
                   robot, k, what);
    }
  }

  // Cloud and detections first, the keyframe last (the order keyframes.idl describes).
  void PlayNext() {
    PlayedKeyframe kf;
    try {
      kf = player.Next();
    } catch (const Error& e) {
      throw Error("rgbd_player " + std::to_string(robot) + ": stopped at keyframe " +
                  std::to_string(player.next()) + ": " + e.what());
    }
    if (kf.status == TrackingStatus::kLost) ++lost;
    Check(cloud_writer.Write(ToCloudIdl(robot, kf)), "point cloud", kf.index);
    for (size_t i = 0; i < kf.detections.size(); ++i) {
      Check(detection_writer.Write(ToDetectionIdl(robot, kf, i)), "detection", kf.index);
      ++detections_sent;
    }
    Check(keyframe_writer.Write(ToKeyframeIdl(robot, kf)), "keyframe", kf.index);
  }

  bool Matched() const {
    const size_t n = static_cast<size_t>(params.expect_readers);
    return camera_writer.matched_readers() >= n && cloud_writer.matched_readers() >= n &&
           detection_writer.matched_readers() >= n && keyframe_writer.matched_readers() >= n;
  }

  void Spin() override {
    const auto tick = clock.PendingWhenReady([this] { return Matched(); });
    if (!tick) return;
    const bool due = !player.done() && tick->Reached(player.StampOf(player.next()));
    if (camera_sent == 0 || due) {
      Check(camera_writer.Write(camera), "camera info", player.next());
      ++camera_sent;
    }
    while (!player.done() && tick->Reached(player.StampOf(player.next()))) PlayNext();
    constexpr auto kTimeout = std::chrono::seconds(60);
    if (!dds::AllAcknowledged(kTimeout, camera_writer, cloud_writer, detection_writer,
                              keyframe_writer)) {
      throw Error("rgbd_player " + std::to_string(robot) +
                  ": the readers did not acknowledge within 60 s");
    }
    clock.Ack(*tick);
  }

  bool Done() const override { return clock.finished(); }

  std::string Status() const override {
    char line[240];
    std::snprintf(line, sizeof(line),
                  "rgbd_player robot %u: published keyframe %zu/%zu (%zu lost by the odometry), "
                  "%zu detections, camera info %zu times, %zu write failures",
                  robot, player.next(), player.size(), lost, detections_sent, camera_sent,
                  write_failures);
    return line;
  }
};

}  // namespace
}  // namespace rendezvous::frontend

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::frontend::RgbdPlayerComponent, "rgbd_player")
