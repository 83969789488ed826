// Two robots without known models: per-robot odometry, floor, object segments and model; the
// team's graph through the object-object match.
#include "two_robots.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "rendezvous/discovery/discovery.h"
#include "rendezvous/frontend/backprojection.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/objects/segmentation.h"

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

// Plane n . p + d = 0 with the camera origin on its positive side (d > 0).
Eigen::Vector4d Oriented(Eigen::Vector3d n, double d) {
  const double s = n.norm();
  n /= s;
  d /= s;
  if (d < 0) return {-n.x(), -n.y(), -n.z(), -d};
  return {n.x(), n.y(), n.z(), d};
}

// The plane of camera frame `T_a_c`'s frame a, given the plane in camera frame c.
Eigen::Vector4d TransformPlane(const Pose3& T_a_c, const Eigen::Vector4d& plane_c) {
  const Eigen::Vector3d n = T_a_c.R * plane_c.head<3>();
  return {n.x(), n.y(), n.z(), plane_c[3] - n.dot(T_a_c.t)};
}

// Least-squares plane (PCA) through the points within `band` of `plane`; twice, the second
// time with half the band. Returns `plane` unchanged when fewer than 500 points support it.
Eigen::Vector4d RefitPlane(const Points& points, Eigen::Vector4d plane, double band) {
  for (int pass = 0; pass < 2; ++pass, band *= 0.5) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    size_t n = 0;
    for (const auto& pf : points) {
      const Eigen::Vector3d p = pf.cast<double>();
      if (std::abs(plane.head<3>().dot(p) + plane[3]) > band) continue;
      sum += p;
      outer += p * p.transpose();
      ++n;
    }
    if (n < 500) return plane;
    const Eigen::Vector3d mean = sum / n;
    const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    Eigen::Vector3d normal = es.eigenvectors().col(0);
    if (normal.dot(plane.head<3>()) < 0) normal = -normal;
    plane = Oriented(normal, -normal.dot(mean));
  }
  return plane;
}

// The floor in the first frame: among the dominant planes (discovery's RANSAC plane removal),
// those facing up in a roughly upright camera; the one farthest below the camera.
std::optional<Eigen::Vector4d> FindFloor(const discovery::Cloud& cloud, const RobotParams& params) {
  discovery::DiscoveryParams dp;
  dp.min_plane_fraction = 0.05;
  dp.max_planes = 4;
  dp.plane_distance_m = 0.02;
  const discovery::DiscoveryResult r = discovery::Discover(cloud, dp);
  std::optional<Eigen::Vector4d> best;
  for (const auto& plane : r.planes) {
    const Eigen::Vector4d p = Oriented(plane.normal.cast<double>(), plane.d);
    if (-p.y() < params.floor_min_up) continue;  // optical y points down
    if (!best || p[3] > (*best)[3]) best = p;
  }
  return best;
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

  // 2. Floor, object segments (detector box minus floor, nearest Euclidean cluster), model.
  t0 = Clock::now();
  std::optional<Eigen::Vector4d> floor_odom;
  objects::SegmentParams sp;
  sp.box_margin_px = params.box_margin_px;
  sp.plane_iterations = 0;  // the floor is removed beforehand, from the whole image
  sp.min_points = 200;
  sp.max_depth_m = params.max_depth_m;
  for (std::size_t k = 0; k < run.size(); ++k) {
    const std::size_t i = first + k;
    const discovery::Cloud cloud =
        OrganisedCloud(player.LoadDepth(i), K, params.cloud_stride, params.max_depth_m);
    const Points points = ValidPoints(cloud);
    const Pose3& T_oc = run.T_odom_camera[k];
    if (!floor_odom) {
      if (const auto f = FindFloor(cloud, params)) floor_odom = TransformPlane(T_oc, *f);
    }
    run.segments.emplace_back();
    run.segment_reasons.emplace_back();
    if (!floor_odom) {
      run.segment_reasons.back() = "no floor found yet";
      continue;
    }
    // Track the floor: predicted from the odometry, refitted in this frame.
    const Eigen::Vector4d floor_c =
        RefitPlane(points, TransformPlane(T_oc.Inverse(), *floor_odom), params.floor_refit_band_m);
    floor_odom = TransformPlane(T_oc, floor_c);
    const auto& dets = player.frame(i).detections;
    if (dets.empty()) {
      run.segment_reasons.back() = "no detection";
      continue;
    }
    const auto det = std::max_element(
        dets.begin(), dets.end(), [](const auto& a, const auto& b) { return a.score < b.score; });
    Points above;
    for (const auto& p : points)
      if (floor_c.head<3>().dot(p.cast<double>()) + floor_c[3] > params.floor_band_m)
        above.push_back(p);
    const objects::Segment s = objects::SegmentDetection(above, det->box, K, sp);
    if (s.termination != objects::SegmentationTermination::kSegmented) {
      run.segment_reasons.back() = s.message;
      continue;
    }
    Points seg;
    seg.reserve(s.indices.size());
    for (int j : s.indices) seg.push_back(above[static_cast<size_t>(j)]);
    run.modeler.AddSegment(T_oc, seg, static_cast<int>(k));
    run.segments.back() = std::move(seg);
  }
  if (floor_odom) run.floor_odom = *floor_odom;
  size_t best = 0;
  for (size_t m = 0; m < run.modeler.models().size(); ++m) {
    if (run.modeler.models()[m].NumVoxels() > best) {
      best = run.modeler.models()[m].NumVoxels();
      run.object_model = static_cast<int>(m);
    }
  }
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
  objects::ModelAlignmentParams ap;
  ap.use_global = false;
  ap.yaw_hypotheses = 0;  // the model's axes are the odometry's, not upright
  ap.max_tilt_from_guess_rad = M_PI;
  ap.min_model_coverage = 0.0;  // a full model seen from one side
  Matrix6 fallback = Matrix6::Zero();
  fallback.diagonal() << Eigen::Vector3d::Constant(std::pow(params.observation_sigma_t_m, -2)),
      Eigen::Vector3d::Constant(std::pow(params.observation_sigma_r_rad, -2));
  for (int k : model->keyframes()) {
    const auto& seg = run.segments[static_cast<size_t>(k)];
    if (seg.empty()) continue;
    ++local.frames;
    RelativePoseFactor f;
    f.from = Key::Pose(run.robot, static_cast<uint64_t>(k));
    f.to = Key::Object(run.robot, 0);
    const Pose3 guess =
        run.T_odom_camera[static_cast<size_t>(k)].Inverse() * model->T_world_object();
    f.T_from_to = guess;
    f.information = fallback;
    if (params.align_observations) {
      const objects::ModelAlignmentSummary a =
          objects::AlignModel(model_points, seg, ap, objects::InitialGuess{guess, {0, 0, 0}});
      if (a.termination == objects::ModelAlignmentTermination::kAligned) {
        f.T_from_to = a.T_scene_model;
        f.information = a.information;
        ++local.aligned;
      } else {
        ++local.fallback;
      }
    } else {
      ++local.fallback;
    }
    f.ComputeIsotropicWeights();
    out.push_back(f);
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
  const Eigen::Vector4d floor_c =
      RefitPlane(points, TransformPlane(T_oc.Inverse(), run.floor_odom), params.floor_refit_band_m);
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
