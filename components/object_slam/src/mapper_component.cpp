// The object mapper component: takes one robot's camera (rt/rendezvous/camera_info), keyframes,
// depth clouds and detections from the robot's own DDS domain (published by the sim_frontend
// component, or any front-end; keyframes wait until a valid camera arrived), turns detections
// into pose-object factors by aligning the class models of the object catalogue (param
// `catalogue`: catalogue.yaml or its folder, objects::ReadCatalogue) with objects_core, keeps
// the robot's landmark map, and during rendezvous exchanges object lists (never point clouds)
// over the radio; the lower id of each pair aligns the two lists and sends the resulting
// inter-robot constraints to the other. With `exchange: local_maps` it sends local maps
// instead (rt/rendezvous/local_map: its last keyframes and the objects measured there, in
// samples of at most 1400 bytes; Lazaro et al. IROS 2013 Sec. IV-B), and the lower id of each
// pair aligns them robustly through a pool of candidate edges (local_maps.h): the accepted
// candidates are pose-pose inter-robot constraints.
// With each graph (rt/rendezvous/local_graph) it writes its own objects
// (rt/rendezvous/own_objects, robot domain only) for the map export.
// `mapper.association` (nearest | em | hard) says how measurements find their landmark
// (LandmarkMapper; em / hard through SemanticSlam over every detection's box and depth).
// At the end of the mission it writes graph.g2o (own graph plus inter-robot constraints),
// objects.json, mission.json and associations.json (each detection's landmark) into its output
// folder.
#include <rendezvous/msg/camera_infoPubSubTypes.h>
#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/link_statusPubSubTypes.h>
#include <rendezvous/msg/local_mapPubSubTypes.h>
#include <rendezvous/msg/loop_closurePubSubTypes.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>
#include <rendezvous/msg/teamPubSubTypes.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "object_conversions.h"
#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/idl/camera_info_conversions.h"
#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/idl/graph_conversions.h"
#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pixel_box.h"
#include "rendezvous/object_slam/landmark_mapper.h"
#include "rendezvous/object_slam/local_map_messages.h"
#include "rendezvous/object_slam/local_maps.h"
#include "rendezvous/object_slam/map_alignment.h"
#include "rendezvous/objects/catalogue.h"
#include "rendezvous/objects/model_alignment.h"
#include "rendezvous/objects/segmentation.h"
#include "rendezvous/radio/link_events.h"

namespace rendezvous::object_slam {

using CameraType = msg::dds_::CameraInfo_PubSubType;
using MapType = msg::dds_::ObjectMapUpdate_PubSubType;
using ClosureType = msg::dds_::LoopClosures_PubSubType;
using KeyframeType = msg::dds_::Keyframe_PubSubType;
using CloudType = msg::dds_::PointCloud_PubSubType;
using DetectionType = msg::dds_::ObjectDetection_PubSubType;
using LinkType = msg::dds_::LinkStatus_PubSubType;
using GraphType = msg::dds_::LocalGraph_PubSubType;
using LocalMapType = msg::dds_::LocalMap_PubSubType;
using Clock = std::chrono::steady_clock;

namespace {

struct Params {
  std::string catalogue_path;          ///< `catalogue`: catalogue.yaml or its folder (required)
  objects::ObjectCatalogue catalogue;  ///< read from catalogue_path
  MapperParams mapper;
  MapAlignmentParams alignment;
  int optimize_every = 20;      ///< keyframes between local optimisations
  double share_period_s = 2.0;  ///< clock seconds between object lists while a link is up
  int expect_readers = 1;       ///< readers of the object lists and loop closures (the radio)
  int expect_optimizer = 0;     ///< readers of the local graph (1 with a team_optimizer)
  bool share_objects =
      true;  ///< false: send no object lists (the point-cloud baseline, cloud_exchange)
  /// `exchange`: object_lists (whole object maps, AlignObjectMaps) or local_maps (the last
  /// keyframes and their measurements, LocalMapMatcher).
  bool local_maps = false;
  LocalMapExchangeParams local_map;  ///< `local_maps` section

  static Params FromParams(const ParamNode& n) {
    n.RequireOnlyKeys({"catalogue", "mapper", "alignment", "optimize_every", "share_period_s",
                       "expect_readers", "expect_optimizer", "share_objects", "exchange",
                       "local_maps"});
    Params p;
    p.catalogue_path = n.RequireString("catalogue");
    if (p.catalogue_path.empty()) {
      throw ConfigError(n.Where("catalogue"),
                        "must name the object catalogue (catalogue.yaml or its folder)");
    }
    try {
      p.catalogue = objects::ReadCatalogue(p.catalogue_path);
    } catch (const Error& e) {  // the file's own field and line are in e.what()
      throw ConfigError(n.Where("catalogue"), e.what());
    }
    p.mapper = MapperParams::FromParams(n.Section("mapper"));
    p.alignment = MapAlignmentParams::FromParams(n.Section("alignment"));
    p.optimize_every = static_cast<int>(n.GetInt("optimize_every", p.optimize_every));
    p.share_period_s = n.GetDouble("share_period_s", p.share_period_s);
    p.expect_readers = static_cast<int>(n.GetInt("expect_readers", p.expect_readers));
    p.expect_optimizer = static_cast<int>(n.GetInt("expect_optimizer", p.expect_optimizer));
    if (p.expect_optimizer < 0) throw ConfigError(n.Where("expect_optimizer"), "must be >= 0");
    p.share_objects = n.GetBool("share_objects", p.share_objects);
    const std::string exchange = n.GetString("exchange", "object_lists");
    if (exchange != "object_lists" && exchange != "local_maps")
      throw ConfigError(n.Where("exchange"),
                        "'" + exchange + "' is not object_lists or local_maps");
    p.local_maps = exchange == "local_maps";
    p.local_map = LocalMapExchangeParams::FromParams(n.Section("local_maps"));
    if (p.expect_readers < 0) throw ConfigError(n.Where("expect_readers"), "must be >= 0");
    if (p.optimize_every < 1) throw ConfigError(n.Where("optimize_every"), "must be >= 1");
    if (!(p.share_period_s > 0)) throw ConfigError(n.Where("share_period_s"), "must be > 0");
    return p;
  }
};

std::vector<ObjectClassInfo> ClassInfos(const objects::ObjectCatalogue& catalogue) {
  std::vector<ObjectClassInfo> out;
  for (const auto& c : catalogue.classes)
    out.push_back({c.name, c.extent, YawSymmetry{c.yaw_symmetry_order}});
  return out;
}

// ---- The front-end's samples, checked (they come from another component, maybe another
// process): every check throws rendezvous::Error naming the sample and the field.

// Keyframes buffered ahead of the next one to process; samples further ahead are refused.
constexpr uint64_t kMaxKeyframesAhead = 2000;
// Detections one keyframe may announce.
constexpr uint32_t kMaxDetectionsPerKeyframe = 10000;

struct FrontendKeyframe {
  double stamp_s = 0.0;
  Pose3 T_prev_this;                      // odometry; identity at keyframe 0
  Matrix6 information = Matrix6::Zero();  // of T_prev_this; zero at keyframe 0
  uint32_t num_detections = 0;
};

struct FrontendDetection {
  uint32_t class_id = 0;
  double score = 0.0;
  PixelBox box;
  double surface_depth_m = 0.0;  // the front-end's position z (mean depth of the box's points)
};

// What the mapper knows about its sensors (the catalogue, then the camera once it arrived), to
// check samples against.
struct SensorLimits {
  size_t max_points = 0;                 // pixels of the depth camera
  double width = 0, height = 0;          // image size, pixels
  std::vector<std::string> class_names;  // the catalogue, by class id
};

bool AllFinite(const double* v, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

FrontendKeyframe KeyframeFromIdl(const msg::dds_::Keyframe_& m) {
  const std::string where = "Keyframe_ " + std::to_string(m.index());
  FrontendKeyframe k;
  k.stamp_s = static_cast<double>(m.stamp_ns()) * 1e-9;
  idl::CheckedPose(m.pose(), where + ": pose");
  k.T_prev_this = idl::CheckedPose(m.odometry(), where + ": odometry");
  // Keyframe 0 starts the odometry frame: no motion, no information.
  k.information =
      idl::CheckedUpperTriangle(m.information(), where + ": information", m.index() > 0);
  if (m.num_detections() > kMaxDetectionsPerKeyframe) {
    throw Error(where + ": num_detections " + std::to_string(m.num_detections()) + " is above " +
                std::to_string(kMaxDetectionsPerKeyframe));
  }
  k.num_detections = m.num_detections();
  return k;
}

std::vector<Eigen::Vector3f> CloudFromIdl(const msg::dds_::PointCloud_& m,
                                          const SensorLimits& limits) {
  const std::string where = "PointCloud_ " + std::to_string(m.keyframe());
  const auto& xyz = m.xyz();
  if (xyz.size() % 3 != 0)
    throw Error(where + ": xyz has " + std::to_string(xyz.size()) + " floats, not 3 per point");
  const size_t n = xyz.size() / 3;
  if (n > limits.max_points) {
    throw Error(where + ": " + std::to_string(n) + " points, more than the camera's " +
                std::to_string(limits.max_points) + " pixels");
  }
  std::vector<Eigen::Vector3f> points(n);
  for (size_t i = 0; i < n; ++i) {
    points[i] = Eigen::Vector3f(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    if (!points[i].allFinite())
      throw Error(where + ": xyz: point " + std::to_string(i) + " is not finite");
  }
  return points;
}

FrontendDetection DetectionFromIdl(const msg::dds_::ObjectDetection_& m,
                                   const SensorLimits& limits) {
  const std::string where = "ObjectDetection_ of keyframe " + std::to_string(m.keyframe());
  if (m.class_id() >= limits.class_names.size()) {
    throw Error(where + ": class_id: unknown class " + std::to_string(m.class_id()));
  }
  if (m.class_name() != limits.class_names[m.class_id()]) {
    throw Error(where + ": class_name '" + m.class_name() + "' is not class " +
                std::to_string(m.class_id()) + " ('" + limits.class_names[m.class_id()] + "')");
  }
  if (!(m.score() >= 0.0f && m.score() <= 1.0f))
    throw Error(where + ": score " + std::to_string(m.score()) + " is not in [0, 1]");
  const auto& b = m.box();
  if (!AllFinite(b.data(), 4) || !(b[0] >= 0 && b[0] < b[2] && b[2] <= limits.width && b[1] >= 0 &&
                                   b[1] < b[3] && b[3] <= limits.height)) {
    throw Error(where + ": box is not a non-empty box inside the " +
                std::to_string(static_cast<int>(limits.width)) + " x " +
                std::to_string(static_cast<int>(limits.height)) + " image");
  }
  if (!AllFinite(m.position().data(), 3)) throw Error(where + ": position: non-finite value");
  const auto& c = m.covariance();
  if (!AllFinite(c.data(), 6) || c[0] < 0 || c[3] < 0 || c[5] < 0)
    throw Error(where + ": covariance: not a covariance");
  FrontendDetection d;
  d.class_id = m.class_id();
  d.score = m.score();
  d.box = {b[0], b[1], b[2], b[3]};
  d.surface_depth_m = m.position()[2];
  return d;
}

// One keyframe's samples as they come in. Complete once the Keyframe_, the cloud and
// num_detections detections are in; a cloud or detection refused by the checks counts as in
// (the keyframe goes on without it) so that one bad sample does not stall the robot's map.
struct PendingKeyframe {
  std::optional<FrontendKeyframe> keyframe;
  std::optional<std::vector<Eigen::Vector3f>> points;
  bool cloud_refused = false;
  std::vector<FrontendDetection> detections;
  size_t detections_refused = 0;

  bool Complete() const {
    return keyframe && (points || cloud_refused) &&
           detections.size() + detections_refused >= keyframe->num_detections;
  }
};

}  // namespace

namespace {

class MapperComponent : public Component {
 public:
  uint32_t robot;
  std::string out_dir;
  std::function<void()> wake;
  Params params;
  // A priori knowledge: the object catalogue (classes, sizes, symmetry, model clouds). The
  // camera (image size, intrinsics, T_robot_camera), keyframes, clouds and detections come from
  // the front-end over DDS; who is in range from the radio's link events.
  objects::ObjectCatalogue catalogue;
  std::optional<CameraInfo> camera;      // none until the front-end's first valid CameraInfo_
  msg::dds_::CameraInfo_ camera_sample;  // that sample, to tell repeats from changes
  SensorLimits limits;
  std::vector<ObjectClassInfo> classes;
  std::vector<YawSymmetry> symmetry;
  LandmarkMapper mapper;
  dds::Writer<MapType> map_writer;
  dds::Writer<ClosureType> closure_writer;
  dds::Writer<GraphType> graph_writer;  // to this robot's team optimizer
  dds::Writer<MapType> own_writer;      // own objects with each graph, to this robot's map export
  std::unique_ptr<dds::Writer<LocalMapType>> local_map_writer;  // with params.local_maps
  uint32_t graph_version = 0;
  bool graph_changed = false;  // since the last LocalGraph_
  std::mutex mutex;
  std::deque<msg::dds_::CameraInfo_> cameras_in;
  std::deque<msg::dds_::ObjectMapUpdate_> maps_in;
  std::deque<msg::dds_::LoopClosures_> closures_in;
  std::deque<msg::dds_::Keyframe_> keyframes_in;
  std::deque<msg::dds_::PointCloud_> clouds_in;
  std::deque<msg::dds_::ObjectDetection_> detections_in;
  std::deque<msg::dds_::LinkStatus_> links_in;
  std::deque<msg::dds_::LocalMap_> local_maps_in;
  Clock::time_point start = Clock::now();
  dds::Reader<CameraType> camera_reader;
  dds::Reader<MapType> map_reader;
  dds::Reader<ClosureType> closure_reader;
  dds::Reader<KeyframeType> keyframe_reader;
  dds::Reader<CloudType> cloud_reader;
  dds::Reader<DetectionType> detection_reader;
  dds::Reader<LinkType> link_reader;
  std::unique_ptr<dds::Reader<LocalMapType>> local_map_reader;
  clock::ClockFollower clock;
  radio::LinkEvents links;  // who is in range (the radio's link events), who has our list
  std::map<uint64_t, PendingKeyframe> pending;  // by keyframe index, all >= next_keyframe
  uint64_t next_keyframe = 0;
  double last_share_s = -1e9;
  std::vector<SharedObject> last_sent;  // the last object list this robot sent
  std::map<uint32_t, std::vector<SharedObject>> latest_theirs;      // other robots' latest lists
  std::map<uint32_t, std::vector<RelativePoseFactor>> constraints;  // by the other robot
  std::map<uint32_t, int> alignments_accepted, alignments_rejected;
  // Local maps (params.local_maps): what was sent, the peers' latest maps, one pool per peer.
  uint32_t local_map_version = 0;
  size_t local_map_keyframes_sent = 0;  // keyframes the robot had when it last sent one
  size_t local_maps_sent = 0, local_map_samples_sent = 0, max_local_map_sample_bytes = 0;
  double local_align_ms = 0.0;
  std::map<uint32_t, LocalMapAssembler> local_assemblers;
  std::map<uint32_t, SensedLocalMap> latest_local;
  std::map<uint32_t, std::unique_ptr<LocalMapMatcher>> matchers;
  uint64_t cloud_bytes = 0, cloud_points = 0;
  size_t detections = 0, aligned = 0, rejected_alignments = 0, rejected_samples = 0;
  size_t maps_sent = 0;
  double align_ms = 0.0;
  // Local optimisations: how many, how many did not converge, and the last one's summary.
  size_t optimizations = 0, optimizations_not_converged = 0;
  optimizer::Summary last_optimization;
  bool finished = false;

  explicit MapperComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        out_dir(o.output_dir),
        wake(o.wake),
        params(Params::FromParams(o.params)),
        catalogue(std::move(params.catalogue)),
        classes(ClassInfos(catalogue)),
        mapper(robot, classes, params.mapper),
        map_writer(*o.participant, dds::kObjectMapTopic),
        closure_writer(*o.participant, dds::kLoopClosuresTopic),
        graph_writer(*o.participant, dds::kLocalGraphTopic),
        own_writer(*o.participant, dds::kOwnObjectsTopic),
        camera_reader(*o.participant, dds::kCameraInfoTopic,
                      [this](const msg::dds_::CameraInfo_& s) { Queue(s, &cameras_in); }),
        map_reader(*o.participant, dds::kObjectMapTopic,
                   [this](const msg::dds_::ObjectMapUpdate_& s) {
                     if (s.robot_id() == robot) return;
                     std::lock_guard<std::mutex> lock(mutex);
                     maps_in.push_back(s);
                     if (wake) wake();
                   }),
        closure_reader(*o.participant, dds::kLoopClosuresTopic,
                       [this](const msg::dds_::LoopClosures_& s) {
                         if (s.to_robot() != robot || s.robot_id() == robot) return;
                         std::lock_guard<std::mutex> lock(mutex);
                         closures_in.push_back(s);
                         if (wake) wake();
                       }),
        keyframe_reader(*o.participant, dds::kKeyframesTopic,
                        [this](const msg::dds_::Keyframe_& s) { Queue(s, &keyframes_in); }),
        cloud_reader(*o.participant, dds::kPointCloudTopic,
                     [this](const msg::dds_::PointCloud_& s) { Queue(s, &clouds_in); }),
        detection_reader(
            *o.participant, dds::kDetectionsTopic,
            [this](const msg::dds_::ObjectDetection_& s) { Queue(s, &detections_in); }),
        link_reader(*o.participant, dds::kLinkStatusTopic,
                    [this](const msg::dds_::LinkStatus_& s) { Queue(s, &links_in); }),
        clock(*o.participant, robot, "object_mapper", {clock::ClockPhase::kMap}, o.wake),
        links(robot) {
    for (const auto& c : classes) {
      symmetry.push_back(c.symmetry);
      limits.class_names.push_back(c.name);
    }
    if (params.local_maps) {
      local_map_writer =
          std::make_unique<dds::Writer<LocalMapType>>(*o.participant, dds::kLocalMapTopic);
      local_map_reader = std::make_unique<dds::Reader<LocalMapType>>(
          *o.participant, dds::kLocalMapTopic, [this](const msg::dds_::LocalMap_& s) {
            if (s.robot_id() == robot) return;
            Queue(s, &local_maps_in);
          });
    }
  }

  // The lower id of a pair aligns its local map with the peer's latest (LocalMapMatcher) and
  // sends the accepted edges, as with object lists.
  void AlignLocal(uint32_t other, const SensedLocalMap& mine) {
    std::unique_ptr<LocalMapMatcher>& m = matchers[other];
    if (!m) m = std::make_unique<LocalMapMatcher>(robot, other, symmetry, params.local_map);
    const auto t0 = Clock::now();
    const LocalMapMatcher::Update u = m->Align(mine, latest_local.at(other));
    local_align_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    const auto& al = u.pool.alignment;
    if (al.termination != optimizer::LocalMapAlignmentTermination::kNoCandidates)
      ++(u.accepted ? alignments_accepted : alignments_rejected)[other];
    std::fprintf(stderr,
                 "[object_mapper %u] local map of robot %u: %zu new candidates, %zu evaluated, "
                 "%s (%zu inliers on %zu objects%s%s), %zu edges\n",
                 robot, other, u.added, u.pool.inliers.size() + u.pool.outliers.size(),
                 u.accepted ? "aligned" : "not aligned", u.pool.inliers.size(), u.objects,
                 al.message.empty() ? "" : "; ", al.message.c_str(), m->edges().size());
    if (!u.edges_changed) return;
    constraints[other] = m->edges();
    closure_writer.Write(ToIdl(robot, other, constraints[other]));
    graph_changed = true;
  }

  // While a link is up, every share period: the local map again once half of its keyframes
  // are new (or a robot came into range that has not had it).
  void ShareLocalMap(double t, uint64_t stamp_ns) {
    if (!links.AnyInRange() || t - last_share_s < params.share_period_s - 1e-9) return;
    last_share_s = t;
    const size_t n = mapper.num_keyframes();
    const size_t half = static_cast<size_t>(std::max(1, params.local_map.nodes / 2));
    const bool fresh = n >= local_map_keyframes_sent + half;
    if (n == 0 || (!fresh && !links.SomeoneNew())) return;
    const SensedLocalMap mine = LastNodes(mapper, params.local_map.nodes);
    const std::vector<LocalMapPart> parts = SplitLocalMap(mine, ++local_map_version, stamp_ns);
    for (const LocalMapPart& p : parts) {
      if (!local_map_writer->Write(ToIdl(p)))
        throw Error("object_mapper " + std::to_string(robot) + ": DDS refused a local map");
      max_local_map_sample_bytes = std::max(max_local_map_sample_bytes, EncodedSize(p));
    }
    ++local_maps_sent;
    local_map_samples_sent += parts.size();
    local_map_keyframes_sent = n;
    links.ToldAll();
    std::fprintf(stderr,
                 "[object_mapper %u] t = %.1f s: sent a local map (%zu keyframes, %zu "
                 "measurements, %zu samples) to the robots in range\n",
                 robot, t, mine.map.nodes.size(), mine.objects.size(), parts.size());
    if (!fresh) return;
    for (const auto& [other, theirs] : latest_local) {
      if (robot < other && links.in_range().count(other)) AlignLocal(other, mine);
    }
  }

  void ReceiveLocalMaps() {
    std::deque<msg::dds_::LocalMap_> in;
    {
      std::lock_guard<std::mutex> lock(mutex);
      in.swap(local_maps_in);
    }
    for (const auto& m : in) {
      try {
        const uint32_t other = m.robot_id();
        std::optional<SensedLocalMap> full =
            local_assemblers[other].Add(FromIdl(m, classes.size()));
        if (!full) continue;
        latest_local[other] = std::move(*full);
        if (robot < other) AlignLocal(other, LastNodes(mapper, params.local_map.nodes));
      } catch (const std::exception& e) {
        Reject(e.what());
      }
    }
  }

  // An object list is worth sending again only when it says something new: another set of
  // objects, or an object that moved (local optimisation) by more than a few centimetres.
  static bool Changed(const std::vector<SharedObject>& a, const std::vector<SharedObject>& b) {
    if (a.size() != b.size()) return true;
    for (size_t i = 0; i < a.size(); ++i) {
      if (a[i].index != b[i].index || (a[i].T_odom_object.t - b[i].T_odom_object.t).norm() > 0.05 ||
          (a[i].T_odom_object.R - b[i].T_odom_object.R).norm() > 0.05) {
        return true;
      }
    }
    return false;
  }

  // The lower id of a pair aligns both robots' object lists and sends the constraints.
  void Align(uint32_t other) {
    const std::vector<SharedObject>& theirs = latest_theirs.at(other);
    const std::vector<SharedObject> mine = OwnObjects();
    const MapAlignmentSummary al = AlignObjectMaps(mine, theirs, symmetry, params.alignment);
    if (al.termination != MapAlignmentTermination::kAligned) {
      ++alignments_rejected[other];
      std::fprintf(stderr, "[object_mapper %u] objects of robot %u: no alignment (%s)\n", robot,
                   other, al.message.c_str());
      return;
    }
    std::fprintf(stderr, "[object_mapper %u] objects of robot %u: aligned, %zu shared objects\n",
                 robot, other, al.inliers.size());
    ++alignments_accepted[other];
    constraints[other] =
        ObjectConstraints(robot, mine, other, theirs, al, symmetry, params.alignment);
    closure_writer.Write(ToIdl(robot, other, constraints[other]));
    graph_changed = true;
  }

  template <class Sample>
  void Queue(const Sample& s, std::deque<Sample>* queue) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      queue->push_back(s);
    }
    if (wake) wake();
  }

  void Reject(const std::string& why) {
    constexpr size_t kShown = 20;
    ++rejected_samples;
    if (rejected_samples <= kShown)
      std::fprintf(stderr, "[object_mapper %u] rejected a sample: %s\n", robot, why.c_str());
    if (rejected_samples == kShown)
      std::fprintf(stderr, "[object_mapper %u] further rejections not shown\n", robot);
  }

  // The buffer slot of a front-end sample of keyframe `index` from `sender`, or null (and the
  // sample rejected) when it is not this robot's or not a keyframe still to come.
  PendingKeyframe* Slot(const char* type, uint32_t sender, uint64_t index) {
    const std::string what = std::string(type) + " " + std::to_string(index);
    if (sender != robot) {
      Reject(what + ": from robot " + std::to_string(sender) + " on robot " +
             std::to_string(robot) + "'s domain");
      return nullptr;
    }
    if (index < next_keyframe) {
      Reject(what + ": keyframe already processed (duplicate or out of order; next is " +
             std::to_string(next_keyframe) + ")");
      return nullptr;
    }
    if (index - next_keyframe >= kMaxKeyframesAhead) {
      Reject(what + ": more than " + std::to_string(kMaxKeyframesAhead) +
             " keyframes ahead of keyframe " + std::to_string(next_keyframe));
      return nullptr;
    }
    return &pending[index];
  }

  // Drops detections beyond the announced number (the first ones in stay).
  void TrimDetections(uint64_t index, PendingKeyframe* p) {
    while (p->keyframe &&
           p->detections.size() + p->detections_refused > p->keyframe->num_detections) {
      if (p->detections_refused > 0) {
        --p->detections_refused;
      } else {
        p->detections.pop_back();
      }
      Reject("ObjectDetection_ of keyframe " + std::to_string(index) +
             ": more detections than Keyframe_.num_detections " +
             std::to_string(p->keyframe->num_detections));
    }
  }

  // The front-end's camera: the first valid CameraInfo_ of this robot sets the image size and
  // intrinsics the other samples are checked against; identical repeats are expected.
  void TakeCameraInfo() {
    std::deque<msg::dds_::CameraInfo_> in;
    {
      std::lock_guard<std::mutex> lock(mutex);
      in.swap(cameras_in);
    }
    for (const auto& m : in) {
      if (m.robot_id() != robot) {
        Reject("CameraInfo_: from robot " + std::to_string(m.robot_id()) + " on robot " +
               std::to_string(robot) + "'s domain");
        continue;
      }
      if (camera) {
        if (!(m == camera_sample))
          Reject("CameraInfo_: differs from the camera received first (kept that one)");
        continue;
      }
      try {
        CameraInfo c = idl::CheckedCameraInfo(m, "CameraInfo_");
        // Segmentation projects the cloud through K alone: boxes must be in undistorted pixels.
        if (c.HasDistortion())
          throw Error(
              "CameraInfo_.d: distortion is not supported (the mapper needs rectified images)");
        limits.max_points = static_cast<size_t>(c.width) * static_cast<size_t>(c.height);
        limits.width = c.width;
        limits.height = c.height;
        mapper.SetCamera(c);  // em / hard: SemanticSlam projects the boxes through it
        camera = std::move(c);
        camera_sample = m;
      } catch (const std::exception& e) {
        Reject(e.what());
      }
    }
  }

  // Moves the front-end's samples into the keyframe buffer, checking each.
  void TakeFrontendSamples() {
    std::deque<msg::dds_::Keyframe_> kfs;
    std::deque<msg::dds_::PointCloud_> pcs;
    std::deque<msg::dds_::ObjectDetection_> dets;
    {
      std::lock_guard<std::mutex> lock(mutex);
      kfs.swap(keyframes_in);
      pcs.swap(clouds_in);
      dets.swap(detections_in);
    }
    for (const auto& m : pcs) {
      PendingKeyframe* p = Slot("PointCloud_", m.robot_id(), m.keyframe());
      if (!p) continue;
      if (p->points || p->cloud_refused) {
        Reject("PointCloud_ " + std::to_string(m.keyframe()) + ": duplicate");
        continue;
      }
      try {
        p->points = CloudFromIdl(m, limits);
      } catch (const std::exception& e) {
        p->cloud_refused = true;
        Reject(e.what());
      }
    }
    for (const auto& m : dets) {
      PendingKeyframe* p = Slot("ObjectDetection_ of keyframe", m.robot_id(), m.keyframe());
      if (!p) continue;
      try {
        p->detections.push_back(DetectionFromIdl(m, limits));
      } catch (const std::exception& e) {
        ++p->detections_refused;
        Reject(e.what());
      }
      TrimDetections(m.keyframe(), p);
    }
    for (const auto& m : kfs) {
      PendingKeyframe* p = Slot("Keyframe_", m.robot_id(), m.index());
      if (!p) continue;
      if (p->keyframe) {
        Reject("Keyframe_ " + std::to_string(m.index()) + ": duplicate");
        continue;
      }
      try {
        p->keyframe = KeyframeFromIdl(m);
      } catch (const std::exception& e) {
        // Without its odometry the keyframe cannot join the chain: the map stops before it.
        Reject(e.what());
      }
      TrimDetections(m.index(), p);
    }
  }

  void ProcessKeyframe(uint64_t k, const PendingKeyframe& in) {
    const FrontendKeyframe& kf = *in.keyframe;
    static const std::vector<Eigen::Vector3f> kNoPoints;
    const std::vector<Eigen::Vector3f>& points = in.points ? *in.points : kNoPoints;
    mapper.AddKeyframe(k, kf.T_prev_this, kf.information);
    // The clouds themselves go to map_export on rt/rendezvous/point_cloud; here only their size.
    const uint32_t n = static_cast<uint32_t>(points.size());
    cloud_bytes += n * 3 * sizeof(float);
    cloud_points += n;

    const Pose3& T_robot_camera = camera->T_robot_camera;
    objects::SegmentParams sp;
    sp.up_camera = T_robot_camera.R.transpose() * Eigen::Vector3d::UnitZ();
    for (const FrontendDetection& d : in.detections) {
      ++detections;
      // Every detection, aligned or not, is a box for em / hard association.
      BoxDetection box;
      box.class_id = d.class_id;
      box.score = d.score;
      box.box = d.box;
      box.surface_depth_m =
          d.surface_depth_m > 0 ? d.surface_depth_m : std::numeric_limits<double>::quiet_NaN();
      const size_t slot = mapper.AddDetection(k, box);
      const auto t0 = Clock::now();
      const objects::Segment seg = objects::SegmentDetection(points, d.box, *camera, sp);
      if (seg.termination != objects::SegmentationTermination::kSegmented) {
        ++rejected_alignments;
        continue;
      }
      std::vector<Eigen::Vector3f> pts;
      pts.reserve(seg.indices.size());
      for (int i : seg.indices) pts.push_back(points[i]);
      // Objects stand upright on the floor: the guess has the robot's axes (z up) at the
      // segment's centroid; AlignModel puts the model's visible side there and tries yaws.
      const objects::CatalogueClass& cls = catalogue.classes[d.class_id];
      objects::InitialGuess guess;
      guess.T_scene_model = Pose3(T_robot_camera.R.transpose(), seg.centroid_camera);
      // The robot and the objects stand on the floor: z = 0 of the robot frame.
      const Pose3 T_camera_robot = T_robot_camera.Inverse();
      const Eigen::Vector3d up = T_camera_robot.R.col(2);
      guess.support_plane_scene =
          Eigen::Vector4d(up.x(), up.y(), up.z(), -up.dot(T_camera_robot.t));
      objects::ModelAlignmentParams ap;
      ap.use_global = false;  // the upright guess and yaw hypotheses suffice here
      ap.max_scene_points = 600;
      ap.method = objects::ModelAlignmentMethod::kUpright;  // 4-DoF, ambiguity-checked
      ap.yaw_symmetry_order = cls.yaw_symmetry_order;
      const objects::ModelAlignmentSummary al =
          objects::AlignModel(cls.model_points, pts, ap, guess);
      align_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      if (al.termination != objects::ModelAlignmentTermination::kAligned) {
        ++rejected_alignments;
        continue;
      }
      ++aligned;
      ObjectObservation obs;
      obs.keyframe = k;
      obs.class_id = d.class_id;
      obs.T_robot_object = T_robot_camera * al.T_scene_model;
      obs.information = al.information;
      obs.score = d.score;
      obs.detection = slot;
      mapper.AddObservation(obs);
    }
    if ((k + 1) % static_cast<uint64_t>(params.optimize_every) == 0) Optimize();
  }

  // One local optimisation, kept and logged in one line.
  void Optimize() {
    last_optimization = mapper.Optimize();
    const optimizer::Summary& s = last_optimization;
    ++optimizations;
    if (!s.converged()) ++optimizations_not_converged;
    std::fprintf(stderr,
                 "[object_mapper %u] local optimisation over %zu keyframes: %s after %d "
                 "iterations, cost %.6g -> %.6g, %.3f s (%s)\n",
                 robot, mapper.num_keyframes(), optimizer::ToString(s.termination).c_str(),
                 s.iterations, s.initial_cost, s.final_cost, s.wall_time_s, s.message.c_str());
    graph_changed = true;
  }

  // Whether an inter-robot constraint still names one of this robot's confirmed landmarks at
  // its end on this robot (em / hard: a landmark can vanish when associations change).
  bool OwnEndExists(const RelativePoseFactor& f, const PoseGraph& own) const {
    for (const Key& k : {f.from, f.to}) {
      if (k.robot_id == robot && !own.HasVariable(k)) return false;
    }
    return true;
  }

  // The robot's graph with the inter-robot constraints (other robots' objects as variables).
  PoseGraph TeamGraph() const {
    PoseGraph g = mapper.Graph();
    const PoseGraph own = g;
    for (const auto& [other, fs] : constraints) {
      for (const auto& f : fs) {
        if (!OwnEndExists(f, own)) continue;
        g.EnsureVariable(f.from);
        g.EnsureVariable(f.to);
        g.AddFactor(f);
      }
    }
    return g;
  }

  std::vector<SharedObject> OwnObjects() const {
    std::vector<SharedObject> out;
    for (const auto& l : mapper.ConfirmedLandmarks()) {
      out.push_back(
          {l.index, l.class_id, l.T_odom_object, l.covariance, classes[l.class_id].extent});
    }
    return out;
  }

  void Receive() {
    std::deque<msg::dds_::ObjectMapUpdate_> maps;
    std::deque<msg::dds_::LoopClosures_> closures;
    {
      std::lock_guard<std::mutex> lock(mutex);
      maps.swap(maps_in);
      closures.swap(closures_in);
    }
    for (const auto& m : maps) {
      try {
        const uint32_t other = m.robot_id();
        latest_theirs[other] = FromIdl(m, classes.size());
        if (robot < other) Align(other);
      } catch (const std::exception& e) {
        Reject(e.what());
      }
    }
    for (const auto& c : closures) {
      try {
        constraints[c.robot_id()] = FromIdl(c);
        graph_changed = true;
      } catch (const std::exception& e) {
        Reject(e.what());
      }
    }
  }

  // Link events of this tick (the radio published them in the deliver phase).
  void TakeLinkEvents() {
    std::deque<msg::dds_::LinkStatus_> in;
    {
      std::lock_guard<std::mutex> lock(mutex);
      in.swap(links_in);
    }
    for (const auto& e : in) {
      if (!links.Apply(e.robot_id(), e.peer(), e.up(), e.stamp_ns()))
        Reject("LinkStatus_: from robot " + std::to_string(e.robot_id()) + " about robot " +
               std::to_string(e.peer()) + " on robot " + std::to_string(robot) + "'s domain");
    }
  }

  bool Matched() const {
    // The writers also match this component's own readers of the same topics.
    const size_t n = static_cast<size_t>(params.expect_readers) + 1;
    if (local_map_writer && local_map_writer->matched_readers() < n) return false;
    return map_writer.matched_readers() >= n && closure_writer.matched_readers() >= n &&
           graph_writer.matched_readers() >= static_cast<size_t>(params.expect_optimizer);
  }

  // One map tick at clock time t: every keyframe up to t (the front-end published them in the
  // sense phase), what the radio delivered, link events; then object lists to the robots in range.
  void Step(const clock::Tick& tick) {
    const double t = tick.t_s();
    TakeCameraInfo();
    // Without the camera no sample can be checked: they wait in their queues.
    if (camera) TakeFrontendSamples();
    for (auto it = pending.find(next_keyframe);
         it != pending.end() && it->second.keyframe && tick.Reached(it->second.keyframe->stamp_s);
         it = pending.find(next_keyframe)) {
      // Everything for this keyframe that the front-end sent is in; what is missing is lost.
      ProcessKeyframe(next_keyframe++, it->second);
      pending.erase(it);
    }
    TakeLinkEvents();
    Receive();
    if (params.local_maps) {
      ReceiveLocalMaps();
      ShareLocalMap(t, tick.stamp_ns);
    } else if (params.share_objects && links.AnyInRange() &&
               t - last_share_s >= params.share_period_s - 1e-9) {
      const auto mine = OwnObjects();
      const bool changed = Changed(mine, last_sent);
      if (!mine.empty() && (changed || links.SomeoneNew())) {
        map_writer.Write(ToIdl(robot, mine));
        ++maps_sent;
        last_sent = mine;
        links.ToldAll();
        std::fprintf(stderr,
                     "[object_mapper %u] t = %.1f s: sent %zu objects to the robots in range\n",
                     robot, t, mine.size());
        // Our map improved: align it again with the lists we hold from robots in range.
        if (changed) {
          for (const auto& [other, theirs] : latest_theirs) {
            if (robot < other && links.in_range().count(other)) Align(other);
          }
        }
      }
      last_share_s = t;
    }
    if (tick.step == tick.last_step) {
      if (!camera) {
        std::fprintf(stderr,
                     "[object_mapper %u] no valid CameraInfo_ received: no keyframe processed\n",
                     robot);
      }
      if (!pending.empty()) {
        std::fprintf(stderr,
                     "[object_mapper %u] %zu keyframes from %llu on never completed (a Keyframe_ "
                     "missing): the map "
                     "ends before keyframe %llu\n",
                     robot, pending.size(), static_cast<unsigned long long>(pending.begin()->first),
                     static_cast<unsigned long long>(next_keyframe));
      }
      if (mapper.num_keyframes() == 0)
        std::fprintf(stderr, "[object_mapper %u] no keyframe received\n", robot);
      mapper.Finish();  // em / hard: the last full solve, and the landmarks from it
      Optimize();
      finished = true;
    }
    if (graph_changed && mapper.num_keyframes() > 0) {
      if (!graph_writer.Write(idl::ToIdl(TeamGraph(), robot, ++graph_version, tick.stamp_ns))) {
        throw Error("object_mapper " + std::to_string(robot) + ": DDS refused the local graph");
      }
      auto own = ToIdl(robot, OwnObjects());
      own.stamp_ns(tick.stamp_ns);
      if (!own_writer.Write(own))
        throw Error("object_mapper " + std::to_string(robot) + ": DDS refused its own objects");
      graph_changed = false;
    }
    constexpr auto kTimeout = std::chrono::seconds(60);
    if (!dds::AllAcknowledged(kTimeout, map_writer, closure_writer, graph_writer, own_writer) ||
        (local_map_writer && !local_map_writer->WaitForAcknowledgments(kTimeout))) {
      throw Error(
          "object_mapper " + std::to_string(robot) +
          ": the radio, the team optimizer or the map export did not acknowledge within 60 s");
    }
  }

  void Spin() override {
    const auto tick = clock.PendingWhenReady([this] { return Matched(); });
    if (!tick) return;
    Step(*tick);
    clock.Ack(*tick);
  }

  void WriteResults() {
    PoseGraph g = mapper.Graph();
    const PoseGraph own = g;
    size_t inter = 0;
    for (const auto& [other, fs] : constraints) {
      for (const auto& f : fs) {
        if (!OwnEndExists(f, own)) continue;
        g.AddFactor(f);
        ++inter;
      }
    }
    WriteG2o(g, out_dir + "/graph.g2o", G2oKeyFormat::kGtsamSymbol, static_cast<int>(robot));
    Json objs = Json::array();
    for (const auto& l : mapper.ConfirmedLandmarks()) {
      Json o;
      o["index"] = l.index;
      o["class"] = classes[l.class_id].name;
      o["class_id"] = l.class_id;
      o["observations"] = l.observations;
      objs.push_back(std::move(o));
    }
    Json r;
    r["robot"] = robot;
    r["keyframes"] = mapper.num_keyframes();
    r["detections"] = detections;
    r["aligned_detections"] = aligned;
    r["rejected_detections"] = rejected_alignments;
    r["align_ms_per_detection"] = detections ? align_ms / static_cast<double>(detections) : 0.0;
    r["landmarks"] = mapper.ConfirmedLandmarks().size();
    r["objects"] = std::move(objs);
    r["inter_robot_constraints"] = inter;
    Json neighbours = Json::array();
    for (const auto& [other, fs] : constraints) {
      Json n;
      n["robot"] = other;
      n["constraints"] = fs.size();
      n["alignments_accepted"] = alignments_accepted[other];
      n["alignments_rejected"] = alignments_rejected[other];
      const auto m = matchers.find(other);
      if (m != matchers.end()) {
        n["candidates_kept"] = m->second->pool().kept().size();
        n["candidates_dropped"] = m->second->pool().dropped().size();
      }
      neighbours.push_back(std::move(n));
    }
    r["neighbours"] = std::move(neighbours);
    // Memory of the two map representations of this run: the object-level map is what the
    // object list serialises to; the point-cloud map is every keyframe's cloud (float xyz).
    r["memory_bytes"]["object_map"] = map_writer_sample_bytes();
    r["memory_bytes"]["point_cloud_map"] = cloud_bytes;
    r["point_cloud_points"] = cloud_points;
    r["object_lists_sent"] = maps_sent;
    r["object_list_bytes_sent"] = map_writer.bytes_sent();
    r["loop_closure_bytes_sent"] = closure_writer.bytes_sent();
    r["exchange"] = params.local_maps ? "local_maps" : "object_lists";
    if (params.local_maps) {
      Json l;
      l["sent"] = local_maps_sent;
      l["samples_sent"] = local_map_samples_sent;
      l["bytes_sent"] = local_map_writer->bytes_sent();
      l["max_sample_bytes"] = max_local_map_sample_bytes;
      l["align_ms"] = local_align_ms;
      r["local_maps"] = std::move(l);
    }
    r["rejected_samples"] = rejected_samples;
    r["association"] = ToString(params.mapper.association);
    if (const ObjectSemanticAssociation* sem = mapper.semantic()) {
      Json j;
      j["e_steps"] = sem->results().e_steps;
      j["approximate_e_steps"] = sem->results().approximate_e_steps;
      j["em_iterations"] = sem->results().em_iterations;
      j["converged"] = sem->results().converged;
      j["semantic_landmarks"] = sem->results().landmarks.size();
      r["semantic"] = std::move(j);
    }
    WriteAssociations();
    Json last;
    last["termination"] = optimizer::ToString(last_optimization.termination);
    last["message"] = last_optimization.message;
    last["iterations"] = last_optimization.iterations;
    last["initial_cost"] = last_optimization.initial_cost;
    last["final_cost"] = last_optimization.final_cost;
    last["wall_time_s"] = last_optimization.wall_time_s;
    Json local;
    local["count"] = optimizations;
    local["not_converged"] = optimizations_not_converged;
    local["last"] = std::move(last);
    r["local_optimizations"] = std::move(local);
    r["link_events"] = links.log();
    r["clock_ticks"] = clock.ticks();
    r["graph_versions"] = graph_version;
    r["wall_time_s"] = std::chrono::duration<double>(Clock::now() - start).count();
    WriteJsonFile(r, out_dir + "/mission.json");
  }

  // associations.json: what this robot decided for each detection it received (the
  // evaluation scores it afterwards; nothing of it comes back to the robot).
  void WriteAssociations() const {
    Json dets = Json::array();
    for (const DetectionAssociation& d : mapper.detections()) {
      Json j;
      j["keyframe"] = d.keyframe;
      j["slot"] = d.slot;
      j["class_id"] = d.detection.class_id;
      j["box"] = {d.detection.box.u_min, d.detection.box.v_min, d.detection.box.u_max,
                  d.detection.box.v_max};
      j["landmark"] = d.landmark;
      j["measured"] = d.measured;
      dets.push_back(std::move(j));
    }
    Json lms = Json::array();
    for (const auto& l : mapper.ConfirmedLandmarks()) {
      Json j;
      j["index"] = l.index;
      j["class_id"] = l.class_id;
      lms.push_back(std::move(j));
    }
    Json a;
    a["format"] = "rendezvous.object_associations";
    a["robot"] = robot;
    a["association"] = ToString(params.mapper.association);
    a["detections"] = std::move(dets);
    a["landmarks"] = std::move(lms);
    WriteJsonFile(a, out_dir + "/associations.json");
  }

  uint64_t map_writer_sample_bytes() {
    MapType type;
    auto sample = ToIdl(robot, OwnObjects());
    return type.getSerializedSizeProvider(&sample)();
  }

  bool Done() const override { return clock.finished(); }

  std::string Status() const override {
    char line[200];
    std::snprintf(
        line, sizeof(line),
        "object_mapper robot %u: %s%llu keyframes processed, %zu buffered, %zu landmarks, "
        "%zu aligned of %zu "
        "detections, %zu rejected samples",
        robot, camera ? "" : "waiting for the camera info, ",
        static_cast<unsigned long long>(next_keyframe), pending.size(),
        mapper.ConfirmedLandmarks().size(), aligned, detections, rejected_samples);
    return line;
  }

  void Shutdown() override {
    // After lingering: late loop closures belong in the graph too.
    WriteResults();
  }
};

}  // namespace

}  // namespace rendezvous::object_slam

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::object_slam::MapperComponent, "object_mapper")
