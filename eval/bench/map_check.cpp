// rendezvous_check_map: reads an experiment's map.bt with OctoMap's own OcTree::readBinary and
// checks it against the simulator's ground truth: the true objects the team mapped and the walls
// must be occupied where the map's robots looked, and the free space the robots drove through must
// not be.
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/se3.h"

using namespace rendezvous;

namespace {

const char* kAbout =
    R"(DIR is the output folder of an object experiment (rendezvous run): DIR/map.bt is read with
octomap::OcTree::readBinary, DIR/ground_truth/objects_gt.json and DIR/report.json
(octomap.frame_in_world, else team_frame_in_world of the first of octomap.robots; octomap.robots;
octomap.trajectories, else DIR/robotK.tum; the room size from the ground truth) give where
surfaces are. Only objects observed by a robot of octomap.robots (report.json
objects[].observed_by) count: the map holds those robots' clouds alone.
Prints the fraction of true objects with an occupied voxel inside their box, the fraction
of wall samples (1 m high, every 0.5 m, where the robots' trajectories came within 6 m) with an
occupied voxel within one voxel, and the fraction of the robots' own positions (0.5 m above the
floor) that are occupied. Exits 1 when a fraction is outside its limit (defaults: objects >= 0.8,
walls >= 0.6, free <= 0.02), 2 on bad input. With --robot-maps N it first checks that each of
DIR/robot0 .. robotN-1 holds a map.bt that OcTree::readBinary reads and that has occupied
leaves (the robots' own map_export files), and exits 1 when one does not.
)";

bool OccupiedNear(const octomap::OcTree& tree, const Eigen::Vector3d& p, double radius) {
  const double res = tree.getResolution();
  for (double dx = -radius; dx <= radius + 1e-9; dx += res) {
    for (double dy = -radius; dy <= radius + 1e-9; dy += res) {
      for (double dz = -radius; dz <= radius + 1e-9; dz += res) {
        const octomap::OcTreeNode* n = tree.search(p.x() + dx, p.y() + dy, p.z() + dz);
        if (n && tree.isNodeOccupied(n)) return true;
      }
    }
  }
  return false;
}

Pose3 FrameOf(const Json& report, const std::string& robot) {
  std::string where = "report.json: octomap.frame_in_world";
  const Json* f = JsonFind(JsonField(report, "octomap", "report.json:"), "frame_in_world");
  if (!f) {
    where = "report.json: team_frame_in_world";
    f = &JsonField(JsonField(report, "team_frame_in_world", "report.json:"), robot, where);
    where = JsonPath(where, robot);
  }
  const std::string r_at = JsonPath(where, "rotation_row_major"),
                    t_at = JsonPath(where, "translation");
  const Json& R = JsonArray(JsonField(*f, "rotation_row_major", where), r_at, 9);
  const Json& t = JsonArray(JsonField(*f, "translation", where), t_at, 3);
  Pose3 T;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) T.R(i, j) = JsonNumber(R[3 * i + j], r_at);
    T.t[i] = JsonNumber(t[i], t_at);
  }
  return T;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir;
  double min_objects = 0.8, min_walls = 0.6, max_free = 0.02;
  CLI::App app("", "rendezvous_check_map");
  cli::Describe(
      &app,
      "rendezvous_check_map DIR [--min-objects F] [--min-walls F] [--max-free F] [--robot-maps N]",
      kAbout);
  app.add_option("DIR", dir, "output folder of an object experiment")->required();
  app.add_option("--min-objects", min_objects,
                 "smallest fraction of true objects hit (default 0.8)")
      ->option_text("F")
      ->check(cli::kFinite);
  app.add_option("--min-walls", min_walls, "smallest fraction of wall samples hit (default 0.6)")
      ->option_text("F")
      ->check(cli::kFinite);
  app.add_option("--max-free", max_free,
                 "largest fraction of the robots' positions occupied (default 0.02)")
      ->option_text("F")
      ->check(cli::kFinite);
  int robot_maps = 0;
  app.add_option("--robot-maps", robot_maps,
                 "first check DIR/robot0 .. robotN-1's own map.bt files (default 0)")
      ->option_text("N")
      ->check(CLI::NonNegativeNumber);
  if (const auto code = cli::Parse(app, argc, argv)) return *code;
  try {
    bool robots_ok = true;
    for (int r = 0; r < robot_maps; ++r) {
      const std::string path = dir + "/robot" + std::to_string(r) + "/map.bt";
      octomap::OcTree own(0.1);
      if (!own.readBinary(path)) throw Error(path + ": OcTree::readBinary failed");
      size_t occupied = 0;
      for (auto it = own.begin_leafs(); it != own.end_leafs(); ++it)
        occupied += own.isNodeOccupied(*it);
      std::printf("%s: resolution %.3f m, %zu leaves, %zu occupied\n", path.c_str(),
                  own.getResolution(), own.getNumLeafNodes(), occupied);
      robots_ok = robots_ok && occupied > 0;
    }
    if (!robots_ok) {
      std::fprintf(stderr, "rendezvous_check_map: a robot's map.bt has no occupied leaf\n");
      return 1;
    }
    octomap::OcTree tree(0.1);
    if (!tree.readBinary(dir + "/map.bt")) throw Error(dir + "/map.bt: OcTree::readBinary failed");
    const Json report = ReadJsonFile(dir + "/report.json");
    const Json truth = ReadJsonFile(dir + "/ground_truth/objects_gt.json");
    const std::string truth_file = dir + "/ground_truth/objects_gt.json";
    const Json& octomap = JsonField(report, "octomap", "report.json:");
    const Json& robots = JsonArray(JsonField(octomap, "robots", "report.json: octomap"),
                                   "report.json: octomap.robots");
    if (robots.empty()) throw Error("report.json: octomap.robots is empty");
    auto robot_id = [](const Json& r) {
      return JsonInteger(r, "report.json: octomap.robots", 0, UINT32_MAX);
    };
    // The map is in the team frame of its robots: world -> team.
    const Pose3 T_world_team = FrameOf(report, "robot" + std::to_string(robot_id(robots[0])));
    const Pose3 T_team_world = T_world_team.Inverse();
    const double res = tree.getResolution();
    // Objects: every true object that the team mapped (report.json objects[].truth_object) must
    // have an occupied voxel inside its (slightly grown) box.
    std::set<long> in_map;
    for (const auto& r : robots) in_map.insert(robot_id(r));
    std::set<long> mapped;
    const Json& report_objects =
        JsonArray(JsonField(report, "objects", "report.json:"), "report.json: objects");
    for (size_t i = 0; i < report_objects.size(); ++i) {
      const Json& o = report_objects[i];
      const std::string at = JsonPath("report.json: objects", i);
      const Json* observers = JsonFind(o, "observed_by");
      bool seen = !observers;
      if (!seen) {
        for (const auto& b : JsonArray(*observers, JsonPath(at, "observed_by"))) {
          seen = seen || in_map.count(JsonInteger(b, JsonPath(at, "observed_by")));
        }
      }
      if (seen && JsonNumber(JsonField(o, "position_error_m", at),
                             JsonPath(at, "position_error_m")) < 1.0) {
        mapped.insert(
            JsonInteger(JsonField(o, "truth_object", at), JsonPath(at, "truth_object"), -1));
      }
    }
    int objects = 0, objects_hit = 0;
    const Json& true_objects =
        JsonArray(JsonField(truth, "objects", truth_file + ":"), truth_file + ": objects");
    for (size_t i = 0; i < true_objects.size(); ++i) {
      const Json& o = true_objects[i];
      const std::string at = JsonPath(truth_file + ": objects", i);
      if (!mapped.count(JsonInteger(JsonField(o, "id", at), JsonPath(at, "id")))) continue;
      const std::string p_at = JsonPath(at, "pose.position"), e_at = JsonPath(at, "extent");
      const Json& p =
          JsonArray(JsonField(JsonField(o, "pose", at), "position", JsonPath(at, "pose")), p_at, 3);
      const Json& e = JsonArray(JsonField(o, "extent", at), e_at, 3);
      const Eigen::Vector3d c(JsonNumber(p[0], p_at), JsonNumber(p[1], p_at),
                              JsonNumber(p[2], p_at));
      const double radius = 0.5 * std::max(JsonNumber(e[0], e_at), JsonNumber(e[1], e_at)) + res;
      ++objects;
      objects_hit += OccupiedNear(tree, T_team_world * c, radius);
    }
    // Walls: samples 1 m above the floor along the four walls, where the map knows anything.
    const Json& room = JsonField(truth, "room", truth_file + ":");
    const std::string room_at = truth_file + ": room";
    const double room_x = JsonNumber(JsonField(room, "size_x", room_at), room_at + ".size_x");
    const double room_y = JsonNumber(JsonField(room, "size_y", room_at), room_at + ".size_y");
    int walls = 0, walls_hit = 0;
    auto wall_sample = [&](double x, double y) {
      const Eigen::Vector3d pt = T_team_world * Eigen::Vector3d(x, y, 1.0);
      // Known space next to the wall on the inside: the wall was in view.
      const Eigen::Vector3d inside =
          T_team_world *
          Eigen::Vector3d(std::clamp(x, 0.3, room_x - 0.3), std::clamp(y, 0.3, room_y - 0.3), 1.0);
      const octomap::OcTreeNode* n = tree.search(inside.x(), inside.y(), inside.z());
      if (!n) return;
      ++walls;
      walls_hit += OccupiedNear(tree, pt, 2 * res);
    };
    for (double s = 0.25; s < room_x; s += 0.5) {
      wall_sample(s, 0.0);
      wall_sample(s, room_y);
    }
    for (double s = 0.25; s < room_y; s += 0.5) {
      wall_sample(0.0, s);
      wall_sample(room_x, s);
    }
    // Free space: the robots' positions in the map (TUM files in the map's frame), 0.5 m up.
    int free_samples = 0, free_occupied = 0;
    std::vector<std::string> paths;
    if (const Json* tr = JsonFind(octomap, "trajectories")) {
      const std::string at = "report.json: octomap.trajectories";
      for (const auto& p : JsonArray(*tr, at)) paths.push_back(dir + "/" + JsonString(p, at));
    } else {
      for (const auto& r : robots)
        paths.push_back(dir + "/robot" + std::to_string(robot_id(r)) + ".tum");
    }
    for (const auto& path : paths) {
      FILE* f = std::fopen(path.c_str(), "r");
      if (!f) throw IoError("cannot open " + path);
      char line[512];
      while (std::fgets(line, sizeof(line), f)) {
        double t, x, y, z;
        if (line[0] == '#' || std::sscanf(line, "%lf %lf %lf %lf", &t, &x, &y, &z) != 4) continue;
        const Eigen::Vector3d p =
            T_team_world * (T_world_team * Eigen::Vector3d(x, y, z) + Eigen::Vector3d(0, 0, 0.5));
        const octomap::OcTreeNode* n = tree.search(p.x(), p.y(), p.z());
        ++free_samples;
        free_occupied += n && tree.isNodeOccupied(n);
      }
      std::fclose(f);
    }
    const double fo = objects ? static_cast<double>(objects_hit) / objects : 0.0;
    const double fw = walls ? static_cast<double>(walls_hit) / walls : 0.0;
    const double ff = free_samples ? static_cast<double>(free_occupied) / free_samples : 1.0;
    std::printf("map.bt: resolution %.3f m, %zu leaves\n", res, tree.getNumLeafNodes());
    std::printf("objects occupied: %d/%d (%.3f, limit >= %.2f)\n", objects_hit, objects, fo,
                min_objects);
    std::printf("wall samples occupied: %d/%d (%.3f, limit >= %.2f)\n", walls_hit, walls, fw,
                min_walls);
    std::printf("robot positions occupied: %d/%d (%.3f, limit <= %.2f)\n", free_occupied,
                free_samples, ff, max_free);
    return (fo >= min_objects && fw >= min_walls && ff <= max_free && objects > 0 && walls > 0) ? 0
                                                                                                : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rendezvous_check_map: %s\n", e.what());
    return 2;
  }
}
