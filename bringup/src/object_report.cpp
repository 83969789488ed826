// Evaluation and exports of an object experiment (see object_report.h).
#include "object_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "link_setup.h"
#include "object_association_report.h"
#include "rendezvous/eval/metrics.h"
#include "rendezvous/eval/object_metrics.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/trajectory_io.h"
#include "rendezvous/map_export/object_map.h"
#include "rendezvous/map_export/octomap_builder.h"
#include "rendezvous/map_export/trajectory_export.h"

namespace rendezvous::cli {
namespace {

using simulator::ObjectWorld;

// One robot's map as its map_export wrote it (robotK/map.bt, objects.json, map_trajectory.tum,
// map_export.json), with the alignment of its frame onto the world: its own keyframes at the
// map's estimate against their true poses (Umeyama, SE(3)). Objects never enter the alignment.
struct RobotMapFiles {
  std::string dir;
  Json summary;                                // map_export.json
  std::vector<map_export::MapObject> objects;  // map frame
  map_export::OctomapStats octomap;
  eval::Sim3 S_world_map;
  double trajectory_rmse_m = 0.0;  // of the alignment: the map's own trajectory against the truth
};

RobotMapFiles ReadRobotMap(const simulator::ObjectWorld& world, uint32_t r,
                           const std::string& out) {
  RobotMapFiles m;
  m.dir = out + "/robot" + std::to_string(r);
  m.summary = ReadJsonFile(m.dir + "/map_export.json");
  m.objects = map_export::ReadObjectMapJson(m.dir + "/objects.json");
  m.octomap = map_export::OctomapBuilder::ReadOctomap(m.dir + "/map.bt").Stats();
  const Trajectory est = ReadTum(m.dir + "/map_trajectory.tum");
  Trajectory ref;
  const auto& run = world.robots.at(r);
  for (size_t k = 0; k < run.keyframes.size(); ++k)
    ref.push_back({run.keyframes[k].stamp_s, run.T_world_robot[k]});
  if (est.size() >= 3) {
    const eval::AteResult ate = eval::ComputeAte(ref, est);
    m.S_world_map = ate.S_ref_est;
    m.trajectory_rmse_m = ate.translation.rmse;
  }
  return m;
}

uint32_t ClassIdOf(const simulator::ObjectWorld& world, const map_export::MapObject& o,
                   const std::string& file) {
  for (size_t c = 0; c < world.classes.size(); ++c) {
    if (world.classes[c].name == o.class_name) return static_cast<uint32_t>(c);
  }
  throw ParseError(file, 0,
                   "object " + o.id.ToString() + ": class '" + o.class_name +
                       "' is not in the world's catalogue");
}

// The number j[key], or 0 when it is missing or not a number: the HTML only shows what the
// results files hold.
double NumberIn(const Json& j, const std::string& key) {
  const Json* v = JsonFind(j, key);
  return v && v->is_number() ? v->get<double>() : 0.0;
}

// j[key] as JSON text (a robot id, or "team"), "?" when missing.
std::string TextIn(const Json& j, const std::string& key) {
  const Json* v = JsonFind(j, key);
  return v ? DumpJson(*v) : "?";
}

std::string StringIn(const Json& j, const std::string& key) {
  const Json* v = JsonFind(j, key);
  return v && v->is_string() ? v->get<std::string>() : "?";
}

Json FrameJson(const eval::Sim3& S) {
  Json rotation = Json::array();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rotation.push_back(S.R(i, j));
  }
  Json f;
  f["rotation_row_major"] = std::move(rotation);
  f["translation"] = {S.t[0], S.t[1], S.t[2]};
  return f;
}

// The SE(3) alignment of a team's estimate onto the ground truth (Umeyama), with per-robot ATE.
struct TeamAlignment {
  eval::Sim3 S;  // world <- team frame
  std::map<uint32_t, double> ate;
};

TeamAlignment AlignTeam(const ObjectRunData& d, const std::vector<Pose3>& est,
                        const std::set<uint32_t>& members) {
  Trajectory ref, e;
  std::vector<uint32_t> robot_of;
  for (size_t v = 0; v < d.graph.NumVariables(); ++v) {
    const Key& k = d.graph.KeyAt(v);
    if (k.kind != KeyKind::kPose || !members.count(k.robot_id)) continue;
    const double stamp = static_cast<double>(ref.size());
    ref.push_back({stamp, d.world->robots[k.robot_id].T_world_robot[k.index]});
    e.push_back({stamp, est[v]});
    robot_of.push_back(k.robot_id);
  }
  const eval::AteResult ate = eval::ComputeAte(ref, e);
  TeamAlignment out;
  out.S = ate.S_ref_est;
  std::map<uint32_t, std::pair<double, size_t>> acc;
  for (size_t i = 0; i < ate.pairs.size(); ++i) {
    auto& a = acc[robot_of[ate.pairs[i].second]];
    a.first += ate.errors[i] * ate.errors[i];
    a.second += 1;
  }
  for (const auto& [r, a] : acc) out.ate[r] = std::sqrt(a.first / static_cast<double>(a.second));
  return out;
}

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                         "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

std::string Svg(double w, double h, const std::string& body) {
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h
    << "' viewBox='0 0 " << w << " " << h << "' font-family='sans-serif' font-size='12'>" << body
    << "</svg>\n";
  return s.str();
}

// A number with `digits` significant digits for the page.
std::string Number(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

}  // namespace

void EvaluateAndExport(const ObjectRunData& d, Json* report) {
  const ObjectWorld& world = *d.world;
  const size_t num_robots = world.robots.size();
  // ---- Trajectories against ground truth, per connected team. ----
  std::vector<TeamAlignment> align_of(num_robots), align_central_of(num_robots);
  std::set<int> done;
  for (uint32_t r = 0; r < num_robots; ++r) {
    if (!done.insert(d.team[r]).second) continue;
    std::set<uint32_t> members;
    for (uint32_t q = 0; q < num_robots; ++q) {
      if (d.team[q] == d.team[r]) members.insert(q);
    }
    const TeamAlignment a = AlignTeam(d, d.distributed, members);
    const TeamAlignment c = AlignTeam(d, d.centralized, members);
    for (uint32_t q : members) {
      align_of[q] = a;
      align_central_of[q] = c;
    }
  }
  Json ate, ate_c, ratio;
  for (uint32_t r = 0; r < num_robots; ++r) {
    const std::string k = "robot" + std::to_string(r);
    ate[k] = align_of[r].ate.at(r);
    ate_c[k] = align_central_of[r].ate.at(r);
    ratio[k] = align_of[r].ate.at(r) / std::max(1e-12, align_central_of[r].ate.at(r));
  }
  // Evaluation aid: where each robot's team frame (its team's anchor frame, in which robotK.tum
  // is written) sits in the simulator's world frame.
  Json frames;
  for (uint32_t r = 0; r < num_robots; ++r)
    frames["robot" + std::to_string(r)] = FrameJson(align_of[r].S);
  (*report)["team_frame_in_world"] = std::move(frames);
  (*report)["ate_m"] = std::move(ate);
  (*report)["ate_centralized_m"] = std::move(ate_c);
  (*report)["ate_distributed_over_centralized"] = std::move(ratio);

  // ---- The robots' own maps (written by their map_export components), against the truth. ----
  // Each map is in its robot's frame (the team frame of its last online team run, else its
  // odometry frame); the evaluation aligns it to the world through the robot's own trajectory.
  std::vector<eval::ClassifiedPoint> truth;
  for (const auto& o : world.objects) truth.push_back({o.class_id, o.T_world_object.t});
  const eval::ObjectMatchParams match_params;  // 1 m gate
  std::vector<RobotMapFiles> maps;
  std::vector<eval::ObjectMatch> matches;
  Json per_robot;
  for (uint32_t r = 0; r < num_robots; ++r) {
    maps.push_back(ReadRobotMap(world, r, d.out));
    const RobotMapFiles& m = maps.back();
    std::vector<eval::ClassifiedPoint> in_world;
    for (const auto& o : m.objects)
      in_world.push_back(
          {ClassIdOf(world, o, m.dir + "/objects.json"), m.S_world_map * o.T_world_object.t});
    // One-to-one against the true objects of the same class: a duplicate is a false positive.
    matches.push_back(eval::MatchObjects(in_world, truth, match_params));
    const eval::ObjectMatch& x = matches.back();
    Json j;
    const std::string summary_file = m.dir + "/map_export.json";
    j["frame"] =
        JsonString(JsonField(m.summary, "frame", summary_file + ":"), summary_file + ": frame");
    j["frame_anchor"] = JsonInteger(JsonField(m.summary, "frame_anchor", summary_file + ":"),
                                    summary_file + ": frame_anchor");
    j["team_run"] = JsonInteger(JsonField(m.summary, "team_run", summary_file + ":"),
                                summary_file + ": team_run");
    j["frame_in_world"] = FrameJson(m.S_world_map);
    j["trajectory_alignment_rmse_m"] = m.trajectory_rmse_m;
    j["objects_mapped"] = m.objects.size();
    j["objects_evaluated"] = x.matched;
    j["object_precision"] = x.precision;
    j["object_recall"] = x.recall;
    j["object_position_rmse_m"] = x.rmse_m;
    int several = 0;
    for (const auto& o : m.objects) several += o.observed_by.size() >= 2;
    j["objects_seen_by_several_robots"] = several;
    j["occupied_leaves"] = m.octomap.occupied_leaves;
    j["memory_bytes"] = m.octomap.memory_bytes;
    j["resolution_m"] = m.octomap.resolution_m;
    per_robot["robot" + std::to_string(r)] = std::move(j);
  }
  (*report)["maps"] = std::move(per_robot);
  // The files at the top level are a copy of one robot's map: the lowest id (the team frame's
  // anchor) of the largest team; the top-level object metrics are that map's.
  std::map<int, int> size_of;
  for (uint32_t r = 0; r < num_robots; ++r) ++size_of[d.team[r]];
  uint32_t chosen = 0;
  for (uint32_t r = 0; r < num_robots; ++r) {
    if (size_of[d.team[r]] > size_of[d.team[chosen]]) chosen = r;
  }
  const RobotMapFiles& copied = maps[chosen];
  const eval::ObjectMatch& match = matches[chosen];
  const std::vector<map_export::MapObject>& map_objects = copied.objects;
  for (const char* f : {"map.bt", "objects.json", "objects.ply"}) {
    std::error_code ec;
    std::filesystem::copy_file(copied.dir + "/" + f, d.out + "/" + f,
                               std::filesystem::copy_options::overwrite_existing, ec);
    if (ec)
      throw IoError("cannot copy " + copied.dir + "/" + f + " to " + d.out + ": " + ec.message());
  }
  (*report)["map_source"] =
      "robot" + std::to_string(chosen) +
      "'s map (map.bt, objects.json, objects.ply copied): the lowest id of the largest team";
  Json objects = Json::array();
  int inter_robot_objects = 0;
  for (size_t i = 0; i < map_objects.size(); ++i) {
    const int t = match.truth_of_mapped[i];
    Json j;
    j["id"] = map_objects[i].id.ToString();
    j["class"] = map_objects[i].class_name;
    j["observed_by"] = map_objects[i].observed_by;
    inter_robot_objects += map_objects[i].observed_by.size() >= 2;
    j["truth_object"] = t >= 0 ? static_cast<int64_t>(world.objects[t].id) : int64_t{-1};
    j["assigned"] = t >= 0;
    // To its assigned true object; for a false positive, to the nearest of its class.
    j["position_error_m"] = match.error_m[i];
    objects.push_back(std::move(j));
  }
  (*report)["objects"] = std::move(objects);
  (*report)["objects_evaluated"] = match.matched;
  (*report)["objects_mapped"] = map_objects.size();
  (*report)["objects_true"] = truth.size();
  (*report)["object_precision"] = match.precision;
  (*report)["object_recall"] = match.recall;
  (*report)["objects_seen_by_several_robots"] = inter_robot_objects;
  (*report)["object_position_rmse_m"] = match.rmse_m;
  // The landmark scores under MR.CLAM's names (eval::ScorePointLandmarks): the copied map's
  // objects matched one-to-one to the world's true objects of their class within 1 m.
  // association_accuracy: each robot's own landmarks (the team's estimate) matched one-to-one
  // the same way, against which object made each detection (object_association_report.h).
  Json landmarks;
  landmarks["count"] = map_objects.size();
  Json count_per_robot;
  for (uint32_t r = 0; r < num_robots; ++r)
    count_per_robot["robot" + std::to_string(r)] = maps[r].objects.size();
  landmarks["count_per_robot"] = std::move(count_per_robot);
  landmarks["true_count"] = truth.size();
  landmarks["matched"] = match.matched;
  landmarks["position_rmse_m"] = match.matched > 0 ? Json(match.rmse_m) : Json(nullptr);
  landmarks["gate_m"] = match_params.gate_m;
  std::vector<eval::Sim3> S_world_team;
  for (uint32_t r = 0; r < num_robots; ++r) S_world_team.push_back(align_of[r].S);
  landmarks["association_accuracy"] = ScoreObjectAssociations(
      world, d.graph, d.distributed, S_world_team, d.out, match_params.gate_m);
  (*report)["landmarks"] = std::move(landmarks);

  // ---- Memory, and what establishing the links cost (measured at the radios). ----
  Json mem;
  int64_t total_obj = 0, total_cloud = 0;
  for (uint32_t r = 0; r < num_robots; ++r) {
    const std::string k = "robot" + std::to_string(r);
    const std::string file = d.out + "/" + k + "/mission.json";
    const Json& memory = JsonField(d.missions.at(r), "memory_bytes", file + ":");
    const std::string at = file + ": memory_bytes";
    const int64_t om = JsonInteger(JsonField(memory, "object_map", at), at + ".object_map");
    const int64_t pc =
        JsonInteger(JsonField(memory, "point_cloud_map", at), at + ".point_cloud_map");
    mem["object_map"][k] = om;
    mem["point_cloud_map"][k] = pc;
    total_obj += om;
    total_cloud += pc;
  }
  (*report)["memory_bytes"] = std::move(mem);
  (*report)["memory_ratio_point_cloud_over_object"] =
      total_obj > 0 ? static_cast<double>(total_cloud) / static_cast<double>(total_obj) : 0.0;
  WriteLinkSetup(d, report);

  // ---- Trajectories (TUM, keyframe stamps) of the post-mission estimate. ----
  PoseGraph est = d.graph;
  est.SetEstimates(d.distributed);
  for (uint32_t r = 0; r < num_robots; ++r) {
    const auto& run = world.robots[r];
    map_export::WriteRobotTum(est, r, d.out + "/robot" + std::to_string(r) + ".tum",
                              [&](const Key& k) { return run.keyframes.at(k.index).stamp_s; });
  }
  // The OctoMap of the copied map: its robot's own clouds at its estimate.
  Json octomap;
  octomap["robots"] = {chosen};
  octomap["occupied_leaves"] = copied.octomap.occupied_leaves;
  octomap["memory_bytes"] = copied.octomap.memory_bytes;
  octomap["resolution_m"] = copied.octomap.resolution_m;
  octomap["frame_in_world"] = FrameJson(copied.S_world_map);
  octomap["trajectories"] = {"robot" + std::to_string(chosen) + "/map_trajectory.tum"};
  (*report)["octomap"] = std::move(octomap);

  // Inter-robot constraints within each team.
  if (report->contains("teams") && (*report)["teams"].is_array()) {
    for (Json& t : (*report)["teams"]) {
      std::set<uint32_t> members;
      if (t.contains("robots")) {
        for (const Json& v : t["robots"]) members.insert(v.get<uint32_t>());
      }
      long n = 0;
      for (const auto& f : d.graph.factors()) {
        n += f.from.robot_id != f.to.robot_id && members.count(f.from.robot_id) &&
             members.count(f.to.robot_id);
      }
      t["inter_robot_constraints"] = n;
    }
  }

  // ---- report.html: teams first, then the top view, bytes per link, convergence. ----
  const double W = 520, H = 520, margin = 20;
  const double sx = (W - 2 * margin) / world.params.room_x_m,
               sy = (H - 2 * margin) / world.params.room_y_m;
  auto X = [&](double x) { return margin + x * sx; };
  auto Y = [&](double y) { return H - margin - y * sy; };
  std::ostringstream top;
  top << "<rect x='" << margin << "' y='" << margin << "' width='" << W - 2 * margin << "' height='"
      << H - 2 * margin << "' fill='none' stroke='#444'/>";
  for (const auto& o : world.objects) {
    top << "<rect x='" << X(o.T_world_object.t.x() - o.extent.x() / 2) << "' y='"
        << Y(o.T_world_object.t.y() + o.extent.y() / 2) << "' width='" << o.extent.x() * sx
        << "' height='" << o.extent.y() * sy << "' fill='#ddd' stroke='#999'/>";
  }
  for (uint32_t r = 0; r < num_robots; ++r) {
    std::ostringstream gt, es;
    for (const auto& T : world.robots[r].T_world_robot)
      gt << X(T.t.x()) << "," << Y(T.t.y()) << " ";
    for (size_t k = 0; k < world.robots[r].T_world_robot.size(); ++k) {
      const Eigen::Vector3d p = align_of[r].S * d.distributed[d.graph.IndexOf(Key::Pose(r, k))].t;
      es << X(p.x()) << "," << Y(p.y()) << " ";
    }
    top << "<polyline points='" << gt.str()
        << "' fill='none' stroke='#bbb' stroke-dasharray='3,3'/>";
    top << "<polyline points='" << es.str() << "' fill='none' stroke='" << kColors[r % 8]
        << "' stroke-width='1.5'/>";
  }
  for (size_t i = 0; i < map_objects.size(); ++i) {
    const Eigen::Vector3d p = copied.S_world_map * map_objects[i].T_world_object.t;
    top << "<circle cx='" << X(p.x()) << "' cy='" << Y(p.y()) << "' r='4' fill='"
        << (map_objects[i].observed_by.size() > 1 ? "#000" : "#666") << "'><title>"
        << map_objects[i].class_name << "</title></circle>";
  }
  std::ostringstream bars;
  double max_bytes = 1;
  for (const auto& l : d.links) max_bytes = std::max(max_bytes, NumberIn(l, "bytes"));
  int row = 0;
  for (const auto& l : d.links) {
    const double b = NumberIn(l, "bytes");
    const double y = 20 + 18 * row++;
    std::ostringstream label;
    label << StringIn(l, "phase") << " " << TextIn(l, "from") << "&#8594;" << TextIn(l, "to");
    bars << "<text x='5' y='" << y + 11 << "'>" << label.str() << "</text><rect x='170' y='" << y
         << "' width='" << 300 * b / max_bytes << "' height='13' fill='#1f77b4'/><text x='"
         << 175 + 300 * b / max_bytes << "' y='" << y + 11 << "'>" << static_cast<long>(b)
         << " B</text>";
  }
  const Json& ate_r = (*report)["ate_m"];
  const Json& ate_cr = (*report)["ate_centralized_m"];
  const Json& mem_r = (*report)["memory_bytes"];
  const Json& setup_r = (*report)["link_setup_bytes"];
  // Bytes per second on each link over time (the radios' clock), one polyline per link.
  std::ostringstream timeline;
  {
    const double w = 520, h = 220, l = 50, b = 30;
    size_t max_t = 1;
    double max_b = 1;
    for (const auto& link : d.links) {
      const Json* tl = JsonFind(link, "bytes_per_second_timeline");
      if (!tl || !tl->is_array()) continue;
      max_t = std::max(max_t, tl->size());
      for (const auto& v : *tl) max_b = std::max(max_b, v.is_number() ? v.get<double>() : 0.0);
    }
    timeline << "<line x1='" << l << "' y1='" << h - b << "' x2='" << w - 10 << "' y2='" << h - b
             << "' stroke='#444'/>"
             << "<line x1='" << l << "' y1='10' x2='" << l << "' y2='" << h - b
             << "' stroke='#444'/>"
             << "<text x='" << l << "' y='" << h - 8 << "'>0 s</text><text x='" << w - 60 << "' y='"
             << h - 8 << "'>" << max_t << " s</text><text x='2' y='20'>" << static_cast<long>(max_b)
             << " B/s</text>";
    int li = 0;
    for (const auto& link : d.links) {
      const Json* tl = JsonFind(link, "bytes_per_second_timeline");
      if (!tl || !tl->is_array() || tl->empty()) continue;
      std::ostringstream pts;
      for (size_t i = 0; i < tl->size(); ++i) {
        const double v = (*tl)[i].is_number() ? (*tl)[i].get<double>() : 0.0;
        pts << l + (w - 10 - l) * (static_cast<double>(i) + 0.5) / static_cast<double>(max_t) << ","
            << (h - b) - (h - b - 10) * v / max_b << " ";
      }
      timeline << "<polyline points='" << pts.str() << "' fill='none' stroke='" << kColors[li++ % 8]
               << "'><title>" << StringIn(link, "phase") << " " << TextIn(link, "from") << " to "
               << TextIn(link, "to") << "</title></polyline>";
    }
  }
  // Convergence of each DGS team: every robot's largest change per round (log scale).
  std::ostringstream conv;
  int conv_rows = 0;
  for (const auto& team : (*report)["teams"]) {
    const Json* rr = JsonFind(team, "robot_results");
    if (!rr || !rr->is_object()) continue;
    const double w = 520, h = 200, l = 50, b = 25, y0 = 10 + 210.0 * conv_rows++;
    size_t max_n = 1;
    for (const auto& [name, res] : rr->items()) {
      if (const Json* c = JsonFind(res, "convergence"); c && c->is_array())
        max_n = std::max(max_n, c->size());
    }
    const double lo = -8, hi = 1;  // log10 of the change
    conv << "<line x1='" << l << "' y1='" << y0 + h - b << "' x2='" << w - 10 << "' y2='"
         << y0 + h - b << "' stroke='#444'/>"
         << "<text x='2' y='" << y0 + 12 << "'>1e1</text><text x='2' y='" << y0 + h - b
         << "'>1e-8</text>"
         << "<text x='" << w - 160 << "' y='" << y0 + h - 8
         << "'>rounds (rotation, then pose)</text>";
    int ri = 0;
    for (const auto& [name, res] : rr->items()) {
      const Json* c = JsonFind(res, "convergence");
      if (!c || !c->is_array()) continue;
      std::ostringstream pts;
      for (size_t i = 0; i < c->size(); ++i) {
        const double v =
            std::clamp(std::log10(std::max(1e-12, NumberIn((*c)[i], "change"))), lo, hi);
        pts << l + (w - 10 - l) * static_cast<double>(i) /
                       static_cast<double>(std::max<size_t>(1, max_n - 1))
            << "," << y0 + (h - b) - (h - b - 10) * (v - lo) / (hi - lo) << " ";
      }
      conv << "<polyline points='" << pts.str() << "' fill='none' stroke='" << kColors[ri++ % 8]
           << "'><title>" << name << "</title></polyline>";
    }
  }
  if (conv_rows == 0) {
    conv << "<text x='10' y='20' font-size='14' fill='#b00'>no team formed: no Distributed "
            "Gauss-Seidel ran</text>";
  }
  const std::vector<uint32_t> lone = LoneRobots(*report);
  const Json& r_now = *report;
  std::ofstream html(d.out + "/report.html");
  html << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>rendezvous report</title>"
       << "<style>body{font-family:sans-serif;margin:2em;max-width:60em}table{border-collapse:"
          "collapse}"
          "td,th{border:1px solid #ccc;padding:3px "
          "8px;text-align:right}td{white-space:nowrap}td:first-child{text-align:left}"
          ".headline{font-size:1.3em;font-weight:bold}.bad,.warning{color:#b00}.warning{font-"
          "weight:bold;margin:0.2em 0}"
          "tr.alone td{color:#b00}details pre{font-size:0.8em}</style></head><body>"
       << "<h1>" << HtmlEscape(StringIn(r_now, "experiment")) << "</h1>" << TeamsHeadlineHtml(r_now)
       << "<p>Objects (" << HtmlEscape(StringIn(r_now, "map_source")) << "): " << match.matched
       << " of " << map_objects.size() << " mapped matched one-to-one to " << truth.size()
       << " true objects of their class (within " << match_params.gate_m << " m): precision "
       << Number(match.precision, 3) << ", recall " << Number(match.recall, 3) << ", position RMSE "
       << Number(match.rmse_m, 3) << " m; " << d.graph.NumInterRobotFactors()
       << " inter-robot constraints.</p>"
       << "<h2>Teams</h2>" << TeamsTableHtml(r_now)
       << "<h2>Timeline</h2><p>Per team over the clock: its size, its inter-robot constraints, its "
          "cost and its ATE; "
          "dashed lines where a team reached its final membership.</p>"
       << TimelineSvg(r_now) << "<h2>Online team runs</h2>" << OnlineRunsTableHtml(r_now)
       << "<h2>Robots</h2><table><tr><th>robot</th><th>team</th><th>ATE m</th><th>ATE centralized "
          "m</th>"
          "<th>object map B</th><th>point-cloud map B</th><th>link setup: objects B</th>"
          "<th>link setup: "
       << (d.exchange == "point_clouds" ? "point clouds B (measured)"
                                        : "point clouds B (estimate: cloud map x robots met)")
       << "</th><th>link setup: wire B</th></tr>";
  for (uint32_t r = 0; r < num_robots; ++r) {
    const std::string k = "robot" + std::to_string(r);
    auto at = [&](const Json& j, const char* a) {
      return Number(j.contains(a) ? NumberIn(j[a], k) : 0.0, 12);
    };
    const bool alone = std::count(lone.begin(), lone.end(), r) > 0;
    std::set<uint32_t> team;
    for (uint32_t q = 0; q < num_robots; ++q) {
      if (d.team[q] == d.team[r]) team.insert(q);
    }
    html << "<tr" << (alone ? " class='alone'" : "") << "><td>" << k << "</td><td>"
         << (alone ? std::string("alone") : RobotSet(team)) << "</td><td>"
         << Number(NumberIn(ate_r, k), 4) << "</td><td>" << Number(NumberIn(ate_cr, k), 4)
         << "</td><td>" << at(mem_r, "object_map") << "</td><td>" << at(mem_r, "point_cloud_map")
         << "</td><td>" << at(setup_r, "objects") << "</td><td>"
         << at(setup_r, d.exchange == "point_clouds" ? "point_clouds" : "point_clouds_estimate")
         << "</td><td>" << Number(NumberIn((*report)["link_setup_wire_bytes"], k), 12)
         << "</td></tr>";
  }
  html << "</table><h2>Top view</h2><p>Ground truth dashed grey, estimates in colour, each team "
          "aligned to the "
          "world on its own (a lone robot's map is aligned alone: it looks right but is in no "
          "shared frame); "
          "grey boxes are the true objects, dots the objects of the copied map ("
       << HtmlEscape(StringIn(*report, "map_source")) << "; black: mapped by several robots).</p>"
       << Svg(W, H, top.str()) << "<h2>Bytes per link</h2>" << Svg(520, 30 + 18 * row, bars.str())
       << "<h2>Bytes per second per link over time</h2>" << Svg(520, 220, timeline.str())
       << "<h2>Convergence of the Distributed Gauss-Seidel teams</h2><p>Each robot's largest "
          "update per round.</p>"
       << Svg(520, std::max(30, 210 * conv_rows), conv.str())
       << "<details><summary>teams as in report.json</summary><pre>"
       << HtmlEscape(DumpJson(r_now["teams"])) << "</pre></details></body></html>\n";
  if (!html) throw IoError("cannot write " + d.out + "/report.html");
}

}  // namespace rendezvous::cli
