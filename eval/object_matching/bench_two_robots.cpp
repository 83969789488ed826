// rendezvous_bench_two_robots: two robots without known models on TUM fr3/cabinet (thesis
// defence, part 3: objects modeled while mapping, object-object inter-robot loop closures).
// Robot 0 gets frames [0, K), robot 1 frames [K, N); each runs VO in its own frame and models
// the cabinet; the two models are matched (objects::ObjectObjectMatch), the team's graph is
// solved centralized and by Distributed Gauss-Seidel, and robot 1's frame in robot 0's is
// compared with the ground truth. Matching the model against wrong objects must be rejected.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rendezvous/discovery/model_descriptor.h"
#include "rendezvous/eval/metrics.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/data_root.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/map_export/object_map.h"
#include "rendezvous/map_export/trajectory_export.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/dgs.h"
#include "rendezvous/optimizer/objective.h"
#include "two_robots.h"

namespace {

using namespace rendezvous;
namespace om = rendezvous::object_matching;
using Clock = std::chrono::steady_clock;

constexpr double kRadToDeg = 180.0 / M_PI;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct PoseError {
  double t_m = 0.0, r_deg = 0.0;
};
PoseError Difference(const Pose3& est, const Pose3& truth) {
  const Pose3 e = truth.Inverse() * est;
  return {e.t.norm(), Eigen::AngleAxisd(e.R).angle() * kRadToDeg};
}

Trajectory StampedTrajectory(const frontend::DatasetPlayer& player, std::size_t first,
                             const std::vector<Pose3>& poses) {
  Trajectory t;
  for (std::size_t k = 0; k < poses.size(); ++k)
    t.push_back({player.frame(first + k).stamp, poses[k]});
  return t;
}

std::vector<Pose3> RobotPoses(const PoseGraph& g, const std::vector<Pose3>& x, uint32_t robot,
                              std::size_t n) {
  std::vector<Pose3> out;
  for (std::size_t k = 0; k < n; ++k) out.push_back(x[g.IndexOf(Key::Pose(robot, k))]);
  return out;
}

// Oriented box of the model: z along the floor's up normal, x along the footprint's principal
// axis; extent from the 2% / 98% quantiles.
map_export::MapObject ObjectOf(const om::RobotRun& run, const Pose3& T_team_odom) {
  const auto* model = run.Model();
  const Eigen::Vector3d z = run.floor_odom.head<3>().normalized();
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : model->Points()) pts.push_back(model->T_world_object() * p.cast<double>());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - z * z.transpose();
  for (const auto& p : pts) cov += P * (p - mean) * (P * (p - mean)).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Eigen::Vector3d x = es.eigenvectors().col(2).normalized();
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;
  std::vector<double> c[3];
  for (const auto& p : pts) {
    const Eigen::Vector3d q = R.transpose() * (p - mean);
    for (int a = 0; a < 3; ++a) c[a].push_back(q[a]);
  }
  Eigen::Vector3d lo, hi;
  for (int a = 0; a < 3; ++a) {
    std::sort(c[a].begin(), c[a].end());
    lo[a] = c[a][static_cast<size_t>(0.02 * (c[a].size() - 1))];
    hi[a] = c[a][static_cast<size_t>(0.98 * (c[a].size() - 1))];
  }
  map_export::MapObject o;
  o.id = Key::Object(run.robot, 0);
  o.class_name = "cabinet";
  o.T_world_object = T_team_odom * Pose3(R, mean + R * (0.5 * (lo + hi)));
  o.extent_m = hi - lo;
  o.covariance = Matrix6::Identity() * 1e-4;  // not estimated by this benchmark
  o.observed_by = {run.robot};
  return o;
}

int Run(int argc, char** argv) {
  std::string dataset, out = "out/bench_two_robots";
  long split = -1;
  double max_rel_m = -1, max_rel_deg = -1;
  om::RobotParams params;
  double min_match_overlap = objects::ModelAlignmentParams().min_match_overlap;
  const om::VerifiedMatchParams vdefaults;
  double min_object_overlap = vdefaults.min_object_overlap, min_ratio = vdefaults.min_ratio,
         min_score = vdefaults.min_score;
  om::SceneParams scene_params;
  om::VerifiedMatchParams vopt;  // object-view options from the command line
  bool skip_wrong = false;
  double descriptor_voxel_m = 0.0;
  CLI::App app("", "rendezvous_bench_two_robots");
  cli::Describe(&app,
                "rendezvous_bench_two_robots [--dataset DIR] [--out DIR] [--split K]\n"
                "                                   [--max-relative-m M] [--max-relative-deg D]\n"
                "                                   [--no-align-observations]",
                "", "A missing dataset prints SKIP and exits 0 (exit 1 under CI=true).");
  app.get_formatter()->column_width(27);
  app.add_option("--dataset", dataset,
                 "CubeSLAM keyframe folder (default: $RENDEZVOUS_DATA/rgbd/tum_fr3_cabinet)")
      ->option_text("DIR");
  app.add_option("--out", out,
                 "writes robot0.tum, robot1.tum (team frame = robot 0's first camera),\n"
                 "objects.json, report.json (default: out/bench_two_robots)")
      ->option_text("DIR");
  app.add_option("--split", split,
                 "robot 0: frames [0, K), robot 1: frames [K, N) (default: N / 2)")
      ->option_text("K");
  app.add_option("--max-relative-m", max_rel_m,
                 "exit 1 unless the match is accepted, robot 1's frame in robot 0's\n"
                 "(centralized solution) is within M metres and D degrees of the\n"
                 "ground truth, and every wrong object is rejected")
      ->option_text("M")
      ->check(cli::kFinite);
  app.add_option("--max-relative-deg", max_rel_deg, "see --max-relative-m")
      ->option_text("D")
      ->check(cli::kFinite);
  app.add_option("--min-match-overlap", min_match_overlap,
                 "ModelAlignmentParams::min_match_overlap of the candidate search")
      ->option_text("F")
      ->check(cli::kFinite);
  app.add_option("--min-object-overlap", min_object_overlap,
                 "object gate of a hypothesis (default 0.45)")
      ->option_text("F")
      ->check(cli::kFinite);
  app.add_option("--min-score", min_score,
                 "verification score of the best hypothesis (default 0.3)")
      ->option_text("F")
      ->check(cli::kFinite);
  app.add_option("--min-ratio", min_ratio, "best / runner-up verification score (default 1.5)")
      ->option_text("F")
      ->check(cli::kFinite);
  app.add_option("--scene-radius", scene_params.radius_m,
                 "scene context around the object, m (default 3)")
      ->option_text("M")
      ->check(cli::kFinite);
  app.add_option("--descriptor-voxel", descriptor_voxel_m,
                 "match the compact descriptors (discovery::Describe at M metres, what\n"
                 "object_discovery publishes) instead of the full models (default 0: full)")
      ->option_text("M")
      ->check(cli::kFinite);
  app.add_flag("--no-wrong-objects", skip_wrong,
               "skip the wrong-object checks (experiments; fails them)");
  app.add_flag_callback(
      "--keep-floor", [&] { scene_params.remove_floor = false; },
      "keep the floor in the scene clouds");
  app.add_flag_callback(
      "--keep-object", [&] { scene_params.exclude_object_m = 0.0; },
      "keep the object in the scene clouds");
  app.add_flag_callback(
      "--no-align-observations", [&] { params.align_observations = false; },
      "pose-object factors from the odometry only");
  app.add_flag_callback(
      "--object-view-score", [&] { vopt.use_object_view_score = true; },
      "rank by the model-vs-depth visibility score");
  app.add_flag_callback(
      "--no-object-view-score", [&] { vopt.use_object_view_score = false; },
      "do not rank by the model-vs-depth visibility score");
  app.add_flag_callback(
      "--no-frame-object-score", [&] { vopt.use_frame_object_score = false; },
      "do not rank by the junction frame-to-frame object score");
  app.add_option("--object-view-frames", vopt.object_view_frames,
                 "frames of each robot at the junction (default 10, 0: all)")
      ->option_text("N");
  app.add_option("--object-view-tol", vopt.object_view_tol_m,
                 "depth agreement of the object-view scores (default 0.04)")
      ->option_text("M")
      ->check(cli::kFinite);
  if (const auto code = cli::Parse(app, argc, argv)) return *code;
  if (dataset.empty()) dataset = DataPath("rgbd/tum_fr3_cabinet");
  if (!std::filesystem::exists(dataset + "/truth_cam_poses.txt")) {
    if (UnderCi()) {
      std::cerr << "dataset missing under CI: " << dataset << " (set RENDEZVOUS_DATA)\n";
      return 1;
    }
    std::cout << "SKIP: dataset missing: " << dataset << " (set RENDEZVOUS_DATA)\n";
    return kSkipExitCode;
  }
  std::filesystem::create_directories(out);
  const auto t_start = Clock::now();
  const auto player = frontend::DatasetPlayer::Open(dataset);
  const std::size_t n = player.size();
  const std::size_t K = split < 0 ? n / 2 : static_cast<std::size_t>(split);
  if (K < 3 || K + 3 > n) throw ConfigError("--split", "needs at least 3 frames per robot");
  if (!player.HasGroundTruth()) throw ConfigError("--dataset", "needs ground truth to evaluate");

  Json report = Json::object();
  report["dataset"] = dataset;
  report["frames"] = n;
  report["split"] = K;
  std::printf("fr3/cabinet, two robots: robot 0 frames [0, %zu), robot 1 frames [%zu, %zu)\n", K, K,
              n);

  // Ground truth relative to robot 0's first camera; robot 1's odometry frame is its first
  // camera, so its true pose in the team frame is G[K].
  std::vector<Pose3> G;
  const Pose3 T_w_first = *player.frame(0).T_world_camera;
  for (const auto& f : player.frames()) G.push_back(T_w_first.Inverse() * *f.T_world_camera);
  const Pose3 T_true_0_1 = G[K];
  const std::vector<Pose3> G0(G.begin(), G.begin() + K), G1(G.begin() + K, G.end());

  // Each robot on its own.
  std::vector<om::RobotRun> runs;
  runs.push_back(om::RunRobot(player, 0, 0, K, params));
  runs.push_back(om::RunRobot(player, 1, K, n, params));
  std::vector<std::vector<RelativePoseFactor>> obs(2);
  Json robots_json = Json::array();
  for (auto& r : runs) {
    int lost = 0, segs = 0;
    for (const auto& f : r.odometry) lost += f.status == frontend::TrackingStatus::kLost;
    for (const auto& s : r.segments) segs += !s.empty();
    const auto t0 = Clock::now();
    om::ObservationStats os;
    obs[r.robot] = om::ObservationFactors(r, params, &os);
    const double obs_ms = MsSince(t0);
    const auto* m = r.Model();
    std::printf(
        "robot %u: %zu frames, %d lost; VO %.1f ms/frame; %d object segments -> %zu "
        "models; object model %zu voxels from %d segments (modeling %.1f ms/frame); "
        "pose-object factors %d (%d aligned onto the model, %d from the odometry, "
        "%.1f ms)\n",
        r.robot, r.size(), lost, r.vo_ms / r.size(), segs, r.modeler.models().size(),
        m ? m->NumVoxels() : 0, m ? m->num_observations() : 0, r.modeling_ms / r.size(), os.frames,
        os.aligned, os.fallback, obs_ms);
    for (std::size_t k = 0; k < r.size(); ++k)
      if (r.segments[k].empty())
        std::printf("  frame %zu: no segment (%s)\n", r.first + k, r.segment_reasons[k].c_str());
    Json j = Json::object();
    j["robot"] = r.robot;
    j["first_frame"] = r.first;
    j["frames"] = r.size();
    j["lost"] = lost;
    j["segments"] = segs;
    j["models"] = r.modeler.models().size();
    j["model_voxels"] = m ? m->NumVoxels() : 0;
    j["model_observations"] = m ? m->num_observations() : 0;
    j["observation_factors_aligned"] = os.aligned;
    j["observation_factors_odometry"] = os.fallback;
    const auto ate = eval::ComputeAte(StampedTrajectory(player, r.first, r.robot == 0 ? G0 : G1),
                                      StampedTrajectory(player, r.first, r.T_odom_camera));
    for (std::size_t k : {std::size_t(3), std::size_t(10), std::size_t(20), r.size() - 1}) {
      const Pose3& g = (r.robot == 0 ? G0 : G1)[k];
      const Pose3 g_rel = (r.robot == 0 ? G0 : G1)[0].Inverse() * g;
      std::printf(
          "  diag robot %u frame %zu: VO rot %.1f deg, truth rot %.1f deg, diff %.1f deg\n",
          r.robot, k, Eigen::AngleAxisd(r.T_odom_camera[k].R).angle() * kRadToDeg,
          Eigen::AngleAxisd(g_rel.R).angle() * kRadToDeg,
          Eigen::AngleAxisd(g_rel.R.transpose() * r.T_odom_camera[k].R).angle() * kRadToDeg);
    }
    std::printf("  robot %u VO alone: ATE RMSE %.3f m (SE(3) aligned, own frame)\n", r.robot,
                ate.translation.rmse);
    j["vo_ate_rmse_m"] = ate.translation.rmse;
    j["vo_ms_per_frame"] = r.vo_ms / r.size();
    j["modeling_ms_per_frame"] = r.modeling_ms / r.size();
    robots_json.push_back(std::move(j));
  }
  report["robots"] = std::move(robots_json);
  if (!runs[0].Model() || !runs[1].Model()) {
    std::printf("FAIL: a robot has no object model\n");
    WriteJsonFile(report, (std::filesystem::path(out) / "report.json").string());
    return 1;
  }
  // What would cross the radio: each model's compact descriptor (object_discovery's
  // ObjectModelList_ payload), and the junction frames the verification reads.
  Json wire = Json::object();
  const double wire_voxel = descriptor_voxel_m > 0 ? descriptor_voxel_m : 0.02;
  std::vector<discovery::ModelDescriptor> descriptors;
  for (const auto& r : runs) {
    descriptors.push_back(discovery::Describe(*r.Model(), r.floor_odom.head<3>(), wire_voxel,
                                              discovery::kMaxDescriptorPoints));
    std::printf("robot %u model descriptor at %.3f m: %zu points, %zu bytes\n", r.robot, wire_voxel,
                descriptors.back().NumPoints(), discovery::PayloadBytes(descriptors.back()));
    Json j = Json::object();
    j["voxel_m"] = wire_voxel;
    j["points"] = descriptors.back().NumPoints();
    j["payload_bytes"] = discovery::PayloadBytes(descriptors.back());
    wire["robot" + std::to_string(r.robot)] = std::move(j);
  }
  wire["used_by_match"] = descriptor_voxel_m > 0;
  const om::Points model0 =
      descriptor_voxel_m > 0 ? discovery::DescriptorPoints(descriptors[0]) : runs[0].ModelPoints();
  const om::Points model1 =
      descriptor_voxel_m > 0 ? discovery::DescriptorPoints(descriptors[1]) : runs[1].ModelPoints();

  // Object-object match with hypothesis verification on the robots' scenes.
  objects::ModelAlignmentParams ap;
  ap.min_match_overlap = min_match_overlap;
  om::VerifiedMatchParams vp;
  vp.align = ap;
  vp.min_object_overlap = min_object_overlap;
  vp.min_ratio = min_ratio;
  vp.min_score = min_score;
  vp.use_object_view_score = vopt.use_object_view_score;
  vp.use_frame_object_score = vopt.use_frame_object_score;
  vp.object_view_frames = vopt.object_view_frames;
  vp.object_view_tol_m = vopt.object_view_tol_m;
  const Eigen::Vector3d up0 = runs[0].floor_odom.head<3>(), up1 = runs[1].floor_odom.head<3>();
  auto t0 = Clock::now();
  std::vector<om::Scene> scenes;
  for (const auto& r : runs) scenes.push_back(om::SceneCloud(player, r, params, scene_params));
  const double scene_ms = MsSince(t0);
  for (const auto& sc : scenes) {
    std::printf("  frame points:");
    for (const auto& f : sc.frame_points) std::printf(" %zu", f.size());
    std::printf("\n");
  }
  std::printf(
      "scenes (radius %.1f m, floor %s, object %s): robot 0 %zu points, robot 1 %zu "
      "points, %zu + %zu depth views, %.0f ms\n",
      scene_params.radius_m, scene_params.remove_floor ? "removed" : "kept",
      scene_params.exclude_object_m > 0 ? "excluded" : "kept", scenes[0].points.size(),
      scenes[1].points.size(), scenes[0].views.size(), scenes[1].views.size(), scene_ms);
  // The verification's junction data per robot (robot 0's last, robot 1's first
  // object_view_frames frames): uint16 millimetre depth views, int16 millimetre object
  // segments (xyz), a pose each.
  for (std::size_t r = 0; r < scenes.size(); ++r) {
    const om::Scene& sc = scenes[r];
    const std::size_t nf = sc.views.size(),
                      use = std::min<std::size_t>(nf,
                                                  static_cast<std::size_t>(vp.object_view_frames));
    std::size_t bytes = 0;
    for (std::size_t i = 0; i < use; ++i) {
      const std::size_t k = r == 0 ? nf - use + i : i;
      bytes += static_cast<std::size_t>(sc.views[k].width) * sc.views[k].height * 2 +
               (k < sc.frame_object.size() ? sc.frame_object[k].size() * 6 : 0) + 56;
    }
    std::printf("robot %zu junction verification data: %zu frames, %zu bytes\n", r, use, bytes);
    wire["robot" + std::to_string(r)]["junction_frames"] = use;
    wire["robot" + std::to_string(r)]["junction_bytes"] = bytes;
  }
  report["wire"] = wire;
  t0 = Clock::now();
  const om::VerifiedMatch vm =
      om::MatchVerified(model0, up0, scenes[0], model1, up1, scenes[1], vp);
  const objects::ObjectMatchSummary& match = vm.match;
  const double match_ms = MsSince(t0);
  // Evaluation only: the ground truth of T_a_b.
  const Pose3 T_true_a_b =
      runs[0].Model()->T_world_object().Inverse() * T_true_0_1 * runs[1].Model()->T_world_object();
  std::printf("object candidates: %zu kept (of %d yaws), %.0f ms; verification %.0f ms\n",
              vm.hypotheses.size(), vp.yaw_hypotheses, vm.candidates_ms, vm.verify_ms);
  Json hj = Json::array();
  for (size_t i = 0; i < vm.hypotheses.size(); ++i) {
    const auto& h = vm.hypotheses[i];
    const PoseError eo = Difference(h.T_a_b_object, T_true_a_b),
                    e = Difference(h.T_a_b, T_true_a_b);
    std::printf(
        "  hyp %zu%s yaw0 %5.1f: object overlap %.3f/%.3f fit %.4f tilt %.1f %s | "
        "scene overlap %.3f/%.3f free %.3f/%.3f view %.3f (pair a%d/b%d %.3f) score %.3f (before "
        "ICP %.3f) | vs truth: "
        "object %.3f m %.1f deg, after ICP %.3f m %.1f deg\n",
        i,
        static_cast<int>(i) == vm.chosen ? "*" : (static_cast<int>(i) == vm.runner_up ? "'" : " "),
        h.yaw_deg, h.overlap_a, h.overlap_b, h.fitness_rmse_m, h.tilt_rad * kRadToDeg,
        h.gated ? "gated" : "-----", h.scene_overlap_ab, h.scene_overlap_ba, h.free_space_ab,
        h.free_space_ba, h.view_score, h.best_pair_a, h.best_pair_b, h.best_pair_share, h.score,
        h.score_before_icp, eo.t_m, eo.r_deg, e.t_m, e.r_deg);
    std::printf(
        "      object view: a in b's cameras %.3f (free %.3f; %ld consistent, %ld violations, "
        "%ld occluded), b in a's %.3f (free %.3f; %ld/%ld/%ld)\n",
        h.object_view_ab, h.object_free_ab, h.object_consistent_ab, h.object_violations_ab,
        h.object_occluded_ab, h.object_view_ba, h.object_free_ba, h.object_consistent_ba,
        h.object_violations_ba, h.object_occluded_ba);
    {
      const PoseError ej = Difference(h.T_a_b_junction_icp, T_true_a_b);
      std::printf(
          "      frame-to-frame object (junction): %.3f (minus seen-through %.3f); after junction "
          "ICP %.3f (%.3f) (%.3f m %.1f deg vs truth)\n",
          h.frame_object_score, h.frame_object_free, h.frame_object_score_icp,
          h.frame_object_free_icp, ej.t_m, ej.r_deg);
    }
    Json j = Json::object();
    j["frame_object_score"] = h.frame_object_score;
    j["frame_object_score_icp"] = h.frame_object_score_icp;
    j["seed_yaw_deg"] = h.yaw_deg;
    j["object_view_ab"] = h.object_view_ab;
    j["object_view_ba"] = h.object_view_ba;
    j["object_free_ab"] = h.object_free_ab;
    j["object_free_ba"] = h.object_free_ba;
    j["object_overlap_a"] = h.overlap_a;
    j["object_overlap_b"] = h.overlap_b;
    j["object_fitness_rmse_m"] = h.fitness_rmse_m;
    j["tilt_deg"] = h.tilt_rad * kRadToDeg;
    j["gated"] = h.gated;
    j["scene_overlap_ab"] = h.scene_overlap_ab;
    j["scene_overlap_ba"] = h.scene_overlap_ba;
    j["free_space_ab"] = h.free_space_ab;
    j["free_space_ba"] = h.free_space_ba;
    j["score"] = h.score;
    j["score_before_icp"] = h.score_before_icp;
    j["view_score"] = h.view_score;
    j["best_pair_frame_robot0"] = h.best_pair_a;
    j["best_pair_frame_robot1"] = h.best_pair_b;
    j["best_pair_share"] = h.best_pair_share;
    j["object_error_vs_truth_m"] = eo.t_m;
    j["object_error_vs_truth_deg"] = eo.r_deg;
    j["error_vs_truth_m"] = e.t_m;
    j["error_vs_truth_deg"] = e.r_deg;
    j["chosen"] = static_cast<int>(i) == vm.chosen;
    j["runner_up"] = static_cast<int>(i) == vm.runner_up;
    hj.push_back(std::move(j));
  }
  std::printf(
      "object-object match (%zu vs %zu points): %s%s%s; score ratio best / runner-up "
      "%.2f (needs %.2f), object overlap %.3f, %.0f ms\n",
      model0.size(), model1.size(), match.matched() ? "ACCEPTED" : "rejected",
      match.message.empty() ? "" : ": ", match.message.c_str(), vm.ratio, vp.min_ratio,
      match.overlap, match_ms);
  {
    om::Hypothesis ht;
    om::ScoreAt(model0, scenes[0], model1, scenes[1], T_true_a_b, vp, &ht);
    std::printf(
        "  diagnostic (ground truth, evaluation only): scores at the true T_a_b: scene "
        "overlap %.3f/%.3f free %.3f/%.3f view %.3f (pair a%d/b%d %.3f) score %.3f\n",
        ht.scene_overlap_ab, ht.scene_overlap_ba, ht.free_space_ab, ht.free_space_ba, ht.view_score,
        ht.best_pair_a, ht.best_pair_b, ht.best_pair_share, ht.score);
    std::printf(
        "      object view at the true T_a_b: a in b's cameras %.3f (free %.3f; %ld/%ld/%ld), "
        "b in a's %.3f (free %.3f; %ld/%ld/%ld)\n",
        ht.object_view_ab, ht.object_free_ab, ht.object_consistent_ab, ht.object_violations_ab,
        ht.object_occluded_ab, ht.object_view_ba, ht.object_free_ba, ht.object_consistent_ba,
        ht.object_violations_ba, ht.object_occluded_ba);
    std::printf("      frame-to-frame object at the true T_a_b: %.3f; after junction ICP %.3f\n",
                ht.frame_object_score, ht.frame_object_score_icp);
  }
  if (std::getenv("RENDEZVOUS_DUMP_SCENES")) {  // debugging: top-down clouds in a's frame
    const Eigen::Vector3d z = up0.normalized();
    Eigen::Vector3d x = (Eigen::Vector3d::UnitX() - z * z.x()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    auto dump = [&](const std::string& file, const Pose3& T, const om::Points& pts) {
      FILE* f = std::fopen((std::filesystem::path(out) / file).c_str(), "w");
      for (const auto& p : pts) {
        const Eigen::Vector3d q = T * p.cast<double>();
        std::fprintf(f, "%.3f %.3f %.3f\n", q.dot(x), q.dot(y), q.dot(z));
      }
      std::fclose(f);
    };
    auto cams = [&](const om::Scene& sc) {
      om::Points c;
      for (const auto& T : sc.T_object_camera) c.push_back(T.t.cast<float>());
      return c;
    };
    dump("a_model.xyz", Pose3(), model0);
    dump("a_scene.xyz", Pose3(), scenes[0].points);
    dump("a_cams.xyz", Pose3(), cams(scenes[0]));
    std::vector<std::pair<std::string, Pose3>> Ts = {{"truth", T_true_a_b}};
    for (size_t i = 0; i < vm.hypotheses.size(); ++i)
      Ts.push_back({"hyp" + std::to_string(i), vm.hypotheses[i].T_a_b_object});
    for (const auto& [nm, T] : Ts) {
      dump("b_model_" + nm + ".xyz", T, model1);
      dump("b_scene_" + nm + ".xyz", T, scenes[1].points);
      dump("b_cams_" + nm + ".xyz", T, cams(scenes[1]));
    }
  }
  const PoseError match_error = Difference(match.T_a_b, T_true_a_b);
  std::printf(
      "  match transform vs ground truth: %.3f m, %.2f deg (includes both robots' VO "
      "drift)\n",
      match_error.t_m, match_error.r_deg);
  Json mj = Json::object();
  mj["error_vs_truth_m"] = match_error.t_m;
  mj["error_vs_truth_deg"] = match_error.r_deg;
  mj["method"] = "verified";
  mj["hypotheses"] = std::move(hj);
  mj["chosen"] = vm.chosen;
  mj["runner_up"] = vm.runner_up;
  mj["score_ratio"] = std::isfinite(vm.ratio) ? vm.ratio : -1.0;
  mj["min_ratio"] = vp.min_ratio;
  mj["min_score"] = vp.min_score;
  mj["min_object_overlap"] = vp.min_object_overlap;
  mj["scene_points_robot0"] = scenes[0].points.size();
  mj["scene_points_robot1"] = scenes[1].points.size();
  mj["scene_ms"] = scene_ms;
  mj["candidates_ms"] = vm.candidates_ms;
  mj["verify_ms"] = vm.verify_ms;
  mj["accepted"] = match.matched();
  mj["termination"] = objects::ToString(match.termination);
  mj["reason"] = match.message;
  mj["fitness_rmse_m"] = match.fitness_rmse_m;
  mj["overlap"] = match.overlap;
  mj["time_ms"] = match_ms;
  mj["T_a_b"] = PoseToJson(match.T_a_b);
  report["match"] = std::move(mj);

  // Wrong objects: must be rejected.
  // Each with its up direction: the floor patches are in the odometry frame of the robot that
  // saw them, the boxes in their own frame (z up).
  struct Wrong {
    std::string name;
    om::Points points;
    Eigen::Vector3d up;
  };
  std::vector<Wrong> wrong;
  wrong.push_back({"floor patch (robot 0, frame 0, r 0.8 m)",
                   om::FloorPatch(player, runs[0], 0, params, 0.8), up0});
  wrong.push_back({"floor patch (robot 1, last frame, r 0.8 m)",
                   om::FloorPatch(player, runs[1], runs[1].size() - 1, params, 0.8), up1});
  wrong.push_back({"box 0.40 x 0.30 x 0.05 m", om::BoxSurface({0.40, 0.30, 0.05}, 0.01),
                   Eigen::Vector3d::UnitZ()});
  wrong.push_back({"box 1.20 x 0.20 x 0.20 m", om::BoxSurface({1.20, 0.20, 0.20}, 0.01),
                   Eigen::Vector3d::UnitZ()});
  wrong.push_back({"box 0.50 x 0.50 x 1.50 m (tall)", om::BoxSurface({0.50, 0.50, 1.50}, 0.01),
                   Eigen::Vector3d::UnitZ()});
  bool wrong_ok = true;
  Json wj = Json::array();
  if (skip_wrong) wrong.clear();  // experiments only: the check then fails below
  if (skip_wrong) wrong_ok = false;
  for (const auto& [name, pts, up_w] : wrong) {
    for (int r = 0; r < 2; ++r) {
      t0 = Clock::now();
      // The wrong object stands in for robot (1 - r)'s cabinet, with that robot's real scene:
      // the object gate has to reject it (the scene would fit).
      const om::VerifiedMatch wu = om::MatchVerified(r == 0 ? model0 : model1, r == 0 ? up0 : up1,
                                                     scenes[r], pts, up_w, scenes[1 - r], vp);
      const objects::ObjectMatchSummary& w = wu.match;
      const double ms = MsSince(t0);
      std::printf(
          "wrong object: robot %d's model vs %s (%zu points): %s (%s); fitness %.4f m, "
          "overlap %.3f, %.0f ms\n",
          r, name.c_str(), pts.size(), w.matched() ? "ACCEPTED" : "rejected", w.message.c_str(),
          w.fitness_rmse_m, w.overlap, ms);
      wrong_ok &= !w.matched();
      Json j = Json::object();
      j["model_of_robot"] = r;
      j["object"] = name;
      j["points"] = pts.size();
      j["accepted"] = w.matched();
      j["termination"] = objects::ToString(w.termination);
      j["reason"] = w.message;
      j["fitness_rmse_m"] = w.fitness_rmse_m;
      j["overlap"] = w.overlap;
      j["method"] = "verified";
      wj.push_back(j);
    }
  }
  report["wrong_objects"] = wj;
  report["wrong_objects_rejected"] = wrong_ok;

  int rc = 0;
  if (!match.matched()) {
    std::printf("FAIL: the two cabinet models did not match; no team graph\n");
    WriteJsonFile(report, (std::filesystem::path(out) / "report.json").string());
    return 1;
  }

  // The team's graph and its solutions.
  PoseGraph graph = om::BuildTeamGraph(runs[0], runs[1], obs[0], obs[1], match);
  const std::vector<Pose3> initial = graph.estimates();
  std::vector<Pose3> central = initial;
  optimizer::SolverParams sp;
  const optimizer::Summary cs = optimizer::SolveCentralized(graph, &central, sp);
  std::vector<Pose3> dgs;
  optimizer::DgsParams dp;
  dp.rotation_tolerance = 1e-4;
  dp.pose_tolerance = 1e-4;
  dp.refine = true;  // the object factors' ICP information is large: two stages stop far off
  const optimizer::DgsSummary ds = optimizer::RunDistributedGaussSeidel(graph, dp, &dgs);
  std::printf("team graph: %zu variables, %zu factors (%zu inter-robot)\n", graph.NumVariables(),
              graph.NumFactors(), graph.NumInterRobotFactors());
  std::printf("centralized: %s, %d iterations, cost %.4g -> %.4g, %.1f ms\n",
              optimizer::ToString(cs.termination).c_str(), cs.iterations, cs.initial_cost,
              cs.final_cost, cs.wall_time_s * 1e3);
  std::printf(
      "DGS (2 robots): %s, %d rotation + %d pose iterations, cost %.6g (centralized "
      "%.6g), %zu messages, %zu bytes, %.1f ms\n",
      ds.converged ? "converged" : "not converged", ds.rotation_iterations, ds.pose_iterations,
      ds.final_cost, optimizer::ChordalCost(graph, central), ds.messages, ds.bytes_sent,
      ds.wall_time_s * 1e3);

  Json sol = Json::object();
  PoseError central_rel;
  for (const auto& [name, x] :
       {std::pair<const char*, const std::vector<Pose3>*>{"initial", &initial},
        {"centralized", &central},
        {"dgs", &dgs}}) {
    const auto p0 = RobotPoses(graph, *x, 0, runs[0].size());
    const auto p1 = RobotPoses(graph, *x, 1, runs[1].size());
    const PoseError rel = Difference(p1[0], T_true_0_1);
    if (std::string(name) == "centralized") central_rel = rel;
    const auto a0 =
        eval::ComputeAte(StampedTrajectory(player, 0, G0), StampedTrajectory(player, 0, p0));
    const auto a1 =
        eval::ComputeAte(StampedTrajectory(player, K, G1), StampedTrajectory(player, K, p1));
    std::vector<Pose3> all = p0, gall = G;
    all.insert(all.end(), p1.begin(), p1.end());
    const auto team =
        eval::ComputeAte(StampedTrajectory(player, 0, gall), StampedTrajectory(player, 0, all));
    eval::AteParams none;
    none.alignment = eval::TrajectoryAlignment::kNone;
    const auto team_none = eval::ComputeAte(StampedTrajectory(player, 0, gall),
                                            StampedTrajectory(player, 0, all), none);
    const auto r1_none =
        eval::ComputeAte(StampedTrajectory(player, K, G1), StampedTrajectory(player, K, p1), none);
    std::printf(
        "%-11s T_robot0_robot1 error %.3f m, %.2f deg; ATE RMSE robot 0 %.3f m, robot 1 "
        "%.3f m (each SE(3) aligned); team %.3f m (one SE(3) alignment), %.3f m "
        "(unaligned, robot 0's frame); robot 1 unaligned in robot 0's frame %.3f m\n",
        name, rel.t_m, rel.r_deg, a0.translation.rmse, a1.translation.rmse, team.translation.rmse,
        team_none.translation.rmse, r1_none.translation.rmse);
    Json j = Json::object();
    j["relative_error_m"] = rel.t_m;
    j["relative_error_deg"] = rel.r_deg;
    j["T_robot0_robot1"] = PoseToJson(p1[0]);
    j["ate_robot0_m"] = a0.translation.rmse;
    j["ate_robot1_m"] = a1.translation.rmse;
    j["ate_team_m"] = team.translation.rmse;
    j["ate_team_unaligned_m"] = team_none.translation.rmse;
    j["ate_robot1_unaligned_m"] = r1_none.translation.rmse;
    sol[name] = j;
  }
  sol["T_robot0_robot1_true"] = PoseToJson(T_true_0_1);
  sol["centralized"]["termination"] = optimizer::ToString(cs.termination);
  sol["centralized"]["iterations"] = cs.iterations;
  sol["centralized"]["wall_time_s"] = cs.wall_time_s;
  sol["dgs"]["converged"] = ds.converged;
  sol["dgs"]["rotation_iterations"] = ds.rotation_iterations;
  sol["dgs"]["pose_iterations"] = ds.pose_iterations;
  sol["dgs"]["cost"] = ds.final_cost;
  sol["dgs"]["centralized_cost"] = optimizer::ChordalCost(graph, central);
  sol["dgs"]["messages"] = ds.messages;
  sol["dgs"]["bytes_sent"] = ds.bytes_sent;
  sol["dgs"]["wall_time_s"] = ds.wall_time_s;
  report["solution"] = sol;

  // Outputs in the team frame (robot 0's first camera), centralized solution.
  graph.SetEstimates(central);
  auto stamp_of = [&](const Key& k) {
    return player.frame((k.robot_id == 0 ? 0 : K) + k.index).stamp;
  };
  for (uint32_t r = 0; r < 2; ++r)
    map_export::WriteRobotTum(
        graph, r, (std::filesystem::path(out) / ("robot" + std::to_string(r) + ".tum")).string(),
        stamp_of);
  std::vector<map_export::MapObject> objects;
  for (uint32_t r = 0; r < 2; ++r) {
    const Pose3 T_team_object = central[graph.IndexOf(Key::Object(r, 0))];
    const Pose3 T_team_odom = T_team_object * runs[r].Model()->T_world_object().Inverse();
    objects.push_back(ObjectOf(runs[r], T_team_odom));
    objects.back().observed_by = {0, 1};
    std::printf(
        "cabinet as modelled by robot %u: extent %.2f x %.2f x %.2f m, centre [%.3f %.3f "
        "%.3f] m (team frame)\n",
        r, objects.back().extent_m.x(), objects.back().extent_m.y(), objects.back().extent_m.z(),
        objects.back().T_world_object.t.x(), objects.back().T_world_object.t.y(),
        objects.back().T_world_object.t.z());
  }
  map_export::WriteObjectMapJson(objects, (std::filesystem::path(out) / "objects.json").string());
  const double total_s = MsSince(t_start) / 1e3;
  report["wall_time_s"] = total_s;
  WriteJsonFile(report, (std::filesystem::path(out) / "report.json").string());
  std::printf("wrote %s/{robot0.tum, robot1.tum, objects.json, report.json}; %.1f s in all\n",
              out.c_str(), total_s);

  if (max_rel_m > 0 || max_rel_deg > 0) {
    if (!wrong_ok) {
      std::printf("FAIL: a wrong object was accepted\n");
      rc = 1;
    }
    if (max_rel_m > 0 && !(central_rel.t_m <= max_rel_m)) {
      std::printf("FAIL: relative-transform error %.3f m > %.3f m\n", central_rel.t_m, max_rel_m);
      rc = 1;
    }
    if (max_rel_deg > 0 && !(central_rel.r_deg <= max_rel_deg)) {
      std::printf("FAIL: relative-transform error %.2f deg > %.2f deg\n", central_rel.r_deg,
                  max_rel_deg);
      rc = 1;
    }
    if (rc == 0)
      std::printf(
          "PASS: match accepted, relative-transform error %.3f m / %.2f deg within "
          "%.3f m / %.2f deg, wrong objects rejected\n",
          central_rel.t_m, central_rel.r_deg, max_rel_m, max_rel_deg);
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "rendezvous_bench_two_robots: " << e.what() << "\n";
    return 2;
  }
}
