// The `point_landmark_mapper` component: one robot's map of point landmarks from a front-end
// that reports them as detections of class `landmark` (the pyfg_player: position in the robot
// frame, the landmark's id as label or none). It subscribes to the robot's keyframes and
// detections (rt/rendezvous/keyframes, rt/rendezvous/detections), keeps the robot's graph
// (PointLandmarkMapper), and while a radio link is up shares its landmark list (the landmarks'
// ids and odometry-frame positions, rt/rendezvous/object_map, class 0) with the robots in
// range. A peer's list gives the same-landmark constraints between the two robots' copies of
// every landmark id both hold (the inter-robot constraints of known-id landmarks). At the end of
// the mission it estimates the scales of its own noise model from its own graph (variance
// component estimation; applied when the odometry rotation scale is `auto`), then writes
// graph.g2o (own graph plus those constraints) and mission.json (with `noise_scales`). Sightings
// without id are associated as `mapper.association` says (nearest, em, hard: PointLandmarkMapper).
#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/link_statusPubSubTypes.h>
#include <rendezvous/msg/loop_closurePubSubTypes.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/inbox.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/object_slam/point_landmark_mapper.h"
#include "rendezvous/radio/link_events.h"

namespace rendezvous::object_slam {
namespace {

using DetectionType = msg::dds_::ObjectDetection_PubSubType;
using KeyframeType = msg::dds_::Keyframe_PubSubType;
using LinkType = msg::dds_::LinkStatus_PubSubType;
using MapType = msg::dds_::ObjectMapUpdate_PubSubType;
using ClosureType = msg::dds_::LoopClosures_PubSubType;
using Clock = std::chrono::steady_clock;

struct Params {
  PointMapperParams mapper;
  double share_period_s = 2.0;  ///< clock seconds between landmark lists while a link is up
  int expect_readers = 1;       ///< readers of the landmark lists (the radio)

  static Params FromParams(const ParamNode& n) {
    n.RequireOnlyKeys({"mapper", "share_period_s", "expect_readers"});
    Params p;
    p.mapper = PointMapperParams::FromParams(n.Section("mapper"));
    p.share_period_s = n.GetDouble("share_period_s", p.share_period_s);
    p.expect_readers = static_cast<int>(n.GetInt("expect_readers", p.expect_readers));
    if (!(p.share_period_s > 0)) throw ConfigError(n.Where("share_period_s"), "must be > 0");
    if (p.expect_readers < 0) throw ConfigError(n.Where("expect_readers"), "must be >= 0");
    return p;
  }
};

struct PendingKeyframe {
  std::optional<msg::dds_::Keyframe_> keyframe;
  std::vector<PointObservation> observations;
};

class PointMapperComponent : public Component {
 public:
  uint32_t robot;
  std::string out_dir;
  Params params;
  PointLandmarkMapper mapper;
  dds::Writer<MapType> map_writer;
  // Unused but matched: the radio carries loop closures too and waits for both ends.
  dds::Writer<ClosureType> closure_writer;
  // Filled by the readers' callbacks, taken in Spin().
  Inbox<msg::dds_::Keyframe_> keyframes_in;
  Inbox<msg::dds_::ObjectDetection_> detections_in;
  Inbox<msg::dds_::LinkStatus_> links_in;
  Inbox<msg::dds_::ObjectMapUpdate_> maps_in;
  dds::Reader<KeyframeType> keyframe_reader;
  dds::Reader<DetectionType> detection_reader;
  dds::Reader<LinkType> link_reader;
  dds::Reader<MapType> map_reader;
  dds::Reader<ClosureType> closure_reader;
  clock::ClockFollower clock;
  std::map<uint64_t, PendingKeyframe> pending;
  uint64_t next_keyframe = 0;
  radio::LinkEvents links;
  std::map<uint32_t, std::vector<RelativePoseFactor>> constraints;
  std::map<uint32_t, size_t> lists_received;
  std::map<uint32_t, std::vector<uint64_t>> peer_ids;  // the latest list of each peer
  std::vector<uint64_t> last_sent;
  double last_share_s = -1e9;
  size_t lists_sent = 0, rejected = 0;
  const Clock::time_point start = Clock::now();

  explicit PointMapperComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        out_dir(o.output_dir),
        params(Params::FromParams(o.params)),
        mapper(robot, params.mapper),
        map_writer(*o.participant, dds::kObjectMapTopic),
        closure_writer(*o.participant, dds::kLoopClosuresTopic),
        keyframes_in(o.wake),
        detections_in(o.wake),
        links_in(o.wake),
        maps_in(o.wake),
        keyframe_reader(*o.participant, dds::kKeyframesTopic,
                        [this](const msg::dds_::Keyframe_& s) { keyframes_in.Push(s); }),
        detection_reader(*o.participant, dds::kDetectionsTopic,
                         [this](const msg::dds_::ObjectDetection_& s) { detections_in.Push(s); }),
        link_reader(*o.participant, dds::kLinkStatusTopic,
                    [this](const msg::dds_::LinkStatus_& s) { links_in.Push(s); }),
        map_reader(*o.participant, dds::kObjectMapTopic,
                   [this](const msg::dds_::ObjectMapUpdate_& s) {
                     if (s.robot_id() != robot) maps_in.Push(s);
                   }),
        closure_reader(*o.participant, dds::kLoopClosuresTopic,
                       [](const msg::dds_::LoopClosures_&) {}),
        clock(*o.participant, robot, "point_landmark_mapper", {clock::ClockPhase::kMap}, o.wake),
        links(robot) {}

  void Reject(const std::string& why) {
    if (++rejected <= 20)
      std::fprintf(stderr, "[point_landmark_mapper %u] rejected a sample: %s\n", robot,
                   why.c_str());
  }

  PendingKeyframe* Slot(const std::string& what, uint32_t sender, uint64_t index) {
    if (sender != robot) {
      Reject(what + ": from robot " + std::to_string(sender));
      return nullptr;
    }
    if (index < next_keyframe) {
      Reject(what + ": keyframe " + std::to_string(index) + " already processed");
      return nullptr;
    }
    return &pending[index];
  }

  // A detection of class `landmark`: position in the robot frame, the x/y block of its
  // covariance (z is not observed by a planar log).
  static PointObservation ObservationFromIdl(const msg::dds_::ObjectDetection_& m) {
    const std::string where = "ObjectDetection_ of keyframe " + std::to_string(m.keyframe());
    if (m.class_name() != "landmark")
      throw MessageError(where + ": class_name '" + m.class_name() + "' is not a point landmark");
    PointObservation o;
    o.keyframe = m.keyframe();
    o.label = m.label();
    o.t_robot_landmark = Eigen::Vector2d(m.position()[0], m.position()[1]);
    const auto& c = m.covariance();
    o.covariance << c[0], c[1], c[1], c[3];
    return o;
  }

  void TakeFrontendSamples() {
    for (const auto& m : detections_in.Take()) {
      PendingKeyframe* p = Slot("ObjectDetection_", m.robot_id(), m.keyframe());
      if (!p) continue;
      try {
        p->observations.push_back(ObservationFromIdl(m));
      } catch (const Error& e) {
        Reject(e.what());
      }
    }
    for (const auto& m : keyframes_in.Take()) {
      PendingKeyframe* p = Slot("Keyframe_", m.robot_id(), m.index());
      if (p) p->keyframe = m;
    }
  }

  void ProcessKeyframe(uint64_t k, const PendingKeyframe& in) {
    const std::string where = "Keyframe_ " + std::to_string(k);
    const Pose3 odometry = idl::CheckedPose(in.keyframe->odometry(), where + ": odometry");
    const Matrix6 info =
        idl::CheckedUpperTriangle(in.keyframe->information(), where + ": information", k > 0);
    mapper.AddKeyframe(k, odometry, info);
    for (const auto& o : in.observations) {
      try {
        mapper.AddObservation(o);
      } catch (const Error& e) {
        Reject(e.what());
      }
    }
  }

  void TakeLinkEvents() {
    for (const auto& e : links_in.Take()) links.Apply(e.robot_id(), e.peer(), e.up(), e.stamp_ns());
  }

  // A peer's list: the same-landmark constraints with every id both robots hold. The latest
  // list replaces the earlier ones (a list only grows).
  void ReceiveLists() {
    for (const auto& m : maps_in.Take()) {
      std::vector<uint64_t> ids;
      for (const auto& o : m.objects()) {
        if (o.id().robot_id() == m.robot_id()) ids.push_back(o.id().index());
      }
      ++lists_received[m.robot_id()];
      peer_ids[m.robot_id()] = ids;
      const auto fs = mapper.SameLandmarkConstraints(m.robot_id(), ids);
      if (fs.size() != constraints[m.robot_id()].size()) {
        std::fprintf(stderr,
                     "[point_landmark_mapper %u] landmarks of robot %u: %zu shared landmark ids\n",
                     robot, m.robot_id(), fs.size());
      }
      constraints[m.robot_id()] = fs;
    }
  }

  msg::dds_::ObjectMapUpdate_ OwnList(uint64_t stamp_ns) const {
    msg::dds_::ObjectMapUpdate_ out;
    out.robot_id(robot);
    out.stamp_ns(stamp_ns);
    for (const auto& l : mapper.landmarks()) {
      msg::dds_::MapObject_ o;
      o.id().robot_id(robot);
      o.id().index(l.index);
      o.class_id(0);
      idl::PutPose(
          Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(l.t_odom.x(), l.t_odom.y(), 0)),
          &o.pose());
      out.objects().push_back(o);
    }
    return out;
  }

  void Step(const clock::Tick& tick) {
    const double t = tick.t_s();
    TakeFrontendSamples();
    for (auto it = pending.find(next_keyframe);
         it != pending.end() && it->second.keyframe &&
         it->second.observations.size() >= it->second.keyframe->num_detections();
         it = pending.find(next_keyframe)) {
      ProcessKeyframe(next_keyframe++, it->second);
      pending.erase(it);
    }
    TakeLinkEvents();
    ReceiveLists();
    if (links.AnyInRange() && t - last_share_s >= params.share_period_s - 1e-9) {
      std::vector<uint64_t> ids;
      for (const auto& l : mapper.landmarks()) ids.push_back(l.index);
      if (!ids.empty() && (ids != last_sent || links.SomeoneNew())) {
        if (!map_writer.Write(OwnList(tick.stamp_ns)))
          throw Error("point_landmark_mapper " + std::to_string(robot) + ": DDS refused the list");
        ++lists_sent;
        last_sent = ids;
        links.ToldAll();
      }
      last_share_s = t;
    }
    if (!map_writer.WaitForAcknowledgments(std::chrono::seconds(60)))
      throw Error("point_landmark_mapper " + std::to_string(robot) +
                  ": the radio did not acknowledge within 60 s");
  }

  bool Matched() const {
    // The writers also match this component's own readers of the same topics.
    const size_t n = static_cast<size_t>(params.expect_readers) + 1;
    return map_writer.matched_readers() >= n && closure_writer.matched_readers() >= n;
  }

  void Spin() override {
    const auto tick = clock.PendingWhenReady([this] { return Matched(); });
    if (!tick) return;
    Step(*tick);
    clock.Ack(*tick);
  }

  bool Done() const override { return clock.finished(); }

  std::string Status() const override {
    char line[200];
    std::snprintf(line, sizeof(line),
                  "point_landmark_mapper robot %u: %llu keyframes, %zu observations, %zu "
                  "landmarks, %zu peers in range, %zu rejected samples",
                  robot, static_cast<unsigned long long>(next_keyframe), mapper.num_observations(),
                  mapper.landmarks().size(), links.in_range().size(), rejected);
    return line;
  }

  static Json GroupsJson(const NoiseEstimate& e) {
    Json j;
    for (const auto& g : e.groups) {
      j[g.name] = {{"scale", g.scale},
                   {"redundancy", g.redundancy},
                   {"components", g.components},
                   {"estimated", g.estimated}};
    }
    return j;
  }

  // Variance component estimation on the robot's own graph; applied when params say auto. A
  // graph it cannot use keeps the configured scale, and the reason goes to mission.json.
  Json EstimateNoise() {
    Json j;
    j["mode"] = params.mapper.estimate_odometry_rotation_variance_scale ? "auto" : "fixed";
    try {
      const PointNoiseScales s = mapper.EstimateNoiseScales();
      j["estimated_odometry_rotation_variance_scale"] = s.rotation_variance_scale;
      j["groups"] = GroupsJson(s.per_group);
      j["pooled"] = GroupsJson(s.pooled);
      j["iterations"] = s.per_group.iterations + s.pooled.iterations;
      j["converged"] = s.per_group.converged && s.pooled.converged;
      std::fprintf(stderr,
                   "[point_landmark_mapper %u] noise scales: odometry translation %.4g, odometry "
                   "rotation %.4g, landmarks %.4g; rotation / pooled translation %.4g (%s)\n",
                   robot, s.per_group.groups[0].scale, s.per_group.groups[1].scale,
                   s.per_group.groups[2].scale, s.rotation_variance_scale,
                   s.applied ? "applied" : "not applied");
    } catch (const Error& e) {
      std::fprintf(stderr, "[point_landmark_mapper %u] no noise estimate: %s\n", robot, e.what());
      j["error"] = e.what();
    }
    j["odometry_rotation_variance_scale"] = mapper.odometry_rotation_variance_scale();
    return j;
  }

  void Shutdown() override {
    if (!pending.empty())
      std::fprintf(stderr,
                   "[point_landmark_mapper %u] %zu keyframes from %llu on never completed: the "
                   "map ends before keyframe %llu\n",
                   robot, pending.size(), static_cast<unsigned long long>(pending.begin()->first),
                   static_cast<unsigned long long>(next_keyframe));
    // em/hard: the last keyframe and a full solve decide every sighting's landmark.
    mapper.Finish();
    // What a peer said it observed stays true: landmarks this robot saw after the peer's last
    // list was received join too.
    for (const auto& [peer, ids] : peer_ids)
      constraints[peer] = mapper.SameLandmarkConstraints(peer, ids);
    Json noise = EstimateNoise();
    PoseGraph g = mapper.Graph();
    size_t inter = 0;
    Json neighbours = Json::array();
    for (const auto& [peer, fs] : constraints) {
      for (const auto& f : fs) g.AddFactor(f);
      inter += fs.size();
      Json n;
      n["robot"] = peer;
      n["shared_landmarks"] = fs.size();
      n["lists_received"] = lists_received[peer];
      neighbours.push_back(std::move(n));
    }
    WriteG2o(g, out_dir + "/graph.g2o", G2oKeyFormat::kGtsamSymbol, static_cast<int>(robot));
    Json r;
    r["robot"] = robot;
    r["keyframes"] = mapper.num_keyframes();
    r["observations"] = mapper.num_observations();
    r["landmarks"] = mapper.landmarks().size();
    r["association"] = ToString(params.mapper.association);
    r["inter_robot_constraints"] = inter;
    r["noise_scales"] = std::move(noise);
    r["neighbours"] = std::move(neighbours);
    r["landmark_lists_sent"] = lists_sent;
    r["landmark_list_bytes_sent"] = map_writer.bytes_sent();
    r["rejected_samples"] = rejected;
    r["link_events"] = links.log();
    r["clock_ticks"] = clock.ticks();
    r["wall_time_s"] = std::chrono::duration<double>(Clock::now() - start).count();
    WriteJsonFile(r, out_dir + "/mission.json");
  }
};

}  // namespace
}  // namespace rendezvous::object_slam

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::object_slam::PointMapperComponent,
                              "point_landmark_mapper")
