// Benchmark: our centralized chordal solver against Ceres on the SE-Sync objective, both started
// from one chordal initialisation, on the shared pose-graph benchmarks.
//
// Ceres minimises exactly the objective our solver minimises (Rosen et al. IJRR 2019 Eq. 11):
// per edge r = (sqrt(kappa) vec(R_j - R_i R_ij), sqrt(tau) (t_j - t_i - R_i t_ij)), rotations as
// unit quaternions on EigenQuaternionManifold, pose 0 held constant. Both results are scored by
// our ChordalCost and compared with the certified optima F* of the data README. Our result is
// then verified by SE-Sync's certificate (optimizer/certificate.h): `certified`, the
// suboptimality bound and the certificate's time.
// Only this file includes Ceres.

#include <ceres/ceres.h>
#include <ceres/version.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench_common.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/data_root.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/certificate.h"
#include "rendezvous/optimizer/objective.h"

namespace rendezvous::bench {
namespace {

namespace opt = rendezvous::optimizer;

// A solver "reaches" the optimum when |F - F*| / F* is below this.
constexpr double kGapTolerance = 1e-4;
// Iteration cap of both solvers.
constexpr int kMaxIterations = 200;

struct BenchOptions {
  std::vector<std::string> files = {"sphere2500", "torus3D", "cubicle", "smallGrid3D",
                                    "parking-garage"};
  std::string data_root;                    ///< empty: RENDEZVOUS_DATA / default
  std::string json_path;                    ///< empty: no JSON
  std::vector<int> ceres_threads = {1, 2};  ///< one Ceres row per entry
  int repeat = 1;                           ///< solves per solver; the fastest is reported
  bool ceres_report = false;                ///< print Ceres' FullReport to stderr
};

// Returns the exit code when the program should stop (after --help or a usage error).
std::optional<int> ParseArgs(int argc, char** argv, BenchOptions* options) {
  CLI::App app("", "rendezvous_bench_solvers");
  char footer[512];
  std::snprintf(footer, sizeof footer,
                "Exits 1 when a solver ends farther than %g (relative) from F*, or when data is\n"
                "missing under CI=true; skips missing data otherwise.",
                kGapTolerance);
  cli::Describe(
      &app,
      "rendezvous_bench_solvers [--files a,b,c] [--data DIR] [--json OUT.json]\n"
      "                                [--ceres-threads 1,2] [--repeat N] [--ceres-report]",
      "", footer);
  app.add_option("--files", options->files,
                 "pose graphs under DIR/pose_graphs (name without .g2o, or a\n"
                 "path to a .g2o file); default sphere2500,torus3D,cubicle,\n"
                 "smallGrid3D,parking-garage")
      ->option_text("a,b,c")
      ->delimiter(',')
      ->allow_extra_args(false);
  app.add_option("--data", options->data_root,
                 "data root (default $RENDEZVOUS_DATA, else the shared data)")
      ->option_text("DIR");
  app.add_option("--json", options->json_path, "also write the table as JSON")
      ->option_text("OUT.json");
  app.add_option("--ceres-threads", options->ceres_threads,
                 "one Ceres run per thread count (default 1,2)")
      ->option_text("1,2")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->check(CLI::Range(1, 64));
  app.add_option("--repeat", options->repeat,
                 "solve N times from the same initialisation, report the fastest")
      ->option_text("N")
      ->check(CLI::Range(1, 64));
  app.add_flag("--ceres-report", options->ceres_report,
               "print Ceres' full report (time per stage) to stderr");
  return cli::Parse(app, argc, argv);
}

// Name as shown in the table, and path of the g2o file.
struct GraphFile {
  std::string name;
  std::string path;
};

GraphFile ResolveFile(const std::string& data_root, const std::string& entry) {
  const std::filesystem::path p(entry);
  if (p.extension() == ".g2o" || entry.find('/') != std::string::npos) {
    return {p.stem().string(), entry};
  }
  return {entry, data_root + "/pose_graphs/" + entry + ".g2o"};
}

// Ceres residual of one relative-pose factor on the SE-Sync objective: 9 rotation entries
// sqrt(kappa) vec(R_j - R_i R_ij) (column-major) and 3 translation entries
// sqrt(tau) (t_j - t_i - R_i t_ij). Frames as in RelativePoseFactor: (R_ij, t_ij) = T_from_to.
// Ceres' cost is half the sum of squares, i.e. F / 2.
class ChordalEdgeResidual {
 public:
  explicit ChordalEdgeResidual(const RelativePoseFactor& factor)
      : R_ij_(factor.T_from_to.R),
        t_ij_(factor.T_from_to.t),
        sqrt_kappa_(std::sqrt(factor.kappa)),
        sqrt_tau_(std::sqrt(factor.tau)) {}

  // Quaternions in Eigen's memory order (x, y, z, w), kept unit by EigenQuaternionManifold.
  template <typename T>
  bool operator()(const T* q_i_ptr, const T* t_i_ptr, const T* q_j_ptr, const T* t_j_ptr,
                  T* residual_ptr) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_i(q_i_ptr);
    const Eigen::Map<const Eigen::Quaternion<T>> q_j(q_j_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_i(t_i_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_j(t_j_ptr);
    const Eigen::Matrix<T, 3, 3> R_i = q_i.toRotationMatrix();
    const Eigen::Matrix<T, 3, 3> R_j = q_j.toRotationMatrix();
    Eigen::Map<Eigen::Matrix<T, 3, 3>> r_rotation(residual_ptr);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r_translation(residual_ptr + 9);
    r_rotation = T(sqrt_kappa_) * (R_j - R_i * R_ij_.cast<T>());
    r_translation = T(sqrt_tau_) * (t_j - t_i - R_i * t_ij_.cast<T>());
    return true;
  }

  static ceres::CostFunction* Create(const RelativePoseFactor& factor) {
    return new ceres::AutoDiffCostFunction<ChordalEdgeResidual, 12, 4, 3, 4, 3>(
        new ChordalEdgeResidual(factor));
  }

 private:
  Eigen::Matrix3d R_ij_;
  Eigen::Vector3d t_ij_;
  double sqrt_kappa_;
  double sqrt_tau_;
};

// One solver's result on one file.
struct SolverRun {
  std::string solver;
  int threads = 1;
  bool ok = false;          ///< ran without error
  double solve_s = 0.0;     ///< fastest of the repetitions, including problem set-up
  double internal_s = 0.0;  ///< the solver's own timer (Summary / ceres total_time)
  int iterations = 0;
  double final_cost = std::numeric_limits<double>::quiet_NaN();   ///< our ChordalCost
  double solver_cost = std::numeric_limits<double>::quiet_NaN();  ///< the solver's own F
  std::string termination;
  std::string message;
};

// `lagged` false: the solver as it was before steps from an earlier factor (a numeric
// factorisation every iteration), row "ours-fact", the baseline measured in the same run.
SolverRun RunOurs(const PoseGraph& graph, const std::vector<Pose3>& init, int repeat, bool lagged,
                  std::vector<Pose3>* result) {
  SolverRun run;
  run.solver = lagged ? "ours" : "ours-fact";
  opt::SolverParams params;
  params.objective = opt::Objective::kChordal;
  params.max_iterations = kMaxIterations;
  if (!lagged) params.max_lagged_cg_iterations = 0;
  run.solve_s = std::numeric_limits<double>::infinity();
  for (int rep = 0; rep < repeat; ++rep) {
    std::vector<Pose3> poses = init;
    const auto start = Clock::now();
    const opt::Summary summary = opt::SolveCentralized(graph, &poses, params);
    const double elapsed = Seconds(start);
    if (elapsed < run.solve_s) {
      run.solve_s = elapsed;
      run.internal_s = summary.wall_time_s;
    }
    run.iterations = summary.iterations;
    run.solver_cost = summary.final_cost;
    run.termination = opt::ToString(summary.termination);
    run.message = summary.message;
    run.ok = summary.termination != opt::TerminationType::kFailure;
    run.final_cost = opt::ChordalCost(graph, poses);
    *result = std::move(poses);
  }
  return run;
}

SolverRun RunCeres(const PoseGraph& graph, const std::vector<Pose3>& init, int threads, int repeat,
                   bool print_report) {
  SolverRun run;
  run.solver = "ceres";
  run.threads = threads;
  run.solve_s = std::numeric_limits<double>::infinity();

  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  options.max_num_iterations = kMaxIterations;
  options.num_threads = threads;
  options.minimizer_progress_to_stdout = false;
  options.logging_type = ceres::SILENT;
  std::string why;
  if (!options.IsValid(&why)) {
    run.termination = "failure";
    run.message = "invalid Ceres options: " + why;
    return run;
  }

  const size_t n = graph.NumVariables();
  // Dense indices of each factor's poses, looked up once (not timed, like graph loading).
  std::vector<std::pair<size_t, size_t>> ends;
  ends.reserve(graph.NumFactors());
  for (const auto& f : graph.factors())
    ends.emplace_back(graph.IndexOf(f.from), graph.IndexOf(f.to));

  for (int rep = 0; rep < repeat; ++rep) {
    const auto start = Clock::now();
    std::vector<double> quaternions(4 * n);
    std::vector<double> translations(3 * n);
    for (size_t k = 0; k < n; ++k) {
      const Eigen::Quaterniond q = Eigen::Quaterniond(init[k].R).normalized();
      std::copy(q.coeffs().data(), q.coeffs().data() + 4, &quaternions[4 * k]);
      std::copy(init[k].t.data(), init[k].t.data() + 3, &translations[3 * k]);
    }
    // One manifold shared by every rotation block; owned here, not by the problem.
    auto manifold = std::make_unique<ceres::EigenQuaternionManifold>();
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    for (size_t k = 0; k < n; ++k) {
      problem.AddParameterBlock(&quaternions[4 * k], 4, manifold.get());
      problem.AddParameterBlock(&translations[3 * k], 3);
    }
    for (size_t e = 0; e < graph.NumFactors(); ++e) {
      const auto [i, j] = ends[e];
      problem.AddResidualBlock(ChordalEdgeResidual::Create(graph.factors()[e]), nullptr,
                               &quaternions[4 * i], &translations[3 * i], &quaternions[4 * j],
                               &translations[3 * j]);
    }
    // Gauge: pose 0 stays where the initialisation put it, as in SolveCentralized.
    problem.SetParameterBlockConstant(&quaternions[0]);
    problem.SetParameterBlockConstant(&translations[0]);

    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    std::vector<Pose3> poses(n);
    for (size_t k = 0; k < n; ++k) {
      poses[k] = Pose3::FromQuaternion(Eigen::Map<const Eigen::Quaterniond>(&quaternions[4 * k]),
                                       Eigen::Map<const Eigen::Vector3d>(&translations[3 * k]));
    }
    const double elapsed = Seconds(start);
    if (elapsed < run.solve_s) {
      run.solve_s = elapsed;
      run.internal_s = summary.total_time_in_seconds;
    }
    // Steps taken; Ceres' own list also holds iteration 0 (the initial point).
    run.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
    run.solver_cost = 2.0 * summary.final_cost;
    run.termination = ceres::TerminationTypeToString(summary.termination_type);
    run.message = summary.message;
    run.ok = summary.IsSolutionUsable();
    run.final_cost = opt::ChordalCost(graph, poses);
    if (print_report) std::fprintf(stderr, "%s\n", summary.FullReport().c_str());
  }
  return run;
}

std::string SolverLabel(const SolverRun& run) {
  if (run.solver == "ceres") return "ceres-" + std::to_string(run.threads) + "t";
  return run.solver;
}

struct FileResult {
  GraphFile file;
  size_t poses = 0;
  size_t edges = 0;
  double f_star = std::numeric_limits<double>::quiet_NaN();  ///< NaN when unknown
  double load_s = 0.0;
  double init_s = 0.0;
  double initial_cost = 0.0;
  std::vector<SolverRun> runs;
  opt::Certificate certificate;  ///< of our solver's result
};

double RelativeGap(double cost, double f_star) { return (cost - f_star) / f_star; }

bool WithinTolerance(const SolverRun& run, double f_star) {
  if (!run.ok || !std::isfinite(run.final_cost)) return false;
  if (std::isnan(f_star)) return true;  // no certified optimum to compare with
  return std::abs(RelativeGap(run.final_cost, f_star)) <= kGapTolerance;
}

void PrintTable(const std::vector<FileResult>& results) {
  std::printf("%-15s %-9s %10s %10s %6s %18s %11s %11s %4s\n", "file", "solver", "solve_s", "e2e_s",
              "iters", "final_cost", "rel_gap", "ours/this", "ok");
  for (const auto& r : results) {
    const SolverRun* ours = nullptr;
    for (const auto& run : r.runs) {
      if (run.solver == "ours") ours = &run;
    }
    for (const auto& run : r.runs) {
      char gap[32] = "n/a";
      if (!std::isnan(r.f_star))
        std::snprintf(gap, sizeof(gap), "%.3e", RelativeGap(run.final_cost, r.f_star));
      char ratio[32] = "-";
      if (run.solver != "ours" && ours != nullptr && run.solve_s > 0) {
        std::snprintf(ratio, sizeof(ratio), "%.3f", ours->solve_s / run.solve_s);
      }
      std::printf("%-15s %-9s %10.4f %10.4f %6d %18.10g %11s %11s %4s\n", r.file.name.c_str(),
                  SolverLabel(run).c_str(), run.solve_s, r.load_s + r.init_s + run.solve_s,
                  run.iterations, run.final_cost, gap, ratio,
                  WithinTolerance(run, r.f_star) ? "yes" : "NO");
    }
  }
  std::printf("\n%-15s %7s %7s %10s %10s %18s %14s\n", "file", "poses", "edges", "load_s", "init_s",
              "init_cost", "F*");
  for (const auto& r : results) {
    std::printf("%-15s %7zu %7zu %10.4f %10.4f %18.10g %14.10g\n", r.file.name.c_str(), r.poses,
                r.edges, r.load_s, r.init_s, r.initial_cost, r.f_star);
  }
  std::printf(
      "\nCertificate of our result (SE-Sync: lambda_min of S = Q - Lambda, certified when >= "
      "-eta;\n"
      "bound = F - dual bound >= F - f*):\n");
  std::printf("%-15s %9s %3s %13s %11s %11s %8s %9s %9s\n", "file", "certified", "d", "lambda_min",
              "eta", "bound", "lanczos", "cert_s", "cert/ours");
  for (const auto& r : results) {
    const opt::Certificate& c = r.certificate;
    double ours_s = 0.0;
    for (const auto& run : r.runs) {
      if (run.solver == "ours") ours_s = run.solve_s;
    }
    std::printf("%-15s %9s %3d %13.4e %11.3e %11.3e %8d %9.4f %9.3f\n", r.file.name.c_str(),
                c.certified ? "yes" : "NO", c.dimension, c.min_eigenvalue, c.eta,
                c.suboptimality_bound, c.lanczos_iterations, c.time_s,
                ours_s > 0 ? c.time_s / ours_s : 0.0);
  }
  std::printf("\n");
  for (const auto& r : results) {
    for (const auto& run : r.runs) {
      if (run.solver != "ours") continue;
      std::printf("%s end to end: %.3f s\n", r.file.name.c_str(),
                  r.load_s + r.init_s + run.solve_s);
    }
  }
}

Json ToJson(const std::vector<FileResult>& results, const std::string& data_root, int repeat,
            bool all_ok) {
  Json root = Json::object();
  root["benchmark"] = "rendezvous_bench_solvers";
  root["objective"] = "chordal (SE-Sync, Rosen et al. IJRR 2019)";
  root["data_root"] = data_root;
  root["ceres_version"] = CERES_VERSION_STRING;
  root["max_iterations"] = kMaxIterations;
  root["repeat"] = repeat;
  root["gap_tolerance"] = kGapTolerance;
  root["all_within_tolerance"] = all_ok;
  Json files = Json::array();
  for (const auto& r : results) {
    Json f = Json::object();
    f["file"] = r.file.name;
    f["path"] = r.file.path;
    f["poses"] = r.poses;
    f["edges"] = r.edges;
    f["f_star"] = std::isnan(r.f_star) ? Json() : Json(r.f_star);
    f["load_s"] = r.load_s;
    f["init_s"] = r.init_s;
    f["initial_cost"] = r.initial_cost;
    const SolverRun* ours = nullptr;
    for (const auto& run : r.runs) {
      if (run.solver == "ours") ours = &run;
    }
    Json runs = Json::array();
    for (const auto& run : r.runs) {
      Json j = Json::object();
      j["solver"] = SolverLabel(run);
      j["threads"] = run.threads;
      j["solve_s"] = run.solve_s;
      j["solver_internal_s"] = run.internal_s;
      j["end_to_end_s"] = r.load_s + r.init_s + run.solve_s;
      j["iterations"] = run.iterations;
      j["final_cost"] = run.final_cost;
      j["solver_reported_cost"] = run.solver_cost;
      j["relative_gap"] =
          std::isnan(r.f_star) ? Json() : Json(RelativeGap(run.final_cost, r.f_star));
      if (run.solver != "ours" && ours != nullptr && run.solve_s > 0) {
        j["ratio_ours_over_this"] = ours->solve_s / run.solve_s;
      }
      j["termination"] = run.termination;
      j["message"] = run.message;
      j["within_tolerance"] = WithinTolerance(run, r.f_star);
      runs.push_back(std::move(j));
    }
    f["runs"] = std::move(runs);
    const opt::Certificate& c = r.certificate;
    Json cert = Json::object();
    cert["certified"] = c.certified;
    cert["suboptimality_bound"] = c.suboptimality_bound;
    cert["min_eigenvalue"] = c.min_eigenvalue;
    cert["max_eigenvalue"] = c.max_eigenvalue;
    cert["eta"] = c.eta;
    cert["dimension"] = c.dimension;
    cert["dual_bound"] = c.dual_bound;
    cert["lanczos_iterations"] = c.lanczos_iterations;
    cert["lanczos_converged"] = c.lanczos_converged;
    cert["time_s"] = c.time_s;
    cert["message"] = c.message;
    f["certificate"] = std::move(cert);
    files.push_back(std::move(f));
  }
  root["files"] = std::move(files);
  return root;
}

int Main(int argc, char** argv) {
  BenchOptions options;
  if (const auto code = ParseArgs(argc, argv, &options)) return *code;
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    std::fprintf(stderr, "rendezvous_bench_solvers: this Ceres was built without SuiteSparse\n");
    return 1;
  }
  const std::string data_root = ResolveDataRoot(options.data_root);

  std::vector<GraphFile> files;
  for (const auto& entry : options.files) {
    GraphFile file = ResolveFile(data_root, entry);
    if (!std::filesystem::exists(file.path)) {
      if (UnderCi()) {
        std::fprintf(stderr, "[bench] dataset missing under CI: %s (set RENDEZVOUS_DATA)\n",
                     file.path.c_str());
        return 1;
      }
      std::fprintf(stderr, "[bench] skipping %s: dataset missing at %s (set RENDEZVOUS_DATA)\n",
                   file.name.c_str(), file.path.c_str());
      continue;
    }
    files.push_back(file);
  }
  if (files.empty()) {
    std::printf("skipped: no pose-graph data under %s (set RENDEZVOUS_DATA or --data)\n",
                data_root.c_str());
    return kSkipExitCode;
  }

  std::vector<FileResult> results;
  bool all_ok = true;
  for (const auto& file : files) {
    FileResult r;
    r.file = file;
    if (auto it = CertifiedOptima().find(file.name); it != CertifiedOptima().end()) {
      r.f_star = it->second;
    }
    std::fprintf(stderr, "[bench] %s: loading %s\n", file.name.c_str(), file.path.c_str());
    auto start = Clock::now();
    const PoseGraph graph = ReadG2o(file.path);
    r.load_s = Seconds(start);
    r.poses = graph.NumVariables();
    r.edges = graph.NumFactors();
    std::fprintf(stderr, "[bench] %s: %zu poses, %zu edges, loaded in %.3f s\n", file.name.c_str(),
                 r.poses, r.edges, r.load_s);

    start = Clock::now();
    const std::vector<Pose3> init = opt::ChordalInitialization(graph);
    r.init_s = Seconds(start);
    r.initial_cost = opt::ChordalCost(graph, init);
    std::fprintf(stderr, "[bench] %s: chordal initialisation cost %.10g in %.3f s\n",
                 file.name.c_str(), r.initial_cost, r.init_s);

    std::vector<Pose3> ours, baseline;
    r.runs.push_back(RunOurs(graph, init, options.repeat, true, &ours));
    r.certificate = opt::VerifyGlobalOptimality(graph, ours, r.runs.back().final_cost);
    r.runs.push_back(RunOurs(graph, init, options.repeat, false, &baseline));
    std::fprintf(stderr,
                 "[bench] %s: certificate %s, lambda_min %.4e (eta %.3e), bound %.3e, %d Lanczos "
                 "steps, %.3f s\n",
                 file.name.c_str(), r.certificate.certified ? "certified" : "NOT certified",
                 r.certificate.min_eigenvalue, r.certificate.eta, r.certificate.suboptimality_bound,
                 r.certificate.lanczos_iterations, r.certificate.time_s);
    for (int threads : options.ceres_threads) {
      r.runs.push_back(RunCeres(graph, init, threads, options.repeat, options.ceres_report));
    }
    for (const auto& run : r.runs) {
      const bool ok = WithinTolerance(run, r.f_star);
      all_ok = all_ok && ok;
      std::fprintf(stderr, "[bench] %s: %-9s cost %.10g, %d iterations, %.3f s (%s: %s)%s\n",
                   file.name.c_str(), SolverLabel(run).c_str(), run.final_cost, run.iterations,
                   run.solve_s, run.termination.c_str(), run.message.c_str(),
                   ok ? "" : "  <-- not within tolerance of F*");
    }
    results.push_back(std::move(r));
  }

  PrintTable(results);
  if (!options.json_path.empty()) {
    WriteJsonFile(ToJson(results, data_root, options.repeat, all_ok), options.json_path);
    std::fprintf(stderr, "[bench] wrote %s\n", options.json_path.c_str());
  }
  if (!all_ok) {
    std::fprintf(stderr, "[bench] FAILED: a solver ended farther than %g (relative) from F*\n",
                 kGapTolerance);
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace rendezvous::bench

int main(int argc, char** argv) {
  try {
    return rendezvous::bench::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rendezvous_bench_solvers: %s\n", e.what());
    return 1;
  }
}
