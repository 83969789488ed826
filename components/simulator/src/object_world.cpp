// The object world: objects placed beside the robots' paths, then per keyframe the odometry,
// the ray-cast point cloud and the detections.
#include "rendezvous/simulator/object_world.h"

#include <algorithm>
#include <cmath>

#include "object_world_internal.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::simulator {

namespace {

// Random streams, one per purpose (RandomStream's `stream`).
enum Stream : uint64_t { kObjects = 1, kOdometry, kRange, kDetector, kFalsePositive };

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

// Rejection sampling: each object's footprint circle stays clear of every path segment, the
// walls and the other objects, so that no camera is ever inside an object.
std::vector<ObjectInstance> PlaceObjects(const ObjectWorldParams& p,
                                         const std::vector<ObjectClass>& classes,
                                         const std::vector<std::vector<Eigen::Vector2d>>& paths) {
  constexpr int kAttempts = 5000;
  constexpr double kWallGap = 0.05;
  std::mt19937_64 rng = RandomStream(p.seed, kObjects, 0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ObjectInstance> out;
  std::vector<double> radii;
  for (uint32_t c = 0; c < classes.size(); ++c) {
    const Eigen::Vector3d& e = classes[c].extent;
    const double r = 0.5 * std::hypot(e.x(), e.y());
    for (int n = 0; n < p.objects_per_class; ++n) {
      bool placed = false;
      for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
        const Eigen::Vector2d xy(r + kWallGap + u(rng) * (p.room_x_m - 2 * (r + kWallGap)),
                                 r + kWallGap + u(rng) * (p.room_y_m - 2 * (r + kWallGap)));
        const double yaw = 2 * M_PI * u(rng);
        // A room narrower than the object makes the range above negative.
        if (xy.x() < r || xy.y() < r || xy.x() > p.room_x_m - r || xy.y() > p.room_y_m - r)
          continue;
        bool clear = true;
        for (const auto& path : paths) {
          for (size_t i = 0; i + 1 < path.size() && clear; ++i) {
            clear = SegmentDistance(xy, path[i], path[i + 1]) >= r + p.object_clearance_m;
          }
        }
        for (size_t j = 0; j < out.size() && clear; ++j) {
          clear = (out[j].T_world_object.t.head<2>() - xy).norm() >=
                  r + radii[j] + p.object_clearance_m;
        }
        if (!clear) continue;
        ObjectInstance obj;
        obj.id = static_cast<uint32_t>(out.size());
        obj.class_id = c;
        obj.T_world_object = Pose3::FromPlanar(xy.x(), xy.y(), yaw);
        obj.T_world_object.t.z() = e.z() / 2;
        obj.extent = e;
        out.push_back(obj);
        radii.push_back(r);
        placed = true;
      }
      if (!placed) {
        throw ConfigError("object_world.objects_per_class",
                          "cannot place " + classes[c].name + " " + std::to_string(n) +
                              " clear of the robots' paths; lower objects_per_class or "
                              "object_clearance_m, or enlarge the room");
      }
    }
  }
  return out;
}

Pose3 RobotToCamera(const CameraParams& c) {
  // Optical axes in the robot frame (x ahead, y left, z up): z ahead, x right, y down.
  Eigen::Matrix3d R_optical;
  R_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d pitch =
      Eigen::AngleAxisd(c.pitch_down_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return Pose3(pitch * R_optical, Eigen::Vector3d(0, 0, c.height_m));
}

CameraInfo MakeCamera(const CameraParams& c) {
  const double f = 0.5 * c.width / std::tan(0.5 * c.hfov_rad);
  return CameraInfo::Pinhole(static_cast<uint32_t>(c.width), static_cast<uint32_t>(c.height), f, f,
                             0.5 * c.width, 0.5 * c.height, RobotToCamera(c));
}

void AddOdometry(const ObjectWorldParams& p, RobotRun* run) {
  std::mt19937_64 rng = RandomStream(p.seed, kOdometry, run->robot_id);
  std::normal_distribution<double> nt(0.0, p.translation_sigma_m), nr(0.0, p.rotation_sigma_rad);
  Matrix6 info = Matrix6::Zero();
  info.diagonal() << Eigen::Vector3d::Constant(1 / (p.translation_sigma_m * p.translation_sigma_m)),
      Eigen::Vector3d::Constant(1 / (p.rotation_sigma_rad * p.rotation_sigma_rad));
  for (size_t k = 1; k < run->keyframes.size(); ++k) {
    const Pose3 rel = run->T_world_robot[k - 1].Inverse() * run->T_world_robot[k];
    const Eigen::Vector3d dt(nt(rng), nt(rng), nt(rng)), dr(nr(rng), nr(rng), nr(rng));
    run->keyframes[k].T_prev_this = Pose3(rel.R * so3::Exp(dr), rel.t + dt);
    run->keyframes[k].information = info;
  }
}

// Turns per-pixel ranges into the keyframe's cloud and detections.
class Sensor {
 public:
  Sensor(const ObjectWorld& world, uint32_t robot)
      : world_(world),
        caster_(world),
        range_rng_(RandomStream(world.params.seed, kRange, robot)),
        detector_rng_(RandomStream(world.params.seed, kDetector, robot)),
        fp_rng_(RandomStream(world.params.seed, kFalsePositive, robot)) {}

  void Observe(const Pose3& T_world_camera, Keyframe* kf) {
    const ObjectWorldParams& p = world_.params;
    const uint32_t width = world_.camera.width;
    caster_.Cast(T_world_camera, &range_, &label_);
    const size_t n_obj = world_.objects.size();
    std::vector<int> count(n_obj, 0);
    std::vector<Eigen::Vector3d> sum(n_obj, Eigen::Vector3d::Zero());
    std::vector<PixelBox> box(n_obj, PixelBox{1e9, 1e9, -1e9, -1e9});
    pixel_point_.assign(range_.size(), -1);
    std::normal_distribution<double> noise(0.0, p.camera.range_sigma_m);
    for (size_t i = 0; i < range_.size(); ++i) {
      if (range_[i] < 0) continue;
      const double r = range_[i] + (p.camera.range_sigma_m > 0 ? noise(range_rng_) : 0.0);
      const Eigen::Vector3d pt = caster_.rays()[i] * r;
      pixel_point_[i] = static_cast<int>(kf->points.size());
      kf->points.push_back(pt.cast<float>());
      kf->labels.push_back(label_[i]);
      if (label_[i] == 0) continue;
      const size_t k = label_[i] - 1;
      const double u = static_cast<double>(i % width), v = static_cast<double>(i / width);
      ++count[k];
      sum[k] += pt;
      box[k] = {std::min(box[k].u_min, u), std::min(box[k].v_min, v), std::max(box[k].u_max, u + 1),
                std::max(box[k].v_max, v + 1)};
    }
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (size_t k = 0; k < n_obj; ++k) {
      if (count[k] < p.detector.min_points) continue;
      // Draw both numbers for every visible object so the miss rate does not shift the scores.
      const bool missed = unit(detector_rng_) < p.detector.miss_probability;
      const double score = 0.6 + 0.4 * unit(detector_rng_);
      if (missed) continue;
      Detection d;
      d.class_id = world_.objects[k].class_id;
      d.score = score;
      d.box = box[k];
      d.centroid_camera = sum[k] / count[k];
      d.num_points = count[k];
      d.object_id = static_cast<int64_t>(k);
      kf->detections.push_back(d);
    }
    AddFalsePositive(kf);
  }

 private:
  // One spurious detection with probability false_positive_rate: a random class and box whose
  // centroid is what the cloud holds inside that box.
  void AddFalsePositive(Keyframe* kf) {
    const ObjectWorldParams& p = world_.params;
    const CameraInfo& cam = world_.camera;
    const int width = static_cast<int>(cam.width), height = static_cast<int>(cam.height);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const bool happens = unit(fp_rng_) < p.detector.false_positive_rate;
    const uint32_t cls = std::min<uint32_t>(
        static_cast<uint32_t>(unit(fp_rng_) * world_.classes.size()), world_.classes.size() - 1);
    const int w = std::min(width, 6 + static_cast<int>(unit(fp_rng_) * 15));
    const int h = std::min(height, 6 + static_cast<int>(unit(fp_rng_) * 15));
    const int u0 = static_cast<int>(unit(fp_rng_) * (width - w + 1));
    const int v0 = static_cast<int>(unit(fp_rng_) * (height - h + 1));
    const double score = 0.3 + 0.4 * unit(fp_rng_);
    const double depth =
        p.camera.min_range_m + unit(fp_rng_) * (p.camera.max_range_m - p.camera.min_range_m);
    if (!happens || world_.classes.empty()) return;
    Detection d;
    d.class_id = cls;
    d.score = score;
    d.box = {double(u0), double(v0), double(u0 + w), double(v0 + h)};
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int v = v0; v < v0 + h; ++v) {
      for (int u = u0; u < u0 + w; ++u) {
        const int i = pixel_point_[static_cast<size_t>(v) * width + u];
        if (i < 0) continue;
        sum += kf->points[i].cast<double>();
        ++d.num_points;
      }
    }
    d.centroid_camera = d.num_points > 0
                            ? Eigen::Vector3d(sum / d.num_points)
                            : Eigen::Vector3d(cam.Ray(u0 + w / 2 + 0.5, v0 + h / 2 + 0.5) * depth);
    kf->detections.push_back(d);
  }

  const ObjectWorld& world_;
  RayCaster caster_;
  std::mt19937_64 range_rng_, detector_rng_, fp_rng_;
  std::vector<double> range_;
  std::vector<uint16_t> label_;
  std::vector<int> pixel_point_;  ///< per pixel: index into the cloud, -1 without a return
};

}  // namespace

std::mt19937_64 RandomStream(uint64_t seed, uint64_t stream, uint64_t index) {
  // SplitMix64 over the three words: nearby inputs give unrelated generator seeds.
  auto mix = [](uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  return std::mt19937_64(mix(mix(mix(seed) ^ stream) ^ index));
}

ObjectWorld MakeObjectWorld(const ObjectWorldParams& params) {
  std::string field, reason;
  if (FirstInvalidField(params, &field, &reason))
    throw ConfigError("object_world." + field, reason);
  ObjectWorld world;
  world.params = params;
  world.camera = MakeCamera(params.camera);
  for (const ObjectClassSpec& spec : params.classes) {
    world.classes.push_back(BuildObjectClass(spec, params.model_points));
  }
  std::vector<std::vector<Eigen::Vector2d>> paths;
  for (int r = 0; r < params.num_robots; ++r) paths.push_back(RobotWaypoints(params, r));
  world.objects = PlaceObjects(params, world.classes, paths);

  for (int r = 0; r < params.num_robots; ++r) {
    RobotRun run;
    run.robot_id = static_cast<uint32_t>(r);
    run.T_world_robot =
        SampleKeyframes(paths[r], params.keyframe_spacing_m, params.keyframe_turn_rad);
    run.keyframes.resize(run.T_world_robot.size());
    Sensor sensor(world, run.robot_id);
    for (size_t k = 0; k < run.keyframes.size(); ++k) {
      run.keyframes[k].stamp_s = k * params.keyframe_period_s;
      sensor.Observe(run.T_world_robot[k] * world.camera.T_robot_camera, &run.keyframes[k]);
    }
    AddOdometry(params, &run);
    world.robots.push_back(std::move(run));
  }
  world.rendezvous = RendezvousSchedule(world, params.comm_range_m);
  return world;
}

std::vector<RendezvousWindow> RendezvousSchedule(const ObjectWorld& world, double range_m) {
  size_t steps = 0;
  for (const RobotRun& r : world.robots) steps = std::max(steps, r.T_world_robot.size());
  auto at = [&](const RobotRun& r, size_t t) {
    return r.T_world_robot[std::min(t, r.T_world_robot.size() - 1)].t;
  };
  const double dt = world.params.keyframe_period_s;
  std::vector<RendezvousWindow> out;
  for (size_t a = 0; a < world.robots.size(); ++a) {
    for (size_t b = a + 1; b < world.robots.size(); ++b) {
      const RobotRun &ra = world.robots[a], &rb = world.robots[b];
      if (ra.T_world_robot.empty() || rb.T_world_robot.empty()) continue;
      long start = -1;
      for (size_t t = 0; t <= steps; ++t) {
        const bool near = t < steps && (at(ra, t) - at(rb, t)).norm() <= range_m;
        if (near && start < 0) start = static_cast<long>(t);
        if (!near && start >= 0) {
          out.push_back({ra.robot_id, rb.robot_id, start * dt, t * dt});
          start = -1;
        }
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const RendezvousWindow& x, const RendezvousWindow& y) {
    if (x.start_s != y.start_s) return x.start_s < y.start_s;
    if (x.robot_a != y.robot_a) return x.robot_a < y.robot_a;
    return x.robot_b < y.robot_b;
  });
  return out;
}

std::vector<RelativePoseFactor> OdometryFactors(const RobotRun& run) {
  std::vector<RelativePoseFactor> out;
  for (size_t k = 1; k < run.keyframes.size(); ++k) {
    RelativePoseFactor f;
    f.from = Key::Pose(run.robot_id, k - 1);
    f.to = Key::Pose(run.robot_id, k);
    f.T_from_to = run.keyframes[k].T_prev_this;
    f.information = run.keyframes[k].information;
    f.ComputeIsotropicWeights();
    out.push_back(f);
  }
  return out;
}

}  // namespace rendezvous::simulator
