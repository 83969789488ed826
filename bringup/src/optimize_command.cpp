// rendezvous optimize: load a graph, optimise it with the chosen method, write results.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "optimize_run.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/optimizer/robust.h"

namespace rendezvous::cli {
namespace {

const char* kOptimizeAbout =
    R"(INPUT is a g2o file (2D or 3D), a folder of per-robot g2o files (0.g2o, 1.g2o, ...; GTSAM symbol
keys), or a Kimera-Multi folder (robotK/measurements.csv).)";

struct OptimizeArgs {
  std::string input;
  OptimizeOptions opt;
  std::string objective = "chordal";
  long robots = 0;
  std::string output;
  std::string report;
  bool quiet = false;
  bool no_flagged_init = false;
};

int Optimize(OptimizeArgs args) {
  try {
    const std::string& input = args.input;
    OptimizeOptions opt = args.opt;
    opt.objective = optimizer::ObjectiveFromString(args.objective, "--objective");
    opt.verbose = !args.quiet;
    opt.flagged_init = !args.no_flagged_init;
    const long robots = args.robots;
    optimizer::RobustModeFromString(opt.robust, "--robust");  // fail before loading
    RobustEdgesInterOnly(opt.robust_edges);

    const auto t0 = std::chrono::steady_clock::now();
    if (opt.verbose) std::cerr << "[rendezvous] loading " << input << "\n";
    PoseGraph graph = LoadGraph(input);
    if (robots > 0) graph = SplitIntoRobots(graph, static_cast<uint32_t>(robots));
    opt.g2o_symbol_keys = graph.RobotIds().size() > 1 && robots == 0;
    const double load_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (opt.verbose) {
      std::fprintf(stderr, "[rendezvous] %zu poses, %zu edges, %zu robots (%.3f s)\n",
                   graph.NumVariables(), graph.NumFactors(), graph.RobotIds().size(), load_s);
    }
    OptimizeResult result = RunOptimization(graph, opt);
    result.report["input"] = input;
    if (!result.report.contains("robust")) {
      // Not applied: the default mode on a single-robot graph or with a method that does not
      // reject, or no loop closure to judge.
      result.report["robust"] = opt.robust_explicit ? opt.robust : "none";
      result.report["robust_edges"] = opt.robust_edges;
      result.report["rejected_count"] = 0;
      result.report["rejected_edges"] = Json::array();
    }
    result.report["load_time_s"] = load_s;
    PrintSummary(result.report, std::cout);
    if (!args.output.empty()) {
      graph.SetEstimates(result.poses);
      const bool symbols = graph.RobotIds().size() > 1 && robots == 0;
      WriteG2o(graph, args.output, symbols ? G2oKeyFormat::kGtsamSymbol : G2oKeyFormat::kPlain);
    }
    if (!args.report.empty()) WriteJsonFile(result.report, args.report);
    return result.converged ? 0 : 1;
  } catch (const Error& e) {
    std::cerr << "rendezvous optimize: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous optimize: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

void AddOptimizeCommand(CLI::App* app, CommandRun* run) {
  CLI::App* sub = app->add_subcommand(
      "optimize", "optimise a pose graph (g2o file, per-robot g2o folder, Kimera-Multi folder)");
  Describe(sub, "rendezvous optimize INPUT [options]", kOptimizeAbout,
           "'cost' in the report is always the SE-Sync objective of the result, whatever was "
           "optimised.");
  auto a = std::make_shared<OptimizeArgs>();
  OptimizeOptions& o = a->opt;
  sub->add_option("INPUT", a->input, "g2o file, per-robot g2o folder or Kimera-Multi folder")
      ->required();
  sub->add_option("--method", o.method,
                  "centralized (default), dgs (two-stage Distributed Gauss-Seidel, Choudhary\n"
                  "et al. 2017), dgs-refine (dgs, then distributed Newton steps to the optimum),\n"
                  "condensed (robots send condensed graphs, Lazaro et al. 2013) or\n"
                  "condensed-ideal (robots send their whole graphs: the paper's reference)")
      ->option_text("M");
  sub->add_option("--order", o.order,
                  "Gauss-Seidel order of the robots (default: flagged-initialisation order)")
      ->option_text("R1,R2,...")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_flag("--jacobi", o.jacobi,
                "Jacobi iterations (all robots in parallel) instead of Gauss-Seidel");
  sub->add_option("--sor", o.sor_gamma, "successive over-relaxation factor in (0, 2) (default 1)")
      ->option_text("GAMMA")
      ->check(kFinite);
  sub->add_option("--pose-passes", o.pose_passes,
                  "dgs: Gauss-Newton passes of the pose stage (default 1, as the paper; 0 with\n"
                  "dgs-refine: the refinement solves the pose stage's system instead)")
      ->option_text("N")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--tolerance", o.tolerance,
                  "dgs: stop each stage when every robot's change is below T (default 0.1)")
      ->option_text("T")
      ->check(kFinite & CLI::PositiveNumber);
  sub->add_option("--steps", o.steps,
                  "condensed: the robots' maps grow and are exchanged in N steps (default 10)")
      ->option_text("N")
      ->check(CLI::PositiveNumber);
  CLI::Option* robust_option =
      sub->add_option("--robust", o.robust,
                      "outlier loop closures (centralized, dgs, dgs-refine): none, pcm (pairwise\n"
                      "consistency maximisation on inter-robot loop closures, Mangelson et al.\n"
                      "2018), gnc (graduated non-convexity, truncated least squares, Yang et al.\n"
                      "2020, on the loop closures --robust-edges names) or pcm+gnc (both; the\n"
                      "default for graphs with inter-robot loop closures: without this flag a\n"
                      "single-robot graph and the condensed methods run without rejection); the\n"
                      "report lists rejected_edges and rejected_edges_per_robot_pair")
          ->option_text("MODE");
  sub->add_option("--robust-edges", o.robust_edges,
                  "which loop closures GNC judges: all (default, intra-robot ones too) or\n"
                  "inter (inter-robot only)")
      ->option_text("inter|all");
  sub->add_flag("--no-flagged-init", a->no_flagged_init,
                "use neighbours' estimates before they are initialised");
  sub->add_option("--objective", a->objective,
                  "chordal (default; the SE-Sync objective) or geodesic (g2o chi-square)")
      ->option_text("O");
  sub->add_option("--robots", a->robots, "split a single g2o file into N contiguous robot blocks")
      ->option_text("N")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--max-iterations", o.max_iterations,
                  "Gauss-Newton iterations at most (default 100)")
      ->option_text("K");
  sub->add_option("--output", a->output, "write the optimised estimate")->option_text("OUT.g2o");
  sub->add_option("--report", a->report,
                  "write a JSON report (method, robots, poses, edges, cost, iterations,\n"
                  "wall_time_s, converged, ...)")
      ->option_text("OUT.json");
  sub->add_flag("--certify,!--no-certify", o.certify,
                "centralized: verify global optimality (SE-Sync's certificate: minimum\n"
                "eigenvalue of S = Q - Lambda by Lanczos; on by default); the report adds\n"
                "certified, suboptimality_bound and certificate");
  sub->add_flag("--quiet", a->quiet, "no progress lines");
  sub->callback([a, run, robust_option] {
    a->opt.robust_explicit = robust_option->count() > 0;
    *run = [a] { return Optimize(*a); };
  });
}

}  // namespace rendezvous::cli
