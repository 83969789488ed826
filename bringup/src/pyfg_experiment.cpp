// PyFG (MR.CLAM) experiment runner (see pyfg_experiment.h).
#include "pyfg_experiment.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>
#include <thread>

#include "mapping_run.h"
#include "process.h"
#include "rendezvous/eval/metrics.h"
#include "rendezvous/eval/point_landmark_metrics.h"
#include "rendezvous/interfaces/assignment.h"
#include "rendezvous/interfaces/data_root.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pyfg_io.h"
#include "rendezvous/interfaces/union_find.h"
#include "rendezvous/object_slam/point_landmark_mapper.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/objective.h"
#include "rendezvous/radio/channel.h"
#include "security_setup.h"
#include "team_run.h"
#include "team_solve.h"

namespace rendezvous::cli {
namespace {

using Clock = std::chrono::steady_clock;

std::string ResolvePath(const std::string& dataset) {
  if (std::filesystem::exists(dataset)) return dataset;
  return DataPath(dataset);
}

// The `pyfg` section: the clock and the sharing of landmark lists.
struct PyfgSection {
  double speedup = 0.0;         ///< upper bound on clock seconds per wall second; 0: unbounded
  double clock_step_s = 0.2;    ///< clock seconds between main ticks (MR.CLAM poses: ~0.2 s apart)
  int clock_substeps = 20;      ///< fine steps per main tick while the radio carries samples
  double tail_s = 2.0;          ///< clock seconds after the last pose
  double share_period_s = 2.0;  ///< clock seconds between landmark lists while a link is up

  static PyfgSection FromParams(const ParamNode& n) {
    n.RequireOnlyKeys({"speedup", "clock_step_s", "clock_substeps", "tail_s", "share_period_s"});
    PyfgSection s;
    s.speedup = n.GetDouble("speedup", s.speedup);
    s.clock_step_s = n.GetDouble("clock_step_s", s.clock_step_s);
    s.clock_substeps = static_cast<int>(n.GetInt("clock_substeps", s.clock_substeps));
    s.tail_s = n.GetDouble("tail_s", s.tail_s);
    s.share_period_s = n.GetDouble("share_period_s", s.share_period_s);
    if (!(s.speedup >= 0)) throw ConfigError(n.Where("speedup"), "must be >= 0");
    if (!(s.clock_step_s > 0)) throw ConfigError(n.Where("clock_step_s"), "must be > 0");
    if (s.clock_substeps < 1 || s.clock_substeps > 1000)
      throw ConfigError(n.Where("clock_substeps"), "must be in [1, 1000]");
    if (!(s.tail_s >= 0)) throw ConfigError(n.Where("tail_s"), "must be >= 0");
    if (!(s.share_period_s > 0)) throw ConfigError(n.Where("share_period_s"), "must be > 0");
    return s;
  }
};

// The radio keys this runner reads beyond ExperimentConfig's.
struct LinkSection {
  bool measured = false;         ///< `links`: range (default) | measured (EDGE_RANGE times)
  double range_m = 2.0;          ///< `range_m` of the range model on the motion capture
  double measured_hold_s = 1.0;  ///< a range measured at t keeps the link up over [t, t + hold)

  static LinkSection FromParams(const ParamNode& n) {
    LinkSection s;
    const std::string links = n.GetString("links", "range");
    if (links != "range" && links != "measured")
      throw ConfigError(n.Where("links"), "must be range or measured (got '" + links + "')");
    s.measured = links == "measured";
    s.range_m = n.GetDouble("range_m", s.range_m);
    s.measured_hold_s = n.GetDouble("measured_hold_s", s.measured_hold_s);
    if (!(s.range_m > 0)) throw ConfigError(n.Where("range_m"), "must be > 0");
    if (!(s.measured_hold_s > 0)) throw ConfigError(n.Where("measured_hold_s"), "must be > 0");
    return s;
  }
};

// The channel, for the radios alone: the robots' motion-capture positions (range model) or the
// pairs' measured ranges as a link schedule.
void WriteChannel(const PyfgDataset& d, const LinkSection& links, const std::string& path) {
  if (!links.measured) {
    std::map<uint32_t, radio::PositionTrack> tracks;
    for (uint32_t r = 0; r < d.robots.size(); ++r) {
      for (const auto& p : d.robots[r].poses) {
        tracks[r].t_s.push_back(p.stamp_s - d.start_s);
        tracks[r].position.push_back(Eigen::Vector3d(p.x, p.y, 0.0));
      }
    }
    radio::WriteChannelFile(tracks, links.range_m, path);
    return;
  }
  // Per pair, the union of [t, t + hold) over its ranges.
  std::map<std::pair<uint32_t, uint32_t>, std::vector<std::pair<double, double>>> spans;
  for (const auto& r : d.ranges) {
    const double t = r.stamp_s - d.start_s;
    spans[{std::min(r.robot_a, r.robot_b), std::max(r.robot_a, r.robot_b)}].push_back(
        {t, t + links.measured_hold_s});
  }
  Json list = Json::array();
  for (auto& [pair, s] : spans) {
    std::sort(s.begin(), s.end());
    std::vector<std::pair<double, double>> merged;
    for (const auto& x : s) {
      if (!merged.empty() && x.first <= merged.back().second) {
        merged.back().second = std::max(merged.back().second, x.second);
      } else {
        merged.push_back(x);
      }
    }
    for (const auto& m : merged) {
      Json l;
      l["robots"] = {pair.first, pair.second};
      l["start_s"] = m.first;
      l["end_s"] = m.second;
      list.push_back(std::move(l));
    }
  }
  Json j;
  j["links"] = std::move(list);
  WriteJsonFile(j, path);
}

struct Robot {
  uint32_t id = 0;
  std::string dir;
  ChildProcess mapper, radio;
};

std::string RunMapping(const ExperimentConfig& cfg, const ParamNode& root, const PyfgDataset& d,
                       const std::string& file, const PyfgSection& ps, const std::string& out,
                       bool verbose, std::vector<Robot>* robots, std::vector<ChildProcess*>* all,
                       ChildProcess* clock) {
  const std::string session = cfg.name + "-map-" + std::to_string(::getpid());
  const uint32_t n = static_cast<uint32_t>(d.robots.size());
  std::vector<uint32_t> team(n);
  std::iota(team.begin(), team.end(), 0u);
  const std::string channel = std::filesystem::absolute(out + "/channel.json").string();
  WriteChannel(d, LinkSection::FromParams(root.Section("radio")), channel);
  std::vector<std::string> consumers;
  std::vector<uint32_t> domains;
  for (uint32_t r = 0; r < n; ++r) {
    for (const char* c : {"pyfg_player", "point_landmark_mapper", "mission_radio"})
      consumers.push_back(std::to_string(r) + "/" + c);
    domains.push_back(static_cast<uint32_t>(cfg.domain_base) + r);
  }
  domains.push_back(static_cast<uint32_t>(cfg.domain_base + 100));
  const std::string clock_dir = out + "/clock";
  std::filesystem::create_directories(clock_dir);
  {
    std::ofstream p(clock_dir + "/params.yaml");
    p << "clock:\n  step_s: " << ps.clock_step_s << "\n  substeps: " << ps.clock_substeps
      << "\n  end_s: " << (d.end_s - d.start_s) + ps.tail_s << "\n  speedup: " << ps.speedup
      << "\n  consumers: [";
    for (size_t i = 0; i < consumers.size(); ++i) p << (i ? ", " : "") << consumers[i];
    p << "]\n  domains: " << YamlList(domains) << "\n";
    if (!p) throw IoError("cannot write " + clock_dir + "/params.yaml");
  }
  const ParamNode player = root.Section("player");
  player.RequireOnlyKeys({"strip_ids"});
  const bool strip_ids = player.GetBool("strip_ids", false);
  robots->resize(n);
  for (uint32_t r = 0; r < n; ++r) {
    Robot& m = (*robots)[r];
    m.id = r;
    m.dir = out + "/robot" + std::to_string(r);
    std::filesystem::create_directories(m.dir);
    std::filesystem::remove(m.dir + "/mission.json");
    std::filesystem::remove(m.dir + "/graph.g2o");
    std::ofstream p(m.dir + "/params.yaml");
    p << "pyfg_player:\n  dataset: " << std::filesystem::absolute(file).string()
      << "\n  strip_ids: " << (strip_ids ? "true" : "false")
      << "\npoint_landmark_mapper:\n  mapper: " << root.Section("mapper").ToYaml()
      << "\n  share_period_s: " << ps.share_period_s
      << "\nmission_radio:\n  team_domain: " << cfg.domain_base + 100 << "\n  session: " << session
      << "\n  team: " << YamlList(team) << "\n  bytes_per_second: " << cfg.bytes_per_second
      << "\n  loss: " << cfg.loss << "\n  seed: " << (cfg.seed * 1000 + r)
      << "\n  channel: " << channel << "\n  expect_optimizer: 0\n"
      << cfg.WireFaultsYaml(r);
    if (!p) throw IoError("cannot write " + m.dir + "/params.yaml");
  }
  std::vector<uint32_t> secured = team;
  secured.push_back(0);  // the clock's process
  const std::string security = PrepareTeamSecurity(cfg, out, secured);
  ConfigureContainer(clock, "clock", 0, cfg.domain_base + 100, "clock", clock_dir, session,
                     "clock.log", 10, security);
  Spawn(clock);
  all->push_back(clock);
  for (auto& m : *robots) {
    const int domain = cfg.domain_base + static_cast<int>(m.id);
    ConfigureContainer(&m.radio, "radio" + std::to_string(m.id), m.id, domain, "mission_radio",
                       m.dir, session, "radio.log", 10, security);
    ConfigureContainer(&m.mapper, "mapper" + std::to_string(m.id), m.id, domain,
                       "pyfg_player,point_landmark_mapper", m.dir, session, "mapper.log", 10,
                       security);
    Spawn(&m.radio);
    Spawn(&m.mapper);
    all->push_back(&m.mapper);
    all->push_back(&m.radio);
  }
  std::vector<MissionProcesses> mission;
  for (auto& m : *robots) mission.push_back({&m.mapper, &m.radio});
  return WaitForMission(mission, clock, cfg.timeout_s, verbose);
}

// An estimate of the whole graph, scored against the motion capture.
struct Scored {
  std::map<uint32_t, double> ate;        // per robot
  std::map<uint32_t, eval::Sim3> frame;  // world <- estimate frame, per robot
};

// ATE per robot after one SE(3) alignment per group (Umeyama on all of a group's poses, as the
// object experiment aligns each connected team).
Scored Score(const PoseGraph& g, const std::vector<Pose3>& est, const PyfgDataset& d,
             const std::vector<std::set<uint32_t>>& groups) {
  Scored out;
  for (const auto& members : groups) {
    Trajectory ref, e;
    std::vector<uint32_t> robot_of;
    for (size_t v = 0; v < g.NumVariables(); ++v) {
      const Key& k = g.KeyAt(v);
      if (k.kind != KeyKind::kPose || !members.count(k.robot_id)) continue;
      const PyfgPose& p = d.robots.at(k.robot_id).poses.at(k.index);
      const double stamp = static_cast<double>(ref.size());
      ref.push_back({stamp, Pose3::FromPlanar(p.x, p.y, p.theta)});
      e.push_back({stamp, est[v]});
      robot_of.push_back(k.robot_id);
    }
    const eval::AteResult ate = eval::ComputeAte(ref, e);
    std::map<uint32_t, std::pair<double, size_t>> acc;
    for (size_t i = 0; i < ate.pairs.size(); ++i) {
      auto& a = acc[robot_of[ate.pairs[i].second]];
      a.first += ate.errors[i] * ate.errors[i];
      a.second += 1;
    }
    for (const auto& [r, a] : acc) {
      out.ate[r] = std::sqrt(a.first / static_cast<double>(a.second));
      out.frame[r] = ate.S_ref_est;
    }
  }
  return out;
}

// Landmark estimates of `robots` in the world frame of `frame_of`, scored one-to-one against the
// true landmarks: by id when the landmarks have ids (a landmark held by several robots counts
// once, the lowest robot id's copy), else by the Hungarian method on distance, gated at 1 m.
Json ScoreLandmarks(const PoseGraph& g, const std::vector<Pose3>& est, const PyfgDataset& d,
                    const Scored& frame_of, const std::set<uint32_t>& robots,
                    std::vector<std::pair<uint64_t, Eigen::Vector2d>>* mapped_out = nullptr) {
  std::vector<std::pair<uint64_t, Eigen::Vector2d>> mapped;
  std::set<uint64_t> seen;
  for (uint32_t r : robots) {
    for (size_t v = 0; v < g.NumVariables(); ++v) {
      const Key& k = g.KeyAt(v);
      if (k.kind != KeyKind::kObject || k.robot_id != r) continue;
      if (k.index < object_slam::kUnlabelledLandmarkBase && !seen.insert(k.index).second) continue;
      mapped.push_back({k.index, (frame_of.frame.at(r) * est[v].t).head<2>()});
    }
  }
  std::vector<std::pair<uint64_t, Eigen::Vector2d>> truth(d.landmarks.begin(), d.landmarks.end());
  Eigen::MatrixXd cost(mapped.size(), truth.size());
  for (size_t i = 0; i < mapped.size(); ++i) {
    for (size_t j = 0; j < truth.size(); ++j) {
      const bool labelled = mapped[i].first < object_slam::kUnlabelledLandmarkBase;
      const double dist = (mapped[i].second - truth[j].second).norm();
      cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          labelled
              ? (mapped[i].first == truth[j].first ? dist : std::numeric_limits<double>::infinity())
              : dist;
    }
  }
  AssignmentParams ap;
  const bool labelled = !mapped.empty() && mapped[0].first < object_slam::kUnlabelledLandmarkBase;
  if (!labelled) ap.max_cost = 1.0;
  const Assignment a = SolveAssignment(cost, ap);
  double sum = 0.0;
  for (const auto& [i, j] : a.pairs) sum += cost(i, j) * cost(i, j);
  Json j;
  j["landmarks_mapped"] = mapped.size();
  j["landmarks_true"] = truth.size();
  j["landmarks_evaluated"] = a.pairs.size();
  j["landmark_position_rmse_m"] =
      a.pairs.empty() ? Json() : Json(std::sqrt(sum / static_cast<double>(a.pairs.size())));
  if (mapped_out) *mapped_out = std::move(mapped);
  return j;
}

const char* kPyfgTrackColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                  "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

std::string Fixed(double v, int digits = 3) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

// report.html: the robots table, then a top view of the five trajectories (motion capture dashed,
// team estimate solid) and the landmarks (true: squares; mapped: circles).
void WriteHtml(const Json& report, const PoseGraph& g, const std::vector<Pose3>& est,
               const Scored& s, const PyfgDataset& d,
               const std::vector<std::pair<uint64_t, Eigen::Vector2d>>& mapped,
               const std::string& path) {
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  auto grow = [&](double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (const auto& r : d.robots)
    for (const auto& p : r.poses) grow(p.x, p.y);
  for (const auto& [id, p] : d.landmarks) grow(p.x(), p.y());
  const double W = 560, margin = 20;
  const double scale = (W - 2 * margin) / std::max(x1 - x0, y1 - y0) * 0.9;
  const double H = 2 * margin + (y1 - y0) * scale / 0.9;
  auto X = [&](double x) { return margin + (x - x0) * scale; };
  auto Y = [&](double y) { return H - margin - (y - y0) * scale; };
  std::ostringstream top;
  for (uint32_t r = 0; r < d.robots.size(); ++r) {
    std::ostringstream gt, es;
    for (const auto& p : d.robots[r].poses) gt << X(p.x) << "," << Y(p.y) << " ";
    for (size_t k = 0; k < d.robots[r].poses.size(); ++k) {
      const Key key = Key::Pose(r, k);
      if (!g.HasVariable(key) || !s.frame.count(r)) continue;
      const Eigen::Vector3d p = s.frame.at(r) * est[g.IndexOf(key)].t;
      es << X(p.x()) << "," << Y(p.y()) << " ";
    }
    top << "<polyline points='" << gt.str() << "' fill='none' stroke='" << kPyfgTrackColors[r % 8]
        << "' stroke-opacity='0.4' stroke-dasharray='3,3'/>";
    top << "<polyline points='" << es.str() << "' fill='none' stroke='" << kPyfgTrackColors[r % 8]
        << "' stroke-width='1.5'><title>robot" << r << "</title></polyline>";
  }
  for (const auto& [id, p] : d.landmarks) {
    top << "<rect x='" << X(p.x()) - 4 << "' y='" << Y(p.y()) - 4
        << "' width='8' height='8' fill='none' stroke='#000'><title>L" << id
        << " (true)</title></rect>";
  }
  for (const auto& [id, p] : mapped) {
    top << "<circle cx='" << X(p.x()) << "' cy='" << Y(p.y()) << "' r='3' fill='#000'><title>"
        << (id < object_slam::kUnlabelledLandmarkBase ? "L" + std::to_string(id) : "landmark")
        << " (mapped)</title></circle>";
  }
  std::ostringstream html;
  html << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>"
       << report["experiment"].get<std::string>()
       << "</title><style>body{font-family:sans-serif}td,th{padding:2px 8px;text-align:right}"
          "</style></head><body><h1>"
       << report["experiment"].get<std::string>() << "</h1><p>" << d.path << ": " << d.robots.size()
       << " robots, " << d.landmarks.size()
       << " landmarks. ATE against the motion capture after SE(3) alignment (each connected "
          "team as one; odometry and alone: each robot on its own).</p>"
       << "<table><tr><th>robot</th><th>ATE m</th><th>ATE centralized m</th><th>ATE alone m</th>"
          "<th>ATE odometry m</th></tr>";
  for (uint32_t r = 0; r < d.robots.size(); ++r) {
    const std::string k = "robot" + std::to_string(r);
    html << "<tr><td>" << k << "</td>";
    for (const char* m : {"ate_m", "ate_centralized_m", "ate_alone_m", "ate_odometry_m"})
      html << "<td>" << Fixed(report[m][k].get<double>()) << "</td>";
    html << "</tr>";
  }
  const Json& lm = report["landmarks"];
  html << "</table><p>Landmark position RMSE "
       << (lm["landmark_position_rmse_m"].is_number()
               ? Fixed(lm["landmark_position_rmse_m"].get<double>())
               : std::string("-"))
       << " m over " << lm["landmarks_evaluated"].get<size_t>() << " of "
       << lm["landmarks_true"].get<size_t>() << " landmarks.</p><h2>Top view</h2>"
       << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
       << "' font-family='sans-serif' font-size='12'>" << top.str() << "</svg>"
       << "<p>Dashed: motion capture; solid: the team's estimate; squares: true landmarks; dots: "
          "mapped landmarks.</p></body></html>\n";
  std::ofstream f(path);
  f << html.str();
  if (!f) throw IoError("cannot write " + path);
}

}  // namespace

bool IsPyfgDataset(const std::string& dataset) {
  if (dataset == "grid" || dataset == "objects") return false;
  try {
    FindPyfgFile(ResolvePath(dataset));
    return true;
  } catch (const IoError&) {
    return false;
  }
}

int RunPyfgExperiment(const ExperimentConfig& cfg, const std::string& experiment_path,
                      const std::string& out, bool verbose) {
  const auto t_start = Clock::now();
  const ParamNode root = ParamNode::LoadFile(experiment_path);
  const PyfgSection ps = PyfgSection::FromParams(root.Section("pyfg"));
  LinkSection::FromParams(root.Section("radio"));
  object_slam::PointMapperParams::FromParams(root.Section("mapper"));  // validate before starting
  const std::string file = FindPyfgFile(ResolvePath(cfg.dataset));
  // A malformed log stops here, before any process starts, with its file and line.
  const PyfgDataset d = ReadPyfg(file);
  const uint32_t n = static_cast<uint32_t>(d.robots.size());
  if (verbose) {
    size_t obs = 0;
    for (const auto& r : d.robots) obs += r.observations.size();
    std::fprintf(stderr, "[run] %s: %s, %u robots, %zu landmark observations, %.1f s\n",
                 cfg.name.c_str(), file.c_str(), n, obs, d.end_s - d.start_s);
  }
  InstallInterruptHandlers();
  std::vector<Robot> robots;
  std::vector<ChildProcess*> all;
  ChildProcess clock;
  const std::string failure =
      RunMapping(cfg, root, d, file, ps, out, verbose, &robots, &all, &clock);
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
  const std::vector<std::set<uint32_t>>& teams = solved.teams;
  std::vector<std::set<uint32_t>> singles;
  for (uint32_t r = 0; r < n; ++r) singles.push_back({r});
  const std::vector<Pose3>&distributed = solved.distributed, &centralized = solved.centralized,
        &alone = solved.alone, &odometry = solved.odometry;
  std::map<uint32_t, Json>& missions = solved.missions;
  Json procs = Json::array();
  for (auto* c : all) {
    Json p;
    p["name"] = c->name;
    p["exit_code"] = c->exit_code;
    p["wall_s"] = c->wall_s;
    p["max_rss_bytes"] = static_cast<int64_t>(c->max_rss_kb) * 1024;
    procs.push_back(std::move(p));
  }
  for (Json& p : solved.processes) procs.push_back(std::move(p));

  // ---- Scores against the motion capture. ----
  const Scored sd = Score(graph, distributed, d, teams), sc = Score(graph, centralized, d, teams),
               sa = Score(graph, alone, d, singles), so = Score(graph, odometry, d, singles);
  // The team's estimate scored like alone and odometry (one alignment per robot): the shape of
  // each trajectory without the error of the robots' placement in the team frame.
  const Scored sp = Score(graph, distributed, d, singles);
  Json report;
  report["experiment"] = cfg.name;
  report["security"] = cfg.security;
  report["dataset"] = file;
  report["method"] = cfg.method;
  report["robots"] = n;
  report["links"] = LinkSection::FromParams(root.Section("radio")).measured ? "measured" : "range";
  report["strip_ids"] = root.Section("player").GetBool("strip_ids", false);
  report["poses"] = graph.NumVariables();
  report["edges"] = graph.NumFactors();
  report["inter_robot_edges"] = graph.NumInterRobotFactors();
  report["mapping_time_s"] = mapping_s;
  report["teams"] = std::move(solved.teams_json);
  double team_sq = 0, central_sq = 0, alone_sq = 0, odo_sq = 0, per_robot_sq = 0;
  size_t poses = 0;
  for (uint32_t r = 0; r < n; ++r) {
    const std::string k = "robot" + std::to_string(r);
    report["ate_m"][k] = sd.ate.at(r);
    report["ate_centralized_m"][k] = sc.ate.at(r);
    report["ate_alone_m"][k] = sa.ate.at(r);
    report["ate_odometry_m"][k] = so.ate.at(r);
    report["ate_ratio"][k] = sd.ate.at(r) / std::max(1e-12, sc.ate.at(r));
    const double np = static_cast<double>(d.robots[r].poses.size());
    team_sq += np * sd.ate.at(r) * sd.ate.at(r);
    central_sq += np * sc.ate.at(r) * sc.ate.at(r);
    alone_sq += np * sa.ate.at(r) * sa.ate.at(r);
    odo_sq += np * so.ate.at(r) * so.ate.at(r);
    per_robot_sq += np * sp.ate.at(r) * sp.ate.at(r);
    report["ate_per_robot_alignment_m"][k] = sp.ate.at(r);
    poses += d.robots[r].poses.size();
    report["inter_robot_constraints"][k] = missions[r]["inter_robot_constraints"];
    report["landmark_list_bytes_sent"][k] = missions[r]["landmark_list_bytes_sent"];
    // Each robot's own estimate of its noise model (the point mapper's mission.json).
    report["noise_scales"][k] = missions[r].value("noise_scales", Json());
  }
  // Over every pose of every robot: the numbers the benchmark compares.
  const double np = static_cast<double>(poses);
  report["summary"] = {{"ate_m", std::sqrt(team_sq / np)},
                       {"ate_centralized_m", std::sqrt(central_sq / np)},
                       {"ate_alone_m", std::sqrt(alone_sq / np)},
                       {"ate_odometry_m", std::sqrt(odo_sq / np)},
                       {"ate_per_robot_alignment_m", std::sqrt(per_robot_sq / np)}};
  // Landmarks of the largest team (lowest id first among equals), in its aligned frame.
  std::set<uint32_t> largest;
  for (const auto& t : teams) {
    if (t.size() > largest.size()) largest = t;
  }
  std::vector<std::pair<uint64_t, Eigen::Vector2d>> mapped;
  report["landmarks"] = ScoreLandmarks(graph, distributed, d, sd, largest, &mapped);
  report["landmarks"]["robots"] = largest;
  // Every team's map: count, RMSE and association accuracy against the log's true ids.
  const Json scored = eval::ScorePointLandmarks(graph, distributed, d, sd.frame, teams);
  for (const auto& [k, v] : scored.items()) report["landmarks"][k] = v;
  report["association"] = root.Section("mapper").GetString("association", "nearest");
  report["landmarks_centralized"] = ScoreLandmarks(graph, centralized, d, sc, largest);
  for (uint32_t r = 0; r < n; ++r)
    report["landmarks_alone"]["robot" + std::to_string(r)] =
        ScoreLandmarks(graph, alone, d, sa, {r});
  report["landmark_position_rmse_m"] = report["landmarks"]["landmark_position_rmse_m"];
  report["processes"] = std::move(procs);
  report["wall_time_s"] = std::chrono::duration<double>(Clock::now() - t_start).count();
  WriteJsonFile(report, out + "/report.json");
  WriteHtml(report, graph, distributed, sd, d, mapped, out + "/report.html");
  for (uint32_t r = 0; r < n; ++r) {
    Trajectory tum;
    for (size_t k = 0; k < d.robots[r].poses.size(); ++k) {
      const Key key = Key::Pose(r, k);
      if (graph.HasVariable(key))
        tum.push_back({d.robots[r].poses[k].stamp_s, distributed[graph.IndexOf(key)]});
    }
    WriteTum(out + "/robot" + std::to_string(r) + ".tum", tum);
  }

  std::printf("%-7s %9s %9s %9s %9s %11s\n", "robot", "ATE m", "ATE cent", "ATE alone", "ATE odom",
              "constraints");
  for (uint32_t r = 0; r < n; ++r) {
    std::printf("%-7s %9.3f %9.3f %9.3f %9.3f %11zu\n", ("robot" + std::to_string(r)).c_str(),
                sd.ate.at(r), sc.ate.at(r), sa.ate.at(r), so.ate.at(r),
                JsonInteger(missions[r]["inter_robot_constraints"], "mission.json"));
  }
  for (uint32_t r = 0; r < n; ++r) {
    const Json& ns = report["noise_scales"]["robot" + std::to_string(r)];
    if (!ns.is_object() || !ns.contains("groups")) continue;
    const Json& g = ns["groups"];
    std::printf(
        "robot%u noise scales (own graph): odometry translation %.3g, rotation %.3g, landmarks "
        "%.3g; odometry rotation variance scale used %.3g (%s)\n",
        r, g["odometry_translation"]["scale"].get<double>(),
        g["odometry_rotation"]["scale"].get<double>(), g["landmark"]["scale"].get<double>(),
        ns["odometry_rotation_variance_scale"].get<double>(),
        ns["mode"].get<std::string>().c_str());
  }
  const Json& s = report["summary"];
  const Json& lm = report["landmarks"];
  std::printf(
      "all poses: ATE %.4f m (centralized %.4f, alone %.4f, odometry %.4f; the team's estimate "
      "aligned per robot %.4f); landmark RMSE %s m over %zu landmarks; %zu team(s); wall time "
      "%.0f s\n",
      s["ate_m"].get<double>(), s["ate_centralized_m"].get<double>(),
      s["ate_alone_m"].get<double>(), s["ate_odometry_m"].get<double>(),
      s["ate_per_robot_alignment_m"].get<double>(),
      lm["landmark_position_rmse_m"].is_number()
          ? Fixed(lm["landmark_position_rmse_m"].get<double>(), 4).c_str()
          : "-",
      lm["landmarks_evaluated"].get<size_t>(), teams.size(), report["wall_time_s"].get<double>());
  const Json& acc = lm["association_accuracy"];
  std::printf(
      "landmarks: %zu mapped (%zu true), RMSE %s m over %zu matched; association (%s) within "
      "robots %s of %zu sightings, across robots %s of %zu joins\n",
      lm["count"].get<size_t>(), lm["true_count"].get<size_t>(),
      lm["position_rmse_m"].is_number() ? Fixed(lm["position_rmse_m"].get<double>(), 4).c_str()
                                        : "-",
      lm["matched"].get<size_t>(), report["association"].get<std::string>().c_str(),
      acc["within_robots"].is_number() ? Fixed(acc["within_robots"].get<double>(), 4).c_str() : "-",
      acc["sightings"].get<size_t>(),
      acc["across_robots"].is_number() ? Fixed(acc["across_robots"].get<double>(), 4).c_str() : "-",
      acc["joins"].get<size_t>());
  std::printf("results in %s/ (report.json, report.html, robotK.tum, team_graph.g2o, robotK/)\n",
              out.c_str());
  return 0;
}

}  // namespace rendezvous::cli
