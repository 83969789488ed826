// rendezvous run: one container process per robot (the optimizer component on the robot's
// domain) plus one radio process per robot bridging to the team domain; progress, clean
// shutdown, and DIR/report.json with the optimize report's fields, processes and links.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "commands.h"
#include "experiment.h"
#include "object_experiment.h"
#include "optimize_run.h"
#include "process.h"
#include "pyfg_experiment.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/data_root.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/condensed_team.h"
#include "rendezvous/optimizer/dgs.h"
#include "rendezvous/optimizer/dgs_node.h"
#include "rendezvous/optimizer/objective.h"
#include "rendezvous/optimizer/robust_solve.h"
#include "rendezvous/simulator/grid_world.h"
#include "rgbd_experiment.h"
#include "team_run.h"
#include "team_solve.h"

namespace rendezvous::cli {
namespace {

const char* kRunAbout =
    R"(Runs a multi-robot experiment over DDS on this host: one container process per robot (its
optimizer component on the robot's own DDS domain) and one radio process per robot that bridges
to the shared team domain while a rendezvous is on, limited to the configured bytes per second.
Writes DIR/report.json, DIR/result.g2o (the team's estimate) and per-robot folders DIR/robotK/
(graph, params, logs, results). Recorded data goes through the same component graph: a PyFG log
(MR.CLAM: players, point-landmark mappers, radios) or, with an rgbd section, an RGB-D sequence
split between robots (players, object discovery, model matchers, radios); see
bringup/experiments/mrclam_5robots.yaml and tum_cabinet_2robots.yaml. Ctrl-C stops every process
cleanly.)";

struct RunArgs {
  std::string experiment;
  std::optional<std::string> dataset;
  std::optional<int> robots;
  std::optional<long> seed;
  std::optional<std::string> out;
  bool quiet = false;
  bool reuse_mapping = false;
};

std::string ResolveDataset(const std::string& dataset) {
  if (std::filesystem::exists(dataset)) return dataset;
  const std::string under = DataPath(dataset);
  if (std::filesystem::exists(under)) return under;
  throw ConfigError("experiment.dataset",
                    "'" + dataset + "' is neither a path nor under " + DataRoot());
}

// experiment.lost_after_s: the team finished without the robots in run.lost. Their parts of the
// map are missing (report `lost_robots`, `missing`); the survivors' graph (their poses and the
// edges between them) is scored against its own optimum, solved in process from the chordal
// initialisation (null when losing them split the survivors apart), and written as result.g2o.
int WriteWithoutLost(const PoseGraph& graph, const std::vector<Pose3>& truth,
                     const ExperimentConfig& cfg, const TeamRun& run, const std::string& out) {
  std::set<uint32_t> alive;
  for (uint32_t id : graph.RobotIds()) alive.insert(id);
  for (uint32_t id : run.lost) alive.erase(id);
  PoseGraph sub = Subgraph(graph, alive, /*inter_robot=*/true);
  std::vector<Pose3> poses, sub_truth;
  for (size_t v = 0; v < sub.NumVariables(); ++v) {
    const size_t g = graph.IndexOf(sub.KeyAt(v));
    poses.push_back(run.poses[g]);
    if (!truth.empty()) sub_truth.push_back(truth[g]);
  }
  Json report = run.report;
  report["robust"] = cfg.robust;
  report["complete"] = false;
  report["converged"] = true;  // the survivors finished their stages
  const double cost = optimizer::ChordalCost(sub, poses);
  report["survivors_cost"] = cost;
  report["survivors_poses"] = sub.NumVariables();
  report["survivors_edges"] = sub.NumFactors();
  Json optimum = nullptr, gap = nullptr;
  try {
    std::vector<Pose3> best = optimizer::ChordalInitialization(sub);
    optimizer::SolveCentralized(sub, &best);
    const double c = optimizer::ChordalCost(sub, best);
    optimum = c;
    gap = (cost - c) / std::max(c, 1e-300);
  } catch (const ProblemError&) {  // disconnected without the lost robots
  }
  report["survivors_optimum_cost"] = optimum;
  report["survivors_cost_relative_gap"] = gap;
  if (!sub_truth.empty()) AddGroundTruthErrors(sub, poses, sub_truth, &report);
  sub.SetEstimates(poses);
  WriteG2o(sub, out + "/result.g2o", G2oKeyFormat::kGtsamSymbol);
  WriteJsonFile(report, out + "/report.json");
  PrintSummary(report, std::cout);
  for (const auto& m : report["missing"]) {
    std::printf("robot %u lost: its %zu poses (%s .. %s) and %zu inter-robot edges are missing\n",
                m["robot"].get<uint32_t>(), m["poses"].get<size_t>(),
                m["first_pose"].get<std::string>().c_str(),
                m["last_pose"].get<std::string>().c_str(), m["inter_robot_edges"].get<size_t>());
  }
  std::printf("survivors: cost %.10g, their graph's optimum %s (relative gap %s)\n", cost,
              optimum.is_null() ? "n/a" : std::to_string(optimum.get<double>()).c_str(),
              gap.is_null() ? "n/a" : std::to_string(gap.get<double>()).c_str());
  std::printf("results in %s/ (report.json, result.g2o without the lost robots, robotK/)\n",
              out.c_str());
  return 0;
}

int Run(const RunArgs& args) {
  try {
    ExperimentConfig cfg = ExperimentConfig::Load(args.experiment);
    cfg.dataset = args.dataset.value_or(cfg.dataset);
    cfg.robots = args.robots.value_or(cfg.robots);
    cfg.seed = args.seed.value_or(cfg.seed);
    const bool verbose = !args.quiet;
    const std::string out = args.out.value_or("out/" + cfg.name);
    std::filesystem::create_directories(out);

    // The object, MR.CLAM and RGB-D missions also run a shared clock process on the team
    // domain (which would need a namespace of its own) and have no outlier rejection yet.
    const bool pose_graph_experiment = cfg.dataset != "objects" &&
                                       !IsRgbdExperiment(ParamNode::LoadFile(args.experiment)) &&
                                       !IsPyfgDataset(cfg.dataset);
    if (!pose_graph_experiment && !cfg.robust_explicit) cfg.robust = "none";
    if (cfg.robust != "none" && !pose_graph_experiment && cfg.dataset != "objects") {
      throw ConfigError(cfg.robust_where,
                        "outlier rejection is wired into pose-graph and object experiments "
                        "only, not yet into RGB-D or PyFG ones");
    }
    if (cfg.lost_after_s > 0 && !pose_graph_experiment) {
      throw ConfigError("experiment.lost_after_s",
                        "a robot lost for good is handled in pose-graph experiments only (dataset "
                        "grid or a graph file/folder), not yet in object, RGB-D or PyFG missions");
    }
    if (cfg.hosts.netns() && !pose_graph_experiment) {
      throw ConfigError("hosts.mode",
                        "netns runs graph teams (dataset: grid or a g2o/dpgo path) only");
    }
    if (cfg.dataset == "objects")
      return RunObjectExperiment(cfg, args.experiment, out, verbose, args.reuse_mapping);
    if (IsRgbdExperiment(ParamNode::LoadFile(args.experiment)))
      return RunRgbdExperiment(cfg, args.experiment, out, verbose);
    if (IsPyfgDataset(cfg.dataset)) return RunPyfgExperiment(cfg, args.experiment, out, verbose);

    // The team's graph.
    PoseGraph graph;
    std::vector<Pose3> truth;
    if (cfg.dataset == "grid") {
      simulator::GridWorldParams gp;
      gp.num_robots = static_cast<uint32_t>(cfg.robots > 0 ? cfg.robots : 4);
      gp.side = static_cast<uint32_t>(cfg.grid_side);
      gp.seed = static_cast<uint64_t>(cfg.seed);
      auto world = simulator::MakeGridWorld(gp);
      graph = std::move(world.graph);
      truth = std::move(world.ground_truth);
    } else {
      graph = LoadGraph(ResolveDataset(cfg.dataset));
      if (cfg.robots > 0 && graph.RobotIds().size() == 1) {
        graph = SplitIntoRobots(graph, static_cast<uint32_t>(cfg.robots));
      }
    }
    if (graph.RobotIds().size() < 2)
      throw ConfigError("experiment.robots", "a team needs at least 2 robots");
    // Outlier loop closures: rejected in process by the robots' own protocol (PCM, GNC-TLS
    // around in-process DGS); the DDS team then solves the graph without them.
    Json robust_report;
    const bool inter_only = cfg.robust_edges == "inter";
    bool judged = false;
    for (const auto& f : graph.factors())
      judged = judged || optimizer::IsJudgedLoopClosure(f, inter_only);
    if (cfg.robust != "none" && judged) {
      optimizer::RobustParams rp;
      rp.inter_robot_only = inter_only;
      rp.mode = optimizer::RobustModeFromString(cfg.robust, cfg.robust_where);
      rp.distributed = true;
      rp.dgs = cfg.dgs;
      const optimizer::RobustResult rr = optimizer::RejectOutliers(graph, rp);
      AddRobustReport(graph, rr, rp.mode, true, true, &robust_report);
      robust_report["robust_time_s"] = rr.wall_time_s;
      if (verbose) {
        std::fprintf(stderr, "[run] robust %s: rejected %zu of %zu loop closures\n",
                     cfg.robust.c_str(), robust_report["rejected_count"].get<size_t>(),
                     robust_report["loop_closures"].get<size_t>());
      }
      graph = rr.kept;
      robust_report["robust_edges"] = cfg.robust_edges;
    }
    // A partition of its own keeps this run apart from any other on the same domain ids.
    const std::string session = cfg.name + "-" + std::to_string(::getpid());
    if (verbose) {
      std::fprintf(stderr, "[run] %s: %zu robots, %zu poses, %zu edges (%zu inter-robot)\n",
                   cfg.name.c_str(), graph.RobotIds().size(), graph.NumVariables(),
                   graph.NumFactors(), graph.NumInterRobotFactors());
    }
    InstallInterruptHandlers();
    TeamRun run = RunTeamOverDds(graph, cfg, out, session, verbose);
    if (!run.failure.empty()) {
      std::fprintf(stderr, "[run] failed: %s\n", run.failure.c_str());
      return 1;
    }
    if (!run.lost.empty()) return WriteWithoutLost(graph, truth, cfg, run, out);
    const std::vector<Pose3>& poses = run.poses;
    Json report = run.report;
    const double cost = optimizer::ChordalCost(graph, poses);
    // The same team in process: the reference the DDS result must reproduce.
    std::vector<Pose3> ref_poses;
    double ref_cost = 0.0;
    if (cfg.method == "condensed") {
      optimizer::CondensedTeamParams ref_params;
      ref_params.steps = 1;  // the whole graph at once, as the components hold it
      ref_params.max_iterations = cfg.dgs.max_iterations;
      ref_cost = optimizer::RunCondensedTeam(graph, ref_params, &ref_poses).cost;
      AddMergedCost(graph, poses, cfg.dgs.max_iterations, &report);
    } else {
      optimizer::DgsParams ref_params = cfg.dgs;
      ref_params.robot_order = run.order;
      const optimizer::DgsSummary ref =
          optimizer::RunDistributedGaussSeidel(graph, ref_params, &ref_poses);
      ref_cost = ref.final_cost;
      report["payload_min_bytes"] = ref.payload_min_bytes;
    }
    report["robust"] = cfg.robust;
    report["robust_edges"] = cfg.robust_edges;
    for (const auto& [k, v] : robust_report.items()) report[k] = v;
    report["cost"] = cost;
    report["in_process_cost"] = ref_cost;
    report["cost_relative_difference"] = (cost - ref_cost) / ref_cost;
    report["geodesic_cost"] = optimizer::GeodesicCost(graph, poses);
    report["converged"] = true;
    const size_t num_processes = report["processes"].size();
    if (!truth.empty()) AddGroundTruthErrors(graph, poses, truth, &report);
    PoseGraph solved = graph;
    solved.SetEstimates(poses);
    WriteG2o(solved, out + "/result.g2o", G2oKeyFormat::kGtsamSymbol);
    WriteJsonFile(report, out + "/report.json");
    PrintSummary(report, std::cout);
    std::printf(
        "over DDS: cost %.10g, in process %.10g (relative difference %.2e); %zu processes\n", cost,
        ref_cost, (cost - ref_cost) / ref_cost, num_processes);
    std::printf("results in %s/ (report.json, result.g2o, robotK/)\n", out.c_str());
    return 0;
  } catch (const Error& e) {
    std::cerr << "rendezvous run: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous run: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

void AddRunCommand(CLI::App* app, CommandRun* run) {
  CLI::App* sub = app->add_subcommand("run", kRunSummary);
  Describe(sub, "rendezvous run EXPERIMENT.yaml [options]", kRunAbout,
           "Example experiments: bringup/experiments/*.yaml. Exit codes: 0 converged, 1 a process "
           "crashed,\nthe team did not finish or timed out, 2 bad input.");
  auto a = std::make_shared<RunArgs>();
  sub->add_option("EXPERIMENT.yaml", a->experiment, "the experiment file")->required();
  sub->add_option("--dataset", a->dataset,
                  "override experiment.dataset: \"grid\", \"objects\", a g2o file / folder, a\n"
                  "PyFG log (.pyfg, e.g. MR.CLAM) or a folder holding one, or (experiments with\n"
                  "an rgbd section) an RGB-D folder in the TUM or the keyframe layout; relative\n"
                  "paths that do not exist are taken under RENDEZVOUS_DATA")
      ->option_text("DIR");
  sub->add_option("--robots", a->robots, "override experiment.robots")->option_text("N");
  sub->add_option("--seed", a->seed, "override experiment.seed (grid world)")->option_text("N");
  sub->add_option("--out", a->out, "output folder (default out/<experiment name>)")
      ->option_text("DIR");
  sub->add_flag("--quiet", a->quiet, "no progress lines");
  sub->add_flag("--reuse-mapping", a->reuse_mapping,
                "object experiments: keep DIR/robotK/ from an earlier run's mapping phase and\n"
                "only optimise and export again");
  sub->callback([a, run] { *run = [a] { return Run(*a); }; });
}

}  // namespace rendezvous::cli
