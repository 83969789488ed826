// Two robots without known models: per-robot odometry, floor, object segments and model; the
// team's graph through the object-object match.
#include "two_robots.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "rendezvous/discovery/discovery.h"
#include "rendezvous/discovery/keyframe_objects.h"
#include "rendezvous/frontend/backprojection.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::object_matching {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Organised camera-frame cloud (every stride-th pixel, NaN where there is no depth).
discovery::Cloud OrganisedCloud(const frontend::DepthImage& depth, const CameraInfo& K, int stride,
                                double max_depth_m) {
  discovery::Cloud cloud;
  cloud.width = static_cast<uint32_t>((depth.width + stride - 1) / stride);
  cloud.height = static_cast<uint32_t>((depth.height + stride - 1) / stride);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.points.reserve(static_cast<size_t>(cloud.width) * cloud.height);
  for (int v = 0; v < depth.height; v += stride) {
    for (int u = 0; u < depth.width; u += stride) {
      const float z = depth.at(u, v);
      if (std::isfinite(z) && z > 0.2f && z < max_depth_m) {
        cloud.points.push_back(K.Backproject(u, v, z).cast<float>());
      } else {
        cloud.points.emplace_back(nan, nan, nan);
      }
    }
  }
  return cloud;
}

Points ValidPoints(const discovery::Cloud& cloud) {
  Points out;
  for (const auto& p : cloud.points)
    if (p.allFinite()) out.push_back(p);
  return out;
}

}  // namespace

RobotParams::RobotParams() {
  modeler.voxel_size_m = 0.01;
  // One object per scene here; its segments' centroids move with the visible side.
  modeler.association_distance_m = 0.5;
}

bool RobotParams::IsValid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!vo.IsValid(why) || !modeler.IsValid(why)) return false;
  if (cloud_stride < 1) return fail("cloud_stride: must be >= 1");
  if (!(max_depth_m > 0.2)) return fail("max_depth_m: must be > 0.2");
  if (!(floor_min_up > 0 && floor_min_up <= 1)) return fail("floor_min_up: must be in (0, 1]");
  if (!(floor_band_m > 0) || !(floor_refit_band_m > 0)) return fail("floor bands: must be > 0");
  if (!(observation_sigma_t_m > 0) || !(observation_sigma_r_rad > 0))
    return fail("observation sigmas: must be > 0");
  return true;
}

const discovery::ObjectModel* RobotRun::Model() const {
  if (object_model < 0) return nullptr;
  return &modeler.models()[static_cast<size_t>(object_model)];
}

Points RobotRun::ModelPoints() const {
  const auto* m = Model();
  return m ? m->Points() : Points{};
}

RobotRun RunRobot(const frontend::DatasetPlayer& player, uint32_t robot, std::size_t first,
                  std::size_t last, const RobotParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("two_robots." + why.substr(0, why.find(':')), why);
  if (!(first < last && last <= player.size())) throw ConfigError("split", "empty frame range");
  const CameraInfo& K = player.params().camera;
  RobotRun run{robot,
               first,
               last,
               {},
               {},
               Eigen::Vector4d::Zero(),
               discovery::ObjectModeler(params.modeler),
               -1,
               {},
               {},
               0.0,
               0.0};

  // 1. Odometry in the robot's own frame (first camera = identity; no ground truth).
  auto t0 = Clock::now();
  frontend::VisualOdometry vo(params.vo, K, Pose3());
  for (std::size_t i = first; i < last; ++i) {
    run.odometry.push_back(
        vo.Track(player.LoadGray(i), player.LoadDepth(i), player.frame(i).stamp));
    run.T_odom_camera.push_back(run.odometry.back().T_world_this);
  }
  run.vo_ms = MsSince(t0);

  // 2. Floor, object segments (detector box minus floor, nearest Euclidean cluster), model:
  // the object_discovery component's per-keyframe modelling.
  t0 = Clock::now();
  discovery::KeyframeObjectsParams kp;
  kp.floor_min_up = params.floor_min_up;
  kp.floor_band_m = params.floor_band_m;
  kp.floor_refit_band_m = params.floor_refit_band_m;
  kp.box_margin_px = params.box_margin_px;
  kp.max_depth_m = params.max_depth_m;
  kp.modeler = params.modeler;
  discovery::KeyframeObjects keyframe_objects(K, kp);
  for (std::size_t k = 0; k < run.size(); ++k) {
    const std::size_t i = first + k;
    const discovery::Cloud cloud =
        OrganisedCloud(player.LoadDepth(i), K, params.cloud_stride, params.max_depth_m);
    std::vector<discovery::BoxDetection> boxes;
    for (const auto& d : player.frame(i).detections) boxes.push_back({d.box, d.score});
    discovery::KeyframeOutcome o =
        keyframe_objects.Add(run.T_odom_camera[k], cloud, boxes, static_cast<int>(k));
    run.segments.push_back(std::move(o.segment));
    run.segment_reasons.push_back(std::move(o.reason));
  }
  if (keyframe_objects.floor_odom()) run.floor_odom = *keyframe_objects.floor_odom();
  run.modeler = keyframe_objects.modeler();
  run.object_model = keyframe_objects.LargestModel();
  run.modeling_ms = MsSince(t0);
  return run;
}

std::vector<RelativePoseFactor> ObservationFactors(const RobotRun& run, const RobotParams& params,
                                                   ObservationStats* stats) {
  std::vector<RelativePoseFactor> out;
  ObservationStats local;
  const auto* model = run.Model();
  if (!model) return out;
  const Points model_points = model->Points();
  objects::ObservationParams op;
  op.align = params.align_observations;
  op.sigma_t_m = params.observation_sigma_t_m;
  op.sigma_r_rad = params.observation_sigma_r_rad;
  for (int k : model->keyframes()) {
    const auto& seg = run.segments[static_cast<size_t>(k)];
    if (seg.empty()) continue;
    ++local.frames;
    bool aligned = false;
    out.push_back(objects::ObservationFactor(
        model_points, model->T_world_object(), run.T_odom_camera[static_cast<size_t>(k)], seg,
        Key::Pose(run.robot, static_cast<uint64_t>(k)), Key::Object(run.robot, 0), op, &aligned));
    ++(aligned ? local.aligned : local.fallback);
  }
  if (stats) *stats = local;
  return out;
}

PoseGraph BuildTeamGraph(const RobotRun& r0, const RobotRun& r1,
                         const std::vector<RelativePoseFactor>& obs0,
                         const std::vector<RelativePoseFactor>& obs1,
                         const objects::ObjectMatchSummary& match) {
  PoseGraph graph;
  const Pose3 T_o1_b = r1.Model()->T_world_object();
  const Pose3 T_o0_a = r0.Model()->T_world_object();
  const Pose3 T_o0_o1 = T_o0_a * match.T_a_b * T_o1_b.Inverse();
  for (const RobotRun* r : {&r0, &r1}) {
    const Pose3 T_team_odom = r->robot == r0.robot ? Pose3() : T_o0_o1;
    for (std::size_t k = 0; k < r->size(); ++k)
      graph.AddVariable(Key::Pose(r->robot, k), T_team_odom * r->T_odom_camera[k]);
    graph.AddVariable(Key::Object(r->robot, 0), T_team_odom * r->Model()->T_world_object());
    for (std::size_t k = 1; k < r->size(); ++k) {
      const auto& fr = r->odometry[k];
      RelativePoseFactor f;
      f.from = Key::Pose(r->robot, fr.reference_frame);
      f.to = Key::Pose(r->robot, k);
      f.T_from_to = fr.T_reference_this;
      f.information = fr.information;
      f.ComputeIsotropicWeights();
      graph.AddFactor(f);
    }
  }
  for (const auto* obs : {&obs0, &obs1})
    for (const auto& f : *obs) graph.AddFactor(f);
  RelativePoseFactor oo;
  oo.from = Key::Object(r0.robot, 0);
  oo.to = Key::Object(r1.robot, 0);
  oo.T_from_to = match.T_a_b;
  oo.information = match.information;
  oo.ComputeIsotropicWeights();
  graph.AddFactor(oo);
  return graph;
}

Scene SceneCloud(const frontend::DatasetPlayer& player, const RobotRun& run,
                 const RobotParams& robot_params, const SceneParams& params) {
  const auto* model = run.Model();
  if (!model) {
    Scene scene;
    scene.K = player.params().camera;
    scene.view_stride = params.view_stride;
    return scene;
  }
  std::vector<frontend::DepthImage> depths(run.size());
  std::vector<objects::SceneFrame> frames(run.size());
  for (std::size_t k = 0; k < run.size(); k += static_cast<std::size_t>(params.frame_step)) {
    depths[k] = player.LoadDepth(run.first + k);
    frames[k].depth = &depths[k];
  }
  for (std::size_t k = 0; k < run.size(); ++k) {
    frames[k].T_odom_camera = run.T_odom_camera[k];
    frames[k].segment = run.segments[k];
  }
  SceneParams p = params;
  p.cloud_max_depth_m = robot_params.max_depth_m;
  return objects::BuildScene(*model, run.floor_odom, player.params().camera, frames, p);
}

Points FloorPatch(const frontend::DatasetPlayer& player, const RobotRun& run, std::size_t k,
                  const RobotParams& params, double radius_m) {
  const Pose3& T_oc = run.T_odom_camera[k];
  const Points points =
      ValidPoints(OrganisedCloud(player.LoadDepth(run.first + k), player.params().camera,
                                 params.cloud_stride, params.max_depth_m));
  const Eigen::Vector4d floor_c = discovery::RefitPlane(
      points, discovery::TransformPlane(T_oc.Inverse(), run.floor_odom), params.floor_refit_band_m);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  if (const auto* m = run.Model()) centre = m->CentroidWorld();
  Points out;
  for (const auto& p : points) {
    if (std::abs(floor_c.head<3>().dot(p.cast<double>()) + floor_c[3]) > 0.5 * params.floor_band_m)
      continue;
    const Eigen::Vector3d q = T_oc * p.cast<double>();
    const Eigen::Vector3d n = run.floor_odom.head<3>();
    const Eigen::Vector3d d = (q - centre) - n * n.dot(q - centre);  // along the floor
    if (d.norm() <= radius_m) out.push_back(q.cast<float>());
  }
  return discovery::VoxelGridFilter(out, 0.01);
}

}  // namespace rendezvous::object_matching
