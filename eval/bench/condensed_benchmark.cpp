// Benchmark of condensed measurements (Lazaro et al., IROS 2013, Sec. V-B) against the ideal
// team that shares whole graphs and against Distributed Gauss-Seidel, on the same runs:
// (1) the paper's Table I in 3D on the simulator's grid worlds of 2, 4 and 8 robots: mean
// chi-square per ground-truth edge; (2) the shared multi-robot graphs (distributed-mapper,
// Kimera-Multi outdoor), which have no ground truth: mean chi-square per edge of their own
// edges; (3) bytes on the wire (encoded samples of at most 1400 bytes) and the robots'
// optimisation time as their maps grow, plotted in report.html (the paper's Fig. 9).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench_common.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/data_root.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/condensed_team.h"
#include "rendezvous/optimizer/dgs.h"
#include "rendezvous/optimizer/objective.h"
#include "rendezvous/simulator/grid_world.h"

namespace rendezvous::bench {
namespace {

namespace opt = rendezvous::optimizer;
constexpr const char* kProgram = "rendezvous_bench_condensed";
// The bound: condensed within 5 % of the ideal's mean chi-square per edge.
constexpr double kAccuracyBound = 1.05;

struct Options {
  bool quick = false;
  std::string data_root;
  std::string json_path;
  std::string out_dir = "condensed_benchmark";
  int steps = 10;
  std::vector<std::string> graphs;  ///< extra graphs (e.g. an experiment's team_graph.g2o)
};

std::optional<int> ParseArgs(int argc, char** argv, Options* o) {
  CLI::App app("", kProgram);
  cli::Describe(&app, std::string(kProgram) + " [--quick] [--steps N] [--out DIR] [--json F]", "",
                "Tables go to stdout, progress to stderr, plots to DIR/report.html. Exits 1 when "
                "condensed is\nmore than 5 % above the ideal's mean chi-square per edge, a "
                "message exceeds 1400 bytes,\nor data is missing under CI=true.");
  app.add_flag("--quick", o->quick, "grid worlds of 2 and 4 robots only, no shared graphs");
  app.add_option("--steps", o->steps, "steps in which the maps grow (default 10)")
      ->option_text("N")
      ->check(CLI::PositiveNumber);
  app.add_option("--data", o->data_root, "data root (default $RENDEZVOUS_DATA)")
      ->option_text("DIR");
  app.add_option("--out", o->out_dir, "folder for report.html (default condensed_benchmark)")
      ->option_text("DIR");
  app.add_option("--json", o->json_path, "also write the tables as JSON")->option_text("F");
  app.add_option("--graph", o->graphs,
                 "also run on this graph (g2o file or folder; repeatable), e.g. the\n"
                 "team_graph.g2o of `rendezvous run bringup/experiments/mrclam_5robots.yaml`;\n"
                 "its largest team of robots joined by inter-robot edges")
      ->option_text("PATH");
  return cli::Parse(app, argc, argv);
}

// The ground-truth graph of the paper's Table I: every edge of the graph with its information
// and the true relative pose as measurement. Without ground truth: the graph itself.
double MeanChi2PerEdge(const PoseGraph& graph, const std::vector<Pose3>* truth,
                       const std::vector<Pose3>& estimate) {
  PoseGraph g = graph;
  if (truth) {
    for (auto& f : g.mutable_factors()) {
      f.T_from_to = (*truth)[g.IndexOf(f.from)].Inverse() * (*truth)[g.IndexOf(f.to)];
    }
  }
  return opt::GeodesicCost(g, estimate) / static_cast<double>(g.NumFactors());
}

struct Row {
  std::string name;
  size_t robots = 0, poses = 0, edges = 0;
  bool ground_truth = false;
  double chi2_condensed = 0, chi2_ideal = 0, chi2_centralized = 0;
  double cost_condensed = 0, cost_ideal = 0, cost_centralized = 0;
  size_t bytes_condensed = 0, bytes_ideal = 0, bytes_dgs = 0;
  size_t messages_condensed = 0, messages_ideal = 0, messages_dgs = 0;
  size_t max_message_condensed = 0, under_1000 = 0;
  double time_condensed = 0, time_ideal = 0;
  opt::CondensedSummary condensed, ideal;
  bool ok = true;
  double Ratio() const { return chi2_condensed / chi2_ideal; }
};

Row Run(const std::string& name, const PoseGraph& graph, const std::vector<Pose3>* truth,
        int steps) {
  Row row;
  row.name = name;
  row.robots = graph.RobotIds().size();
  row.poses = graph.NumVariables();
  row.edges = graph.NumFactors();
  row.ground_truth = truth != nullptr;
  opt::CondensedTeamParams p;
  p.steps = steps;
  std::vector<Pose3> xc, xi, xd;
  std::fprintf(stderr, "[condensed] %s: condensed team\n", name.c_str());
  row.condensed = opt::RunCondensedTeam(graph, p, &xc);
  p.sharing = opt::TeamSharing::kIdeal;
  std::fprintf(stderr, "[condensed] %s: ideal team (whole graphs)\n", name.c_str());
  row.ideal = opt::RunCondensedTeam(graph, p, &xi);
  std::fprintf(stderr, "[condensed] %s: centralized and Distributed Gauss-Seidel\n", name.c_str());
  std::vector<Pose3> central = opt::ChordalInitialization(graph);
  opt::SolverParams sp;
  sp.objective = opt::Objective::kGeodesic;
  opt::SolveCentralized(graph, &central, sp);
  const opt::DgsSummary dgs = opt::RunDistributedGaussSeidel(graph, opt::DgsParams{}, &xd);
  row.chi2_condensed = MeanChi2PerEdge(graph, truth, xc);
  row.chi2_ideal = MeanChi2PerEdge(graph, truth, xi);
  row.chi2_centralized = MeanChi2PerEdge(graph, truth, central);
  row.cost_condensed = row.condensed.cost;
  row.cost_ideal = row.ideal.cost;
  row.cost_centralized = opt::ChordalCost(graph, central);
  row.bytes_condensed = row.condensed.bytes_sent;
  row.bytes_ideal = row.ideal.bytes_sent;
  row.bytes_dgs = dgs.bytes_sent;
  row.messages_condensed = row.condensed.messages;
  row.messages_ideal = row.ideal.messages;
  row.messages_dgs = dgs.messages;
  row.max_message_condensed = row.condensed.max_message_bytes;
  row.time_condensed = row.condensed.wall_time_s;
  row.time_ideal = row.ideal.wall_time_s;
  row.ok = row.Ratio() <= kAccuracyBound && row.max_message_condensed <= opt::kEthernetPayloadBytes;
  return row;
}

void PrintTable(const std::vector<Row>& rows) {
  std::printf("%-26s %6s %6s %3s %11s %11s %11s %7s %10s %10s %10s %6s %4s\n", "graph", "robots",
              "poses", "gt", "chi2/edge C", "ideal", "central", "C/ideal", "bytes C", "bytes ideal",
              "bytes DGS", "max B", "ok");
  for (const auto& r : rows) {
    std::printf("%-26s %6zu %6zu %3s %11.5g %11.5g %11.5g %7.4f %10zu %10zu %10zu %6zu %4s\n",
                r.name.c_str(), r.robots, r.poses, r.ground_truth ? "yes" : "no", r.chi2_condensed,
                r.chi2_ideal, r.chi2_centralized, r.Ratio(), r.bytes_condensed, r.bytes_ideal,
                r.bytes_dgs, r.max_message_condensed, r.ok ? "yes" : "NO");
  }
  std::printf("\n");
}

Json RowJson(const Row& r) {
  Json j;
  j["graph"] = r.name;
  j["robots"] = r.robots;
  j["poses"] = r.poses;
  j["edges"] = r.edges;
  j["ground_truth"] = r.ground_truth;
  j["mean_chi2_per_edge"] = {{"condensed", r.chi2_condensed},
                             {"ideal", r.chi2_ideal},
                             {"centralized", r.chi2_centralized}};
  j["condensed_over_ideal"] = r.Ratio();
  j["cost"] = {{"condensed", r.cost_condensed},
               {"ideal", r.cost_ideal},
               {"centralized", r.cost_centralized}};
  j["bytes_sent"] = {
      {"condensed", r.bytes_condensed}, {"ideal", r.bytes_ideal}, {"dgs", r.bytes_dgs}};
  j["messages"] = {
      {"condensed", r.messages_condensed}, {"ideal", r.messages_ideal}, {"dgs", r.messages_dgs}};
  j["max_message_bytes"] = r.max_message_condensed;
  j["wall_time_s"] = {{"condensed", r.time_condensed}, {"ideal", r.time_ideal}};
  Json tl = Json::array();
  for (const auto* s : {&r.condensed, &r.ideal}) {
    for (const auto& st : s->timeline) {
      tl.push_back({{"method", s == &r.condensed ? "condensed" : "ideal"},
                    {"step", st.step},
                    {"robot", st.robot},
                    {"own_poses", st.own_poses},
                    {"factors", st.factors},
                    {"solve_time_s", st.solve_time_s},
                    {"bytes_received", st.bytes_received}});
    }
  }
  j["timeline"] = std::move(tl);
  j["ok"] = r.ok;
  return j;
}

// One SVG panel: a robot's optimisation time (ms) against its own poses, condensed (green)
// and ideal (red), one polyline per robot (the paper's Fig. 9a-c).
std::string TimePlot(const Row& r) {
  const double w = 420, h = 260, l = 50, b = 36, t = 24, rt = 10;
  double max_x = 1, max_y = 1e-6;
  for (const auto* s : {&r.condensed, &r.ideal}) {
    for (const auto& st : s->timeline) {
      max_x = std::max(max_x, static_cast<double>(st.own_poses));
      max_y = std::max(max_y, 1e3 * st.solve_time_s);
    }
  }
  auto X = [&](double x) { return l + (w - l - rt) * x / max_x; };
  auto Y = [&](double y) { return h - b - (h - b - t) * y / max_y; };
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h << "'>"
    << "<text x='" << l << "' y='16' font-size='13'>" << r.name << ": solve time per robot</text>"
    << "<line x1='" << l << "' y1='" << h - b << "' x2='" << w - rt << "' y2='" << h - b
    << "' stroke='black'/><line x1='" << l << "' y1='" << t << "' x2='" << l << "' y2='" << h - b
    << "' stroke='black'/>"
    << "<text x='" << (w / 2) << "' y='" << h - 6 << "' font-size='11'>own poses</text>"
    << "<text x='4' y='" << t + 10 << "' font-size='11'>" << std::to_string(max_y).substr(0, 6)
    << " ms</text><text x='" << w - rt - 30 << "' y='" << h - b + 14 << "' font-size='11'>" << max_x
    << "</text>";
  for (const auto* sum : {&r.ideal, &r.condensed}) {
    const char* colour = sum == &r.condensed ? "green" : "red";
    std::map<uint32_t, std::string> lines;
    for (const auto& st : sum->timeline) {
      lines[st.robot] +=
          std::to_string(X(st.own_poses)) + "," + std::to_string(Y(1e3 * st.solve_time_s)) + " ";
    }
    for (const auto& [robot, pts] : lines) {
      s << "<polyline fill='none' stroke='" << colour << "' stroke-width='1.5' points='" << pts
        << "'/>";
    }
  }
  s << "<text x='" << l + 10 << "' y='" << t + 12
    << "' font-size='11' fill='green'>condensed</text>"
    << "<text x='" << l + 90 << "' y='" << t + 12 << "' font-size='11' fill='red'>ideal (whole "
    << "graphs)</text></svg>";
  return s.str();
}

void WriteReport(const std::vector<Row>& rows, const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::ofstream html(dir + "/report.html");
  html << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>Condensed measurements</title>"
       << "<style>body{font-family:sans-serif;margin:20px}td,th{padding:3px 8px;text-align:right}"
       << "th{background:#eee}</style></head><body><h1>Condensed measurements vs whole graphs</h1>"
       << "<p>Lazaro et al., IROS 2013, Table I and Fig. 9, redone in 3D. Mean chi-square per "
       << "edge of the ground-truth graph (simulator) or of the graph's own edges (shared "
       << "graphs), at the team estimate each robot's own optimisation left.</p><table><tr>"
       << "<th>graph</th><th>robots</th><th>poses</th><th>chi2/edge condensed</th><th>ideal</th>"
       << "<th>centralized</th><th>condensed/ideal</th><th>bytes condensed</th><th>bytes ideal"
       << "</th><th>bytes DGS</th><th>largest message</th></tr>";
  for (const auto& r : rows) {
    html << "<tr><td style='text-align:left'>" << r.name << "</td><td>" << r.robots << "</td><td>"
         << r.poses << "</td><td>" << r.chi2_condensed << "</td><td>" << r.chi2_ideal << "</td><td>"
         << r.chi2_centralized << "</td><td>" << r.Ratio() << "</td><td>" << r.bytes_condensed
         << "</td><td>" << r.bytes_ideal << "</td><td>" << r.bytes_dgs << "</td><td>"
         << r.max_message_condensed << "</td></tr>";
  }
  html << "</table><h2>Optimisation time per robot as its map grows</h2><div>";
  for (const auto& r : rows) html << TimePlot(r);
  html << "</div></body></html>\n";
}

// The robots of `graph` joined to the robot with the most inter-robot edges' team (the
// condensed team needs every robot reachable), with their factors.
PoseGraph LargestTeam(const PoseGraph& graph) {
  std::map<uint32_t, std::set<uint32_t>> peers;
  for (const auto& f : graph.factors()) {
    if (!f.IsInterRobot()) continue;
    peers[f.from.robot_id].insert(f.to.robot_id);
    peers[f.to.robot_id].insert(f.from.robot_id);
  }
  std::set<uint32_t> best;
  for (const auto& [start, unused] : peers) {
    std::set<uint32_t> team{start};
    std::vector<uint32_t> todo{start};
    while (!todo.empty()) {
      const uint32_t r = todo.back();
      todo.pop_back();
      for (uint32_t p : peers[r]) {
        if (team.insert(p).second) todo.push_back(p);
      }
    }
    if (team.size() > best.size()) best = team;
  }
  PoseGraph out;
  for (size_t v = 0; v < graph.NumVariables(); ++v) {
    if (best.count(graph.KeyAt(v).robot_id)) out.AddVariable(graph.KeyAt(v));
  }
  for (const auto& f : graph.factors()) {
    if (out.HasVariable(f.from) && out.HasVariable(f.to)) out.AddFactor(f);
  }
  return out;
}

int Main(int argc, char** argv) {
  Options options;
  if (const auto code = ParseArgs(argc, argv, &options)) return *code;
  const std::string root = ResolveDataRoot(options.data_root);
  const auto start = Clock::now();
  std::vector<Row> rows;
  const std::vector<uint32_t> counts =
      options.quick ? std::vector<uint32_t>{2, 4} : std::vector<uint32_t>{2, 4, 8};
  for (uint32_t n : counts) {
    simulator::GridWorldParams p;
    p.num_robots = n;
    p.side = 5;
    p.seed = 1;
    const simulator::GridWorld world = simulator::MakeGridWorld(p);
    rows.push_back(Run("grid world " + std::to_string(n) + " robots", world.graph,
                       &world.ground_truth, options.steps));
  }
  std::vector<std::string> missing;
  if (!options.quick) {
    for (const char* rel :
         {"multi_robot/distributed_mapper/example_4robots",
          "multi_robot/distributed_mapper/example_9robots", "multi_robot/kimera_multi/outdoor"}) {
      const std::string path = root + "/" + rel;
      if (!std::filesystem::exists(path)) {
        missing.push_back(path);
        continue;
      }
      std::fprintf(stderr, "[condensed] loading %s\n", path.c_str());
      rows.push_back(Run(std::filesystem::path(rel).filename().string(), LoadGraph(path), nullptr,
                         options.steps));
    }
  }
  for (const auto& path : options.graphs) {
    std::fprintf(stderr, "[condensed] loading %s\n", path.c_str());
    rows.push_back(Run(std::filesystem::path(path).filename().string(),
                       LargestTeam(LoadGraph(path)), nullptr, options.steps));
  }
  PrintTable(rows);
  for (const auto& m : missing) {
    std::fprintf(stderr, "[condensed] %s: dataset missing at %s (set RENDEZVOUS_DATA)\n",
                 UnderCi() ? "FAILED" : "skipping", m.c_str());
  }
  WriteReport(rows, options.out_dir);
  std::fprintf(stderr, "[condensed] wrote %s/report.html\n", options.out_dir.c_str());
  bool ok = true;
  Json j;
  j["benchmark"] = kProgram;
  j["steps"] = options.steps;
  j["missing_data"] = missing;
  for (const auto& r : rows) {
    ok = ok && r.ok;
    j["rows"].push_back(RowJson(r));
  }
  j["all_ok"] = ok;
  j["total_wall_time_s"] = Seconds(start);
  if (!options.json_path.empty()) WriteJsonFile(j, options.json_path);
  std::printf("total wall time: %.2f s\n", Seconds(start));
  if (!missing.empty() && UnderCi()) return 1;
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace rendezvous::bench

int main(int argc, char** argv) {
  try {
    return rendezvous::bench::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rendezvous_bench_condensed: %s\n", e.what());
    return 1;
  }
}
