// rendezvous demo / generate-grid: the built-in multi-robot grid world.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli_args.h"
#include "commands.h"
#include "optimize_run.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/simulator/grid_world.h"

namespace rendezvous::cli {
namespace {

const char* kDemoHelp = R"(usage: rendezvous demo [options]

Generates a multi-robot 3D grid world (as in the Distributed Gauss-Seidel papers), optimises
the team's pose graph and writes DIR/report.json, DIR/graph/K.g2o (per-robot input),
DIR/result.g2o and DIR/ground_truth.g2o.

options:
  --robots N      robots (default 4)
  --side S        each robot's block is S x S x S poses (default 5)
  --seed K        random seed (default 1)
  --method M      dgs-refine (default), dgs or centralized
  --out DIR       output folder (default out/demo)
  --quiet         no progress lines
  --help          this text
)";

const char* kGridHelp = R"(usage: rendezvous generate-grid --out DIR [options]

Writes a multi-robot grid world as DIR/K.g2o per robot (GTSAM symbol keys, inter-robot edges
in both robots' files), DIR/fullGraph.g2o and DIR/ground_truth.g2o.

options:
  --robots N      robots (default 4)
  --side S        each robot's block is S x S x S poses (default 5)
  --seed K        random seed (default 1)
  --out DIR       output folder (required)
  --help          this text
)";

simulator::GridWorldParams GridParams(const Args& args) {
  simulator::GridWorldParams p;
  const long robots = args.GetInt("--robots", p.num_robots);
  const long side = args.GetInt("--side", p.side);
  const long seed = args.GetInt("--seed", static_cast<long>(p.seed));
  if (robots < 1 || robots > 52) throw UsageError("--robots must be in [1, 52]");
  if (side < 2 || side > 100) throw UsageError("--side must be in [2, 100]");
  if (seed < 0) throw UsageError("--seed must be >= 0");
  p.num_robots = static_cast<uint32_t>(robots);
  p.side = static_cast<uint32_t>(side);
  p.seed = static_cast<uint64_t>(seed);
  return p;
}

// Per-robot files in distributed-mapper's layout: own vertices, own edges, and every
// inter-robot edge touching the robot.
void WriteWorld(const simulator::GridWorld& world, const std::string& dir) {
  std::filesystem::create_directories(dir);
  for (uint32_t r : world.graph.RobotIds()) {
    PoseGraph part;
    for (size_t v = 0; v < world.graph.NumVariables(); ++v) {
      if (world.graph.KeyAt(v).robot_id == r) part.AddVariable(world.graph.KeyAt(v), Pose3());
    }
    for (const auto& f : world.graph.factors()) {
      if (f.from.robot_id == r || f.to.robot_id == r) part.AddFactor(f);
    }
    WriteG2o(part, dir + "/" + std::to_string(r) + ".g2o", G2oKeyFormat::kGtsamSymbol,
             static_cast<int>(r));
  }
  WriteG2o(world.graph, dir + "/fullGraph.g2o", G2oKeyFormat::kGtsamSymbol);
  PoseGraph truth = world.graph;
  truth.SetEstimates(world.ground_truth);
  WriteG2o(truth, dir + "/ground_truth.g2o", G2oKeyFormat::kGtsamSymbol);
}

}  // namespace

int GridCommand(int argc, char** argv) {
  try {
    Args args(argc, argv, 2, {"--robots", "--side", "--seed", "--out"}, {"--help"});
    if (args.Has("--help")) {
      std::cout << kGridHelp;
      return 0;
    }
    if (!args.Has("--out")) throw UsageError("--out DIR is required");
    const auto world = simulator::MakeGridWorld(GridParams(args));
    WriteWorld(world, args.Get("--out", ""));
    std::printf("wrote %zu poses, %zu edges (%zu inter-robot) for %zu robots to %s\n",
                world.graph.NumVariables(), world.graph.NumFactors(),
                world.graph.NumInterRobotFactors(), world.graph.RobotIds().size(),
                args.Get("--out", "").c_str());
    return 0;
  } catch (const Error& e) {
    std::cerr << "rendezvous generate-grid: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous generate-grid: " << e.what() << "\n";
    return 1;
  }
}

int DemoCommand(int argc, char** argv) {
  try {
    Args args(argc, argv, 2, {"--robots", "--side", "--seed", "--out", "--method"},
              {"--help", "--quiet"});
    if (args.Has("--help")) {
      std::cout << kDemoHelp;
      return 0;
    }
    const std::string out = args.Get("--out", "out/demo");
    const auto world = simulator::MakeGridWorld(GridParams(args));
    WriteWorld(world, out + "/graph");
    std::printf("grid world: %zu robots, %zu poses, %zu edges (%zu inter-robot)\n",
                world.graph.RobotIds().size(), world.graph.NumVariables(),
                world.graph.NumFactors(), world.graph.NumInterRobotFactors());
    OptimizeOptions opt;
    opt.method = args.Get("--method", "dgs-refine");
    opt.verbose = !args.Has("--quiet");
    OptimizeResult result = RunOptimization(world.graph, opt);
    if (opt.method != "centralized") {
      // The centralized optimum of the same graph, for comparison.
      OptimizeOptions central = opt;
      central.method = "centralized";
      central.verbose = false;
      const OptimizeResult ref = RunOptimization(world.graph, central);
      result.report["centralized_cost"] = *ref.report.Find("cost");
    }
    AddGroundTruthErrors(world.graph, result.poses, world.ground_truth, &result.report);
    PrintSummary(result.report, std::cout);
    PoseGraph solved = world.graph;
    solved.SetEstimates(result.poses);
    WriteG2o(solved, out + "/result.g2o", G2oKeyFormat::kGtsamSymbol);
    {
      PoseGraph truth = world.graph;
      truth.SetEstimates(world.ground_truth);
      WriteG2o(truth, out + "/ground_truth.g2o", G2oKeyFormat::kGtsamSymbol);
    }
    WriteJsonFile(result.report, out + "/report.json");
    std::printf("results in %s/ (report.json, result.g2o, ground_truth.g2o, graph/)\n", out.c_str());
    return result.converged ? 0 : 1;
  } catch (const Error& e) {
    std::cerr << "rendezvous demo: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous demo: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rendezvous::cli
