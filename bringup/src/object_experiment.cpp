// Object experiment runner (see object_experiment.h).
#include "object_experiment.h"

#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <thread>

#include "mapping_run.h"
#include "mission_robust.h"
#include "object_report.h"
#include "online_timeline.h"
#include "process.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/so3.h"
#include "rendezvous/interfaces/union_find.h"
#include "rendezvous/object_slam/landmark_mapper.h"
#include "rendezvous/object_slam/map_alignment.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/objective.h"
#include "rendezvous/optimizer/team_session.h"
#include "rendezvous/radio/channel.h"
#include "rendezvous/simulator/ground_truth_io.h"
#include "rendezvous/simulator/object_world.h"
#include "report_teams.h"
#include "security_setup.h"
#include "simulator_catalogue.h"
#include "team_run.h"

namespace rendezvous::cli {
namespace {

using Clock = std::chrono::steady_clock;

// What the robots exchange to establish their links: object lists (the method), local maps
// (their last keyframes and the objects measured there; Lazaro et al. IROS 2013) or their
// voxel-filtered point-cloud maps (the baseline, cloud_exchange).
enum class Exchange { kObjects, kLocalMaps, kPointClouds };

const char* ToString(Exchange e) {
  switch (e) {
    case Exchange::kObjects:
      return "objects";
    case Exchange::kLocalMaps:
      return "local_maps";
    case Exchange::kPointClouds:
      return "point_clouds";
  }
  return "?";
}

Exchange ExchangeFromString(const std::string& s, const std::string& where) {
  if (s == "objects") return Exchange::kObjects;
  if (s == "local_maps") return Exchange::kLocalMaps;
  if (s == "point_clouds") return Exchange::kPointClouds;
  throw ConfigError(where, "'" + s + "' is not objects, local_maps or point_clouds");
}

struct ObjectsSection {
  /// Upper bound on simulated seconds per wall second; 0: as fast as the robots' processing
  /// allows (the clock is lockstep).
  double speedup = 0.0;
  /// Simulated seconds between main clock ticks (sense, map).
  double clock_step_s = 0.25;
  /// Clock steps per main tick while the team optimizer works (12.5 ms: a round of iterate and
  /// status, ~300 B at 10 kB/s, takes 3).
  int clock_substeps = 20;
  /// Simulated seconds the mission runs after the last keyframe.
  double tail_s = 10.0;
  /// Simulated seconds between object lists while a link is up.
  double share_period_s = 2.0;
  /// Keyframes between a robot's local optimisations.
  int optimize_every = 20;
  double octomap_resolution_m = 0.1;
  /// objects | local_maps (section `local_maps`: LocalMapExchangeParams) | point_clouds
  /// (5 cm voxels, 1400-byte chunks).
  Exchange exchange = Exchange::kObjects;

  static ObjectsSection FromParams(const ParamNode& n) {
    n.RequireOnlyKeys({"speedup", "clock_step_s", "clock_substeps", "tail_s", "share_period_s",
                       "optimize_every", "octomap_resolution_m", "exchange"});
    ObjectsSection s;
    s.exchange =
        ExchangeFromString(n.GetString("exchange", ToString(s.exchange)), n.Where("exchange"));
    s.speedup = n.GetDouble("speedup", s.speedup);
    s.clock_step_s = n.GetDouble("clock_step_s", s.clock_step_s);
    s.clock_substeps = static_cast<int>(n.GetInt("clock_substeps", s.clock_substeps));
    if (s.clock_substeps < 1 || s.clock_substeps > 1000)
      throw ConfigError(n.Where("clock_substeps"), "must be in [1, 1000]");
    s.tail_s = n.GetDouble("tail_s", s.tail_s);
    s.share_period_s = n.GetDouble("share_period_s", s.share_period_s);
    s.optimize_every = static_cast<int>(n.GetInt("optimize_every", s.optimize_every));
    s.octomap_resolution_m = n.GetDouble("octomap_resolution_m", s.octomap_resolution_m);
    if (!(s.speedup >= 0))
      throw ConfigError(n.Where("speedup"), "must be >= 0 (0: as fast as possible)");
    if (!(s.clock_step_s > 0)) throw ConfigError(n.Where("clock_step_s"), "must be > 0");
    if (!(s.tail_s >= 0)) throw ConfigError(n.Where("tail_s"), "must be >= 0");
    if (!(s.share_period_s > 0)) throw ConfigError(n.Where("share_period_s"), "must be > 0");
    if (s.optimize_every < 1) throw ConfigError(n.Where("optimize_every"), "must be >= 1");
    if (!(s.octomap_resolution_m > 0))
      throw ConfigError(n.Where("octomap_resolution_m"), "must be > 0");
    return s;
  }
};

// Inter-robot pose-pose edges (local maps) scored one-to-one against the simulator's true
// relative poses: count; wrong, the edges whose own information rejects the truth (chi-square
// of the geodesic error above 16.81, the 99 % quantile of 6 dof); the largest errors.
Json ScorePoseEdges(const PoseGraph& graph, const simulator::ObjectWorld& world) {
  size_t count = 0, wrong = 0;
  double max_t = 0.0, max_r = 0.0, max_chi2 = 0.0;
  for (const auto& f : graph.factors()) {
    if (!f.IsInterRobot() || f.from.kind != KeyKind::kPose || f.to.kind != KeyKind::kPose) continue;
    const auto& a = world.robots.at(f.from.robot_id).T_world_robot;
    const auto& b = world.robots.at(f.to.robot_id).T_world_robot;
    if (f.from.index >= a.size() || f.to.index >= b.size()) continue;
    const Pose3 truth = a[f.from.index].Inverse() * b[f.to.index];
    const double et = (f.T_from_to.t - truth.t).norm();
    const double er = Eigen::AngleAxisd(f.T_from_to.R.transpose() * truth.R).angle();
    Vector6 e;
    e.head<3>() = f.T_from_to.R.transpose() * (truth.t - f.T_from_to.t);
    e.tail<3>() = so3::Log(f.T_from_to.R.transpose() * truth.R);
    const double chi2 = e.dot(f.information * e);
    ++count;
    wrong += chi2 > 16.81;
    max_chi2 = std::max(max_chi2, chi2);
    max_t = std::max(max_t, et);
    max_r = std::max(max_r, er);
  }
  Json j;
  j["count"] = count;
  j["wrong"] = wrong;
  j["max_translation_error_m"] = max_t;
  j["max_rotation_error_rad"] = max_r;
  j["max_chi2"] = max_chi2;
  return j;
}

struct MappingRobot {
  uint32_t id = 0;
  std::string dir;
  ChildProcess mapper, radio;
};

// The channel is the simulator's: the robots' true positions at their keyframes, for the
// radios' range model only.
void WriteChannel(const simulator::ObjectWorld& world, double range_m, const std::string& path) {
  std::map<uint32_t, radio::PositionTrack> tracks;
  for (const auto& run : world.robots) {
    radio::PositionTrack& t = tracks[run.robot_id];
    for (size_t k = 0; k < run.keyframes.size(); ++k) {
      t.t_s.push_back(run.keyframes[k].stamp_s);
      t.position.push_back(run.T_world_robot[k].t);
    }
  }
  radio::WriteChannelFile(tracks, range_m, path);
}

// Phase 1: every robot maps on its own; object lists cross the radio during rendezvous.
std::string RunMapping(const ExperimentConfig& cfg, const ParamNode& root,
                       const ObjectsSection& objs, const simulator::ObjectWorld& world,
                       const std::string& out, bool verbose, std::vector<MappingRobot>* robots,
                       std::vector<ChildProcess*>* all, ChildProcess* clock_out) {
  const std::string session = cfg.name + "-map-" + std::to_string(::getpid());
  const bool clouds = objs.exchange == Exchange::kPointClouds;
  std::vector<uint32_t> team(world.robots.size());
  std::iota(team.begin(), team.end(), 0u);
  robots->resize(world.robots.size());
  const std::string channel = out + "/channel.json";
  WriteChannel(world, cfg.range_m > 0 ? cfg.range_m : world.params.comm_range_m, channel);
  double last_keyframe_s = 0.0;
  for (const auto& run : world.robots) {
    if (!run.keyframes.empty())
      last_keyframe_s = std::max(last_keyframe_s, run.keyframes.back().stamp_s);
  }
  std::vector<std::string> consumers;
  std::vector<uint32_t> domains;
  for (uint32_t r = 0; r < world.robots.size(); ++r) {
    for (const char* c :
         {"sim_frontend", "object_mapper", "team_optimizer", "mission_radio", "map_export"}) {
      consumers.push_back(std::to_string(r) + "/" + c);
    }
    if (clouds) consumers.push_back(std::to_string(r) + "/cloud_exchange");
    domains.push_back(static_cast<uint32_t>(cfg.domain_base) + r);
  }
  domains.push_back(static_cast<uint32_t>(cfg.domain_base + 100));
  // What the robots know of the world's classes, as files: the mappers never build the world.
  const std::string catalogue = std::filesystem::absolute(out + "/catalogue").string();
  std::filesystem::remove_all(catalogue);
  WriteSimulatorCatalogue(world.params, catalogue);
  const std::string clock_dir = out + "/clock";
  std::filesystem::create_directories(clock_dir);
  {
    std::ofstream p(clock_dir + "/params.yaml");
    p << "clock:\n  step_s: " << objs.clock_step_s << "\n  substeps: " << objs.clock_substeps
      << "\n  end_s: " << last_keyframe_s + objs.tail_s << "\n  speedup: " << objs.speedup
      << "\n  consumers: [";
    for (size_t i = 0; i < consumers.size(); ++i) p << (i ? ", " : "") << consumers[i];
    p << "]\n  domains: " << YamlList(domains) << "\n";
    if (!p) throw IoError("cannot write " + clock_dir + "/params.yaml");
  }
  for (uint32_t r = 0; r < world.robots.size(); ++r) {
    MappingRobot& m = (*robots)[r];
    m.id = r;
    m.dir = out + "/robot" + std::to_string(r);
    std::filesystem::create_directories(m.dir);
    std::filesystem::remove(m.dir + "/mission.json");
    std::ofstream p(m.dir + "/params.yaml");
    p << "object_mapper:\n  catalogue: " << catalogue
      << "\n  mapper: " << root.Section("mapper").ToYaml()
      << "\n  alignment: " << root.Section("alignment").ToYaml()
      << "\n  share_period_s: " << objs.share_period_s
      << "\n  optimize_every: " << objs.optimize_every << "\n  expect_optimizer: 1\n";
    if (clouds) p << "  share_objects: false\n";  // no object lists: no object constraints
    if (objs.exchange == Exchange::kLocalMaps)
      p << "  exchange: local_maps\n  local_maps: " << root.Section("local_maps").ToYaml() << "\n";
    // The online team optimizer: the experiment's solver settings, or its own section.
    if (root.Has("team_optimizer")) {
      p << "team_optimizer: " << root.Section("team_optimizer").ToYaml() << "\n";
    } else {
      p << "team_optimizer:\n" << optimizer::DgsParamsYaml(cfg.dgs, "  ");
    }
    // The same world for the front-end, which plays the robot's sensors.
    p << "sim_frontend:\n  simulator: " << root.Section("simulator").ToYaml()
      << "\n  seed: " << world.params.seed << "\n  robots: " << world.params.num_robots << "\n";
    p << "mission_radio:\n  team_domain: " << cfg.domain_base + 100 << "\n  session: " << session
      << "\n  team: " << YamlList(team) << "\n  bytes_per_second: " << cfg.bytes_per_second
      << "\n  loss: " << cfg.loss << "\n  seed: " << (cfg.seed * 1000 + r)
      << "\n  channel: " << channel << "\n  expect_optimizer: 1\n"
      << cfg.WireFaultsYaml(r);
    if (objs.exchange == Exchange::kLocalMaps) p << "  local_maps: true\n";
    if (clouds) {
      // The baseline: clouds instead of object lists, over the same radio. The camera's
      // extrinsics come from the front-end's rt/rendezvous/camera_info.
      p << "  cloud_chunks: true\ncloud_exchange:\n  horizon_s: " << objs.clock_step_s << "\n";
    }
    // The robot's own map files (map.bt, objects.json, ...), kept during the mission.
    p << "map_export:\n  catalogue: " << catalogue
      << "\n  resolution_m: " << objs.octomap_resolution_m
      << "\n  max_range_m: " << world.params.camera.max_range_m << "\n";
    if (!p) throw IoError("cannot write " + m.dir + "/params.yaml");
  }
  std::vector<uint32_t> secured = team;
  secured.push_back(0);  // the clock's process
  const std::string security = PrepareTeamSecurity(cfg, out, secured);
  ConfigureContainer(clock_out, "clock", 0, cfg.domain_base + 100, "clock", clock_dir, session,
                     "clock.log", 10, security);
  Spawn(clock_out);
  all->push_back(clock_out);
  std::vector<MissionProcesses> mission;
  for (auto& m : *robots) {
    const int domain = cfg.domain_base + static_cast<int>(m.id);
    ConfigureContainer(&m.radio, "radio" + std::to_string(m.id), m.id, domain, "mission_radio",
                       m.dir, session, "radio.log", 10, security);
    // One process, one participant: the front-end's streams to the mapper stay intra-process.
    ConfigureContainer(&m.mapper, "mapper" + std::to_string(m.id), m.id, domain,
                       clouds
                           ? "sim_frontend,object_mapper,team_optimizer,map_export,cloud_exchange"
                           : "sim_frontend,object_mapper,team_optimizer,map_export",
                       m.dir, session, "mapper.log", 10, security);
    Spawn(&m.radio);
    Spawn(&m.mapper);
    all->push_back(&m.mapper);
    all->push_back(&m.radio);
    mission.push_back({&m.mapper, &m.radio});
  }
  return WaitForMission(mission, clock_out, cfg.timeout_s, verbose);
}

// Robots joined by inter-robot factors: per robot id, the number of its connected team.
std::vector<int> ConnectedTeams(const PoseGraph& g, size_t num_robots) {
  UnionFind teams(num_robots);
  for (const auto& f : g.factors()) {
    if (f.IsInterRobot()) teams.Union(f.from.robot_id, f.to.robot_id);
  }
  return teams.Labels();
}

PoseGraph Subgraph(const PoseGraph& g, const std::set<uint32_t>& robots) {
  PoseGraph s;
  for (size_t i = 0; i < g.NumVariables(); ++i) {
    if (robots.count(g.KeyAt(i).robot_id)) s.AddVariable(g.KeyAt(i), g.Estimate(i));
  }
  for (const auto& f : g.factors()) {
    if (robots.count(f.from.robot_id) && robots.count(f.to.robot_id)) s.AddFactor(f);
  }
  return s;
}

}  // namespace

int RunObjectExperiment(const ExperimentConfig& cfg, const std::string& experiment_path,
                        const std::string& out, bool verbose, bool reuse_mapping) {
  const ParamNode root = ParamNode::LoadFile(experiment_path);
  simulator::ObjectWorldParams wp =
      simulator::ObjectWorldParams::FromParams(root.Section("simulator"));
  if (cfg.robots > 0) wp.num_robots = cfg.robots;
  wp.seed = static_cast<uint64_t>(cfg.seed);
  object_slam::MapperParams::FromParams(root.Section("mapper"));  // validate before starting
  object_slam::MapAlignmentParams::FromParams(root.Section("alignment"));  // anything
  const ObjectsSection objs = ObjectsSection::FromParams(root.Section("objects"));
  if (root.Has("team_optimizer"))
    optimizer::TeamOptimizerParams::FromParams(root.Section("team_optimizer"));
  const auto t_start = Clock::now();
  const simulator::ObjectWorld world = simulator::MakeObjectWorld(wp);
  simulator::WriteGroundTruth(world, out + "/ground_truth");
  if (verbose) {
    std::fprintf(
        stderr,
        "[run] %s: object world seed %llu, %zu robots, %zu objects, %zu rendezvous windows\n",
        cfg.name.c_str(), static_cast<unsigned long long>(wp.seed), world.robots.size(),
        world.objects.size(), world.rendezvous.size());
  }
  InstallInterruptHandlers();
  std::vector<MappingRobot> robots;
  std::vector<ChildProcess*> all;
  ChildProcess clock_process;
  std::string failure;
  if (reuse_mapping) {
    for (uint32_t r = 0; r < world.robots.size(); ++r)
      robots.push_back({r, out + "/robot" + std::to_string(r), {}, {}});
  } else {
    failure = RunMapping(cfg, root, objs, world, out, verbose, &robots, &all, &clock_process);
  }
  if (!failure.empty()) {
    std::fprintf(stderr, "[run] failed: %s\n", failure.c_str());
    return 1;
  }
  const double mapping_s = std::chrono::duration<double>(Clock::now() - t_start).count();

  // The team's graph: each robot's own variables and factors; inter-robot constraints appear in
  // both robots' files, once each.
  ObjectRunData data;
  data.world = &world;
  data.out = out;
  std::set<std::pair<Key, Key>> seen;
  std::vector<PoseGraph> locals;
  for (const auto& m : robots) {
    const PoseGraph g = ReadG2o(m.dir + "/graph.g2o", {G2oKeyFormat::kGtsamSymbol, m.id});
    for (size_t i = 0; i < g.NumVariables(); ++i) {
      if (g.KeyAt(i).robot_id == m.id) data.graph.AddVariable(g.KeyAt(i), g.Estimate(i));
    }
    data.missions[m.id] = ReadJsonFile(m.dir + "/mission.json");
    locals.push_back(g);
  }
  for (const auto& g : locals) {
    for (const auto& f : g.factors()) {
      if (!data.graph.HasVariable(f.from) || !data.graph.HasVariable(f.to))
        continue;  // unknown landmark
      if (f.IsInterRobot() && !seen.insert({f.from, f.to}).second) continue;
      data.graph.AddFactor(f);
    }
  }
  data.exchange = ToString(objs.exchange);
  for (const auto& m : robots) {
    const std::string links_file = m.dir + "/radio_links.json";
    const Json l = ReadJsonFile(links_file);
    if (objs.exchange == Exchange::kPointClouds)
      data.cloud_exchanges[m.id] = ReadJsonFile(m.dir + "/cloud_exchange.json");
    for (const auto& x : JsonArray(l, links_file)) {
      Json y = x;
      y["phase"] = "mapping";
      data.links.push_back(std::move(y));
    }
    data.radio_links[m.id] = std::move(l);
  }
  data.team = ConnectedTeams(data.graph, world.robots.size());
  // The team's graph as mapped (each robot's own estimates): `rendezvous optimize` reads it.
  WriteG2o(data.graph, out + "/team_graph.g2o", G2oKeyFormat::kGtsamSymbol);
  // optimizer.robust (missions: only when asked): wrong inter-robot constraints rejected before
  // the final team solve (the online runs of the mission are not filtered).
  Json robust_report;
  if (cfg.robust != "none") {
    robust_report = RejectMissionOutliers(cfg, world, data.team, &data.graph);
    data.team = ConnectedTeams(data.graph, world.robots.size());
    if (verbose) {
      std::fprintf(stderr, "[run] robust %s: rejected %zu inter-robot constraints\n",
                   cfg.robust.c_str(), robust_report["rejected_count"].get<size_t>());
    }
  }

  // Phase 2: each connected team runs Distributed Gauss-Seidel over DDS; a robot that met no one
  // keeps its own optimised map.
  data.distributed = data.graph.estimates();
  data.centralized = data.graph.estimates();
  Json report;
  report["experiment"] = cfg.name;
  report["security"] = cfg.security;
  report["method"] = cfg.method;
  // How the object mappers associated detections (mapper.association: nearest | em | hard).
  report["association"] = root.Section("mapper").GetString("association", "nearest");
  report["robots"] = world.robots.size();
  report["seed"] = wp.seed;
  report["poses"] = data.graph.NumVariables();
  report["edges"] = data.graph.NumFactors();
  report["inter_robot_edges"] = data.graph.NumInterRobotFactors();
  report["inter_robot_pose_edges"] = ScorePoseEdges(data.graph, world);
  report["robust"] = cfg.robust;
  for (const auto& [k, v] : robust_report.items()) report[k] = v;
  report["mapping_time_s"] = mapping_s;
  Json teams = Json::array();
  Json procs = Json::array();
  for (auto* c : all) {
    Json p;
    p["name"] = c->name;
    p["exit_code"] = c->exit_code;
    p["wall_s"] = c->wall_s;
    p["max_rss_bytes"] = static_cast<int64_t>(c->max_rss_kb) * 1024;
    procs.push_back(std::move(p));
  }
  std::set<int> done;
  for (uint32_t r = 0; r < world.robots.size(); ++r) {
    if (!done.insert(data.team[r]).second) continue;
    std::set<uint32_t> members;
    for (uint32_t q = 0; q < world.robots.size(); ++q) {
      if (data.team[q] == data.team[r]) members.insert(q);
    }
    const PoseGraph sub = Subgraph(data.graph, members);
    std::vector<Pose3> central = optimizer::ChordalInitialization(sub);
    optimizer::SolveCentralized(sub, &central);
    std::vector<Pose3> dist = sub.estimates();
    Json t;
    t["robots"] = members;
    if (members.size() >= 2) {
      const std::string dir = out + "/optimizer/team" + std::to_string(r);
      std::filesystem::create_directories(dir);
      if (verbose)
        std::fprintf(stderr, "[run] optimizing team %s over DDS\n",
                     YamlList({members.begin(), members.end()}).c_str());
      TeamRun run = RunTeamOverDds(
          sub, cfg, dir, cfg.name + "-dgs" + std::to_string(r) + "-" + std::to_string(::getpid()),
          verbose);
      if (!run.failure.empty()) {
        std::fprintf(stderr, "[run] failed: %s\n", run.failure.c_str());
        return 1;
      }
      dist = run.poses;
      for (const char* k : {"iterations", "messages", "bytes_sent", "wall_time_s", "startup_time_s",
                            "robot_results"}) {
        if (run.report.contains(k)) t[k] = std::move(run.report[k]);
      }
      for (Json& p : run.report["processes"]) procs.push_back(std::move(p));
      for (Json& l : run.report["links"]) {
        l["phase"] = "optimizing";
        data.links.push_back(std::move(l));
      }
    }
    t["cost_distributed"] = optimizer::ChordalCost(sub, dist);
    t["cost_centralized"] = optimizer::ChordalCost(sub, central);
    teams.push_back(std::move(t));
    for (size_t i = 0; i < sub.NumVariables(); ++i) {
      data.distributed[data.graph.IndexOf(sub.KeyAt(i))] = dist[i];
      data.centralized[data.graph.IndexOf(sub.KeyAt(i))] = central[i];
    }
  }
  report["teams"] = std::move(teams);
  report["processes"] = std::move(procs);
  // The team runs during the mission, each evaluated against its centralized optimum.
  const OnlineTimeline online = EvaluateOnlineRuns(out, world);
  report["timeline"] = online.timeline;
  report["online_runs_abandoned"] = online.abandoned;
  report["online_worst_ate_ratio"] = online.worst_ate_ratio;
  EvaluateAndExport(data, &report);
  report["wall_time_s"] = std::chrono::duration<double>(Clock::now() - t_start).count();
  WriteJsonFile(report, out + "/report.json");

  // Summary: who met whom, then the table.
  std::printf("%s", TeamSummary(report).c_str());
  std::printf("%-7s %9s %9s %9s %11s %13s %13s\n", "robot", "ATE m", "ATE cent", "objects",
              "bytes sent", "object map B", "cloud map B");
  for (uint32_t r = 0; r < world.robots.size(); ++r) {
    const std::string k = "robot" + std::to_string(r);
    // report.json is this run's own; a number it lacks (or holds as null) prints as 0.
    auto num = [&](const char* a, const char* b = nullptr) {
      const Json* j = JsonFind(report, a);
      if (j) j = JsonFind(*j, b ? b : k.c_str());
      if (j && b) j = JsonFind(*j, k.c_str());
      return j && j->is_number() ? j->get<double>() : 0.0;
    };
    const Json& mission = data.missions[r];
    const std::string file = out + "/" + k + "/mission.json";
    auto count = [&](const char* key) {
      return static_cast<double>(
          JsonInteger(JsonField(mission, key, file + ":"), file + ": " + key));
    };
    double sent = count("object_list_bytes_sent") + count("loop_closure_bytes_sent");
    if (const Json* l = JsonFind(mission, "local_maps")) {
      const Json* b = JsonFind(*l, "bytes_sent");
      if (b && b->is_number()) sent += b->get<double>();
    }
    std::printf("%-7s %9.3f %9.3f %9.0f %11.0f %13.0f %13.0f\n", k.c_str(), num("ate_m"),
                num("ate_centralized_m"), count("landmarks"), sent,
                num("memory_bytes", "object_map"), num("memory_bytes", "point_cloud_map"));
  }
  const double rmse = report["object_position_rmse_m"].is_number()
                          ? report["object_position_rmse_m"].get<double>()
                          : 0.0;
  std::printf(
      "object position RMSE %.3f m over %d objects; inter-robot constraints %zu; wall time %.0f "
      "s\n",
      rmse, report["objects_evaluated"].get<int>(), data.graph.NumInterRobotFactors(),
      report["wall_time_s"].get<double>());
  std::printf(
      "results in %s/ (report.json, report.html, map.bt, objects.json, objects.ply, robotK.tum)\n",
      out.c_str());
  return 0;
}

}  // namespace rendezvous::cli
