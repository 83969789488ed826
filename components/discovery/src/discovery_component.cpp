// DDS adapter of object discovery (see discovery_component.h). Clouds are queued by the reader's
// callback (a Fast DDS thread) and discovered in Spin(), so a slow Discover() never blocks DDS.
#include "rendezvous/discovery/discovery_component.h"

#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <set>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::discovery {

using CloudType = msg::dds_::PointCloud_PubSubType;
using DetectionType = msg::dds_::ObjectDetection_PubSubType;
using Clock = std::chrono::steady_clock;

// The camera's keys in the section: all of them or none.
constexpr const char* kCameraKeys[] = {"width", "height", "fx", "fy", "cx", "cy"};

bool ObjectDiscoveryParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (camera) {
    std::string camera_why;
    if (!camera->IsValid(&camera_why)) return fail("camera: " + camera_why);
    if (camera->HasDistortion()) return fail("camera: distortion is not supported");
  }
  if (max_pending_clouds < 1) return fail("max_pending_clouds must be >= 1");
  if (!(idle_exit_s >= 0)) return fail("idle_exit_s must be >= 0");
  return discovery.IsValid(why);
}

ObjectDiscoveryParams ObjectDiscoveryParams::FromParams(const ParamNode& n) {
  std::set<std::string> known = {"plane_distance_m",    "min_plane_fraction", "max_planes",
                                 "ransac_iterations",   "min_height_m",       "max_height_m",
                                 "cluster_tolerance_m", "split_stacks",       "min_points",
                                 "max_points",          "min_extent_m",       "max_extent_m",
                                 "max_pending_clouds",  "idle_exit_s"};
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

  dds::Reader<CloudType> reader;  // last: destroyed first, so no callback outlives the queue

  explicit ObjectDiscoveryComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        params(ObjectDiscoveryParams::FromParams(o.params)),
        wake(o.wake),
        writer(*o.participant, dds::kDiscoveredObjectsTopic),
        reader(*o.participant, dds::kPointCloudTopic,
               [this](const msg::dds_::PointCloud_& s) { Enqueue(s); }) {}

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
    return MakeCloud(std::move(points));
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
    if (!(params.idle_exit_s > 0)) return false;
    std::lock_guard<std::mutex> lock(mutex);
    return any_arrival && pending.empty() &&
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
    return line;
  }
};

}  // namespace

}  // namespace rendezvous::discovery

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::discovery::ObjectDiscoveryComponent, "object_discovery")
