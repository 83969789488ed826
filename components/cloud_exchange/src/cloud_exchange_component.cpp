// The `cloud_exchange` component: the point-cloud baseline of the object exchange
// (objects.exchange: point_clouds). It reads its robot's keyframes (rt/rendezvous/keyframes:
// T_odom_keyframe), depth clouds (rt/rendezvous/point_cloud), camera extrinsics
// (rt/rendezvous/camera_info) and link events (rt/rendezvous/link_status) on the robot's
// domain; when a link comes up it sends the robot's voxel-filtered map to that peer as
// CloudChunk_s (rt/rendezvous/cloud_chunk, at most 1400 bytes each) through the mission_radio,
// paced at the link's rate (CloudSender), and reassembles what the peers send (CloudReceiver).
// Acts in the clock's map phase. Writes cloud_exchange.json: per peer what was sent, and per
// sender what arrived and when the transfer completed.
#include <rendezvous/msg/camera_infoPubSubTypes.h>
#include <rendezvous/msg/cloud_chunkPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/link_statusPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "chunk_conversions.h"
#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/idl/camera_info_conversions.h"
#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"

namespace rendezvous::cloud_exchange {

using ChunkType = msg::dds_::CloudChunk_PubSubType;
using KeyframeType = msg::dds_::Keyframe_PubSubType;
using CloudType = msg::dds_::PointCloud_PubSubType;
using CameraType = msg::dds_::CameraInfo_PubSubType;
using LinkType = msg::dds_::LinkStatus_PubSubType;

namespace {

struct ComponentParams {
  ExchangeParams exchange;
  int expect_readers = 1;  ///< robot-domain readers of our chunks besides our own (the radio)

  static ComponentParams FromParams(const ParamNode& n) {
    n.RequireOnlyKeys({"voxel_m", "horizon_s", "expect_readers"});
    ComponentParams p;
    p.exchange = ExchangeParams::FromParams(n);
    p.expect_readers = static_cast<int>(n.GetInt("expect_readers", p.expect_readers));
    if (p.expect_readers < 0) throw ConfigError(n.Where("expect_readers"), "must be >= 0");
    return p;
  }
};

constexpr auto kAckTimeout = std::chrono::seconds(60);

}  // namespace

namespace {

/// YAML section `cloud_exchange`: voxel_m (0.05 m), horizon_s (0.25 s: the clock step),
/// expect_readers (1: the radio), see ExchangeParams. The camera's extrinsics come from the
/// front-end's rt/rendezvous/camera_info; clouds wait for one.
class CloudExchangeComponent : public Component {
 public:
  uint32_t robot;
  std::string out_dir;
  std::function<void()> wake;
  ComponentParams params;
  CloudSender sender;
  CloudReceiver receiver;
  std::mutex mutex;
  std::deque<msg::dds_::Keyframe_> keyframes_in;
  std::deque<msg::dds_::PointCloud_> clouds_in;
  std::deque<msg::dds_::LinkStatus_> links_in;
  std::deque<msg::dds_::CloudChunk_> chunks_in;
  std::optional<Pose3> T_robot_camera;
  std::map<uint64_t, Pose3> poses;                          // T_odom_keyframe, waiting for a cloud
  std::map<uint64_t, std::vector<Eigen::Vector3f>> clouds;  // camera frame, waiting for a pose
  dds::Writer<ChunkType> chunk_writer;
  dds::Reader<ChunkType> chunk_reader;
  dds::Reader<KeyframeType> keyframe_reader;
  dds::Reader<CloudType> cloud_reader;
  dds::Reader<CameraType> camera_reader;
  dds::Reader<LinkType> link_reader;
  clock::ClockFollower clock;
  uint64_t rejected = 0, chunks_sent = 0, bytes_sent = 0;

  template <class Sample>
  void Queue(const Sample& s, std::deque<Sample>* q) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      q->push_back(s);
    }
    if (wake) wake();
  }

  explicit CloudExchangeComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        out_dir(o.output_dir),
        wake(o.wake),
        params(ComponentParams::FromParams(o.params)),
        sender(robot, params.exchange),
        receiver(robot),
        chunk_writer(*o.participant, dds::kCloudChunkTopic),
        chunk_reader(*o.participant, dds::kCloudChunkTopic,
                     [this](const msg::dds_::CloudChunk_& s) {
                       if (s.robot_id() != robot) Queue(s, &chunks_in);  // ours go out, not in
                     }),
        keyframe_reader(*o.participant, dds::kKeyframesTopic,
                        [this](const msg::dds_::Keyframe_& s) { Queue(s, &keyframes_in); }),
        cloud_reader(*o.participant, dds::kPointCloudTopic,
                     [this](const msg::dds_::PointCloud_& s) { Queue(s, &clouds_in); }),
        camera_reader(*o.participant, dds::kCameraInfoTopic,
                      [this](const msg::dds_::CameraInfo_& s) {
                        if (s.robot_id() != robot) return;
                        try {
                          const CameraInfo c = idl::CheckedCameraInfo(s, "CameraInfo_");
                          std::lock_guard<std::mutex> lock(mutex);
                          T_robot_camera = c.T_robot_camera;
                        } catch (const std::exception& e) {
                          Reject(e.what());
                        }
                        if (wake) wake();
                      }),
        link_reader(*o.participant, dds::kLinkStatusTopic,
                    [this](const msg::dds_::LinkStatus_& s) { Queue(s, &links_in); }),
        clock(*o.participant, robot, "cloud_exchange", {clock::ClockPhase::kMap}, o.wake) {}

  void Reject(const std::string& why) {
    if (++rejected <= 20)
      std::fprintf(stderr, "[cloud_exchange %u] rejected a sample: %s\n", robot, why.c_str());
  }

  // Keyframe poses and clouds of this robot, paired by index, into the sender's map.
  void TakeFrontendSamples() {
    std::deque<msg::dds_::Keyframe_> kfs;
    std::deque<msg::dds_::PointCloud_> pcs;
    std::optional<Pose3> T_rc;
    {
      std::lock_guard<std::mutex> lock(mutex);
      kfs.swap(keyframes_in);
      pcs.swap(clouds_in);
      T_rc = T_robot_camera;
    }
    for (const auto& k : kfs) {
      if (k.robot_id() != robot) continue;
      try {
        poses[k.index()] =
            idl::CheckedPose(k.pose(), "Keyframe_ " + std::to_string(k.index()) + ": pose");
      } catch (const std::exception& e) {
        Reject(e.what());
      }
    }
    for (const auto& c : pcs) {
      if (c.robot_id() != robot) continue;
      const auto& xyz = c.xyz();
      if (xyz.size() % 3 != 0) {
        Reject("PointCloud_ " + std::to_string(c.keyframe()) + ": xyz: not 3 floats per point");
        continue;
      }
      std::vector<Eigen::Vector3f> pts(xyz.size() / 3);
      for (size_t i = 0; i < pts.size(); ++i)
        pts[i] = Eigen::Vector3f(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
      clouds[c.keyframe()] = std::move(pts);  // non-finite points: the voxel grid skips them
    }
    if (!T_rc) return;  // the camera's extrinsics first
    for (auto it = clouds.begin(); it != clouds.end();) {
      auto p = poses.find(it->first);
      if (p == poses.end()) {
        ++it;
        continue;
      }
      sender.AddKeyframe(it->first, p->second * *T_rc, std::move(it->second));
      poses.erase(p);
      it = clouds.erase(it);
    }
  }

  void TakeLinkEvents() {
    std::deque<msg::dds_::LinkStatus_> in;
    {
      std::lock_guard<std::mutex> lock(mutex);
      in.swap(links_in);
    }
    for (const auto& e : in) {
      if (e.robot_id() != robot || e.peer() == robot) continue;  // the mapper reports these
      const double t = static_cast<double>(e.stamp_ns()) * 1e-9;
      if (e.up()) {
        sender.LinkUp(e.peer(), t, e.bytes_per_second());
        receiver.LinkUp(e.peer(), t);
        const auto& tr = sender.transfers().at(e.peer());
        std::fprintf(
            stderr,
            "[cloud_exchange %u] t = %.2f s: link to %u up, sending chunk %zu of %zu (%u points)\n",
            robot, t, e.peer(), tr.cursor, tr.chunks.size(), tr.points);
      } else {
        sender.LinkDown(e.peer(), t);
      }
    }
  }

  void TakeChunks(double t) {
    std::deque<msg::dds_::CloudChunk_> in;
    {
      std::lock_guard<std::mutex> lock(mutex);
      in.swap(chunks_in);
    }
    ChunkType type;
    for (auto& m : in) {
      try {
        const uint64_t bytes = type.getSerializedSizeProvider(&m)();
        if (receiver.Add(FromIdl(m), bytes, t) == CloudReceiver::Added::kCompleted) {
          const auto& r = receiver.incoming().at(m.robot_id());
          std::fprintf(stderr,
                       "[cloud_exchange %u] t = %.2f s: cloud of robot %u complete (%u points, "
                       "%llu bytes)\n",
                       robot, t, m.robot_id(), r.total_points,
                       static_cast<unsigned long long>(r.bytes));
        }
      } catch (const std::exception& e) {
        Reject(e.what());
      }
    }
  }

  void Step(const clock::Tick& tick) {
    const double t = tick.t_s();
    TakeFrontendSamples();
    TakeLinkEvents();
    TakeChunks(t);
    for (const Chunk& c : sender.Step(t)) {
      if (!chunk_writer.Write(ToIdl(c)))
        throw Error("cloud_exchange " + std::to_string(robot) + ": DDS refused a chunk");
      ++chunks_sent;
      bytes_sent += ChunkSerializedBytes(c.xyz.size());
    }
    if (!chunk_writer.WaitForAcknowledgments(kAckTimeout)) {
      throw Error("cloud_exchange " + std::to_string(robot) +
                  ": the radio did not acknowledge within 60 s");
    }
  }

  void Spin() override {
    // The writer also matches our own reader.
    const auto tick = clock.PendingWhenReady([this] {
      return static_cast<int>(chunk_writer.matched_readers()) >= params.expect_readers + 1;
    });
    if (!tick) return;
    Step(*tick);
    clock.Ack(*tick);
  }

  void WriteResults() const {
    Json r;
    r["robot"] = robot;
    r["voxel_m"] = params.exchange.voxel_m;
    r["keyframes"] = sender.keyframes();
    r["map_points_at_end"] = sender.Snapshot().size();
    r["chunks_written"] = chunks_sent;
    r["bytes_written"] = bytes_sent;
    r["rejected_samples"] = rejected;
    Json sent = Json::array();
    for (const auto& [peer, tr] : sender.transfers()) {
      Json j;
      j["to"] = peer;
      j["transfer"] = tr.id;
      j["points"] = tr.points;
      j["chunks"] = tr.chunks.size();
      j["bytes"] = tr.bytes;
      j["handed_chunks"] = tr.handed_chunks;
      j["handed_bytes"] = tr.handed_bytes;
      j["rewound_chunks"] = tr.rewound_chunks;
      j["first_up_s"] = tr.first_up_s;
      j["all_handed"] = tr.cursor == tr.chunks.size();
      sent.push_back(std::move(j));
    }
    r["sent"] = std::move(sent);
    Json received = Json::array();
    for (const auto& [from, in] : receiver.incoming()) {
      Json j;
      j["from"] = from;
      j["transfer"] = in.transfer;
      j["chunks_total"] = in.total;
      j["chunks_received"] = in.received;
      j["points"] = in.total_points;
      j["bytes"] = in.bytes;
      j["chunks_in"] = in.chunks_in;
      j["duplicates"] = in.duplicates;
      j["stale"] = in.stale;
      j["first_up_s"] = in.first_up_s;
      j["first_chunk_s"] = in.first_chunk_s;
      j["complete"] = in.complete();
      if (in.complete()) {
        j["complete_s"] = in.complete_s;
        j["link_setup_s"] = in.complete_s - in.first_up_s;
      } else {
        j["link_setup_s"] = "incomplete";
      }
      received.push_back(std::move(j));
    }
    r["received"] = std::move(received);
    WriteJsonFile(r, out_dir + "/cloud_exchange.json");
  }

  bool Done() const override { return clock.finished(); }

  std::string Status() const override {
    size_t complete = 0;
    for (const auto& [from, in] : receiver.incoming()) complete += in.complete();
    char line[200];
    std::snprintf(
        line, sizeof(line),
        "cloud_exchange robot %u: %zu keyframes, %llu chunks sent, %zu clouds received complete",
        robot, sender.keyframes(), static_cast<unsigned long long>(chunks_sent), complete);
    return line;
  }

  void Shutdown() override { WriteResults(); }
};

}  // namespace

}  // namespace rendezvous::cloud_exchange

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::cloud_exchange::CloudExchangeComponent, "cloud_exchange")
