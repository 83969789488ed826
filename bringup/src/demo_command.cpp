// rendezvous demo / generate-grid: the built-in multi-robot grid world.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "optimize_run.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/simulator/grid_world.h"

namespace rendezvous::cli {
namespace {

const char* kDemoAbout =
    R"(Generates a multi-robot 3D grid world (as in the Distributed Gauss-Seidel papers), optimises
the team's pose graph and writes DIR/report.json, DIR/graph/K.g2o (per-robot input),
DIR/result.g2o and DIR/ground_truth.g2o.)";

const char* kGridAbout =
    R"(Writes a multi-robot grid world as DIR/K.g2o per robot (GTSAM symbol keys, inter-robot edges
in both robots' files), DIR/fullGraph.g2o and DIR/ground_truth.g2o.)";

// --robots, --side and --seed of both commands.
void AddGridOptions(CLI::App* sub, simulator::GridWorldParams* p) {
  sub->add_option("--robots", p->num_robots, "robots (default 4)")
      ->option_text("N")
      ->check(CLI::Range(1, 52));
  sub->add_option("--side", p->side, "each robot's block is S x S x S poses (default 5)")
      ->option_text("S")
      ->check(CLI::Range(2, 100));
  sub->add_option("--seed", p->seed, "random seed (default 1)")->option_text("K");
}

struct DemoArgs {
  simulator::GridWorldParams grid;
  std::string method = "dgs-refine";
  std::string out = "out/demo";
  bool quiet = false;
};

struct GridArgs {
  simulator::GridWorldParams grid;
  std::string out;
};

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

int Grid(const GridArgs& args) {
  try {
    const auto world = simulator::MakeGridWorld(args.grid);
    WriteWorld(world, args.out);
    std::printf("wrote %zu poses, %zu edges (%zu inter-robot) for %zu robots to %s\n",
                world.graph.NumVariables(), world.graph.NumFactors(),
                world.graph.NumInterRobotFactors(), world.graph.RobotIds().size(),
                args.out.c_str());
    return 0;
  } catch (const Error& e) {
    std::cerr << "rendezvous generate-grid: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous generate-grid: " << e.what() << "\n";
    return 1;
  }
}

int Demo(const DemoArgs& args) {
  try {
    const std::string& out = args.out;
    const auto world = simulator::MakeGridWorld(args.grid);
    WriteWorld(world, out + "/graph");
    std::printf("grid world: %zu robots, %zu poses, %zu edges (%zu inter-robot)\n",
                world.graph.RobotIds().size(), world.graph.NumVariables(), world.graph.NumFactors(),
                world.graph.NumInterRobotFactors());
    OptimizeOptions opt;
    opt.method = args.method;
    opt.verbose = !args.quiet;
    OptimizeResult result = RunOptimization(world.graph, opt);
    if (opt.method != "centralized") {
      // The centralized optimum of the same graph, for comparison.
      OptimizeOptions central = opt;
      central.method = "centralized";
      central.verbose = false;
      const OptimizeResult ref = RunOptimization(world.graph, central);
      result.report["centralized_cost"] = ref.report.at("cost");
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
    std::printf("results in %s/ (report.json, result.g2o, ground_truth.g2o, graph/)\n",
                out.c_str());
    return result.converged ? 0 : 1;
  } catch (const Error& e) {
    std::cerr << "rendezvous demo: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous demo: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

void AddGridCommand(CLI::App* app, CommandRun* run) {
  CLI::App* sub =
      app->add_subcommand("generate-grid", "write a multi-robot grid world as per-robot g2o files");
  Describe(sub, "rendezvous generate-grid --out DIR [options]", kGridAbout);
  auto a = std::make_shared<GridArgs>();
  AddGridOptions(sub, &a->grid);
  sub->add_option("--out", a->out, "output folder (required)")->option_text("DIR")->required();
  sub->callback([a, run] { *run = [a] { return Grid(*a); }; });
}

void AddDemoCommand(CLI::App* app, CommandRun* run) {
  CLI::App* sub = app->add_subcommand(
      "demo", "generate a multi-robot grid world and optimise it (the README's main job)");
  Describe(sub, "rendezvous demo [options]", kDemoAbout);
  auto a = std::make_shared<DemoArgs>();
  AddGridOptions(sub, &a->grid);
  sub->add_option("--method", a->method, "dgs-refine (default), dgs or centralized")
      ->option_text("M");
  sub->add_option("--out", a->out, "output folder (default out/demo)")->option_text("DIR");
  sub->add_flag("--quiet", a->quiet, "no progress lines");
  sub->callback([a, run] { *run = [a] { return Demo(*a); }; });
}

}  // namespace rendezvous::cli
