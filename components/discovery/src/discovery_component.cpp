// DDS adapter of object discovery (see discovery_component.h). Clouds are queued by the reader's
// callback (a Fast DDS thread) and discovered in Spin(), so a slow Discover() never blocks DDS.
#include "rendezvous/discovery/discovery_component.h"

#include <rendezvous/msg/camera_infoPubSubTypes.h>
#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/object_modelsPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/discovery/keyframe_view.h"
#include "rendezvous/discovery/model_conversions.h"
#include "rendezvous/discovery/model_descriptor.h"
#include "rendezvous/idl/camera_info_conversions.h"
#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::discovery {

using CloudType = msg::dds_::PointCloud_PubSubType;
using DetectionType = msg::dds_::ObjectDetection_PubSubType;
using KeyframeType = msg::dds_::Keyframe_PubSubType;
using CameraType = msg::dds_::CameraInfo_PubSubType;
using ModelListType = msg::dds_::ObjectModelList_PubSubType;
using ViewType = msg::dds_::ObjectView_PubSubType;
using Clock = std::chrono::steady_clock;

// The camera's keys in the section: all of them or none.
constexpr const char* kCameraKeys[] = {"width", "height", "fx", "fy", "cx", "cy"};

std::string ToString(DiscoveryMode mode) {
  return mode == DiscoveryMode::kModels ? "models" : "candidates";
}

DiscoveryMode ParseDiscoveryMode(const std::string& text, const std::string& field) {
  if (text == "candidates") return DiscoveryMode::kCandidates;
  if (text == "models") return DiscoveryMode::kModels;
  throw ConfigError(field, "'" + text + "' is not one of candidates, models");
}

bool ObjectDiscoveryParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!modeling.IsValid(why)) return false;
  if (clocked && mode != DiscoveryMode::kModels) return fail("clocked needs mode models");
  if (!(descriptor_voxel_m > 0 && descriptor_voxel_m <= 1))
    return fail("descriptor_voxel_m must be in (0, 1]");
  if (descriptor_max_points < 1 ||
      static_cast<size_t>(descriptor_max_points) > kMaxDescriptorPoints)
    return fail("descriptor_max_points must be in [1, " + std::to_string(kMaxDescriptorPoints) +
                "]");
  if (max_models < 1 || static_cast<size_t>(max_models) > kMaxListObjects)
    return fail("max_models must be in [1, " + std::to_string(kMaxListObjects) + "]");
  if (camera) {
    std::string camera_why;
    if (!camera->IsValid(&camera_why)) return fail("camera: " + camera_why);
    if (camera->HasDistortion()) return fail("camera: distortion is not supported");
  }
  if (view_stride < 0) return fail("view_stride must be >= 0");
  if (!(view_max_depth_m > 0.2 && std::isfinite(view_max_depth_m)))
    return fail("view_max_depth_m must be > 0.2");
  if (max_pending_clouds < 1) return fail("max_pending_clouds must be >= 1");
  if (!(idle_exit_s >= 0)) return fail("idle_exit_s must be >= 0");
  return discovery.IsValid(why);
}

ObjectDiscoveryParams ObjectDiscoveryParams::FromParams(const ParamNode& n) {
  std::set<std::string> known = {"plane_distance_m",
                                 "min_plane_fraction",
                                 "max_planes",
                                 "ransac_iterations",
                                 "min_height_m",
                                 "max_height_m",
                                 "cluster_tolerance_m",
                                 "split_stacks",
                                 "min_points",
                                 "max_points",
                                 "min_extent_m",
                                 "max_extent_m",
                                 "max_pending_clouds",
                                 "idle_exit_s",
                                 "mode",
                                 "floor_min_up",
                                 "floor_band_m",
                                 "floor_refit_band_m",
                                 "box_margin_px",
                                 "min_segment_points",
                                 "max_depth_m",
                                 "model_voxel_m",
                                 "association_distance_m",
                                 "descriptor_voxel_m",
                                 "descriptor_max_points",
                                 "max_models",
                                 "clocked",
                                 "view_stride",
                                 "view_max_depth_m"};
  known.insert(std::begin(kCameraKeys), std::end(kCameraKeys));
  n.RequireOnlyKeys(known);
  ObjectDiscoveryParams p;
  DiscoveryParams& d = p.discovery;
  auto count = [&](const char* name, size_t fallback) {
    const long v = n.GetInt(name, static_cast<long>(fallback));
    if (v < 1) throw ConfigError(n.Where(name), "must be >= 1");
    return static_cast<size_t>(v);
  };
  d.plane_distance_m = n.GetDouble("plane_distance_m", d.plane_distance_m);
  d.min_plane_fraction = n.GetDouble("min_plane_fraction", d.min_plane_fraction);
  d.max_planes = static_cast<int>(n.GetInt("max_planes", d.max_planes));
  d.ransac_iterations = static_cast<int>(n.GetInt("ransac_iterations", d.ransac_iterations));
  d.min_height_m = n.GetDouble("min_height_m", d.min_height_m);
  d.max_height_m = n.GetDouble("max_height_m", d.max_height_m);
  d.cluster_tolerance_m = n.GetDouble("cluster_tolerance_m", d.cluster_tolerance_m);
  d.split_stacks = n.GetBool("split_stacks", d.split_stacks);
  d.min_points = count("min_points", d.min_points);
  d.max_points = count("max_points", d.max_points);
  d.min_extent_m = n.GetDouble("min_extent_m", d.min_extent_m);
  d.max_extent_m = n.GetDouble("max_extent_m", d.max_extent_m);
  if (std::any_of(std::begin(kCameraKeys), std::end(kCameraKeys),
                  [&](const char* k) { return n.Has(k); })) {
    for (const char* k : kCameraKeys) {
      if (!n.Has(k)) {
        throw ConfigError(n.Where(k),
                          "missing: the camera needs width, height, fx, fy, cx and cy "
                          "(or none of them)");
      }
    }
    auto side = [&](const char* name) {
      const long v = n.GetInt(name, 0);
      if (v < 1 || v > static_cast<long>(CameraInfo::kMaxImageSide)) {
        throw ConfigError(n.Where(name),
                          "must be in [1, " + std::to_string(CameraInfo::kMaxImageSide) + "]");
      }
      return static_cast<uint32_t>(v);
    };
    p.camera =
        CameraInfo::Pinhole(side("width"), side("height"), n.GetDouble("fx", 0),
                            n.GetDouble("fy", 0), n.GetDouble("cx", 0), n.GetDouble("cy", 0));
  }
  if (n.Has("mode")) p.mode = ParseDiscoveryMode(n.GetString("mode", ""), n.Where("mode"));
  KeyframeObjectsParams& m = p.modeling;
  m.floor_min_up = n.GetDouble("floor_min_up", m.floor_min_up);
  m.floor_band_m = n.GetDouble("floor_band_m", m.floor_band_m);
  m.floor_refit_band_m = n.GetDouble("floor_refit_band_m", m.floor_refit_band_m);
  m.box_margin_px = n.GetDouble("box_margin_px", m.box_margin_px);
  m.min_segment_points = static_cast<int>(n.GetInt("min_segment_points", m.min_segment_points));
  m.max_depth_m = n.GetDouble("max_depth_m", m.max_depth_m);
  m.modeler.voxel_size_m = n.GetDouble("model_voxel_m", m.modeler.voxel_size_m);
  m.modeler.association_distance_m =
      n.GetDouble("association_distance_m", m.modeler.association_distance_m);
  p.descriptor_voxel_m = n.GetDouble("descriptor_voxel_m", p.descriptor_voxel_m);
  p.descriptor_max_points =
      static_cast<int>(n.GetInt("descriptor_max_points", p.descriptor_max_points));
  p.max_models = static_cast<int>(n.GetInt("max_models", p.max_models));
  p.clocked = n.GetBool("clocked", p.clocked);
  p.view_stride = static_cast<int>(n.GetInt("view_stride", p.view_stride));
  p.view_max_depth_m = n.GetDouble("view_max_depth_m", p.view_max_depth_m);
  p.max_pending_clouds = static_cast<int>(n.GetInt("max_pending_clouds", p.max_pending_clouds));
  p.idle_exit_s = n.GetDouble("idle_exit_s", p.idle_exit_s);
  std::string why;
  if (!p.IsValid(&why)) {
    // The messages start with the offending field's name; point at it.
    const std::string field = why.substr(0, why.find_first_of(" ,"));
    throw ConfigError(n.Where(n.Has(field) ? field : ""), why);
  }
  return p;
}

PixelBox ProjectBox(const Eigen::Vector3f& bbox_min, const Eigen::Vector3f& bbox_max,
                    const std::optional<CameraInfo>& camera) {
  if (!camera) return PixelBox();
  constexpr double kMinDepth = 1e-3;  // corners closer than 1 mm (or behind) do not project
  constexpr double kBig = std::numeric_limits<double>::max();
  PixelBox box{kBig, kBig, -kBig, -kBig};
  bool any = false;
  for (int c = 0; c < 8; ++c) {
    const double x = (c & 1) ? bbox_max.x() : bbox_min.x();
    const double y = (c & 2) ? bbox_max.y() : bbox_min.y();
    const double z = (c & 4) ? bbox_max.z() : bbox_min.z();
    if (!(z > kMinDepth)) continue;
    const Eigen::Vector2d uv = camera->Project(Eigen::Vector3d(x, y, z));
    if (!uv.allFinite()) continue;
    box = {std::min(box.u_min, uv.x()), std::min(box.v_min, uv.y()), std::max(box.u_max, uv.x()),
           std::max(box.v_max, uv.y())};
    any = true;
  }
  return any ? box : PixelBox();
}

Eigen::Matrix3d CentroidCovariance(const Cloud& cloud, const Segment& segment) {
  constexpr double kMinVariance = 1e-6;  // a one-point or flat segment is still not exact
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  const size_t n = segment.indices.size();
  if (n >= 2) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (uint32_t i : segment.indices) mean += cloud.points[i].cast<double>();
    mean /= static_cast<double>(n);
    for (uint32_t i : segment.indices) {
      const Eigen::Vector3d d = cloud.points[i].cast<double>() - mean;
      cov += d * d.transpose();
    }
    cov /= static_cast<double>(n - 1) * static_cast<double>(n);
  }
  for (int i = 0; i < 3; ++i) cov(i, i) = std::max(cov(i, i), kMinVariance);
  return cov;
}

namespace {

class ObjectDiscoveryComponent : public Component {
 public:
  uint32_t robot;
  ObjectDiscoveryParams params;
  std::function<void()> wake;
  dds::Writer<DetectionType> writer;

  // Filled by the reader's callback, drained by Spin().
  mutable std::mutex mutex;
  std::deque<msg::dds_::PointCloud_> pending;
  size_t dropped = 0;  // oldest pending clouds dropped when the queue was full
  Clock::time_point last_arrival = Clock::now();
  bool any_arrival = false;

  // Spin() thread only, read by Status() under the mutex.
  size_t clouds = 0, objects = 0, write_failures = 0, discover_failures = 0;
  size_t malformed = 0, empty = 0, no_valid = 0, other_robot = 0, non_finite_points = 0;

  // Mode models: one keyframe's samples until it is complete.
  struct PendingKeyframe {
    std::optional<msg::dds_::Keyframe_> keyframe;
    bool cloud_arrived = false;
    std::optional<Cloud> cloud;            // none: the cloud was refused
    std::vector<BoxDetection> detections;  // the valid ones
    size_t detections_seen = 0;            // refused ones included: completes the keyframe
  };
  std::deque<msg::dds_::Keyframe_> keyframes_in;          // under the mutex
  std::deque<msg::dds_::ObjectDetection_> detections_in;  // under the mutex
  std::deque<msg::dds_::CameraInfo_> cameras_in;          // under the mutex
  std::map<uint64_t, PendingKeyframe> slots;              // Spin() thread
  std::optional<KeyframeObjects> modeling;                // once a valid camera arrived
  std::optional<Pose3> T_robot_camera;
  uint64_t next_keyframe = 0;  // keyframes below this were processed or dropped
  size_t keyframes_modelled = 0, segments = 0, lists_published = 0, refused_samples = 0;
  size_t incomplete_dropped = 0, list_write_failures = 0, models_count = 0, open_slots = 0;
  std::string last_refusal;
  std::optional<dds::Writer<ModelListType>> model_writer;
  std::optional<dds::Writer<ViewType>> view_writer;  // view_stride > 0
  size_t views_published = 0, view_failures = 0;
  std::unique_ptr<clock::ClockFollower> clock;  // clocked: the map phase

  dds::Reader<CloudType> reader;  // the readers last: destroyed first, so no callback outlives
  std::optional<dds::Reader<KeyframeType>> keyframe_reader;  // the queues
  std::optional<dds::Reader<DetectionType>> detection_reader;
  std::optional<dds::Reader<CameraType>> camera_reader;

  explicit ObjectDiscoveryComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        params(ObjectDiscoveryParams::FromParams(o.params)),
        wake(o.wake),
        writer(*o.participant, dds::kDiscoveredObjectsTopic),
        reader(*o.participant, dds::kPointCloudTopic,
               [this](const msg::dds_::PointCloud_& s) { Enqueue(s); }) {
    if (params.mode != DiscoveryMode::kModels) return;
    model_writer.emplace(*o.participant, dds::kObjectModelsTopic);
    if (params.view_stride > 0) view_writer.emplace(*o.participant, dds::kObjectViewsTopic);
    if (params.clocked) {
      clock = std::make_unique<clock::ClockFollower>(
          *o.participant, robot, "object_discovery",
          std::vector<clock::ClockPhase>{clock::ClockPhase::kMap}, o.wake);
    }
    keyframe_reader.emplace(*o.participant, dds::kKeyframesTopic,
                            [this](const msg::dds_::Keyframe_& s) { Push(s, &keyframes_in); });
    detection_reader.emplace(
        *o.participant, dds::kDetectionsTopic,
        [this](const msg::dds_::ObjectDetection_& s) { Push(s, &detections_in); });
    camera_reader.emplace(*o.participant, dds::kCameraInfoTopic,
                          [this](const msg::dds_::CameraInfo_& s) { Push(s, &cameras_in); });
  }

  template <typename Sample>
  void Push(const Sample& s, std::deque<Sample>* queue) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      queue->push_back(s);
      last_arrival = Clock::now();
      any_arrival = true;
    }
    if (wake) wake();
  }

  // Mode models: counts a refused sample, reports the first on stderr.
  void Refuse(const std::string& why) {
    std::lock_guard<std::mutex> lock(mutex);
    if (refused_samples++ == 0)
      std::fprintf(stderr, "[object_discovery %u] %s\n", robot, why.c_str());
    last_refusal = why;
  }

  // The slot of keyframe `index`, or null (refused) when it was already processed.
  PendingKeyframe* SlotOf(const char* what, uint32_t sender, uint64_t index) {
    if (sender != robot) {
      Refuse(std::string(what) + ": from robot " + std::to_string(sender) + " on robot " +
             std::to_string(robot) + "'s domain");
      return nullptr;
    }
    if (index < next_keyframe) {
      Refuse(std::string(what) + " of keyframe " + std::to_string(index) +
             ": that keyframe was already processed");
      return nullptr;
    }
    return &slots[index];
  }

  void TakeModelSamples() {
    std::deque<msg::dds_::Keyframe_> kfs;
    std::deque<msg::dds_::ObjectDetection_> dets;
    std::deque<msg::dds_::CameraInfo_> cams;
    std::deque<msg::dds_::PointCloud_> clouds_in;
    {
      std::lock_guard<std::mutex> lock(mutex);
      kfs.swap(keyframes_in);
      dets.swap(detections_in);
      cams.swap(cameras_in);
      clouds_in.swap(pending);
    }
    for (const auto& m : cams) {
      if (modeling) continue;  // the first valid camera is kept
      if (m.robot_id() != robot) {
        Refuse("CameraInfo_: from robot " + std::to_string(m.robot_id()));
        continue;
      }
      try {
        const CameraInfo c = idl::CheckedCameraInfo(m, "CameraInfo_");
        if (c.HasDistortion()) throw ConfigError("CameraInfo_.d", "distortion is not supported");
        modeling.emplace(c, params.modeling);
        T_robot_camera = c.T_robot_camera;
      } catch (const Error& e) {
        Refuse(e.what());
      }
    }
    for (const auto& m : kfs) {
      PendingKeyframe* p = SlotOf("Keyframe_", m.robot_id(), m.index());
      if (!p) continue;
      try {
        idl::CheckedPose(m.pose(), "Keyframe_.pose");
      } catch (const Error& e) {
        Refuse(std::string("Keyframe_ ") + std::to_string(m.index()) + ": " + e.what());
        p->keyframe.reset();
        slots.erase(m.index());
        continue;
      }
      p->keyframe = m;
    }
    for (const auto& m : clouds_in) {
      PendingKeyframe* p = SlotOf("PointCloud_", m.robot_id(), m.keyframe());
      if (!p) continue;
      p->cloud_arrived = true;
      p->cloud = ToCloud(m);
    }
    for (const auto& m : dets) {
      PendingKeyframe* p = SlotOf("ObjectDetection_", m.robot_id(), m.keyframe());
      if (!p) continue;
      ++p->detections_seen;
      const PixelBox box{m.box()[0], m.box()[1], m.box()[2], m.box()[3]};
      if (!std::isfinite(box.u_min) || !std::isfinite(box.v_min) || !std::isfinite(box.u_max) ||
          !std::isfinite(box.v_max) || !std::isfinite(m.score())) {
        Refuse("ObjectDetection_ of keyframe " + std::to_string(m.keyframe()) +
               ": non-finite box or score");
        continue;
      }
      p->detections.push_back({box, m.score()});
    }
    // Bounded: beyond max_pending_clouds keyframes, the oldest (incomplete) ones go.
    while (slots.size() > static_cast<size_t>(params.max_pending_clouds)) {
      next_keyframe = slots.begin()->first + 1;
      slots.erase(slots.begin());
      ++incomplete_dropped;
    }
  }

  bool Complete(const PendingKeyframe& p) const {
    return modeling && p.keyframe && p.cloud_arrived &&
           p.detections_seen >= p.keyframe->num_detections();
  }

  void ModelKeyframes() {
    TakeModelSamples();
    while (!slots.empty() && Complete(slots.begin()->second)) {
      const uint64_t index = slots.begin()->first;
      PendingKeyframe p = std::move(slots.begin()->second);
      slots.erase(slots.begin());
      next_keyframe = index + 1;
      if (p.detections_seen > p.keyframe->num_detections()) {
        Refuse("keyframe " + std::to_string(index) + ": more detections than num_detections " +
               std::to_string(p.keyframe->num_detections()));
        continue;
      }
      if (!p.cloud) continue;  // refused (counted by ToCloud)
      const Pose3 T_odom_camera =
          idl::CheckedPose(p.keyframe->pose(), "Keyframe_.pose") * *T_robot_camera;
      KeyframeOutcome out;
      try {
        out = modeling->Add(T_odom_camera, ClippedCloud(*p.cloud), p.detections,
                            static_cast<int>(index));
      } catch (const Error& e) {
        Refuse("keyframe " + std::to_string(index) + ": modelling failed: " + e.what());
        continue;
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        ++keyframes_modelled;
        if (out.segmented) ++segments;
      }
      if (out.segmented) PublishModels(*p.keyframe);
      if (view_writer) PublishView(*p.keyframe, T_odom_camera, *p.cloud, out);
    }
    std::lock_guard<std::mutex> lock(mutex);
    open_slots = slots.size();
    models_count = modeling ? modeling->modeler().models().size() : 0;
  }

  // Modelling sees no point beyond modeling.max_depth_m (the floor included), whatever depth
  // the front-end sends for the views.
  Cloud ClippedCloud(const Cloud& cloud) const {
    Cloud out = cloud;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float max_z = static_cast<float>(params.modeling.max_depth_m);
    for (auto& p : out.points)
      if (!(p.z() < max_z)) p = Eigen::Vector3f(nan, nan, nan);
    return out;
  }

  // The keyframe as the object match's verification reads it (every modelled keyframe).
  void PublishView(const msg::dds_::Keyframe_& kf, const Pose3& T_odom_camera, const Cloud& cloud,
                   const KeyframeOutcome& out) {
    bool ok = false;
    try {
      KeyframeView v = MakeKeyframeView(cloud, modeling->camera(), params.view_stride,
                                        params.view_max_depth_m, out.segment);
      v.robot = robot;
      v.keyframe = kf.index();
      v.stamp_ns = kf.stamp_ns();
      v.model = out.segmented ? out.model : -1;
      v.T_odom_camera = T_odom_camera;
      ok = view_writer->Write(ToIdl(v));
    } catch (const Error& e) {
      Refuse("keyframe " + std::to_string(kf.index()) + ": no view: " + e.what());
    }
    std::lock_guard<std::mutex> lock(mutex);
    ++(ok ? views_published : view_failures);
  }

  void PublishModels(const msg::dds_::Keyframe_& kf) {
    ModelList list;
    list.robot = robot;
    list.keyframe = kf.index();
    list.stamp_ns = kf.stamp_ns();
    list.floor_odom = *modeling->floor_odom();
    std::vector<const ObjectModel*> models;
    for (const ObjectModel& m : modeling->modeler().models()) models.push_back(&m);
    std::stable_sort(models.begin(), models.end(), [](const ObjectModel* a, const ObjectModel* b) {
      return a->NumVoxels() > b->NumVoxels();
    });
    if (models.size() > static_cast<size_t>(params.max_models))
      models.resize(static_cast<size_t>(params.max_models));
    for (const ObjectModel* m : models) {
      list.objects.push_back(Describe(*m, list.floor_odom.head<3>(), params.descriptor_voxel_m,
                                      static_cast<size_t>(params.descriptor_max_points)));
    }
    const bool ok = model_writer->Write(ToIdl(list));
    std::lock_guard<std::mutex> lock(mutex);
    if (ok) {
      ++lists_published;
    } else {
      ++list_write_failures;
    }
  }

  void Enqueue(const msg::dds_::PointCloud_& s) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      pending.push_back(s);
      while (pending.size() > static_cast<size_t>(params.max_pending_clouds)) {
        pending.pop_front();
        ++dropped;
      }
      last_arrival = Clock::now();
      any_arrival = true;
    }
    if (wake) wake();
  }

  // Counts and reports (the first of each kind on stderr) a refused sample; false.
  bool Reject(size_t* counter, const msg::dds_::PointCloud_& s, const std::string& why) {
    std::lock_guard<std::mutex> lock(mutex);
    if ((*counter)++ == 0) {
      std::fprintf(stderr, "[object_discovery %u] PointCloud_ %llu from robot %u refused: %s\n",
                   robot, static_cast<unsigned long long>(s.keyframe()), s.robot_id(), why.c_str());
    }
    return false;
  }

  // PointCloud_ -> Cloud; non-finite points become NaN (Discover() skips them).
  std::optional<Cloud> ToCloud(const msg::dds_::PointCloud_& s) {
    if (s.robot_id() != robot) {
      Reject(&other_robot, s, "not this component's robot " + std::to_string(robot));
      return std::nullopt;
    }
    const std::vector<float>& xyz = s.xyz();
    if (xyz.size() % 3 != 0) {
      Reject(&malformed, s,
             "xyz has " + std::to_string(xyz.size()) + " floats, not a multiple of 3");
      return std::nullopt;
    }
    if (xyz.empty()) {
      Reject(&empty, s, "no points");
      return std::nullopt;
    }
    std::vector<Eigen::Vector3f> points(xyz.size() / 3);
    size_t bad = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      points[i] = Eigen::Vector3f(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
      if (!points[i].allFinite()) {
        points[i].setConstant(std::numeric_limits<float>::quiet_NaN());
        ++bad;
      }
    }
    if (bad == points.size()) {
      Reject(&no_valid, s, "no finite point");
      return std::nullopt;
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      non_finite_points += bad;
    }
    Cloud cloud = MakeCloud(std::move(points));
    // An organised cloud (width * height points) keeps its grid: Discover() clusters it by
    // pixel neighbours and strides its RANSAC sample over the rows.
    if (s.width() > 0 && s.height() > 1 &&
        static_cast<size_t>(s.width()) * s.height() == cloud.points.size()) {
      cloud.width = s.width();
      cloud.height = s.height();
    }
    return cloud;
  }

  void Process(const msg::dds_::PointCloud_& s) {
    std::optional<Cloud> cloud = ToCloud(s);
    if (!cloud) return;
    DiscoveryResult result;
    try {
      result = Discover(*cloud, params.discovery);
    } catch (const std::exception& e) {
      Reject(&discover_failures, s, std::string("Discover() failed: ") + e.what());
      return;
    }
    size_t written = 0, failed = 0;
    for (const Segment& seg : result.segments) {
      msg::dds_::ObjectDetection_ out;
      out.robot_id(s.robot_id());
      out.keyframe(s.keyframe());
      out.class_id(0);
      out.class_name("unknown");
      out.score(1.0f);
      const PixelBox box = ProjectBox(seg.bbox_min, seg.bbox_max, params.camera);
      out.box({box.u_min, box.v_min, box.u_max, box.v_max});
      out.position({seg.centroid.x(), seg.centroid.y(), seg.centroid.z()});
      const Eigen::Matrix3d c = CentroidCovariance(*cloud, seg);
      out.covariance({c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)});
      if (writer.Write(out)) {
        ++written;
      } else {
        ++failed;
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    ++clouds;
    objects += written;
    if (failed > 0 && write_failures == 0) {
      std::fprintf(
          stderr,
          "[object_discovery %u] keyframe %llu: DDS refused %zu detections (history full?)\n",
          robot, static_cast<unsigned long long>(s.keyframe()), failed);
    }
    write_failures += failed;
  }

  void Spin() override {
    if (params.mode == DiscoveryMode::kModels && clock) {
      // What the front-end sensed this tick was acknowledged before the map phase: model it,
      // publish, and acknowledge once the lists are delivered.
      const auto tick = clock->PendingWhenReady([] { return true; });
      if (!tick) return;
      ModelKeyframes();
      if (!model_writer->WaitForAcknowledgments(std::chrono::seconds(60)))
        throw Error("object_discovery " + std::to_string(robot) +
                    ": the model readers did not acknowledge within 60 s");
      clock->Ack(*tick);
      return;
    }
    if (params.mode == DiscoveryMode::kModels) {
      ModelKeyframes();
      return;
    }
    for (;;) {
      msg::dds_::PointCloud_ s;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (pending.empty()) return;
        s = std::move(pending.front());
        pending.pop_front();
      }
      Process(s);
    }
  }

  bool Done() const override {
    if (clock) return clock->finished();
    if (!(params.idle_exit_s > 0)) return false;
    std::lock_guard<std::mutex> lock(mutex);
    return any_arrival && pending.empty() && keyframes_in.empty() && open_slots == 0 &&
           Clock::now() - last_arrival > std::chrono::duration<double>(params.idle_exit_s);
  }

  std::string Status() const override {
    std::lock_guard<std::mutex> lock(mutex);
    char line[400];
    std::snprintf(
        line, sizeof(line),
        "object_discovery robot %u: %zu clouds, %zu objects published; rejected clouds: %zu "
        "malformed, "
        "%zu empty, %zu without finite points, %zu from other robots, %zu discovery failures, "
        "%zu dropped (queue full); %zu non-finite points skipped, %zu write failures",
        robot, clouds, objects, malformed, empty, no_valid, other_robot, discover_failures, dropped,
        non_finite_points, write_failures);
    if (params.mode != DiscoveryMode::kModels) return line;
    char models[400];
    std::snprintf(models, sizeof(models),
                  "; models: %zu keyframes modelled, %zu segments, %zu models, %zu lists "
                  "published (%zu write failures), %zu views published (%zu failures), %zu "
                  "incomplete keyframes dropped, %zu samples refused%s",
                  keyframes_modelled, segments, models_count, lists_published, list_write_failures,
                  views_published, view_failures, incomplete_dropped, refused_samples,
                  last_refusal.empty() ? "" : " (last: ");
    return std::string(line) + models + (last_refusal.empty() ? "" : last_refusal + ")");
  }
};

}  // namespace

}  // namespace rendezvous::discovery

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::discovery::ObjectDiscoveryComponent, "object_discovery")
