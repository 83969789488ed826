// DDS adapter of the map export (see map_export_component.h): samples in, RobotMap's setters;
// at the end and on request RobotMap::Write. The policy is in RobotMap.
#include "rendezvous/map_export/map_export_component.h"

#include <rendezvous/msg/camera_infoPubSubTypes.h>
#include <rendezvous/msg/exportPubSubTypes.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>
#include <rendezvous/msg/teamPubSubTypes.h>

#include <cstdio>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>

#include "export_conversions.h"
#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/inbox.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/idl/camera_info_conversions.h"
#include "rendezvous/idl/graph_conversions.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/objects/catalogue.h"

namespace rendezvous::map_export {

using CloudType = msg::dds_::PointCloud_PubSubType;
using CameraType = msg::dds_::CameraInfo_PubSubType;
using GraphType = msg::dds_::LocalGraph_PubSubType;
using MapType = msg::dds_::ObjectMapUpdate_PubSubType;
using EstimateType = msg::dds_::TeamEstimate_PubSubType;
using RequestType = msg::dds_::ExportRequest_PubSubType;
using ReplyType = msg::dds_::ExportReply_PubSubType;

MapExportParams MapExportParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"catalogue", "resolution_m", "max_range_m", "max_points_per_keyframe",
                     "output_dir", "expect_optimizer"});
  MapExportParams p;
  p.catalogue = n.RequireString("catalogue");
  if (p.catalogue.empty())
    throw ConfigError(n.Where("catalogue"),
                      "must name the object catalogue (catalogue.yaml or its folder)");
  p.map = RobotMapParams::FromParams(n);
  p.output_dir = n.GetString("output_dir", p.output_dir);
  p.expect_optimizer = static_cast<int>(n.GetInt("expect_optimizer", p.expect_optimizer));
  if (p.expect_optimizer < 0 || p.expect_optimizer > 1)
    throw ConfigError(n.Where("expect_optimizer"), "must be 0 or 1");
  return p;
}

namespace {

std::vector<std::string> ClassNames(const std::string& path, const ParamNode& n) {
  try {
    std::vector<std::string> names;
    for (const auto& c : objects::ReadCatalogue(path).classes) names.push_back(c.name);
    return names;
  } catch (const Error& e) {  // the file's own field and line are in e.what()
    throw ConfigError(n.Where("catalogue"), e.what());
  }
}

}  // namespace

using dds::Inbox;

namespace {

class MapExportComponent : public Component {
 public:
  uint32_t robot;
  std::string out_dir;
  std::function<void()> wake;
  MapExportParams params;
  RobotMap map;
  std::mutex mutex;
  Inbox<msg::dds_::PointCloud_> clouds_in;
  Inbox<msg::dds_::CameraInfo_> cameras_in;
  Inbox<msg::dds_::LocalGraph_> graphs_in;
  Inbox<msg::dds_::ObjectMapUpdate_> own_in, theirs_in;
  Inbox<msg::dds_::TeamEstimate_> estimates_in;
  Inbox<msg::dds_::ExportRequest_> requests_in;
  dds::Writer<ReplyType> reply_writer;
  dds::Reader<CloudType> cloud_reader;
  dds::Reader<CameraType> camera_reader;
  dds::Reader<GraphType> graph_reader;
  dds::Reader<MapType> own_reader;
  dds::Reader<MapType> theirs_reader;
  dds::Reader<EstimateType> estimate_reader;
  dds::Reader<RequestType> request_reader;
  clock::ClockFollower clock;
  uint64_t stamp_ns = 0;  // the latest tick taken in
  size_t rejected = 0, exports = 0;
  bool final_written = false;
  std::optional<ExportResult> last;

  template <class Sample>
  void Push(Inbox<Sample>* box, const Sample& s) {
    box->Push(&mutex, s, wake);
  }

  explicit MapExportComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        wake(o.wake),
        params(MapExportParams::FromParams(o.params)),
        map(robot, ClassNames(params.catalogue, o.params), params.map),
        reply_writer(*o.participant, dds::kExportReplyTopic),
        cloud_reader(*o.participant, dds::kPointCloudTopic,
                     [this](const msg::dds_::PointCloud_& s) {
                       if (s.robot_id() == robot) Push(&clouds_in, s);
                     }),
        camera_reader(*o.participant, dds::kCameraInfoTopic,
                      [this](const msg::dds_::CameraInfo_& s) {
                        if (s.robot_id() == robot) Push(&cameras_in, s);
                      }),
        graph_reader(*o.participant, dds::kLocalGraphTopic,
                     [this](const msg::dds_::LocalGraph_& s) {
                       if (s.robot_id() == robot) Push(&graphs_in, s);
                     }),
        own_reader(*o.participant, dds::kOwnObjectsTopic,
                   [this](const msg::dds_::ObjectMapUpdate_& s) {
                     if (s.robot_id() == robot) Push(&own_in, s);
                   }),
        theirs_reader(*o.participant, dds::kObjectMapTopic,
                      [this](const msg::dds_::ObjectMapUpdate_& s) {
                        if (s.robot_id() != robot) Push(&theirs_in, s);
                      }),
        estimate_reader(*o.participant, dds::kTeamEstimateTopic,
                        [this](const msg::dds_::TeamEstimate_& s) {
                          if (s.robot_id() == robot) Push(&estimates_in, s);
                        }),
        request_reader(*o.participant, dds::kExportRequestTopic,
                       [this](const msg::dds_::ExportRequest_& s) {
                         if (s.robot_id() == robot) Push(&requests_in, s);
                       }),
        clock(*o.participant, robot, "map_export", {clock::ClockPhase::kSend}, o.wake) {
    out_dir = params.output_dir.empty() ? o.output_dir : params.output_dir;
  }

  void Reject(const std::string& why) {
    if (++rejected <= 20)
      std::fprintf(stderr, "[map_export %u] rejected a sample: %s\n", robot, why.c_str());
  }

  // Every input's writer is matched: nothing written once the clock runs is missed.
  bool Matched() const {
    return cloud_reader.matched_writers() >= 1 && camera_reader.matched_writers() >= 1 &&
           graph_reader.matched_writers() >= 1 && own_reader.matched_writers() >= 1 &&
           estimate_reader.matched_writers() >= static_cast<size_t>(params.expect_optimizer);
  }

  template <class Sample, class F>
  void Each(Inbox<Sample>* box, F&& f) {
    for (const auto& s : box->Take(&mutex)) {
      try {
        f(s);
      } catch (const std::exception& e) {
        Reject(e.what());
      }
    }
  }

  // Everything written in this tick's earlier phases (and before) is in the inboxes.
  void TakeInputs() {
    Each(&cameras_in, [&](const msg::dds_::CameraInfo_& s) {
      map.SetCameraExtrinsics(idl::CheckedCameraInfo(s, "CameraInfo_").T_robot_camera);
    });
    Each(&clouds_in, [&](const msg::dds_::PointCloud_& s) {
      map.AddCloud(s.keyframe(), static_cast<double>(s.stamp_ns()) * 1e-9, CloudFromIdl(s));
    });
    Each(&graphs_in,
         [&](const msg::dds_::LocalGraph_& s) { map.SetLocalGraph(idl::CheckedGraph(s)); });
    Each(&own_in, [&](const msg::dds_::ObjectMapUpdate_& s) {
      map.SetOwnObjects(ObjectsFromIdl(s, "own objects"));
    });
    Each(&theirs_in, [&](const msg::dds_::ObjectMapUpdate_& s) {
      map.SetReceivedObjects(s.robot_id(), ObjectsFromIdl(s, "ObjectMapUpdate_"));
    });
    Each(&estimates_in,
         [&](const msg::dds_::TeamEstimate_& s) { map.SetTeamEstimate(TeamEstimateFromIdl(s)); });
  }

  ExportResult Export(const std::string& why) {
    ExportResult r = map.Write(out_dir);
    const RobotMapStats s = map.Stats();
    const MapFrame f = map.Frame();
    Json j;
    j["robot"] = robot;
    j["t_s"] = static_cast<double>(stamp_ns) * 1e-9;
    j["reason"] = why;
    j["frame"] = f.team ? "team" : "odometry";
    j["frame_anchor"] = f.anchor;
    j["team_run"] = f.run;
    j["team"] = f.members;
    j["keyframes_posed"] = s.keyframes_posed;
    j["keyframes_team"] = s.keyframes_team;
    j["clouds"] = s.clouds;
    j["clouds_waiting"] = s.clouds_waiting;
    j["points_stored"] = s.points_stored;
    j["own_objects"] = s.own_objects;
    j["received_objects"] = s.received_objects;
    j["unplaced_objects"] = s.unplaced_objects;
    j["objects"] = r.objects;
    j["octomap"]["resolution_m"] = r.octomap.resolution_m;
    j["octomap"]["occupied_leaves"] = r.octomap.occupied_leaves;
    j["octomap"]["memory_bytes"] = r.octomap.memory_bytes;
    j["rejected_samples"] = rejected;
    r.files.push_back(out_dir + "/map_export.json");
    j["files"] = r.files;
    WriteJsonFile(j, out_dir + "/map_export.json");
    ++exports;
    std::fprintf(stderr, "[map_export %u] t = %.2f s (%s): wrote", robot,
                 static_cast<double>(stamp_ns) * 1e-9, why.c_str());
    for (const auto& file : r.files) std::fprintf(stderr, " %s", file.c_str());
    std::fprintf(stderr, " (%zu occupied leaves, %zu objects, %s frame of robot %u)\n",
                 r.octomap.occupied_leaves, r.objects, f.team ? "team" : "odometry", f.anchor);
    last = r;
    return r;
  }

  void ServeRequests() {
    for (const auto& q : requests_in.Take(&mutex)) {
      msg::dds_::ExportReply_ reply;
      try {
        const ExportResult r = Export("request " + std::to_string(q.request()));
        reply = ToIdl(robot, q.request(), stamp_ns, &r,
                      std::to_string(r.octomap.occupied_leaves) + " occupied leaves, " +
                          std::to_string(r.objects) + " objects");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "[map_export %u] request %u failed: %s\n", robot, q.request(),
                     e.what());
        reply = ToIdl(robot, q.request(), stamp_ns, nullptr, e.what());
      }
      if (!reply_writer.Write(reply))
        std::fprintf(stderr, "[map_export %u] DDS refused the reply to request %u\n", robot,
                     q.request());
    }
  }

  void Spin() override {
    if (const auto tick = clock.PendingWhenReady([this] { return Matched(); })) {
      stamp_ns = tick->stamp_ns;
      TakeInputs();
      if (tick->step == tick->last_step) {
        Export("end of the mission");
        final_written = true;
      }
      clock.Ack(*tick);
    }
    ServeRequests();
  }

  bool Done() const override { return clock.finished(); }

  std::string Status() const override {
    const RobotMapStats s = map.Stats();
    char line[240];
    std::snprintf(line, sizeof(line),
                  "map_export robot %u: t = %.2f s, %zu keyframes posed, %zu clouds (%zu points), "
                  "%zu own and %zu received "
                  "objects, %zu exports, %zu rejected samples",
                  robot, clock.now_s(), s.keyframes_posed, s.clouds, s.points_stored, s.own_objects,
                  s.received_objects, exports, rejected);
    return line;
  }

  void Shutdown() override {
    // A mission cut short still leaves its map.
    if (!final_written) Export("shutdown before the end of the mission");
  }
};

}  // namespace

}  // namespace rendezvous::map_export

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::map_export::MapExportComponent, "map_export")
