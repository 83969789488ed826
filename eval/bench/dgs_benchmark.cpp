// Benchmark of the in-process Distributed Gauss-Seidel team (Choudhary et al. IJRR 2017) in three
// tables: (1) the distributed-mapper multi-robot grids against the centralized two-stage
// reference and the team's certified optimum, (2) refinement to F* on the shared pose graphs
// split among robots, with dpgo's time to a 1e-4 gap as an external reference, (3) bytes and
// their growth with the number of inter-robot edges on simulated grid worlds.
// Every cost is the SE-Sync objective (Rosen et al. IJRR 2019), scored by ChordalCost.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bench_common.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/data_root.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/dgs.h"
#include "rendezvous/optimizer/objective.h"
#include "rendezvous/simulator/grid_world.h"

namespace rendezvous::bench {
namespace {

namespace opt = rendezvous::optimizer;

constexpr const char* kProgram = "rendezvous_bench_dgs";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A refined result "reaches" the optimum when |F - F*| / F* is below this; it is also the gap
// at which the time to the optimum is read off the cost trace.
constexpr double kGapTolerance = 1e-4;
// The pose-stage threshold of the accuracy/iteration trade-off rows (default: 1e-1).
constexpr double kTightPoseTolerance = 1e-3;
// Lattice block of each robot in the grid worlds of table 3.
constexpr uint32_t kGridSide = 4;

// Team optima F* of distributed-mapper's sets (data README, multi_robot/distributed_mapper).
struct DmSet {
  const char* name;
  double f_star;
};
constexpr DmSet kDmSets[] = {{"example_2robots", 0.9856413042},
                             {"example_4robots", 5.549197088},
                             {"example_9robots", 10.26274408},
                             {"example_16robots", 16.65360231}};

// A single-robot pose graph (pose_graphs/<file>.g2o) split into `robots` contiguous blocks.
struct SplitCase {
  const char* file;
  uint32_t robots;
};
constexpr SplitCase kSplitCases[] = {{"sphere2500", 5}, {"torus3D", 5},     {"parking-garage", 5},
                                     {"cubicle", 5},    {"smallGrid3D", 5}, {"sphere2500", 2},
                                     {"sphere2500", 10}};

// External reference, not computed here: dpgo (mit-acl/dpgo) seconds to a 1e-4 relative gap,
// measured separately on the benchmark machine and supplied with the task.
struct ExternalReference {
  const char* file;
  uint32_t robots;
  double time_to_gap_s;
};
constexpr ExternalReference kDpgoReferences[] = {{"sphere2500", 5, 12.5}, {"torus3D", 5, 27.0}};

double DpgoReference(const std::string& file, uint32_t robots) {
  for (const auto& r : kDpgoReferences) {
    if (file == r.file && robots == r.robots) return r.time_to_gap_s;
  }
  return kNaN;
}

struct BenchOptions {
  bool quick = false;     ///< small subset (the ctest smoke test)
  std::string data_root;  ///< empty: RENDEZVOUS_DATA / default
  std::string json_path;  ///< empty: no JSON
  std::set<std::string> tables = {"dm", "refine", "grid"};
};

// Returns the exit code when the program should stop (after --help or a usage error).
std::optional<int> ParseArgs(int argc, char** argv, BenchOptions* options) {
  CLI::App app("", kProgram);
  char footer[512];
  std::snprintf(
      footer, sizeof footer,
      "Tables go to stdout, progress to stderr. Exits 1 when a refined result ends farther\n"
      "than %g (relative) from F* or a run fails, or when data is missing under CI=true;\n"
      "skips missing data otherwise.",
      kGapTolerance);
  cli::Describe(
      &app,
      std::string(kProgram) + " [--quick] [--tables dm,refine,grid] [--data DIR] [--json OUT.json]",
      "", footer);
  app.add_flag("--quick", options->quick,
               "small subset: the distributed-mapper sets (milliseconds each),\n"
               "smallGrid3D among 5 robots, grid worlds of 2, 4, 9 robots");
  std::vector<std::string> tables;
  app.add_option("--tables", tables,
                 "which tables to run (default all): dm = distributed-mapper sets,\n"
                 "refine = refinement to F* on split pose graphs, grid = bytes and scaling")
      ->option_text("dm,refine,grid")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->check(CLI::IsMember({"dm", "refine", "grid"}));
  app.add_option("--data", options->data_root,
                 "data root (default $RENDEZVOUS_DATA, else the shared data)")
      ->option_text("DIR");
  app.add_option("--json", options->json_path, "also write every table as JSON")
      ->option_text("OUT.json");
  if (const auto code = cli::Parse(app, argc, argv)) return code;
  if (!tables.empty()) options->tables = std::set<std::string>(tables.begin(), tables.end());
  return std::nullopt;
}

// Counters every table reports from a DgsSummary.
struct Traffic {
  size_t messages = 0;
  size_t bytes = 0;
  size_t payload = 0;
  double Ratio() const { return payload > 0 ? static_cast<double>(bytes) / payload : kNaN; }
};

Traffic TrafficOf(const opt::DgsSummary& s) {
  return {s.messages, s.bytes_sent, s.payload_min_bytes};
}

Json TrafficJson(const Traffic& t) {
  Json j = Json::object();
  j["messages"] = t.messages;
  j["bytes_sent"] = t.bytes;
  j["payload_min_bytes"] = t.payload;
  j["bytes_over_payload"] = t.Ratio();
  return j;
}

Json NumberOrNull(double x) { return std::isfinite(x) ? Json(x) : Json(); }

// Seconds since the start of the run at which the cost trace first comes within `tol` of F*.
double TimeToGap(const opt::DgsSummary& s, double f_star, double tol) {
  for (const auto& [t, cost] : s.cost_trace) {
    if (RelativeGap(cost, f_star) <= tol) return t;
  }
  return kNaN;
}

// --- Table 1: distributed-mapper sets -----------------------------------------------------

struct DmRow {
  std::string set;
  std::string config;
  bool flagged = true;
  double pose_tolerance = 0.0;
  bool refine = false;
  int rotation_iterations = 0;
  int pose_iterations = 0;
  int refine_steps = 0;
  int inner_iterations = 0;
  double two_stage_cost = kNaN;
  double central_cost = kNaN;      ///< TwoStageCentralized, same for every row of a set
  double central_geodesic = kNaN;  ///< its geodesic chi-square
  double geodesic = kNaN;          ///< of the returned estimate
  double final_cost = kNaN;
  double f_star = kNaN;
  double wall_s = 0.0;
  bool converged = false;
  Traffic traffic;
  std::string message;
  bool ok = true;  ///< ran; refine rows also reached F*

  double RelDiff() const { return (two_stage_cost - central_cost) / central_cost; }
  double Gap() const { return RelativeGap(final_cost, f_star); }
};

struct DmSetResult {
  std::string name;
  std::string path;
  size_t robots = 0, poses = 0, edges = 0, links = 0;
  double load_s = 0.0;
  std::vector<DmRow> rows;
};

DmSetResult RunDmSet(const DmSet& set, const std::string& path) {
  DmSetResult result;
  result.name = set.name;
  result.path = path;
  std::fprintf(stderr, "[dgs] %s: loading %s\n", set.name, path.c_str());
  const auto start = Clock::now();
  const PoseGraph graph = LoadGraph(path);
  result.load_s = Seconds(start);
  result.robots = graph.RobotIds().size();
  result.poses = graph.NumVariables();
  result.edges = graph.NumFactors();
  result.links = graph.NumInterRobotFactors();

  const std::vector<Pose3> central = opt::TwoStageCentralized(graph);
  const double central_cost = opt::ChordalCost(graph, central);
  const double central_geodesic = opt::GeodesicCost(graph, central);

  struct Config {
    const char* label;
    bool flagged;
    double pose_tolerance;
    bool refine;
  };
  const double default_pose_tol = opt::DgsParams().pose_tolerance;
  const Config configs[] = {{"flagged", true, default_pose_tol, false},
                            {"unflagged", false, default_pose_tol, false},
                            {"flagged pose_tol=1e-3", true, kTightPoseTolerance, false},
                            {"flagged +refine", true, default_pose_tol, true},
                            {"unflagged +refine", false, default_pose_tol, true}};
  for (const auto& c : configs) {
    DmRow row;
    row.set = set.name;
    row.config = c.label;
    row.flagged = c.flagged;
    row.pose_tolerance = c.pose_tolerance;
    row.refine = c.refine;
    row.central_cost = central_cost;
    row.central_geodesic = central_geodesic;
    row.f_star = set.f_star;
    opt::DgsParams params;
    params.flagged_init = c.flagged;
    params.pose_tolerance = c.pose_tolerance;
    params.refine = c.refine;
    try {
      std::vector<Pose3> poses;
      const opt::DgsSummary s = opt::RunDistributedGaussSeidel(graph, params, &poses);
      row.rotation_iterations = s.rotation_iterations;
      row.pose_iterations = s.pose_iterations;
      row.refine_steps = s.refine_steps;
      row.inner_iterations = s.refine_inner_iterations;
      row.two_stage_cost = s.two_stage_cost;
      row.final_cost = s.final_cost;
      row.geodesic = opt::GeodesicCost(graph, poses);
      row.wall_s = s.wall_time_s;
      row.converged = s.converged;
      row.traffic = TrafficOf(s);
      row.message = s.message;
      if (c.refine) row.ok = std::abs(row.Gap()) <= kGapTolerance;
    } catch (const std::exception& e) {
      row.ok = false;
      row.message = std::string("error: ") + e.what();
    }
    std::fprintf(stderr, "[dgs] %s %-22s rot %3d pose %3d  F %.10g  %.3f s (%s)%s\n", set.name,
                 c.label, row.rotation_iterations, row.pose_iterations, row.final_cost, row.wall_s,
                 row.message.c_str(), row.ok ? "" : "  <-- FAILED");
    result.rows.push_back(row);
  }
  return result;
}

void PrintDmTable(const std::vector<DmSetResult>& results) {
  std::printf(
      "== Table 1: distributed-mapper sets (two-stage DGS vs centralized two-stage; refine rows vs "
      "team F*)\n");
  std::printf("%-17s %-22s %4s %4s %14s %14s %10s %12s %12s %14s %11s %7s %4s\n", "set", "config",
              "rot", "pose", "two_stage_F", "central_F", "rel_diff", "geo_chi2", "central_geo",
              "final_F", "gap_to_F*", "wall_s", "ok");
  for (const auto& r : results) {
    for (const auto& row : r.rows) {
      std::printf(
          "%-17s %-22s %4d %4d %14.8g %14.8g %10.3e %12.6g %12.6g %14.10g %11.3e %7.4f %4s\n",
          row.set.c_str(), row.config.c_str(), row.rotation_iterations, row.pose_iterations,
          row.two_stage_cost, row.central_cost, row.RelDiff(), row.geodesic, row.central_geodesic,
          row.final_cost, row.Gap(), row.wall_s,
          !row.ok      ? "NO"
          : row.refine ? "yes"
                       : "-");
    }
  }
  std::printf(
      "rel_diff = (two_stage_F - central_F) / central_F; geo_chi2 = g2o geodesic chi-square of "
      "the\n"
      "returned estimate (the refined one on +refine rows); final_F = two_stage_F without refine;\n"
      "ok: refined |gap| <= %g. Team F*: data README (multi_robot/distributed_mapper).\n",
      kGapTolerance);
  std::printf("\n%-17s %6s %6s %6s %6s %8s\n", "set", "robots", "poses", "edges", "links",
              "load_s");
  for (const auto& r : results) {
    std::printf("%-17s %6zu %6zu %6zu %6zu %8.3f\n", r.name.c_str(), r.robots, r.poses, r.edges,
                r.links, r.load_s);
  }
  std::printf("\n");
}

Json DmJson(const std::vector<DmSetResult>& results) {
  Json sets = Json::array();
  for (const auto& r : results) {
    Json j = Json::object();
    j["set"] = r.name;
    j["path"] = r.path;
    j["robots"] = r.robots;
    j["poses"] = r.poses;
    j["edges"] = r.edges;
    j["inter_robot_edges"] = r.links;
    j["load_s"] = r.load_s;
    Json rows = Json::array();
    for (const auto& row : r.rows) {
      Json o = Json::object();
      o["config"] = row.config;
      o["flagged_init"] = row.flagged;
      o["pose_tolerance"] = row.pose_tolerance;
      o["refine"] = row.refine;
      o["rotation_iterations"] = row.rotation_iterations;
      o["pose_iterations"] = row.pose_iterations;
      o["refine_steps"] = row.refine_steps;
      o["refine_inner_iterations"] = row.inner_iterations;
      o["two_stage_cost"] = NumberOrNull(row.two_stage_cost);
      o["centralized_two_stage_cost"] = NumberOrNull(row.central_cost);
      o["relative_difference"] = NumberOrNull(row.RelDiff());
      o["geodesic_chi2"] = NumberOrNull(row.geodesic);
      o["centralized_geodesic_chi2"] = NumberOrNull(row.central_geodesic);
      o["final_cost"] = NumberOrNull(row.final_cost);
      o["f_star"] = row.f_star;
      o["relative_gap"] = NumberOrNull(row.Gap());
      o["wall_time_s"] = row.wall_s;
      o["converged"] = row.converged;
      o["traffic"] = TrafficJson(row.traffic);
      o["message"] = row.message;
      o["ok"] = row.ok;
      rows.push_back(std::move(o));
    }
    j["rows"] = std::move(rows);
    sets.push_back(std::move(j));
  }
  return sets;
}

// --- Table 2: refinement to the optimum on split pose graphs -----------------------------

struct RefineRow {
  std::string file;
  uint32_t robots = 0;
  size_t poses = 0, edges = 0, links = 0;
  double f_star = kNaN;
  int rotation_iterations = 0, pose_iterations = 0, refine_steps = 0, inner_iterations = 0;
  double two_stage_cost = kNaN;
  double two_stage_s = kNaN;  ///< time at which the two stages ended
  double final_cost = kNaN;
  double wall_s = 0.0;
  double time_to_gap_s = kNaN;  ///< NaN: the trace never came within kGapTolerance
  double dpgo_s = kNaN;         ///< external reference, NaN where none
  bool converged = false;
  Traffic traffic;
  std::string message;
  bool ok = false;

  double Gap() const { return RelativeGap(final_cost, f_star); }
};

RefineRow RunSplit(const PoseGraph& single, const std::string& file, uint32_t robots,
                   double f_star) {
  RefineRow row;
  row.file = file;
  row.robots = robots;
  row.f_star = f_star;
  row.dpgo_s = DpgoReference(file, robots);
  try {
    const PoseGraph graph = SplitIntoRobots(single, robots);
    row.poses = graph.NumVariables();
    row.edges = graph.NumFactors();
    row.links = graph.NumInterRobotFactors();
    opt::DgsParams params;
    params.refine = true;
    std::vector<Pose3> poses;
    const opt::DgsSummary s = opt::RunDistributedGaussSeidel(graph, params, &poses);
    row.rotation_iterations = s.rotation_iterations;
    row.pose_iterations = s.pose_iterations;
    row.refine_steps = s.refine_steps;
    row.inner_iterations = s.refine_inner_iterations;
    row.two_stage_cost = s.two_stage_cost;
    if (!s.cost_trace.empty()) row.two_stage_s = s.cost_trace.front().first;
    row.final_cost = s.final_cost;
    row.wall_s = s.wall_time_s;
    row.time_to_gap_s = TimeToGap(s, f_star, kGapTolerance);
    row.converged = s.converged;
    row.traffic = TrafficOf(s);
    row.message = s.message;
    row.ok = std::abs(row.Gap()) <= kGapTolerance;
  } catch (const std::exception& e) {
    row.message = std::string("error: ") + e.what();
  }
  std::fprintf(stderr,
               "[dgs] %s/%u robots: F %.10g gap %.3e, %.3f s (to 1e-4: %.3f s), %d steps, "
               "%d inner (%s)%s\n",
               file.c_str(), robots, row.final_cost, row.Gap(), row.wall_s, row.time_to_gap_s,
               row.refine_steps, row.inner_iterations, row.message.c_str(),
               row.ok ? "" : "  <-- FAILED");
  return row;
}

void PrintRefineTable(const std::vector<RefineRow>& rows) {
  std::printf(
      "== Table 2: refinement to the optimum (pose graphs split among robots, refine=true)\n");
  std::printf("%-15s %3s %5s %6s %5s %4s %4s %13s %14s %10s %8s %8s %5s %6s %11s %11s %6s %4s\n",
              "graph", "rob", "poses", "edges", "links", "rot", "pose", "two_stage_F", "final_F",
              "gap_to_F*", "wall_s", "t_1e-4_s", "steps", "inner", "bytes", "payload_min", "ratio",
              "ok");
  for (const auto& r : rows) {
    std::printf(
        "%-15s %3u %5zu %6zu %5zu %4d %4d %13.8g %14.10g %10.3e %8.3f %8.3f %5d %6d %11zu %11zu "
        "%6.3f %4s\n",
        r.file.c_str(), r.robots, r.poses, r.edges, r.links, r.rotation_iterations,
        r.pose_iterations, r.two_stage_cost, r.final_cost, r.Gap(), r.wall_s, r.time_to_gap_s,
        r.refine_steps, r.inner_iterations, r.traffic.bytes, r.traffic.payload, r.traffic.Ratio(),
        r.ok ? "yes" : "NO");
  }
  std::printf(
      "t_1e-4_s: first cost-trace entry (after the two stages, then after each refinement step)\n"
      "with gap <= %g, seconds since the start of the run (nan: never). ratio = "
      "bytes/payload_min;\n"
      "refinement bytes include the coarse-space all-gathers and scalar sums, which carry no\n"
      "separator payload. F*: data README (pose_graphs).\n",
      kGapTolerance);
  bool any_reference = false;
  for (const auto& r : rows) any_reference = any_reference || std::isfinite(r.dpgo_s);
  if (any_reference) {
    std::printf(
        "\nExternal reference (not computed by this benchmark): dpgo (mit-acl/dpgo), seconds to a "
        "%g gap,\nmeasured separately on this machine.\n",
        kGapTolerance);
    std::printf("%-15s %3s %12s %12s %12s\n", "graph", "rob", "dpgo_t_s", "ours_t_s", "ours/dpgo");
    for (const auto& r : rows) {
      if (!std::isfinite(r.dpgo_s)) continue;
      std::printf("%-15s %3u %12.3f %12.3f %12.3f\n", r.file.c_str(), r.robots, r.dpgo_s,
                  r.time_to_gap_s, r.time_to_gap_s / r.dpgo_s);
    }
  }
  std::printf("\n");
}

Json RefineJson(const std::vector<RefineRow>& rows) {
  Json out = Json::array();
  for (const auto& r : rows) {
    Json o = Json::object();
    o["graph"] = r.file;
    o["robots"] = r.robots;
    o["poses"] = r.poses;
    o["edges"] = r.edges;
    o["inter_robot_edges"] = r.links;
    o["f_star"] = r.f_star;
    o["rotation_iterations"] = r.rotation_iterations;
    o["pose_iterations"] = r.pose_iterations;
    o["refine_steps"] = r.refine_steps;
    o["refine_inner_iterations"] = r.inner_iterations;
    o["two_stage_cost"] = NumberOrNull(r.two_stage_cost);
    o["two_stage_s"] = NumberOrNull(r.two_stage_s);
    o["final_cost"] = NumberOrNull(r.final_cost);
    o["relative_gap"] = NumberOrNull(r.Gap());
    o["wall_time_s"] = r.wall_s;
    o["time_to_gap_s"] = NumberOrNull(r.time_to_gap_s);
    if (std::isfinite(r.dpgo_s)) {
      Json ref = Json::object();
      ref["source"] = "dpgo (mit-acl/dpgo), external, measured separately on this machine";
      ref["time_to_gap_s"] = r.dpgo_s;
      ref["ratio_ours_over_dpgo"] = NumberOrNull(r.time_to_gap_s / r.dpgo_s);
      o["external_reference"] = std::move(ref);
    }
    o["converged"] = r.converged;
    o["traffic"] = TrafficJson(r.traffic);
    o["message"] = r.message;
    o["ok"] = r.ok;
    out.push_back(std::move(o));
  }
  return out;
}

// --- Table 3: bytes and scaling on grid worlds ----------------------------------------

struct GridRow {
  uint32_t robots = 0;
  size_t poses = 0, edges = 0, links = 0, separators = 0;
  int rotation_iterations = 0, pose_iterations = 0;
  double two_stage_cost = kNaN;
  double wall_s = 0.0;
  bool converged = false;
  Traffic traffic;
  std::string message;
  bool ok = false;

  int Iterations() const { return rotation_iterations + pose_iterations; }
  double BytesPerLinkIteration() const {
    return links > 0 && Iterations() > 0
               ? static_cast<double>(traffic.bytes) / (static_cast<double>(links) * Iterations())
               : kNaN;
  }
};

GridRow RunGrid(uint32_t robots) {
  GridRow row;
  row.robots = robots;
  try {
    simulator::GridWorldParams world;
    world.num_robots = robots;
    world.side = kGridSide;
    const PoseGraph graph = simulator::MakeGridWorld(world).graph;
    row.poses = graph.NumVariables();
    row.edges = graph.NumFactors();
    row.links = graph.NumInterRobotFactors();
    opt::DgsParams params;  // two stages only (refine = false)
    std::vector<Pose3> poses;
    const opt::DgsSummary s = opt::RunDistributedGaussSeidel(graph, params, &poses);
    row.rotation_iterations = s.rotation_iterations;
    row.pose_iterations = s.pose_iterations;
    row.two_stage_cost = s.two_stage_cost;
    row.wall_s = s.wall_time_s;
    row.converged = s.converged;
    row.traffic = TrafficOf(s);
    for (const auto& r : s.robots) row.separators += r.separators;
    row.message = s.message;
    row.ok = true;
  } catch (const std::exception& e) {
    row.message = std::string("error: ") + e.what();
  }
  std::fprintf(stderr,
               "[dgs] grid %u robots: %zu poses, %zu links, rot %d pose %d, %zu bytes (%s)%s\n",
               robots, row.poses, row.links, row.rotation_iterations, row.pose_iterations,
               row.traffic.bytes, row.message.c_str(), row.ok ? "" : "  <-- FAILED");
  return row;
}

// Ordinary least squares y = slope x + intercept.
struct LinearFit {
  size_t points = 0;
  double slope = kNaN;
  double intercept = kNaN;
  double r2 = kNaN;
};

LinearFit FitLine(const std::vector<double>& x, const std::vector<double>& y) {
  LinearFit fit;
  fit.points = x.size();
  if (x.size() < 2) return fit;
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    mx += x[i] / n;
    my += y[i] / n;
  }
  double sxx = 0, sxy = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0)) return fit;
  fit.slope = sxy / sxx;
  fit.intercept = my - fit.slope * mx;
  double ss_res = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double e = y[i] - (fit.slope * x[i] + fit.intercept);
    ss_res += e * e;
  }
  fit.r2 = syy > 0 ? 1.0 - ss_res / syy : 1.0;
  return fit;
}

struct GridResult {
  std::vector<GridRow> rows;
  LinearFit bytes_vs_links;           ///< total two-stage bytes against inter-robot edges
  LinearFit bytes_per_iter_vs_links;  ///< the same per (rotation + pose) iteration
};

GridResult RunGridTable(const std::vector<uint32_t>& robot_counts) {
  GridResult result;
  std::vector<double> x, y, y_iter;
  for (uint32_t n : robot_counts) {
    GridRow row = RunGrid(n);
    if (row.ok) {
      x.push_back(static_cast<double>(row.links));
      y.push_back(static_cast<double>(row.traffic.bytes));
      y_iter.push_back(static_cast<double>(row.traffic.bytes) / std::max(1, row.Iterations()));
    }
    result.rows.push_back(std::move(row));
  }
  result.bytes_vs_links = FitLine(x, y);
  result.bytes_per_iter_vs_links = FitLine(x, y_iter);
  return result;
}

void PrintGridTable(const GridResult& g) {
  std::printf(
      "== Table 3: bytes and scaling (MakeGridWorld, side %u per robot, two stages only, "
      "refine=false)\n",
      kGridSide);
  std::printf("%6s %6s %6s %6s %5s %4s %4s %4s %9s %11s %11s %6s %12s %7s\n", "robots", "poses",
              "edges", "links", "seps", "rot", "pose", "conv", "messages", "bytes", "payload_min",
              "ratio", "B/link/iter", "wall_s");
  for (const auto& r : g.rows) {
    std::printf("%6u %6zu %6zu %6zu %5zu %4d %4d %4s %9zu %11zu %11zu %6.3f %12.2f %7.3f\n",
                r.robots, r.poses, r.edges, r.links, r.separators, r.rotation_iterations,
                r.pose_iterations,
                !r.ok         ? "ERR"
                : r.converged ? "yes"
                              : "no",
                r.traffic.messages, r.traffic.bytes, r.traffic.payload, r.traffic.Ratio(),
                r.BytesPerLinkIteration(), r.wall_s);
  }
  auto print_fit = [](const char* what, const LinearFit& f) {
    std::printf("fit %-34s slope %12.4f  intercept %14.2f  R^2 %.4f  (%zu points)\n", what, f.slope,
                f.intercept, f.r2, f.points);
  };
  print_fit("total bytes ~ links:", g.bytes_vs_links);
  print_fit("bytes per iteration ~ links:", g.bytes_per_iter_vs_links);
  std::printf(
      "links = inter-robot edges; seps = separator poses summed over robots; B/link/iter =\n"
      "bytes / (links * (rot + pose)). The linear-growth claim is tested by the first fit.\n\n");
}

Json GridJson(const GridResult& g) {
  Json out = Json::object();
  out["side"] = kGridSide;
  Json rows = Json::array();
  for (const auto& r : g.rows) {
    Json o = Json::object();
    o["robots"] = r.robots;
    o["poses"] = r.poses;
    o["edges"] = r.edges;
    o["inter_robot_edges"] = r.links;
    o["separators"] = r.separators;
    o["rotation_iterations"] = r.rotation_iterations;
    o["pose_iterations"] = r.pose_iterations;
    o["two_stage_cost"] = NumberOrNull(r.two_stage_cost);
    o["wall_time_s"] = r.wall_s;
    o["converged"] = r.converged;
    o["traffic"] = TrafficJson(r.traffic);
    o["bytes_per_link_per_iteration"] = NumberOrNull(r.BytesPerLinkIteration());
    o["message"] = r.message;
    o["ok"] = r.ok;
    rows.push_back(std::move(o));
  }
  out["rows"] = std::move(rows);
  auto fit_json = [](const LinearFit& f) {
    Json j = Json::object();
    j["points"] = f.points;
    j["slope"] = NumberOrNull(f.slope);
    j["intercept"] = NumberOrNull(f.intercept);
    j["r2"] = NumberOrNull(f.r2);
    return j;
  };
  out["fit_total_bytes_vs_links"] = fit_json(g.bytes_vs_links);
  out["fit_bytes_per_iteration_vs_links"] = fit_json(g.bytes_per_iter_vs_links);
  return out;
}

// --- Main ------------------------------------------------------------------------------

int Main(int argc, char** argv) {
  const auto run_start = Clock::now();
  BenchOptions options;
  if (const auto code = ParseArgs(argc, argv, &options)) return *code;
  const std::string data_root = ResolveDataRoot(options.data_root);
  const bool run_dm = options.tables.count("dm") != 0;
  const bool run_refine = options.tables.count("refine") != 0;
  const bool run_grid = options.tables.count("grid") != 0;

  // Data of tables 1 and 2: all of it is checked before anything runs, so that CI fails fast.
  std::vector<std::pair<DmSet, std::string>> dm_sets;
  std::vector<SplitCase> split_cases;
  std::vector<std::string> missing;
  if (run_dm) {
    for (const auto& set : kDmSets) {
      const std::string name = set.name;
      const std::string path = data_root + "/multi_robot/distributed_mapper/" + name;
      if (std::filesystem::is_directory(path)) {
        dm_sets.emplace_back(set, path);
      } else {
        missing.push_back(path);
      }
    }
  }
  if (run_refine) {
    for (const auto& c : kSplitCases) {
      if (options.quick && !(std::string(c.file) == "smallGrid3D" && c.robots == 5)) continue;
      const std::string path = data_root + "/pose_graphs/" + c.file + ".g2o";
      if (std::filesystem::exists(path)) {
        split_cases.push_back(c);
      } else if (std::find(missing.begin(), missing.end(), path) == missing.end()) {
        missing.push_back(path);
      }
    }
  }
  for (const auto& path : missing) {
    if (UnderCi()) {
      std::fprintf(stderr, "[dgs] dataset missing under CI: %s (set RENDEZVOUS_DATA)\n",
                   path.c_str());
    } else {
      std::fprintf(stderr, "[dgs] skipping: dataset missing at %s (set RENDEZVOUS_DATA)\n",
                   path.c_str());
    }
  }
  if (!missing.empty() && UnderCi()) return 1;
  if (!missing.empty()) {
    std::printf("skipped: %zu dataset(s) missing under %s (set RENDEZVOUS_DATA or --data)\n\n",
                missing.size(), data_root.c_str());
  }

  bool all_ok = true;
  Json root = Json::object();
  root["benchmark"] = kProgram;
  root["objective"] = "chordal (SE-Sync, Rosen et al. IJRR 2019)";
  root["data_root"] = data_root;
  root["quick"] = options.quick;
  root["gap_tolerance"] = kGapTolerance;
  root["missing_data"] = missing;

  if (run_dm && !dm_sets.empty()) {
    std::vector<DmSetResult> results;
    for (const auto& [set, path] : dm_sets) {
      results.push_back(RunDmSet(set, path));
      for (const auto& row : results.back().rows) all_ok = all_ok && row.ok;
    }
    PrintDmTable(results);
    std::fflush(stdout);
    root["distributed_mapper"] = DmJson(results);
  }

  if (run_refine && !split_cases.empty()) {
    std::vector<RefineRow> rows;
    std::map<std::string, PoseGraph> loaded;  // sphere2500 is split three ways
    for (const auto& c : split_cases) {
      auto it = loaded.find(c.file);
      if (it == loaded.end()) {
        const std::string path = data_root + "/pose_graphs/" + c.file + ".g2o";
        std::fprintf(stderr, "[dgs] %s: loading %s\n", c.file, path.c_str());
        it = loaded.emplace(c.file, ReadG2o(path)).first;
      }
      rows.push_back(RunSplit(it->second, c.file, c.robots, CertifiedOptima().at(c.file)));
      all_ok = all_ok && rows.back().ok;
    }
    PrintRefineTable(rows);
    std::fflush(stdout);
    root["refinement"] = RefineJson(rows);
  }

  if (run_grid) {
    const std::vector<uint32_t> counts = options.quick
                                             ? std::vector<uint32_t>{2, 4, 9}
                                             : std::vector<uint32_t>{2, 4, 9, 16, 25, 36, 49};
    const GridResult grid = RunGridTable(counts);
    for (const auto& row : grid.rows) all_ok = all_ok && row.ok;
    PrintGridTable(grid);
    root["grid_scaling"] = GridJson(grid);
  }

  const double total_s = Seconds(run_start);
  root["all_ok"] = all_ok;
  root["total_wall_time_s"] = total_s;
  std::printf("total wall time: %.2f s\n", total_s);
  if (!options.json_path.empty()) {
    WriteJsonFile(root, options.json_path);
    std::fprintf(stderr, "[dgs] wrote %s\n", options.json_path.c_str());
  }
  if (!all_ok) {
    std::fprintf(stderr,
                 "[dgs] FAILED: a run failed or a refined result ended farther than %g "
                 "(relative) from F*\n",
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
    std::fprintf(stderr, "rendezvous_bench_dgs: %s\n", e.what());
    return 1;
  }
}
