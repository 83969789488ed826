// RGB-D experiment runner (see rgbd_experiment.h).
#include "rgbd_experiment.h"

#include <unistd.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "mapping_run.h"
#include "process.h"
#include "rendezvous/eval/metrics.h"
#include "rendezvous/frontend/dataset_player.h"
#include "rendezvous/interfaces/data_root.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/trajectory_io.h"
#include "rendezvous/radio/channel.h"
#include "security_setup.h"
#include "team_run.h"
#include "team_solve.h"

namespace rendezvous::cli {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kRadToDeg = 180.0 / M_PI;

// The `rgbd` section: how the sequence is split and played.
struct RgbdSection {
  int robots = 2;               ///< robots sharing the sequence (consecutive equal shares)
  double frame_period_s = 1.0;  ///< clock seconds between a robot's keyframes
  double clock_step_s = 0.5;    ///< lockstep clock step, s
  double tail_s = 4.0;          ///< clock time after the last keyframe, s
  double share_period_s = 2.0;  ///< model_matcher: seconds between shares while in range
  static RgbdSection FromParams(const ParamNode& n) {
    n.RequireOnlyKeys({"robots", "frame_period_s", "clock_step_s", "tail_s", "share_period_s"});
    RgbdSection s;
    s.robots = static_cast<int>(n.GetInt("robots", s.robots));
    s.frame_period_s = n.GetDouble("frame_period_s", s.frame_period_s);
    s.clock_step_s = n.GetDouble("clock_step_s", s.clock_step_s);
    s.tail_s = n.GetDouble("tail_s", s.tail_s);
    s.share_period_s = n.GetDouble("share_period_s", s.share_period_s);
    if (s.robots < 1 || s.robots > 8) throw ConfigError(n.Where("robots"), "must be in [1, 8]");
    for (const auto& [k, v] : {std::pair<const char*, double>{"frame_period_s", s.frame_period_s},
                               {"clock_step_s", s.clock_step_s},
                               {"share_period_s", s.share_period_s}})
      if (!(v > 0 && std::isfinite(v))) throw ConfigError(n.Where(k), "must be > 0");
    if (!(s.tail_s >= 0)) throw ConfigError(n.Where("tail_s"), "must be >= 0");
    return s;
  }
};

// A flow map's entries without its braces ("" for an empty section).
std::string FlowEntries(const ParamNode& n) {
  std::string y = n.ToYaml();
  if (y.size() >= 2 && y.front() == '{' && y.back() == '}') y = y.substr(1, y.size() - 2);
  while (!y.empty() && y.front() == ' ') y.erase(0, 1);
  while (!y.empty() && y.back() == ' ') y.pop_back();
  return y;
}

std::string Joined(const std::string& generated, const std::string& user) {
  return "{" + generated + (user.empty() ? "" : ", " + user) + "}";
}

struct SplitRobot {
  uint32_t id = 0;
  std::string dir;
  std::size_t first = 0, last = 0;  // dataset frames [first, last]
  ChildProcess mapper, radio;
};

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw IoError("cannot write " + path);
}

}  // namespace

bool IsRgbdExperiment(const ParamNode& root) { return root.Has("rgbd"); }

int RunRgbdExperiment(const ExperimentConfig& cfg, const std::string& experiment_path,
                      const std::string& out, bool verbose) {
  const auto t_start = Clock::now();
  const ParamNode root = ParamNode::LoadFile(experiment_path);
  const RgbdSection rs = RgbdSection::FromParams(root.Section("rgbd"));
  const ParamNode player = root.Section("player");
  for (const char* k : {"dataset", "first_frame", "last_frame", "frame_period_s", "start_s"})
    if (player.Has(k))
      throw ConfigError(player.Where(k), "set by the experiment (rgbd section and dataset)");
  const ParamNode discovery = root.Section("discovery");
  for (const char* k : {"mode", "clocked"})
    if (discovery.Has(k)) throw ConfigError(discovery.Where(k), "set by the experiment");
  const std::string dataset =
      std::filesystem::exists(cfg.dataset) ? cfg.dataset : DataPath(cfg.dataset);
  if (!std::filesystem::is_directory(dataset))
    throw ConfigError("experiment.dataset",
                      "'" + cfg.dataset + "' is not a folder (nor one under " + DataRoot() + ")");
  const std::string dataset_abs = std::filesystem::absolute(dataset).string();
  // The ground truth (never given to the robots): the radio's positions and the scores.
  const frontend::DatasetPlayer truth = frontend::DatasetPlayer::Open(dataset_abs);
  const std::size_t frames = truth.size();
  // A missing image stops the run here, naming it (the players would stop at that frame).
  for (const frontend::Frame& f : truth.frames())
    for (const std::string& path : {f.rgb_path, f.depth_path})
      if (!std::filesystem::exists(path))
        throw IoError(path + ": missing (frame " + std::to_string(f.index) + " of " + dataset_abs +
                      ")");
  const uint32_t n = static_cast<uint32_t>(rs.robots);
  if (frames < 3 * n)
    throw ConfigError("rgbd.robots", std::to_string(frames) + " frames are too few for " +
                                         std::to_string(n) + " robots");
  // Without ground truth for every frame (a user's own recording): the radio links stay up
  // the whole mission and nothing is scored.
  bool has_truth = true;
  for (const frontend::Frame& f : truth.frames()) has_truth = has_truth && f.T_world_camera;
  if (verbose)
    std::fprintf(stderr, "[run] %s: %s, %zu frames, %u robots\n", cfg.name.c_str(),
                 dataset_abs.c_str(), frames, n);

  InstallInterruptHandlers();
  const std::string session = cfg.name + "-map-" + std::to_string(::getpid());
  std::vector<SplitRobot> robots(n);
  std::vector<uint32_t> team;
  for (uint32_t r = 0; r < n; ++r) {
    robots[r].id = r;
    robots[r].first = frames * r / n;
    robots[r].last = frames * (r + 1) / n - 1;
    robots[r].dir = out + "/robot" + std::to_string(r);
    team.push_back(r);
  }
  std::size_t longest = 0;
  for (const auto& m : robots) longest = std::max(longest, m.last - m.first + 1);
  const double end_s = rs.frame_period_s * static_cast<double>(longest - 1) + rs.tail_s;
  // The channel: range model on the true camera positions at each robot's keyframe times;
  // without ground truth every pair's link is up from start to end.
  const std::string channel = std::filesystem::absolute(out + "/channel.json").string();
  std::filesystem::create_directories(out);
  if (!has_truth) {
    Json links = Json::array();
    for (uint32_t a = 0; a < n; ++a)
      for (uint32_t b = a + 1; b < n; ++b)
        links.push_back(Json{{"robots", {a, b}}, {"start_s", 0.0}, {"end_s", end_s + 1.0}});
    WriteJsonFile(Json{{"links", std::move(links)}}, channel);
    std::fprintf(stderr,
                 "[run] %s has no ground truth for every frame: radio links always up, no "
                 "scores\n",
                 dataset_abs.c_str());
  } else {
    std::map<uint32_t, radio::PositionTrack> tracks;
    for (const auto& m : robots)
      for (std::size_t i = m.first; i <= m.last; ++i) {
        tracks[m.id].t_s.push_back(rs.frame_period_s * static_cast<double>(i - m.first));
        tracks[m.id].position.push_back(truth.frame(i).T_world_camera->t);
      }
    radio::WriteChannelFile(tracks, cfg.range_m > 0 ? cfg.range_m : 10.0, channel);
  }

  std::vector<std::string> consumers;
  std::vector<uint32_t> domains;
  for (uint32_t r = 0; r < n; ++r) {
    for (const char* c : {"rgbd_player", "object_discovery", "model_matcher", "mission_radio"})
      consumers.push_back(std::to_string(r) + "/" + c);
    domains.push_back(static_cast<uint32_t>(cfg.domain_base) + r);
  }
  domains.push_back(static_cast<uint32_t>(cfg.domain_base + 100));
  const std::string clock_dir = out + "/clock";
  std::filesystem::create_directories(clock_dir);
  {
    std::string c = "clock:\n  step_s: " + std::to_string(rs.clock_step_s) +
                    "\n  end_s: " + std::to_string(end_s) + "\n  consumers: [";
    for (size_t i = 0; i < consumers.size(); ++i) c += (i ? ", " : "") + consumers[i];
    c += "]\n  domains: " + YamlList(domains) + "\n";
    WriteFile(clock_dir + "/params.yaml", c);
  }
  for (auto& m : robots) {
    std::filesystem::create_directories(m.dir);
    for (const char* f : {"mission.json", "graph.g2o"}) std::filesystem::remove(m.dir + "/" + f);
    char range[200];
    std::snprintf(range, sizeof(range),
                  "dataset: '%s', first_frame: %zu, last_frame: %zu, frame_period_s: %.9g",
                  dataset_abs.c_str(), m.first, m.last, rs.frame_period_s);
    const std::string p =
        "rgbd_player: " + Joined(range, FlowEntries(player)) +
        "\nobject_discovery: " + Joined("mode: models, clocked: true", FlowEntries(discovery)) +
        "\nmodel_matcher:\n  matcher: " + root.Section("matcher").ToYaml() +
        "\n  share_period_s: " + std::to_string(rs.share_period_s) +
        "\nmission_radio:\n  team_domain: " + std::to_string(cfg.domain_base + 100) +
        "\n  session: " + session + "\n  team: " + YamlList(team) +
        "\n  bytes_per_second: " + std::to_string(cfg.bytes_per_second) +
        "\n  loss: " + std::to_string(cfg.loss) +
        "\n  seed: " + std::to_string(cfg.seed * 1000 + m.id) + "\n  channel: " + channel +
        "\n  object_models: true\n  expect_optimizer: 0\n" + cfg.WireFaultsYaml(m.id);
    WriteFile(m.dir + "/params.yaml", p);
  }
  ChildProcess clock;
  std::vector<uint32_t> secured = team;
  secured.push_back(0);  // the clock's process
  const std::string security = PrepareTeamSecurity(cfg, out, secured);
  ConfigureContainer(&clock, "clock", 0, cfg.domain_base + 100, "clock", clock_dir, session,
                     "clock.log", 10, security);
  Spawn(&clock);
  std::vector<ChildProcess*> all{&clock};
  for (auto& m : robots) {
    const int domain = cfg.domain_base + static_cast<int>(m.id);
    ConfigureContainer(&m.radio, "radio" + std::to_string(m.id), m.id, domain, "mission_radio",
                       m.dir, session, "radio.log", 10, security);
    ConfigureContainer(&m.mapper, "mapper" + std::to_string(m.id), m.id, domain,
                       "rgbd_player,object_discovery,model_matcher", m.dir, session, "mapper.log",
                       10, security);
    Spawn(&m.radio);
    Spawn(&m.mapper);
    all.push_back(&m.mapper);
    all.push_back(&m.radio);
  }
  std::vector<MissionProcesses> mission;
  for (auto& m : robots) mission.push_back({&m.mapper, &m.radio});
  const std::string failure = WaitForMission(mission, &clock, cfg.timeout_s, verbose);
  if (!failure.empty()) {
    std::fprintf(stderr, "[run] failed: %s\n", failure.c_str());
    return 1;
  }
  const double mapping_s = std::chrono::duration<double>(Clock::now() - t_start).count();

  std::vector<std::pair<uint32_t, std::string>> dirs;
  for (const auto& m : robots) dirs.push_back({m.id, m.dir});
  TeamSolve solved = SolveTeams(dirs, cfg, out, verbose);
  if (!solved.failure.empty()) {
    std::fprintf(stderr, "[run] failed: %s\n", solved.failure.c_str());
    return 1;
  }
  const PoseGraph& graph = solved.graph;

  // ---- Scores against the ground truth (robot 0's first camera is the team frame). ----
  const Pose3 T_first_world = has_truth ? truth.frame(0).T_world_camera->Inverse() : Pose3();
  auto truth_of = [&](std::size_t i) { return T_first_world * *truth.frame(i).T_world_camera; };
  auto poses_of = [&](const std::vector<Pose3>& est, const SplitRobot& m) {
    Trajectory t;
    for (std::size_t i = m.first; i <= m.last; ++i) {
      const Key k = Key::Pose(m.id, i - m.first);
      if (graph.HasVariable(k)) t.push_back({truth.frame(i).stamp, est[graph.IndexOf(k)]});
    }
    return t;
  };
  auto truth_traj = [&](const SplitRobot& m) {
    Trajectory t;
    for (std::size_t i = m.first; i <= m.last; ++i)
      t.push_back({truth.frame(i).stamp, truth_of(i)});
    return t;
  };
  Json report;
  report["experiment"] = cfg.name;
  report["security"] = cfg.security;
  report["dataset"] = dataset_abs;
  report["method"] = cfg.method;
  report["robots"] = n;
  report["frames"] = frames;
  report["poses"] = graph.NumVariables();
  report["edges"] = graph.NumFactors();
  report["inter_robot_edges"] = graph.NumInterRobotFactors();
  report["mapping_time_s"] = mapping_s;
  report["teams"] = solved.teams_json;
  report["ground_truth"] = has_truth;
  for (const auto& m : robots) {
    const std::string k = "robot" + std::to_string(m.id);
    Json r;
    r["first_frame"] = m.first;
    r["last_frame"] = m.last;
    for (const auto& [name, est] :
         {std::pair<const char*, const std::vector<Pose3>*>{"ate_m", &solved.distributed},
          {"ate_centralized_m", &solved.centralized},
          {"ate_alone_m", &solved.alone},
          {"ate_odometry_m", &solved.odometry}}) {
      const Trajectory e = poses_of(*est, m);
      if (!has_truth) continue;
      report[name][k] =
          e.size() >= 3 ? eval::ComputeAte(truth_traj(m), e).translation.rmse : std::nan("");
    }
    const Json& mission = solved.missions[m.id];
    for (const char* f :
         {"keyframes", "models", "observation_factors", "observation_factors_aligned",
          "inter_robot_constraints", "matches", "model_list_bytes_sent", "view_bytes_sent",
          "views_shared", "rejected_samples"})
      if (mission.contains(f)) r[f] = mission[f];
    report["robot_results"][k] = std::move(r);
  }
  // Each later robot's pose relative to robot 0 (the match's result after the team solve),
  // against the truth: the benchmark's relative-pose error.
  Json rel = Json::object();
  const Key k0 = Key::Pose(0, 0);
  for (const auto& m : robots) {
    if (m.id == 0) continue;
    const Key k = Key::Pose(m.id, 0);
    Json j;
    bool same_team = false;
    for (const auto& t : solved.teams) same_team = same_team || (t.count(0) && t.count(m.id));
    j["connected"] = same_team;
    const Pose3 T_true = has_truth ? truth_of(m.first) : Pose3();
    if (has_truth) j["T_true"] = PoseToJson(T_true);
    if (same_team && graph.HasVariable(k0) && graph.HasVariable(k)) {
      for (const auto& [name, est] :
           {std::pair<const char*, const std::vector<Pose3>*>{"distributed", &solved.distributed},
            {"centralized", &solved.centralized}}) {
        const Pose3 T = (*est)[graph.IndexOf(k0)].Inverse() * (*est)[graph.IndexOf(k)];
        const Pose3 d = T_true.Inverse() * T;
        j[name] = {{"T", PoseToJson(T)}};
        if (!has_truth) continue;
        j[name]["error_m"] = (T.t - T_true.t).norm();
        j[name]["error_deg"] = Eigen::AngleAxisd(d.R).angle() * kRadToDeg;
      }
    }
    rel["robot" + std::to_string(m.id)] = std::move(j);
  }
  report["relative_pose"] = std::move(rel);
  // The team's map as one: every pose of robot 0's team, one SE(3) alignment (the relative
  // placement of the robots counts, unlike the per-robot ATEs above).
  for (const auto& t : solved.teams) {
    if (!has_truth || !t.count(0) || t.size() < 2) continue;
    for (const auto& [name, est] :
         {std::pair<const char*, const std::vector<Pose3>*>{"ate_team_m", &solved.distributed},
          {"ate_team_centralized_m", &solved.centralized}}) {
      Trajectory ref, e;
      for (const auto& m : robots) {
        if (!t.count(m.id)) continue;
        const Trajectory a = truth_traj(m), b = poses_of(*est, m);
        ref.insert(ref.end(), a.begin(), a.end());
        e.insert(e.end(), b.begin(), b.end());
      }
      report["summary"][name] = eval::ComputeAte(ref, e).translation.rmse;
    }
  }
  if (has_truth && report["relative_pose"].contains("robot1") &&
      report["relative_pose"]["robot1"].contains("distributed")) {
    report["summary"]["relative_error_m"] =
        report["relative_pose"]["robot1"]["distributed"]["error_m"];
    report["summary"]["relative_error_deg"] =
        report["relative_pose"]["robot1"]["distributed"]["error_deg"];
  }
  Json procs = Json::array();
  for (auto* c : all)
    procs.push_back(Json{{"name", c->name},
                         {"exit_code", c->exit_code},
                         {"wall_s", c->wall_s},
                         {"max_rss_bytes", static_cast<int64_t>(c->max_rss_kb) * 1024}});
  for (Json& p : solved.processes) procs.push_back(std::move(p));
  report["processes"] = std::move(procs);
  report["wall_time_s"] = std::chrono::duration<double>(Clock::now() - t_start).count();
  WriteJsonFile(report, out + "/report.json");
  for (const auto& m : robots) {
    Trajectory tum;
    for (const auto& p : poses_of(solved.distributed, m)) tum.push_back({p.stamp, p.pose});
    WriteTum(out + "/robot" + std::to_string(m.id) + ".tum", tum);
  }

  if (has_truth) {
    std::printf("%-7s %9s %9s %9s %9s %11s\n", "robot", "ATE m", "ATE cent", "ATE alone",
                "ATE odom", "constraints");
    for (const auto& m : robots) {
      const std::string k = "robot" + std::to_string(m.id);
      std::printf("%-7s %9.3f %9.3f %9.3f %9.3f %11lld\n", k.c_str(),
                  report["ate_m"][k].get<double>(), report["ate_centralized_m"][k].get<double>(),
                  report["ate_alone_m"][k].get<double>(), report["ate_odometry_m"][k].get<double>(),
                  static_cast<long long>(JsonInteger(
                      solved.missions[m.id]["inter_robot_constraints"], "mission.json")));
    }
  }
  for (const auto& [k, j] : report["relative_pose"].items()) {
    if (!j.contains("distributed")) {
      std::printf("%s: not connected to robot0 (no object match)\n", k.c_str());
    } else if (!has_truth) {
      const Json& t = j["distributed"]["T"]["position"];
      std::printf("%s relative to robot0: [%.3f %.3f %.3f] m (no ground truth to score it)\n",
                  k.c_str(), t[0].get<double>(), t[1].get<double>(), t[2].get<double>());
    } else {
      std::printf("%s relative to robot0: error %.3f m, %.2f deg (centralized %.3f m, %.2f deg)\n",
                  k.c_str(), j["distributed"]["error_m"].get<double>(),
                  j["distributed"]["error_deg"].get<double>(),
                  j["centralized"]["error_m"].get<double>(),
                  j["centralized"]["error_deg"].get<double>());
    }
  }
  if (report.contains("summary") && report["summary"].contains("ate_team_m"))
    std::printf("team (one alignment): ATE %.3f m (centralized %.3f m)\n",
                report["summary"]["ate_team_m"].get<double>(),
                report["summary"]["ate_team_centralized_m"].get<double>());
  std::printf("results in %s/ (report.json, robotK.tum, team_graph.g2o, robotK/); %.0f s\n",
              out.c_str(), report["wall_time_s"].get<double>());
  return 0;
}

}  // namespace rendezvous::cli
