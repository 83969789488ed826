// DGS team over DDS (see team_run.h).
#include "team_run.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "mapping_run.h"
#include "netns_hosts.h"
#include "process.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/optimizer/condensed_node.h"
#include "rendezvous/optimizer/dgs.h"
#include "rendezvous/optimizer/dgs_node.h"
#include "security_setup.h"

namespace rendezvous::cli {
namespace {

std::atomic<bool> g_interrupted{false};
void OnInterrupt(int) { g_interrupted = true; }

// Resending a round is a safety net for lossy links; on a slow link it must not crowd out the
// first copies: wait at least as long as ~20 kB take to cross.
int ResendPeriodMs(const ExperimentConfig& cfg) {
  if (cfg.bytes_per_second <= 0) return 200;
  return static_cast<int>(std::max(200.0, 20000.0 * 1000.0 / cfg.bytes_per_second));
}

struct Robot {
  uint32_t id;
  int domain;
  std::string dir;
  ChildProcess container, radio;
  int restarts = 0;   // of the container (ExperimentConfig::restarts)
  bool lost = false;  // died for good (ExperimentConfig::lost_after_s): the team goes on
};

// Killed by a signal (exit code 128 + signal), not an error exit of its own.
bool KilledBySignal(const ChildProcess& c) { return c.exit_code > 128; }

// One of a lost robot's processes (Robot::lost): its exit is not a failure of the run.
bool LostProcess(const std::vector<Robot>& robots, const ChildProcess* c) {
  for (const auto& r : robots) {
    if (r.lost && (c == &r.container || c == &r.radio)) return true;
  }
  return false;
}

}  // namespace

std::string YamlList(const std::vector<uint32_t>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

std::atomic<bool>& Interrupted() { return g_interrupted; }

void InstallInterruptHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnInterrupt;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void AddLostRobots(const PoseGraph& graph, const std::vector<uint32_t>& lost, Json* report) {
  Json missing = Json::array();
  for (uint32_t id : lost) {
    Json m;
    m["robot"] = id;
    size_t poses = 0;
    std::string first, last;
    for (size_t v = 0; v < graph.NumVariables(); ++v) {
      if (graph.KeyAt(v).robot_id != id) continue;
      if (poses++ == 0) first = graph.KeyAt(v).ToString();
      last = graph.KeyAt(v).ToString();
    }
    m["poses"] = poses;
    m["first_pose"] = first;
    m["last_pose"] = last;
    size_t edges = 0;
    std::set<uint32_t> joined;
    for (const auto& f : graph.factors()) {
      if (!f.IsInterRobot() || (f.from.robot_id != id && f.to.robot_id != id)) continue;
      ++edges;
      joined.insert(f.from.robot_id == id ? f.to.robot_id : f.from.robot_id);
    }
    m["inter_robot_edges"] = edges;
    m["joined_robots"] = std::vector<uint32_t>(joined.begin(), joined.end());
    missing.push_back(std::move(m));
  }
  (*report)["lost_robots"] = lost;
  (*report)["missing"] = std::move(missing);
}

TeamRun RunTeamOverDds(const PoseGraph& graph, const ExperimentConfig& cfg, const std::string& out,
                       const std::string& session, bool verbose) {
  TeamRun result;
  const auto team = graph.RobotIds();
  if (team.size() < 2) throw ConfigError("experiment.robots", "a team needs at least 2 robots");
  const Key anchor = optimizer::TeamAnchor(graph);
  const auto order = cfg.dgs.flagged_init ? optimizer::FlaggedOrder(graph, anchor.robot_id) : team;
  result.order = order;
  const int team_domain = cfg.domain_base + 100;
  const bool condensed = cfg.method == "condensed";
  if (condensed && cfg.lost_after_s > 0)
    throw ConfigError("experiment.lost_after_s", "is for dgs and dgs-refine, not condensed");
  // Who sends iterates to whom: robots that share an inter-robot factor (the radios give each
  // such link its own partition, see RadioParams::neighbours).
  std::map<uint32_t, std::set<uint32_t>> neighbours;
  for (const auto& f : graph.factors()) {
    if (!f.IsInterRobot()) continue;
    neighbours[f.from.robot_id].insert(f.to.robot_id);
    neighbours[f.to.robot_id].insert(f.from.robot_id);
  }
  // hosts.mode netns: one network namespace per robot, removed when this function returns.
  std::unique_ptr<NetnsHosts> hosts;
  if (cfg.hosts.netns()) {
    hosts = std::make_unique<NetnsHosts>(std::to_string(::getpid()), team.size(), cfg.hosts);
  }
  auto peers_yaml = [&](size_t k) {
    std::string s = "[";
    for (const auto& a : hosts->Peers(k)) s += (s.size() > 1 ? ", " : "") + a;
    return s + "]";
  };
  // Per-robot inputs.
  std::vector<Robot> robots;
  for (size_t i = 0; i < team.size(); ++i) {
    Robot r;
    r.id = team[i];
    r.domain = cfg.domain_base + static_cast<int>(i);
    r.dir = out + "/robot" + std::to_string(r.id);
    std::filesystem::create_directories(r.dir);
    std::filesystem::remove(r.dir + "/result.json");
    const std::string journal = r.dir + "/journal.bin";
    std::filesystem::remove(journal);  // a fresh run; a restarted process replays it
    const PoseGraph local = optimizer::LocalGraph(graph, r.id);
    WriteG2o(local, r.dir + "/graph.g2o", G2oKeyFormat::kGtsamSymbol, static_cast<int>(r.id));
    std::ofstream p(r.dir + "/params.yaml");
    if (condensed) {
      p << "condensed:\n  graph: " << r.dir
        << "/graph.g2o\n  max_iterations: " << cfg.dgs.max_iterations
        << "\n  resend_period_ms: " << ResendPeriodMs(cfg) << "\n";
    } else {
      p << "optimizer:\n  graph: " << r.dir << "/graph.g2o\n  team: " << YamlList(team)
        << "\n  anchor_robot: " << anchor.robot_id << "\n  anchor_index: " << anchor.index
        << "\n  order: " << YamlList(order) << "\n"
        << optimizer::DgsParamsYaml(cfg.dgs, "  ") << "  resend_period_ms: " << ResendPeriodMs(cfg)
        << "\n  journal: " << journal << "\n";
      if (cfg.lost_after_s > 0) p << "  lost_after_s: " << cfg.lost_after_s << "\n";
    }
    p << "radio:\n  team_domain: " << team_domain << "\n  session: " << session
      << "\n  team: " << YamlList(team) << "\n  bytes_per_second: " << cfg.bytes_per_second
      << "\n  period_ms: " << cfg.period_ms << "\n  loss: " << cfg.loss
      << "\n  seed: " << (cfg.seed * 1000 + r.id) << "\n  neighbours: "
      << YamlList({neighbours[r.id].begin(), neighbours[r.id].end()})
      // A graph team sends no object lists or loop closures, and only `condensed` sends
      // condensed graphs: the radio creates no endpoints for them (fewer team-domain endpoints
      // for every radio to discover and match).
      << "\n  object_bridges: false\n  condensed_bridges: " << (condensed ? "true" : "false")
      << "\n"
      << cfg.WireFaultsYaml(r.id);
    if (hosts) {
      p << "  host_address: " << hosts->Address(i) << "\n  host_peers: " << peers_yaml(i) << "\n";
    }
    if (!cfg.windows.empty()) {
      p << "  rendezvous:\n";
      for (const auto& w : cfg.windows)
        p << "    - {start_s: " << w.start_s << ", end_s: " << w.end_s << "}\n";
    }
    if (!p) throw IoError("cannot write " + r.dir + "/params.yaml");
    robots.push_back(r);
  }

  // Processes.
  const std::string security = PrepareTeamSecurity(cfg, out, team);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ChildProcess*> all;
  for (auto& r : robots) {
    // The same container executable, loading one component: the optimizer or the radio.
    ConfigureContainer(&r.container, "robot" + std::to_string(r.id), r.id, r.domain,
                       condensed ? "condensed" : "optimizer", r.dir, session, "optimizer.log", 2,
                       security);
    ConfigureContainer(&r.radio, "radio" + std::to_string(r.id), r.id, r.domain, "radio", r.dir,
                       session, "radio.log", 2, security);
    if (hosts) {  // both of the robot's processes live on its own host
      const size_t k = static_cast<size_t>(&r - robots.data());
      for (ChildProcess* c : {&r.container, &r.radio}) {
        auto prefix = hosts->Prefix(k);
        c->argv.insert(c->argv.begin(), prefix.begin(), prefix.end());
      }
    }
    Spawn(&r.radio);
    Spawn(&r.container);
    all.push_back(&r.container);
    all.push_back(&r.radio);
  }
  const double startup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::string failure;
  auto last_progress = t0;
  while (true) {
    for (auto& r : robots) {
      // experiment.lost_after_s: a robot whose optimizer (or radio) was killed and will not be
      // started again is lost; its other process goes too, the rest of the team finishes.
      if (r.lost || cfg.lost_after_s <= 0 || condensed) continue;
      const bool optimizer_gone =
          !Poll(&r.container) && KilledBySignal(r.container) && r.restarts >= cfg.restarts;
      const bool radio_gone = !Poll(&r.radio) && KilledBySignal(r.radio);
      if (!optimizer_gone && !radio_gone) continue;
      r.lost = true;
      std::fprintf(stderr,
                   "[run] robot %u: its %s was killed and will not return; the team goes on "
                   "without it (lost_after_s %.1f)\n",
                   r.id, optimizer_gone ? "optimizer" : "radio", cfg.lost_after_s);
      Stop(&r.container, std::chrono::milliseconds(1000));
      Stop(&r.radio, std::chrono::milliseconds(1000));
      result.lost.push_back(r.id);
    }
    size_t done = 0;
    for (auto& r : robots) done += r.lost || std::filesystem::exists(r.dir + "/result.json");
    for (auto& r : robots) {
      ChildProcess* c = &r.container;
      if (r.lost) continue;
      // A killed optimizer comes back and resumes from its journal (experiment.restarts).
      if (!condensed && !Poll(c) && KilledBySignal(*c) && r.restarts < cfg.restarts) {
        ++r.restarts;
        std::fprintf(stderr, "[run] %s was killed (exit code %d): starting it again (%d of %d)\n",
                     c->name.c_str(), c->exit_code, r.restarts, cfg.restarts);
        c->log_path = r.dir + "/optimizer.restart" + std::to_string(r.restarts) + ".log";
        Spawn(c);
      }
    }
    for (auto* c : all) {
      if (LostProcess(robots, c)) continue;
      if (!Poll(c) && c->exit_code != 0 && failure.empty()) {
        failure = c->name + " exited with code " + std::to_string(c->exit_code) + " (see its log " +
                  c->log_path + ")";
      }
    }
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    if (!failure.empty()) break;
    if (done == robots.size()) break;
    if (Interrupted()) {
      failure = "interrupted";
      break;
    }
    if (elapsed > cfg.timeout_s) {
      failure = "timed out after " + std::to_string(cfg.timeout_s) + " s with " +
                std::to_string(done) + "/" + std::to_string(robots.size()) + " robots done";
      break;
    }
    if (verbose && now - last_progress > std::chrono::seconds(1)) {
      std::fprintf(stderr, "[run] %.1f s: %zu/%zu robots done\n", elapsed, done, robots.size());
      last_progress = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json network;
  if (hosts) network = hosts->Report(team);
  // Optimizers first (they may still be answering a neighbour), then the radios.
  for (auto& r : robots) Stop(&r.container, std::chrono::milliseconds(3000));
  for (auto& r : robots) Stop(&r.radio, std::chrono::milliseconds(3000));
  if (!failure.empty()) {
    result.failure = failure;
    return result;
  }

  // Merge the robots' results (a lost robot's poses stay at the graph's initial estimates).
  std::vector<Pose3> poses(graph.NumVariables());
  const std::set<uint32_t> lost(result.lost.begin(), result.lost.end());
  for (size_t v = 0; v < graph.NumVariables(); ++v) {
    if (lost.count(graph.KeyAt(v).robot_id)) poses[v] = graph.Estimate(v);
  }
  Json& report = result.report;
  report["method"] = cfg.method;
  report["experiment"] = cfg.name;
  report["security"] = cfg.security;
  report["robots"] = team.size();
  report["poses"] = graph.NumVariables();
  report["edges"] = graph.NumFactors();
  report["inter_robot_edges"] = graph.NumInterRobotFactors();
  Json per_robot;
  int64_t max_rot = 0, max_pose = 0, max_refine = 0;
  uint64_t messages = 0, bytes = 0, max_message = 0;
  std::map<uint32_t, optimizer::RobotSolution> solutions;  // condensed
  for (auto& r : robots) {
    if (r.lost) continue;  // nothing of it: AddLostRobots says what is missing
    if (condensed) {
      const PoseGraph solved = ReadG2o(r.dir + "/result.g2o", {G2oKeyFormat::kGtsamSymbol, r.id});
      solutions[r.id] = {solved, solved.estimates()};
      const std::string path = r.dir + "/result.json";
      Json res = ReadJsonFile(path);
      messages += static_cast<uint64_t>(
          JsonInteger(JsonField(res, "messages_sent", path + ":"), path + ": messages_sent"));
      bytes += static_cast<uint64_t>(
          JsonInteger(JsonField(res, "bytes_sent", path + ":"), path + ": bytes_sent"));
      max_message = std::max<uint64_t>(max_message,
                                       JsonInteger(JsonField(res, "max_message_bytes", path + ":"),
                                                   path + ": max_message_bytes"));
      per_robot["robot" + std::to_string(r.id)] = std::move(res);
      continue;
    }
    const PoseGraph result = ReadG2o(r.dir + "/result.g2o", {G2oKeyFormat::kGtsamSymbol, r.id});
    for (size_t v = 0; v < result.NumVariables(); ++v) {
      if (result.KeyAt(v).robot_id == r.id && graph.HasVariable(result.KeyAt(v))) {
        poses[graph.IndexOf(result.KeyAt(v))] = result.Estimate(v);
      }
    }
    const std::string path = r.dir + "/result.json";
    Json res = ReadJsonFile(path);
    const Json& iterations = JsonField(res, "iterations", path + ":");
    const std::string it_at = path + ": iterations";
    max_rot = std::max(max_rot,
                       JsonInteger(JsonField(iterations, "rotation", it_at), it_at + ".rotation"));
    max_pose =
        std::max(max_pose, JsonInteger(JsonField(iterations, "pose", it_at), it_at + ".pose"));
    if (const Json* s = JsonFind(iterations, "refine_steps")) {
      max_refine = std::max(max_refine, JsonInteger(*s, it_at + ".refine_steps"));
    }
    messages += static_cast<uint64_t>(
        JsonInteger(JsonField(res, "messages_sent", path + ":"), path + ": messages_sent"));
    bytes += static_cast<uint64_t>(
        JsonInteger(JsonField(res, "bytes_sent", path + ":"), path + ": bytes_sent"));
    per_robot["robot" + std::to_string(r.id)] = std::move(res);
  }
  if (condensed) {
    // Each robot's own poses as its optimisation left them, in the lowest id's frame.
    std::vector<RelativePoseFactor> inter;
    for (const auto& f : graph.factors()) {
      if (f.IsInterRobot()) inter.push_back(f);
    }
    const auto frames = optimizer::FitTeamFrames(inter, solutions);
    for (const auto& [id, s] : solutions) {
      for (size_t v = 0; v < s.graph.NumVariables(); ++v) {
        const Key& k = s.graph.KeyAt(v);
        if (k.robot_id == id && graph.HasVariable(k)) {
          poses[graph.IndexOf(k)] = frames.at(id) * s.estimate[v];
        }
      }
    }
    report["max_message_bytes"] = max_message;
  }
  report["robot_results"] = std::move(per_robot);
  if (!result.lost.empty()) AddLostRobots(graph, result.lost, &report);
  report["wall_time_s"] = wall;
  report["startup_time_s"] = startup_s;
  Json iterations;
  iterations["rotation"] = max_rot;
  iterations["pose"] = max_pose;
  iterations["refine"] = max_refine;
  report["iterations"] = std::move(iterations);
  report["messages"] = messages;
  report["bytes_sent"]["total"] = bytes;
  Json procs = Json::array();
  for (auto* c : all) {
    Json p;
    p["name"] = c->name;
    p["pid"] = static_cast<long>(c->pid);
    p["exit_code"] = c->exit_code;
    p["wall_s"] = c->wall_s;
    p["max_rss_bytes"] = static_cast<int64_t>(c->max_rss_kb) * 1024;
    procs.push_back(std::move(p));
  }
  report["processes"] = std::move(procs);
  if (cfg.restarts > 0) {
    Json restarts;
    for (const auto& r : robots) restarts["robot" + std::to_string(r.id)] = r.restarts;
    report["restarts"] = std::move(restarts);
  }
  Json links = Json::array();
  for (auto& r : robots) {
    const std::string path = r.dir + "/radio_links.json";
    if (!std::filesystem::exists(path)) continue;
    Json robot_links = ReadJsonFile(path);
    JsonArray(robot_links, path);
    for (Json& l : robot_links) links.push_back(std::move(l));
  }
  report["links"] = std::move(links);
  if (hosts) report["network"] = std::move(network);
  // radio.wire_faults: what each radio's faulty transport did, and the team's totals.
  if (cfg.wire_faults.Any()) {
    Json faults, per_robot = Json::array();
    uint64_t datagrams = 0, dropped = 0, duplicated = 0, reordered = 0;
    for (auto& r : robots) {
      const std::string path = r.dir + "/wire_faults.json";
      if (!std::filesystem::exists(path)) continue;
      Json f = ReadJsonFile(path);
      f["robot"] = r.id;
      datagrams += f.value("datagrams", uint64_t{0});
      dropped += f.value("dropped", uint64_t{0});
      duplicated += f.value("duplicated", uint64_t{0});
      reordered += f.value("reordered", uint64_t{0});
      per_robot.push_back(std::move(f));
    }
    faults["datagrams"] = datagrams;
    faults["dropped"] = dropped;
    faults["duplicated"] = duplicated;
    faults["reordered"] = reordered;
    faults["radios"] = std::move(per_robot);
    report["wire_faults"] = std::move(faults);
  }
  result.poses = std::move(poses);
  return result;
}

}  // namespace rendezvous::cli
