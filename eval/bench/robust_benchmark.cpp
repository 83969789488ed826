// Benchmark of outlier loop-closure rejection (issue 15): PCM (Mangelson et al. ICRA 2018),
// GNC-TLS (Yang et al. RA-L 2020) and both, around the centralized solver and Distributed
// Gauss-Seidel with refinement, on the dpgo_ros grid1000 graphs with 10 % and 30 % outliers
// split among 10 robots (precision and recall of the kept loop closures against gt_info.xml,
// final cost against the solve on the inliers only, in the same run) and on Kimera-Multi
// outdoor (no outlier ground truth: rejected counts and costs only).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench_common.h"
#include "rendezvous/eval/loop_closure_truth.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/data_root.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/optimizer/robust_solve.h"

namespace rendezvous::bench {
namespace {

namespace opt = rendezvous::optimizer;
constexpr const char* kProgram = "rendezvous_bench_robust";

struct RobustBenchOptions {
  std::string data_root;
  std::string json_path = "robust_benchmark.json";
  std::vector<std::string> methods{"centralized", "dgs-refine"};
  std::vector<std::string> modes{"none", "pcm", "gnc", "pcm+gnc"};
  bool quick = false;
  double gnc_bound_sq = optimizer::GncParams().noise_bound_sq;
  double pcm_threshold = optimizer::PcmParams().consistency_threshold;
};

std::optional<int> ParseRobustBenchArgs(int argc, char** argv, RobustBenchOptions* o) {
  CLI::App app("", kProgram);
  cli::Describe(&app,
                std::string(kProgram) + " [--quick] [--methods M,..] [--modes R,..] [--json F]", "",
                "Table to stdout, progress to stderr, all numbers to F (default "
                "robust_benchmark.json).\nExits 1 when pcm+gnc misses precision >= 0.99, recall "
                ">= 0.95 or a cost within 1 % of\nthe inliers-only solve on a grid1000 graph, or "
                "data is missing under CI=true.");
  app.add_flag("--quick", o->quick, "the grid1000 graphs only (no Kimera-Multi)");
  app.add_option("--methods", o->methods, "centralized and/or dgs-refine (default both)")
      ->delimiter(',')
      ->option_text("M,..");
  app.add_option("--modes", o->modes, "robust modes (default none,pcm,gnc,pcm+gnc)")
      ->delimiter(',')
      ->option_text("R,..");
  app.add_option("--gnc-bound", o->gnc_bound_sq,
                 "GNC-TLS c^2 per factor (default GncParams::noise_bound_sq)")
      ->option_text("C2");
  app.add_option("--pcm-threshold", o->pcm_threshold,
                 "PCM squared Mahalanobis bound (default PcmParams::consistency_threshold)")
      ->option_text("D2");
  app.add_option("--data", o->data_root, "data root (default $RENDEZVOUS_DATA)")
      ->option_text("DIR");
  app.add_option("--json", o->json_path, "JSON output")->option_text("F");
  return cli::Parse(app, argc, argv);
}

struct RobustBenchRow {
  std::string dataset, method, mode;
  size_t loop_closures = 0, rejected = 0;
  bool truth = false;
  eval::RejectionScore score;
  double cost = 0, inliers_cost = 0, ratio = 0, time_s = 0;
  size_t bytes = 0;
  bool ok = true;
};

// Final solve of `graph` with `method`; returns its SE-Sync cost and adds the bytes exchanged.
double RobustBenchSolve(const PoseGraph& graph, const std::string& method, size_t* bytes) {
  std::vector<Pose3> poses;
  if (method == "centralized") {
    poses = opt::ChordalInitialization(graph);
    opt::SolveCentralized(graph, &poses);
  } else {
    opt::DgsParams p;
    p.refine = true;
    const opt::DgsSummary s = opt::RunDistributedGaussSeidel(graph, p, &poses);
    if (bytes) *bytes += s.bytes_sent;
  }
  return opt::ChordalCost(graph, poses);
}

void RunRobustDataset(const std::string& name, const PoseGraph& graph,
                      const eval::LoopClosureTruth* truth, const RobustBenchOptions& options,
                      std::vector<RobustBenchRow>* rows) {
  for (const std::string& method : options.methods) {
    if (method != "centralized" && method != "dgs-refine") {
      throw ConfigError("--methods", "unknown method '" + method + "'");
    }
    // The reference in the same run: the inliers only (grid1000), or no rejection (Kimera).
    double reference = 0;
    if (truth) {
      std::vector<bool> outlier(graph.NumFactors(), false);
      for (size_t e : truth->outliers) outlier.at(e - 1) = true;
      reference =
          RobustBenchSolve(opt::WithoutFactors(graph, outlier, 1e-6, nullptr), method, nullptr);
    }
    for (const std::string& mode_text : options.modes) {
      RobustBenchRow row;
      row.dataset = name;
      row.method = method;
      row.mode = mode_text;
      row.truth = truth != nullptr;
      std::fprintf(stderr, "[robust] %s %s %s\n", name.c_str(), method.c_str(), mode_text.c_str());
      const auto t0 = Clock::now();
      opt::RobustParams p;
      p.mode = opt::RobustModeFromString(mode_text, "--modes");
      p.distributed = method == "dgs-refine";
      p.dgs.refine = true;
      p.gnc.noise_bound_sq = options.gnc_bound_sq;
      p.pcm.consistency_threshold = options.pcm_threshold;
      const opt::RobustResult r = opt::RejectOutliers(graph, p);
      row.bytes = r.pcm.bytes_sent + r.gnc_solver_bytes + r.gnc_weight_bytes;
      row.cost = RobustBenchSolve(r.kept, method, &row.bytes);
      row.time_s = Seconds(t0);
      for (size_t k = 0; k < graph.NumFactors(); ++k) {
        if (opt::IsOdometry(graph.factors()[k])) continue;
        ++row.loop_closures;
        row.rejected += r.rejected[k];
      }
      if (!truth && mode_text == "none") reference = row.cost;
      row.inliers_cost = reference;
      row.ratio = reference > 0 ? row.cost / reference : 0;
      if (truth) {
        row.score = eval::ScoreRejection(*truth, r.rejected);
        if (mode_text == "pcm+gnc") {
          row.ok = row.score.precision >= 0.99 && row.score.recall >= 0.95 &&
                   std::abs(row.ratio - 1.0) <= 0.01;
        }
      }
      rows->push_back(row);
    }
  }
}

void PrintRobustTable(const std::vector<RobustBenchRow>& rows) {
  std::printf("%-24s %-12s %-8s %6s %8s %9s %7s %14s %14s %8s %9s %12s\n", "dataset", "method",
              "robust", "LCs", "rejected", "precision", "recall", "cost", "reference", "ratio",
              "time [s]", "bytes");
  for (const auto& r : rows) {
    char p[16] = "-", rc[16] = "-";
    if (r.truth) {
      std::snprintf(p, sizeof(p), "%.4f", r.score.precision);
      std::snprintf(rc, sizeof(rc), "%.4f", r.score.recall);
    }
    std::printf("%-24s %-12s %-8s %6zu %8zu %9s %7s %14.6g %14.6g %8.5f %9.2f %12zu%s\n",
                r.dataset.c_str(), r.method.c_str(), r.mode.c_str(), r.loop_closures, r.rejected, p,
                rc, r.cost, r.inliers_cost, r.ratio, r.time_s, r.bytes, r.ok ? "" : "  MISSED");
  }
  std::printf(
      "reference: the same method's solve on the inlier loop closures only (grid1000) or "
      "without rejection (Kimera-Multi, no outlier ground truth)\n");
}

int RobustBenchMain(int argc, char** argv) {
  RobustBenchOptions options;
  if (const auto code = ParseRobustBenchArgs(argc, argv, &options)) return *code;
  const std::string root = ResolveDataRoot(options.data_root);
  const auto start = Clock::now();
  std::vector<RobustBenchRow> rows;
  std::vector<std::string> missing;
  for (const char* folder : {"grid1000_10p_outliers", "grid1000_30p_outliers"}) {
    const std::string dir = root + "/multi_robot/outliers/" + folder;
    if (!std::filesystem::exists(dir + "/measurements.g2o")) {
      missing.push_back(dir);
      continue;
    }
    const PoseGraph g = SplitIntoRobots(LoadGraph(dir + "/measurements.g2o"), 10);
    const eval::LoopClosureTruth truth = eval::ReadLoopClosureTruth(dir + "/gt_info.xml");
    RunRobustDataset(folder, g, &truth, options, &rows);
  }
  if (!options.quick) {
    const std::string dir = root + "/multi_robot/kimera_multi/outdoor";
    if (std::filesystem::exists(dir)) {
      RunRobustDataset("kimera_multi_outdoor", LoadGraph(dir), nullptr, options, &rows);
    } else {
      missing.push_back(dir);
    }
  }
  PrintRobustTable(rows);
  for (const auto& m : missing) {
    std::fprintf(stderr, "[robust] %s: dataset missing at %s (set RENDEZVOUS_DATA)\n",
                 UnderCi() ? "FAILED" : "skipping", m.c_str());
  }
  bool ok = true;
  Json j;
  j["benchmark"] = kProgram;
  j["missing_data"] = missing;
  j["rows"] = Json::array();
  for (const auto& r : rows) {
    ok = ok && r.ok;
    Json one{{"dataset", r.dataset},
             {"method", r.method},
             {"robust", r.mode},
             {"loop_closures", r.loop_closures},
             {"rejected", r.rejected},
             {"cost", r.cost},
             {"reference_cost", r.inliers_cost},
             {"cost_ratio", r.ratio},
             {"time_s", r.time_s},
             {"bytes", r.bytes},
             {"meets_targets", r.ok}};
    if (r.truth) {
      one["precision"] = r.score.precision;
      one["recall"] = r.score.recall;
      one["kept_inliers"] = r.score.kept_inliers;
      one["kept_outliers"] = r.score.kept_outliers;
      one["inliers"] = r.score.inliers;
      one["outliers"] = r.score.outliers;
    }
    j["rows"].push_back(std::move(one));
  }
  j["all_ok"] = ok;
  j["total_wall_time_s"] = Seconds(start);
  WriteJsonFile(j, options.json_path);
  std::printf("total wall time: %.2f s\n", Seconds(start));
  if (!missing.empty() && UnderCi()) return 1;
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace rendezvous::bench

int main(int argc, char** argv) {
  try {
    return rendezvous::bench::RobustBenchMain(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rendezvous_bench_robust: %s\n", e.what());
    return 1;
  }
}
