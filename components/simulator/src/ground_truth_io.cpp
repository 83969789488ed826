#include "rendezvous/simulator/ground_truth_io.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/trajectory_io.h"

namespace rendezvous::simulator {

namespace {

Json Array(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

void WriteRunTum(const RobotRun& run, double period_s, const std::string& path) {
  Trajectory trajectory;
  for (size_t k = 0; k < run.T_world_robot.size(); ++k) {
    trajectory.push_back({k * period_s, run.T_world_robot[k]});
  }
  WriteTum(path, trajectory);
}

}  // namespace

void WriteGroundTruth(const ObjectWorld& world, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create " + dir + ": " + ec.message());
  const std::filesystem::path base(dir);
  for (const RobotRun& run : world.robots) {
    WriteRunTum(run, world.params.keyframe_period_s,
                (base / ("robot" + std::to_string(run.robot_id) + "_gt.tum")).string());
  }

  Json objects = Json::array();
  for (const ObjectInstance& o : world.objects) {
    const Eigen::Quaterniond q = o.T_world_object.Quaternion();
    Json j;
    j["id"] = o.id;
    j["class"] = world.classes[o.class_id].name;
    j["pose"]["position"] = Array(o.T_world_object.t);
    j["pose"]["quaternion_xyzw"] = Array(Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()));
    j["extent"] = Array(o.extent);
    objects.push_back(std::move(j));
  }
  Json doc;
  doc["objects"] = std::move(objects);
  // The room: walls at x = 0 and size_x, y = 0 and size_y, from the floor to wall_height.
  doc["room"]["size_x"] = world.params.room_x_m;
  doc["room"]["size_y"] = world.params.room_y_m;
  doc["room"]["wall_height"] = world.params.wall_height_m;
  WriteJsonFile(doc, (base / "objects_gt.json").string());

  Json windows = Json::array();
  for (const RendezvousWindow& w : world.rendezvous) {
    Json j;
    j["robot_a"] = w.robot_a;
    j["robot_b"] = w.robot_b;
    j["start_s"] = w.start_s;
    j["end_s"] = w.end_s;
    windows.push_back(std::move(j));
  }
  Json schedule;
  schedule["comm_range_m"] = world.params.comm_range_m;
  schedule["windows"] = std::move(windows);
  WriteJsonFile(schedule, (base / "rendezvous_gt.json").string());
}

}  // namespace rendezvous::simulator
