// Benchmark of probabilistic data association for semantic SLAM (Bowman et al., "Probabilistic
// data association for semantic SLAM", ICRA 2017; association::SemanticSlam): (a) the time of
// one keyframe's E step (association weights as ratios of permanents) for 8 detections x 8
// visible landmarks in one block, the worst case after gating, and of the K-best approximation
// for a block too large for the exact sum; (b) synthetic ambiguous scenes (a robot circling
// objects, same-class pairs close together, noisy odometry, misses, false positives, class
// confusion) solved by EM and by the hard (maximum likelihood, Hungarian) baseline: landmark
// count error, landmark position RMSE, ATE and association accuracy.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bench_common.h"
#include "rendezvous/association/e_step.h"
#include "rendezvous/association/semantic_slam.h"
#include "rendezvous/association/synthetic_scene.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/json.h"

namespace rendezvous::bench {
namespace {

namespace assoc = rendezvous::association;
constexpr const char* kProgram = "rendezvous_bench_association";

struct BenchOptions {
  int runs = 1000;  ///< E-step repetitions per timing
  int seeds = 10;   ///< synthetic scenes per method
  int keyframes = 80;
  bool quick = false;
  assoc::synthetic::SceneParams scene;  ///< keyframes and seed are set per run
  std::string json_path;
};

std::optional<int> ParseArgs(int argc, char** argv, BenchOptions* o) {
  CLI::App app("", kProgram);
  cli::Describe(&app,
                std::string(kProgram) +
                    " [--runs 1000] [--seeds 10] [--pair-separation 0.7] [--quick] [--json OUT]",
                "E-step time for 8 detections x 8 landmarks (median, ms), and EM against hard\n"
                "association on synthetic ambiguous scenes (Bowman et al. ICRA 2017).",
                "Tables go to stdout, progress to stderr. Exits 0 after printing the numbers "
                "(no thresholds are asserted), 1 on an error.");
  app.add_option("--runs", o->runs, "E-step repetitions per timing (default 1000)")
      ->option_text("N")
      ->check(CLI::Range(1, 10000000));
  app.add_option("--seeds", o->seeds, "synthetic scenes, each solved by both methods (default 10)")
      ->option_text("K")
      ->check(CLI::Range(0, 100000));
  app.add_option("--keyframes", o->keyframes, "keyframes per scene (default 80)")
      ->option_text("N")
      ->check(CLI::Range(2, 100000));
  app.add_option("--pair-separation", o->scene.pair_separation_m,
                 "distance of the two objects of a same-class pair, metres (default 0.7)")
      ->option_text("M")
      ->check(cli::kFinite & CLI::PositiveNumber);
  app.add_option("--pairs", o->scene.pairs, "same-class pairs per scene (default 2)")
      ->option_text("N")
      ->check(CLI::Range(0, 100));
  app.add_option("--false-positives", o->scene.false_positives,
                 "false positives per keyframe, Poisson mean (default 0.3)")
      ->option_text("X")
      ->check(cli::kFinite & CLI::NonNegativeNumber);
  app.add_option("--odometry-sigma-r", o->scene.odometry_sigma_r_rad,
                 "odometry yaw noise per keyframe, radians (default 0.01)")
      ->option_text("RAD")
      ->check(cli::kFinite & CLI::NonNegativeNumber);
  app.add_option("--class-correct", o->scene.class_correct,
                 "probability that a detection has the true class (default 0.9)")
      ->option_text("P")
      ->check(CLI::Range(0.01, 1.0));
  app.add_flag("--quick", o->quick, "100 runs, 2 scenes of 40 keyframes (the smoke test)");
  app.add_option("--json", o->json_path, "write the results to this JSON file")
      ->option_text("OUT.json");
  if (const auto code = cli::Parse(app, argc, argv)) return code;
  if (o->quick) {
    o->runs = std::min(o->runs, 100);
    o->seeds = std::min(o->seeds, 2);
    o->keyframes = std::min(o->keyframes, 40);
  }
  return std::nullopt;
}

struct Timing {
  double median_ms = 0.0;
  double max_ms = 0.0;
  int approximate_blocks = 0;
};

// One block of n detections and l landmarks, every pair inside the gate (the worst case).
Timing TimeEStep(int n, int l, int runs, const assoc::EStepParams& params, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.01, 1.0);
  std::vector<double> ms;
  Timing t;
  for (int r = 0; r < runs; ++r) {
    Eigen::MatrixXd a(n, l);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < l; ++j) a(i, j) = u(rng);
    }
    Eigen::VectorXd c(n);
    for (int i = 0; i < n; ++i) c[i] = 0.1 * u(rng);
    const auto start = std::chrono::steady_clock::now();
    const assoc::KeyframeWeights w = assoc::ComputeKeyframeWeights(a, c, params);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
    t.approximate_blocks += w.approximate_blocks;
  }
  std::sort(ms.begin(), ms.end());
  t.median_ms = ms[ms.size() / 2];
  t.max_ms = ms.back();
  return t;
}

struct SceneRun {
  uint32_t seed = 0;
  assoc::synthetic::Metrics metrics;
  SolveStats stats;
};

Json MetricsJson(const SceneRun& r) {
  Json j = Json::object();
  j["seed"] = r.seed;
  j["method"] = r.stats.method;
  j["true_landmarks"] = r.metrics.true_landmarks;
  j["estimated_landmarks"] = r.metrics.estimated_landmarks;
  j["landmark_count_error"] = r.metrics.landmark_count_error;
  j["matched"] = r.metrics.matched;
  j["position_rmse_m"] = r.metrics.position_rmse_m;
  j["ate_m"] = r.metrics.ate_m;
  j["association_accuracy"] = r.metrics.association_accuracy;
  j["false_positive_rejection"] = r.metrics.false_positive_rejection;
  AddStatsJson(r.stats, &j);
  return j;
}

int Main(int argc, char** argv) {
  BenchOptions o;
  if (const auto code = ParseArgs(argc, argv, &o)) return *code;
  Json root = Json::object();
  root["benchmark"] = kProgram;
  root["method"] = "Bowman et al. ICRA 2017 (association::SemanticSlam), EM and hard";

  // (a) E-step timing.
  std::fprintf(stderr, "[association] timing the E step, %d runs each\n", o.runs);
  const assoc::EStepParams exact;
  const Timing t88 = TimeEStep(8, 8, o.runs, exact, 1);
  assoc::EStepParams approx;
  approx.max_exact_size = 12;
  const Timing t816 = TimeEStep(8, 16, std::max(1, o.runs / 10), approx, 2);
  std::printf("E step, one block, every pair gated in (median / max over runs):\n");
  std::printf("  8 detections x  8 landmarks, exact permanents : %8.3f / %8.3f ms (target < 5)\n",
              t88.median_ms, t88.max_ms);
  std::printf("  8 detections x 16 landmarks, K-best (K = %d)  : %8.3f / %8.3f ms\n\n",
              approx.approximate_assignments, t816.median_ms, t816.max_ms);
  Json timing = Json::object();
  timing["runs"] = o.runs;
  timing["e_step_8x8_median_ms"] = t88.median_ms;
  timing["e_step_8x8_max_ms"] = t88.max_ms;
  timing["e_step_8x16_kbest_median_ms"] = t816.median_ms;
  timing["e_step_8x16_kbest_max_ms"] = t816.max_ms;
  timing["kbest_k"] = approx.approximate_assignments;
  root["e_step_timing"] = timing;

  // (b) Synthetic ambiguous scenes.
  std::vector<SceneRun> runs;
  for (int s = 0; s < o.seeds; ++s) {
    assoc::synthetic::SceneParams sp = o.scene;
    sp.seed = static_cast<uint32_t>(s + 1);
    sp.keyframes = o.keyframes;
    const assoc::synthetic::Scene scene = assoc::synthetic::MakeScene(sp);
    for (assoc::Method method : {assoc::Method::kEm, assoc::Method::kHard}) {
      assoc::SemanticSlamParams params;
      params.method = method;
      params.box_sigma_fraction = sp.box_sigma_fraction;
      const auto start = std::chrono::steady_clock::now();
      const assoc::SemanticSlamResults r = assoc::synthetic::RunScene(scene, params, 5);
      SceneRun run;
      run.stats =
          StatsOf(method, r,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      run.seed = sp.seed;
      run.metrics = assoc::synthetic::Evaluate(scene, r);
      std::fprintf(stderr, "[association] scene %d/%d %-4s %.1f s\n", s + 1, o.seeds,
                   run.stats.method.c_str(), run.stats.seconds);
      runs.push_back(run);
    }
  }
  Json scenes = Json::object();
  if (!runs.empty()) {
    const assoc::synthetic::SceneParams& sp = o.scene;
    std::printf(
        "Synthetic scenes: %d keyframes on a %g m circle, %d same-class pairs %g m apart + %d "
        "objects,\nodometry %g m / %g rad per keyframe, detection %g, class correct %g, %g false "
        "positives per keyframe.\nLandmarks: those with >= 3 most-likely detections, matched "
        "one-to-one within 1.5 m.\n\n",
        o.keyframes, sp.circle_radius_m, sp.pairs, sp.pair_separation_m, sp.singles,
        sp.odometry_sigma_t_m, sp.odometry_sigma_r_rad, sp.detection_probability, sp.class_correct,
        sp.false_positives);
    std::printf("%5s %-5s %10s %8s %10s %8s %9s %9s %6s\n", "seed", "meth", "landmarks", "count",
                "rmse m", "ate m", "assoc acc", "fp rej", "iters");
    for (const auto& r : runs) {
      std::printf("%5u %-5s %6d/%-3d %8d %10.3f %8.3f %9.3f %9.3f %6d%s\n", r.seed,
                  r.stats.method.c_str(), r.metrics.estimated_landmarks, r.metrics.true_landmarks,
                  r.metrics.landmark_count_error, r.metrics.position_rmse_m, r.metrics.ate_m,
                  r.metrics.association_accuracy, r.metrics.false_positive_rejection,
                  r.stats.em_iterations, r.stats.converged ? "" : "*");
    }
    std::printf("(* EM stopped at max_em_iterations before the tolerances were met)\n\n");
    std::printf("%-5s %12s %10s %8s %9s %9s\n", "mean", "count error", "rmse m", "ate m",
                "assoc acc", "fp rej");
    Json summary = Json::object();
    for (const std::string method : {"em", "hard"}) {
      double count = 0, rmse = 0, ate = 0, acc = 0, fp = 0;
      int k = 0;
      for (const auto& r : runs) {
        if (r.stats.method != method) continue;
        count += r.metrics.landmark_count_error;
        rmse += r.metrics.position_rmse_m;
        ate += r.metrics.ate_m;
        acc += r.metrics.association_accuracy;
        fp += r.metrics.false_positive_rejection;
        ++k;
      }
      std::printf("%-5s %12.2f %10.3f %8.3f %9.3f %9.3f\n", method.c_str(), count / k, rmse / k,
                  ate / k, acc / k, fp / k);
      Json m = Json::object();
      m["landmark_count_error"] = count / k;
      m["position_rmse_m"] = rmse / k;
      m["ate_m"] = ate / k;
      m["association_accuracy"] = acc / k;
      m["false_positive_rejection"] = fp / k;
      summary[method] = m;
    }
    Json per = Json::array();
    for (const auto& r : runs) per.push_back(MetricsJson(r));
    scenes["keyframes"] = o.keyframes;
    scenes["pairs"] = sp.pairs;
    scenes["pair_separation_m"] = sp.pair_separation_m;
    scenes["singles"] = sp.singles;
    scenes["odometry_sigma_t_m"] = sp.odometry_sigma_t_m;
    scenes["odometry_sigma_r_rad"] = sp.odometry_sigma_r_rad;
    scenes["detection_probability"] = sp.detection_probability;
    scenes["class_correct"] = sp.class_correct;
    scenes["false_positives_per_keyframe"] = sp.false_positives;
    scenes["seeds"] = o.seeds;
    scenes["mean"] = summary;
    scenes["runs"] = per;
  }
  root["scenes"] = scenes;
  if (!o.json_path.empty()) {
    WriteJsonFile(root, o.json_path);
    std::fprintf(stderr, "[association] wrote %s\n", o.json_path.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace rendezvous::bench

int main(int argc, char** argv) {
  try {
    return rendezvous::bench::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rendezvous_bench_association: %s\n", e.what());
    return 1;
  }
}
