// rendezvous optimize: load a graph, optimise it with the chosen method, write results.
#include <chrono>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "cli_args.h"
#include "commands.h"
#include "optimize_run.h"
#include "rendezvous/interfaces/graph_io.h"

namespace rendezvous::cli {
namespace {

const char* kHelp = R"(usage: rendezvous optimize INPUT [options]

INPUT is a g2o file (2D or 3D), a folder of per-robot g2o files (0.g2o, 1.g2o, ...; GTSAM symbol
keys), or a Kimera-Multi folder (robotK/measurements.csv).

options:
  --method M           centralized (default), dgs (two-stage Distributed Gauss-Seidel, Choudhary
                       et al. 2017) or dgs-refine (dgs, then distributed Newton steps to the optimum)
  --order R1,R2,...    Gauss-Seidel order of the robots (default: flagged-initialisation order)
  --jacobi             Jacobi iterations (all robots in parallel) instead of Gauss-Seidel
  --sor GAMMA          successive over-relaxation factor in (0, 2) (default 1)
  --pose-passes N      dgs: Gauss-Newton passes of the pose stage (default 1, as the paper; 0 with
                       dgs-refine: the refinement solves the pose stage's system instead)
  --tolerance T        dgs: stop each stage when every robot's change is below T (default 0.1)
  --no-flagged-init    use neighbours' estimates before they are initialised
  --objective O        chordal (default; the SE-Sync objective) or geodesic (g2o chi-square)
  --robots N           split a single g2o file into N contiguous robot blocks
  --max-iterations K   Gauss-Newton iterations at most (default 100)
  --output OUT.g2o     write the optimised estimate
  --report OUT.json    write a JSON report (method, robots, poses, edges, cost, iterations,
                       wall_time_s, converged, ...)
  --quiet              no progress lines
  --help               this text

'cost' in the report is always the SE-Sync objective of the result, whatever was optimised.
)";

}  // namespace

int OptimizeCommand(int argc, char** argv) {
  try {
    Args args(argc, argv, 2,
              {"--method", "--objective", "--robots", "--output", "--report", "--max-iterations",
               "--order", "--sor", "--pose-passes", "--tolerance"},
              {"--help", "--quiet", "--jacobi", "--no-flagged-init"});
    if (args.Has("--help")) {
      std::cout << kHelp;
      return 0;
    }
    if (args.positional().size() != 1) throw UsageError("optimize takes exactly one INPUT");
    const std::string input = args.positional()[0];
    OptimizeOptions opt;
    opt.method = args.Get("--method", "centralized");
    opt.objective = optimizer::ObjectiveFromString(args.Get("--objective", "chordal"), "--objective");
    opt.max_iterations = static_cast<int>(args.GetInt("--max-iterations", 100));
    opt.verbose = !args.Has("--quiet");
    opt.jacobi = args.Has("--jacobi");
    opt.sor_gamma = args.GetDouble("--sor", 1.0);
    opt.pose_passes = static_cast<int>(args.GetDouble("--pose-passes", 1));
    opt.tolerance = args.GetDouble("--tolerance", 0.1);
    if (opt.pose_passes < 0) throw ConfigError("--pose-passes", "must be >= 0 (0 only with dgs-refine)");
    if (!(opt.tolerance > 0)) throw ConfigError("--tolerance", "must be > 0");
    opt.flagged_init = !args.Has("--no-flagged-init");
    if (args.Has("--order")) {
      std::string list = args.Get("--order", "");
      size_t pos = 0;
      while (pos <= list.size()) {
        const size_t comma = std::min(list.find(',', pos), list.size());
        const std::string item = list.substr(pos, comma - pos);
        char* end = nullptr;
        const long r = std::strtol(item.c_str(), &end, 10);
        if (item.empty() || *end != '\0' || r < 0) throw UsageError("--order expects robot ids like 0,1,2");
        opt.order.push_back(static_cast<uint32_t>(r));
        pos = comma + 1;
      }
    }
    const long robots = args.GetInt("--robots", 0);
    if (robots < 0) throw UsageError("--robots must be positive");

    const auto t0 = std::chrono::steady_clock::now();
    if (opt.verbose) std::cerr << "[rendezvous] loading " << input << "\n";
    PoseGraph graph = LoadGraph(input);
    if (robots > 0) graph = SplitIntoRobots(graph, static_cast<uint32_t>(robots));
    const double load_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (opt.verbose) {
      std::fprintf(stderr, "[rendezvous] %zu poses, %zu edges, %zu robots (%.3f s)\n",
                   graph.NumVariables(), graph.NumFactors(), graph.RobotIds().size(), load_s);
    }
    OptimizeResult result = RunOptimization(graph, opt);
    result.report["input"] = input;
    result.report["load_time_s"] = load_s;
    PrintSummary(result.report, std::cout);
    if (args.Has("--output")) {
      graph.SetEstimates(result.poses);
      const bool symbols = graph.RobotIds().size() > 1 && robots == 0;
      WriteG2o(graph, args.Get("--output", ""), symbols ? G2oKeyFormat::kGtsamSymbol : G2oKeyFormat::kPlain);
    }
    if (args.Has("--report")) WriteJsonFile(result.report, args.Get("--report", ""));
    return result.converged ? 0 : 1;
  } catch (const UsageError& e) {
    std::cerr << "rendezvous optimize: " << e.what() << "\n";
    return 2;
  } catch (const Error& e) {
    std::cerr << "rendezvous optimize: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous optimize: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rendezvous::cli
