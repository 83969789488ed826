// DDS adapter and simulator player of the object mapper (see mapper_component.h). The map
// logic is in LandmarkMapper / AlignObjectMaps; model alignment in objects_core.
#include "rendezvous/object_slam/mapper_component.h"

#include <rendezvous/msg/loop_closurePubSubTypes.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>

#include "object_conversions.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/object_slam/landmark_mapper.h"
#include "rendezvous/object_slam/map_alignment.h"
#include "rendezvous/objects/model_alignment.h"
#include "rendezvous/objects/segmentation.h"
#include "rendezvous/simulator/object_world.h"

namespace rendezvous::object_slam {

using MapType = msg::dds_::ObjectMapUpdate_PubSubType;
using ClosureType = msg::dds_::LoopClosures_PubSubType;
using Clock = std::chrono::steady_clock;

namespace {

struct Params {
  simulator::ObjectWorldParams world;
  MapperParams mapper;
  AlignmentParams alignment;
  double speedup = 20.0;        ///< simulated seconds per wall-clock second
  int optimize_every = 20;      ///< keyframes between local optimisations
  double share_period_s = 2.0;  ///< simulated seconds between object lists during a rendezvous
  double linger_s = 2.0;        ///< wall seconds to stay after the mission (late loop closures)
  double epoch_unix_s = 0.0;    ///< Unix time of simulated t = 0, shared with the radios; 0: start

  static Params FromParams(const ParamNode& n) {
    n.RequireOnlyKeys({"simulator", "seed", "robots", "mapper", "alignment", "speedup", "optimize_every",
                       "share_period_s", "linger_s", "epoch_unix_s"});
    Params p;
    p.world = simulator::ObjectWorldParams::FromParams(n.Section("simulator"));
    // The experiment runner's overrides (rendezvous run --seed / --robots).
    p.world.seed = static_cast<uint64_t>(n.GetInt("seed", static_cast<long>(p.world.seed)));
    p.world.num_robots = static_cast<int>(n.GetInt("robots", p.world.num_robots));
    p.mapper = MapperParams::FromParams(n.Section("mapper"));
    p.alignment = AlignmentParams::FromParams(n.Section("alignment"));
    p.speedup = n.GetDouble("speedup", p.speedup);
    p.optimize_every = static_cast<int>(n.GetInt("optimize_every", p.optimize_every));
    p.share_period_s = n.GetDouble("share_period_s", p.share_period_s);
    p.linger_s = n.GetDouble("linger_s", p.linger_s);
    p.epoch_unix_s = n.GetDouble("epoch_unix_s", p.epoch_unix_s);
    if (!(p.speedup > 0)) throw ConfigError(n.Where("speedup"), "must be > 0");
    if (p.optimize_every < 1) throw ConfigError(n.Where("optimize_every"), "must be >= 1");
    if (!(p.share_period_s > 0)) throw ConfigError(n.Where("share_period_s"), "must be > 0");
    if (!(p.linger_s >= 0)) throw ConfigError(n.Where("linger_s"), "must be >= 0");
    return p;
  }
};

std::vector<ObjectClassInfo> ClassInfos(const simulator::ObjectWorld& w) {
  std::vector<ObjectClassInfo> out;
  for (const auto& c : w.classes) out.push_back({c.name, c.extent, DetectYawSymmetry(c.model_points, 0.01)});
  return out;
}

}  // namespace

struct MapperComponent::Impl {
  uint32_t robot;
  std::string out_dir;
  std::function<void()> wake;
  Params params;
  simulator::ObjectWorld world;
  const simulator::RobotRun* run = nullptr;
  std::vector<ObjectClassInfo> classes;
  std::vector<YawSymmetry> symmetry;
  LandmarkMapper mapper;
  std::vector<simulator::RendezvousWindow> windows;  // this robot's
  double mission_end_s = 0.0;                        // simulated: last keyframe or window
  dds::Writer<MapType> map_writer;
  dds::Writer<ClosureType> closure_writer;
  std::mutex mutex;
  std::deque<msg::dds_::ObjectMapUpdate_> maps_in;
  std::deque<msg::dds_::LoopClosures_> closures_in;
  dds::Reader<MapType> map_reader;
  dds::Reader<ClosureType> closure_reader;
  Clock::time_point start = Clock::now();
  size_t next_keyframe = 0;
  double last_share_s = -1e9;
  std::map<uint32_t, std::vector<RelativePoseFactor>> constraints;  // by the other robot
  std::map<uint32_t, int> alignments_accepted, alignments_rejected;
  std::ofstream clouds;
  uint64_t cloud_bytes = 0, cloud_points = 0;
  size_t detections = 0, aligned = 0, rejected_alignments = 0, rejected_samples = 0;
  size_t maps_sent = 0;
  double align_ms = 0.0;
  double max_lag_s = 0.0;  // simulated seconds the mapping fell behind the simulated clock
  bool finished = false;
  Clock::time_point finished_at;

  explicit Impl(const ComponentOptions& o)
      : robot(o.robot_id),
        out_dir(o.output_dir),
        wake(o.wake),
        params(Params::FromParams(o.params)),
        world(simulator::MakeObjectWorld(params.world)),
        classes(ClassInfos(world)),
        mapper(robot, classes, params.mapper),
        map_writer(*o.participant, dds::kObjectMapTopic),
        closure_writer(*o.participant, dds::kLoopClosuresTopic),
        map_reader(*o.participant, dds::kObjectMapTopic,
                   [this](const msg::dds_::ObjectMapUpdate_& s) {
                     if (s.robot_id() == robot) return;
                     std::lock_guard<std::mutex> lock(mutex);
                     maps_in.push_back(s);
                     if (wake) wake();
                   }),
        closure_reader(*o.participant, dds::kLoopClosuresTopic, [this](const msg::dds_::LoopClosures_& s) {
          if (s.to_robot() != robot || s.robot_id() == robot) return;
          std::lock_guard<std::mutex> lock(mutex);
          closures_in.push_back(s);
          if (wake) wake();
        }) {
    if (robot >= world.robots.size()) {
      throw ConfigError("object_mapper", "robot " + std::to_string(robot) + " is not in a world of " +
                                             std::to_string(world.robots.size()) + " robots");
    }
    run = &world.robots[robot];
    for (const auto& c : classes) symmetry.push_back(c.symmetry);
    for (const auto& w : world.rendezvous) {
      if (w.robot_a == robot || w.robot_b == robot) windows.push_back(w);
    }
    mission_end_s = run->keyframes.empty() ? 0.0 : run->keyframes.back().stamp_s;
    for (const auto& w : windows) mission_end_s = std::max(mission_end_s, w.end_s);
    clouds.open(out_dir + "/clouds.bin", std::ios::binary);
    if (!clouds) throw IoError("cannot write " + out_dir + "/clouds.bin");
  }

  double SimTime() const {
    if (params.epoch_unix_s > 0) {
      const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
      return (now - params.epoch_unix_s) * params.speedup;  // negative until the epoch
    }
    return std::chrono::duration<double>(Clock::now() - start).count() * params.speedup;
  }

  bool InRendezvous(double t) const {
    for (const auto& w : windows) {
      if (t >= w.start_s && t < w.end_s) return true;
    }
    return false;
  }

  void ProcessKeyframe(size_t k) {
    const simulator::Keyframe& kf = run->keyframes[k];
    mapper.AddKeyframe(k, kf.T_prev_this, kf.information);
    // clouds.bin: per keyframe uint64 index, uint32 count, count x 3 float32 (camera frame).
    const uint64_t index = k;
    const uint32_t n = static_cast<uint32_t>(kf.points.size());
    clouds.write(reinterpret_cast<const char*>(&index), sizeof(index));
    clouds.write(reinterpret_cast<const char*>(&n), sizeof(n));
    clouds.write(reinterpret_cast<const char*>(kf.points.data()), static_cast<std::streamsize>(n * 3 * sizeof(float)));
    cloud_bytes += n * 3 * sizeof(float);
    cloud_points += n;

    objects::CameraIntrinsics cam{world.camera.fx, world.camera.fy, world.camera.cx, world.camera.cy};
    objects::SegmentParams sp;
    sp.up_camera = world.T_robot_camera.R.transpose() * Eigen::Vector3d::UnitZ();
    for (const auto& d : kf.detections) {
      ++detections;
      const auto t0 = Clock::now();
      const objects::PixelBox box{d.box.u_min, d.box.v_min, d.box.u_max, d.box.v_max};
      const objects::Segment seg = objects::SegmentDetection(kf.points, box, cam, sp);
      if (!seg.ok) {
        ++rejected_alignments;
        continue;
      }
      std::vector<Eigen::Vector3f> pts;
      pts.reserve(seg.indices.size());
      for (int i : seg.indices) pts.push_back(kf.points[i]);
      // Objects stand upright on the floor: the guess has the robot's axes (z up) at the
      // segment's centroid; AlignModel puts the model's visible side there and tries yaws.
      const auto& cls = world.classes[d.class_id];
      objects::InitialGuess guess;
      guess.T_scene_model = Pose3(world.T_robot_camera.R.transpose(), seg.centroid_camera);
      objects::AlignParams ap;
      ap.use_global = false;  // the upright guess and yaw hypotheses suffice here
      ap.max_scene_points = 600;
      const objects::Alignment al = objects::AlignModel(cls.model_points, pts, ap, guess);
      align_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      if (!al.accepted) {
        ++rejected_alignments;
        continue;
      }
      ++aligned;
      ObjectObservation obs;
      obs.keyframe = k;
      obs.class_id = d.class_id;
      obs.T_robot_object = world.T_robot_camera * al.T_scene_model;
      obs.information = al.information;
      obs.score = d.score;
      mapper.AddObservation(obs);
    }
    if ((k + 1) % static_cast<size_t>(params.optimize_every) == 0) mapper.Optimize();
  }

  std::vector<SharedObject> OwnObjects() const {
    std::vector<SharedObject> out;
    for (const auto& l : mapper.ConfirmedLandmarks()) {
      out.push_back({l.index, l.class_id, l.T_odom_object, l.covariance, classes[l.class_id].extent});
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
        const std::vector<SharedObject> theirs = FromIdl(m, classes.size());
        if (robot > other) continue;  // the lower id of the pair aligns
        const std::vector<SharedObject> mine = OwnObjects();
        const MapAlignment al = AlignObjectMaps(mine, theirs, symmetry, params.alignment);
        if (!al.accepted) {
          ++alignments_rejected[other];
          std::fprintf(stderr, "[object_mapper %u] objects of robot %u: no alignment (%s)\n", robot, other, al.reason.c_str());
          continue;
        }
        std::fprintf(stderr, "[object_mapper %u] objects of robot %u: aligned, %zu shared objects\n", robot, other,
                     al.inliers.size());
        ++alignments_accepted[other];
        constraints[other] = ObjectConstraints(robot, mine, other, theirs, al, symmetry, params.alignment);
        closure_writer.Write(ToIdl(robot, other, constraints[other]));
      } catch (const std::exception& e) {
        if (rejected_samples++ == 0) std::fprintf(stderr, "[object_mapper %u] rejected a sample: %s\n", robot, e.what());
      }
    }
    for (const auto& c : closures) {
      try {
        constraints[c.robot_id()] = FromIdl(c);
      } catch (const std::exception& e) {
        if (rejected_samples++ == 0) std::fprintf(stderr, "[object_mapper %u] rejected a sample: %s\n", robot, e.what());
      }
    }
  }

  void Spin() {
    if (finished) {
      Receive();
      return;
    }
    // One keyframe per spin, so that object lists go out and come in on time even when the
    // model alignment makes processing lag behind the simulated clock.
    if (next_keyframe < run->keyframes.size() && run->keyframes[next_keyframe].stamp_s <= SimTime()) {
      max_lag_s = std::max(max_lag_s, SimTime() - run->keyframes[next_keyframe].stamp_s);
      ProcessKeyframe(next_keyframe++);
    }
    Receive();
    const double t = SimTime();
    // Speak only while the simulated rendezvous is on (the radio is up then too); the list
    // carries what was mapped so far (max_lag_s in mission.json says how far behind that was).
    if (InRendezvous(t) && t - last_share_s >= params.share_period_s) {
      const auto mine = OwnObjects();
      if (!mine.empty()) {
        map_writer.Write(ToIdl(robot, mine));
        ++maps_sent;
        std::fprintf(stderr, "[object_mapper %u] t = %.1f s: rendezvous, sent %zu objects\n", robot, t, mine.size());
      }
      last_share_s = t;
    }
    if (next_keyframe == run->keyframes.size() && t > mission_end_s) {
      mapper.Optimize();
      finished = true;
      finished_at = Clock::now();
    }
  }

  void WriteResults() {
    clouds.close();
    PoseGraph g = mapper.Graph();
    size_t inter = 0;
    for (const auto& [other, fs] : constraints) {
      for (const auto& f : fs) {
        g.AddFactor(f);
        ++inter;
      }
    }
    WriteG2o(g, out_dir + "/graph.g2o", G2oKeyFormat::kGtsamSymbol, static_cast<int>(robot));
    Json objs = Json::Array();
    for (const auto& l : mapper.ConfirmedLandmarks()) {
      Json o;
      o["index"] = l.index;
      o["class"] = classes[l.class_id].name;
      o["class_id"] = l.class_id;
      o["observations"] = l.observations;
      objs.Push(o);
    }
    Json r;
    r["robot"] = robot;
    r["keyframes"] = mapper.num_keyframes();
    r["detections"] = detections;
    r["aligned_detections"] = aligned;
    r["rejected_detections"] = rejected_alignments;
    r["align_ms_per_detection"] = detections ? align_ms / static_cast<double>(detections) : 0.0;
    r["landmarks"] = mapper.ConfirmedLandmarks().size();
    r["objects"] = objs;
    r["inter_robot_constraints"] = inter;
    Json& nb = r["neighbours"];
    nb = Json::Array();
    for (const auto& [other, fs] : constraints) {
      Json n;
      n["robot"] = other;
      n["constraints"] = fs.size();
      n["alignments_accepted"] = alignments_accepted[other];
      n["alignments_rejected"] = alignments_rejected[other];
      nb.Push(n);
    }
    // Memory of the two map representations of this run: the object-level map is what the
    // object list serialises to; the point-cloud map is every keyframe's cloud (float xyz).
    r["memory_bytes"]["object_map"] = static_cast<double>(map_writer_sample_bytes());
    r["memory_bytes"]["point_cloud_map"] = static_cast<double>(cloud_bytes);
    r["point_cloud_points"] = static_cast<double>(cloud_points);
    r["object_lists_sent"] = maps_sent;
    r["object_list_bytes_sent"] = static_cast<double>(map_writer.bytes_sent());
    r["loop_closure_bytes_sent"] = static_cast<double>(closure_writer.bytes_sent());
    r["rejected_samples"] = rejected_samples;
    r["max_lag_s"] = max_lag_s;
    r["wall_time_s"] = std::chrono::duration<double>(Clock::now() - start).count();
    WriteJsonFile(r, out_dir + "/mission.json");
  }

  uint64_t map_writer_sample_bytes() {
    MapType type;
    auto sample = ToIdl(robot, OwnObjects());
    return type.getSerializedSizeProvider(&sample)();
  }
};

MapperComponent::MapperComponent(const ComponentOptions& options) {
  if (!options.participant) throw ConfigError("object_mapper", "needs a DDS participant");
  impl_ = std::make_unique<Impl>(options);
}

MapperComponent::~MapperComponent() = default;

void MapperComponent::Spin() {
  impl_->Spin();
}

bool MapperComponent::Done() const {
  return impl_->finished && Clock::now() - impl_->finished_at > std::chrono::duration<double>(impl_->params.linger_s);
}

std::string MapperComponent::Status() const {
  char line[200];
  std::snprintf(line, sizeof(line), "object_mapper robot %u: keyframe %zu/%zu, %zu landmarks, %zu aligned of %zu detections",
                impl_->robot, impl_->next_keyframe, impl_->run->keyframes.size(), impl_->mapper.ConfirmedLandmarks().size(),
                impl_->aligned, impl_->detections);
  return line;
}

void MapperComponent::Shutdown() {
  // After lingering: late loop closures belong in the graph too.
  impl_->WriteResults();
}

}  // namespace rendezvous::object_slam

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::object_slam::MapperComponent, "object_mapper")
