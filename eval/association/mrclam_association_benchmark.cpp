// MR.CLAM without landmark ids, in process: every robot's log is played (pyfg_player's
// MakePlayback, ids stripped) into its PointLandmarkMapper with each association method
// (nearest; SemanticSlam's EM, Bowman et al. ICRA 2017 Prop. 2; the hard Hungarian baseline),
// its graph solved centrally, and the map scored against the log's truth (landmark count,
// position RMSE, association accuracy) and the trajectory against the motion capture (ATE, one
// SE(3) alignment per robot). The same mapper and scores as `rendezvous run`, without DDS.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/eval/point_landmark_metrics.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/data_root.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pyfg_io.h"
#include "rendezvous/object_slam/point_landmark_mapper.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/pyfg_player/playback.h"

namespace rendezvous::bench {
namespace {

constexpr const char* kProgram = "rendezvous_bench_mrclam_association";

struct Outcome {
  Json landmarks;
  double ate_m = 0.0;
  double wall_s = 0.0;
};

Outcome RunMethod(const PyfgDataset& d, const ParamNode& mapper_yaml,
                  object_slam::PointAssociation method) {
  const auto t0 = std::chrono::steady_clock::now();
  object_slam::PointMapperParams params = object_slam::PointMapperParams::FromParams(mapper_yaml);
  params.association = method;
  PoseGraph all;
  std::vector<Pose3> est;
  std::map<uint32_t, eval::Sim3> frame;
  std::vector<std::set<uint32_t>> singles;
  double sq = 0.0;
  size_t poses = 0;
  for (uint32_t r = 0; r < d.robots.size(); ++r) {
    object_slam::PointLandmarkMapper m(r, params);
    const auto played = pyfg_player::MakePlayback(d, r, true);
    for (size_t k = 0; k < played.size(); ++k) {
      m.AddKeyframe(k, played[k].T_prev_this, played[k].information);
      for (const auto& o : played[k].observations) {
        object_slam::PointObservation p;
        p.keyframe = k;
        p.t_robot_landmark = o.t_robot_landmark;
        p.covariance = o.covariance;
        m.AddObservation(p);
      }
    }
    m.Finish();
    try {
      m.EstimateNoiseScales();  // applied when the params say auto, as the component does
    } catch (const Error&) {
    }
    const PoseGraph g = m.Graph();
    std::vector<Pose3> x = optimizer::ChordalInitialization(g);
    optimizer::SolveCentralized(g, &x);
    Trajectory ref, e;
    for (size_t v = 0; v < g.NumVariables(); ++v) {
      const Key& key = g.KeyAt(v);
      all.AddVariable(key, x[v]);
      est.push_back(x[v]);
      if (key.kind != KeyKind::kPose) continue;
      const PyfgPose& p = d.robots[r].poses.at(key.index);
      const double stamp = static_cast<double>(ref.size());
      ref.push_back({stamp, Pose3::FromPlanar(p.x, p.y, p.theta)});
      e.push_back({stamp, x[v]});
    }
    for (const auto& f : g.factors()) all.AddFactor(f);
    const eval::AteResult ate = eval::ComputeAte(ref, e);
    frame[r] = ate.S_ref_est;
    singles.push_back({r});
    for (double err : ate.errors) sq += err * err;
    poses += ate.errors.size();
  }
  Outcome out;
  out.landmarks = eval::ScorePointLandmarks(all, est, d, frame, singles);
  out.ate_m = std::sqrt(sq / static_cast<double>(std::max<size_t>(poses, 1)));
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::string Number(const Json& j, int digits) {
  if (!j.is_number()) return "-";
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", digits, j.get<double>());
  return b;
}

int Main(int argc, char** argv) {
  CLI::App app("", kProgram);
  std::string dataset = "multi_robot/mrclam", experiment, json_path;
  std::vector<std::string> methods = {"nearest", "em", "hard"};
  cli::Describe(&app, std::string(kProgram) + " --experiment YAML [--dataset PATH] [--json FILE]",
                "Each association method on MR.CLAM without landmark ids, every robot alone: "
                "association accuracy, landmark count and RMSE, ATE.");
  app.add_option("--experiment", experiment, "experiment YAML whose `mapper` section is used")
      ->required();
  app.add_option("--dataset", dataset, "a .pyfg file or its folder (under RENDEZVOUS_DATA)");
  app.add_option("--methods", methods, "association methods (nearest, em, hard)")->delimiter(',');
  app.add_option("--json", json_path, "write the results here");
  if (const auto code = cli::Parse(app, argc, argv)) return *code;
  const ParamNode root = ParamNode::LoadFile(experiment);
  const std::string path = std::filesystem::exists(dataset) ? dataset : DataPath(dataset);
  const PyfgDataset d = ReadPyfg(FindPyfgFile(path));
  Json results;
  std::printf("%-8s %9s %9s %7s %6s %10s %8s %7s\n", "method", "within", "unassoc", "count", "true",
              "RMSE m", "ATE m", "wall s");
  for (const auto& name : methods) {
    const auto method = object_slam::PointAssociationFromString(name, "--methods");
    const Outcome o = RunMethod(d, root.Section("mapper"), method);
    const Json& a = o.landmarks["association_accuracy"];
    std::printf("%-8s %9s %9zu %7zu %6zu %10s %8.4f %7.1f\n", name.c_str(),
                Number(a["within_robots"], 4).c_str(), a["unassociated"].get<size_t>(),
                o.landmarks["count"].get<size_t>(), o.landmarks["true_count"].get<size_t>(),
                Number(o.landmarks["position_rmse_m"], 4).c_str(), o.ate_m, o.wall_s);
    std::fflush(stdout);
    results[name] = {{"landmarks", o.landmarks}, {"ate_m", o.ate_m}, {"wall_s", o.wall_s}};
  }
  if (!json_path.empty()) WriteJsonFile(results, json_path);
  return 0;
}

}  // namespace
}  // namespace rendezvous::bench

int main(int argc, char** argv) {
  try {
    return rendezvous::bench::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rendezvous_bench_mrclam_association: %s\n", e.what());
    return 1;
  }
}
