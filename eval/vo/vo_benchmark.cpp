// rendezvous_bench_vo: the RGB-D front-end on TUM fr3/cabinet. Prints ATE / RPE against the
// ground truth, time per frame, keyframes and lost frames, and the cabinet landmark against the
// one mapped with ground-truth poses; writes the trajectory (TUM), an OctoMap of the posed
// depth clouds and the object map.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/frontend/pipeline.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/data_root.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/trajectory_io.h"
#include "rendezvous/map_export/object_map.h"
#include "rendezvous/map_export/octomap_builder.h"

namespace {

using namespace rendezvous;

Trajectory ToTrajectory(const frontend::DatasetPlayer& player, const std::vector<Pose3>& poses) {
  Trajectory t;
  for (std::size_t i = 0; i < poses.size(); ++i) t.push_back({player.frame(i).stamp, poses[i]});
  return t;
}

map_export::MapObject ToMapObject(const frontend::CentroidLandmark& l) {
  map_export::MapObject o;
  o.id = Key::Object(0, l.index);
  o.class_name = l.class_name;
  o.T_world_object = Pose3(Eigen::Matrix3d::Identity(), l.position_world);  // world-axis box
  o.extent_m = l.extent_world_m;
  o.covariance.setZero();
  o.covariance.topLeftCorner<3, 3>() = l.covariance;
  o.covariance.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity();  // orientation unknown
  o.observed_by = {0};
  return o;
}

int Run(int argc, char** argv) {
  std::string dataset, out = "out/bench_vo";
  double max_ate = -1.0;
  bool check = false;
  CLI::App app("", "rendezvous_bench_vo");
  cli::Describe(&app, "rendezvous_bench_vo [--dataset DIR] [--out DIR] [--max-ate M] [--check]");
  app.add_option("--dataset", dataset,
                 "TUM-format RGB-D folder (default: $RENDEZVOUS_DATA/rgbd/tum_fr3_cabinet)")
      ->option_text("DIR");
  app.add_option("--out", out,
                 "writes trajectory.tum, map.bt, objects.json, report.json (default: out/bench_vo)")
      ->option_text("DIR");
  app.add_option("--max-ate", max_ate, "exit 1 when the ATE RMSE exceeds M metres")
      ->option_text("M")
      ->check(cli::kFinite);
  app.add_flag("--check", check, "read every output back; exit 1 when one is missing or bad");
  if (const auto code = cli::Parse(app, argc, argv)) return *code;
  if (dataset.empty()) {
    dataset = DataPath("rgbd/tum_fr3_cabinet");
    if (!DataAvailable("rgbd/tum_fr3_cabinet")) {
      std::cerr << "dataset missing: " << dataset << " (set RENDEZVOUS_DATA)\n";
      return UnderCi() ? 1 : kSkipExitCode;
    }
  }
  std::filesystem::create_directories(out);

  const auto player = frontend::DatasetPlayer::Open(dataset);
  const Pose3 T_world_first =
      player.frame(0).T_world_camera ? *player.frame(0).T_world_camera : Pose3();
  const frontend::OdometryRun run =
      frontend::RunOdometry(player, frontend::VoParams(), T_world_first);
  const std::vector<Pose3> poses = run.Poses();
  std::size_t icp_frames = 0;
  for (const auto& f : run.frames) icp_frames += f.used_icp ? 1 : 0;

  Json report = Json::object();
  report["dataset"] = dataset;
  report["frames"] = player.size();
  report["keyframes"] = run.num_keyframes;
  report["lost"] = run.num_lost;
  report["icp_frames"] = icp_frames;
  report["track_ms_per_frame"] = run.track_ms_mean;
  report["total_ms_per_frame"] = run.total_ms_mean;
  std::cout << "fr3/cabinet VO: " << player.size() << " frames, " << run.num_keyframes
            << " keyframes, " << run.num_lost << " lost, " << icp_frames << " refined by ICP\n"
            << "time: " << run.track_ms_mean << " ms per frame tracking, " << run.total_ms_mean
            << " ms with image loading\n";

  WriteTum((std::filesystem::path(out) / "trajectory.tum").string(), ToTrajectory(player, poses));
  double ate_rmse = 0.0;
  const frontend::CentroidLandmarkMap vo_map = frontend::MapObjects(player, poses);
  const auto vo_objects = vo_map.Confirmed();
  if (player.HasGroundTruth()) {
    std::vector<Pose3> truth;
    for (const auto& f : player.frames()) truth.push_back(*f.T_world_camera);
    const auto ate = eval::ComputeAte(ToTrajectory(player, truth), ToTrajectory(player, poses));
    const auto rpe = eval::ComputeRpe(ToTrajectory(player, truth), ToTrajectory(player, poses));
    ate_rmse = ate.translation.rmse;
    std::cout << "ATE RMSE " << ate.translation.rmse << " m (mean " << ate.translation.mean
              << ", max " << ate.translation.max << ", SE(3) Umeyama aligned)\n"
              << "RPE (delta 1 keyframe) " << rpe.translation.rmse << " m, "
              << rpe.rotation_deg.rmse << " deg RMSE\n";
    report["ate_rmse_m"] = ate.translation.rmse;
    report["ate_max_m"] = ate.translation.max;
    report["rpe_translation_rmse_m"] = rpe.translation.rmse;
    report["rpe_rotation_rmse_deg"] = rpe.rotation_deg.rmse;
    const auto gt_objects = frontend::MapObjects(player, truth).Confirmed();
    if (!vo_objects.empty() && !gt_objects.empty()) {
      const auto& v = vo_objects[0];
      const auto& g = gt_objects[0];
      // Both in the ground truth's world frame (VO starts at the first true pose); also after
      // the ATE alignment of the VO trajectory.
      const double error = (v.position_world - g.position_world).norm();
      const double aligned = (ate.S_ref_est * v.position_world - g.position_world).norm();
      std::cout << "cabinet: " << v.frames.size() << " observations, VO position "
                << v.position_world.transpose() << ", with ground-truth poses "
                << g.position_world.transpose() << "; error " << error << " m (" << aligned
                << " m after the ATE alignment); sigma "
                << v.covariance.diagonal().cwiseSqrt().transpose() << " m; extent "
                << v.extent_world_m.transpose() << " m\n";
      report["cabinet_error_m"] = error;
      report["cabinet_error_aligned_m"] = aligned;
      report["cabinet_observations"] = v.frames.size();
    }
  }

  map_export::OctomapParams octo;
  octo.max_range_m = 5.0;
  octo.discretize = true;
  map_export::OctomapBuilder builder(octo);
  frontend::CloudParams cloud;
  cloud.stride = 8;
  for (std::size_t i = 0; i < player.size(); ++i) {
    builder.InsertCloud(frontend::DepthToCloud(player.LoadDepth(i), player.params().camera, cloud),
                        poses[i]);
  }
  builder.WriteOctomap((std::filesystem::path(out) / "map.bt").string());
  std::vector<map_export::MapObject> objects;
  for (const auto& l : vo_objects) objects.push_back(ToMapObject(l));
  map_export::WriteObjectMapJson(objects, (std::filesystem::path(out) / "objects.json").string());
  WriteJsonFile(report, (std::filesystem::path(out) / "report.json").string());
  const auto stats = builder.Stats();
  std::cout << "wrote " << out << "/{trajectory.tum, map.bt (" << stats.occupied_leaves
            << " occupied leaves), objects.json (" << objects.size() << " objects), report.json}\n";

  int rc = 0;
  if (check) {
    const auto back = ReadTum((std::filesystem::path(out) / "trajectory.tum").string());
    const auto tree =
        map_export::OctomapBuilder::ReadOctomap((std::filesystem::path(out) / "map.bt").string());
    const auto objs =
        map_export::ReadObjectMapJson((std::filesystem::path(out) / "objects.json").string());
    if (back.size() != player.size() || tree.Stats().occupied_leaves == 0 || objs.size() != 1) {
      std::cerr << "check failed: " << back.size() << " poses, " << tree.Stats().occupied_leaves
                << " occupied leaves, " << objs.size() << " objects\n";
      rc = 1;
    }
  }
  if (max_ate > 0 && !(ate_rmse <= max_ate)) {
    std::cerr << "ATE RMSE " << ate_rmse << " m exceeds --max-ate " << max_ate << "\n";
    rc = 1;
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "rendezvous_bench_vo: " << e.what() << "\n";
    return 2;
  }
}
