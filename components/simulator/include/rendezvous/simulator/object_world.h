// The default world of the object pipeline: a walled room with furniture, robots on lawnmower
// paths that meet at a central hub a few times, noisy odometry, a ray-cast depth camera and an
// object detector. Everything is a pure function of ObjectWorldParams (including the seed).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pixel_box.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/interfaces/se3.h"
#include "rendezvous/simulator/object_models.h"

namespace rendezvous::simulator {

/// Depth camera on each robot, looking along the robot's heading: what MakeObjectWorld turns
/// into ObjectWorld::camera (the intrinsics and T_robot_camera), and the sensor's range and noise.
struct CameraParams {
  int width = 64;                ///< rays per image row (pixels)
  int height = 48;               ///< rays per image column (pixels)
  double hfov_rad = 1.2;         ///< horizontal field of view; square pixels set the vertical one
  double min_range_m = 0.2;      ///< nearer surfaces give no return
  double max_range_m = 6.0;      ///< farther surfaces give no return
  double range_sigma_m = 0.01;   ///< Gaussian noise along each ray, metres
  double height_m = 0.5;         ///< above the floor
  double pitch_down_rad = 0.15;  ///< tilt towards the floor
};

/// Object detector run on every keyframe.
struct DetectorParams {
  double miss_probability = 0.1;      ///< chance that a visible object is not reported
  double false_positive_rate = 0.05;  ///< chance per keyframe of one spurious detection
  int min_points = 15;                ///< rays that must hit an object for it to be visible
};

struct ObjectWorldParams {
  uint64_t seed = 1;                  ///< the world is a pure function of these params
  int num_robots = 4;                 ///< each owns one cell of a near-square grid over the room
  double room_x_m = 20.0;             ///< room size along x, metres (walls at 0 and room_x_m)
  double room_y_m = 20.0;             ///< room size along y, metres
  double wall_height_m = 3.0;         ///< no ceiling: rays above the walls give no return
  double corridor_width_m = 4.0;      ///< free band between robots' cells; above comm_range_m,
                                      ///< robots only meet when they visit the hub
  double wall_margin_m = 1.0;         ///< distance of the outer lanes from the walls
  double lane_spacing_m = 2.5;        ///< largest spacing between lawnmower lanes
  int hub_visits = 2;                 ///< trips per robot to the hub (the cell corner nearest
                                      ///< the room's centre), each a rendezvous
  double hub_offset_m = 0.75;         ///< each robot stops this far from the hub per axis
  double keyframe_spacing_m = 0.5;    ///< largest distance between keyframes
  double keyframe_turn_rad = 0.5;     ///< largest heading change between keyframes (turns in place)
  double keyframe_period_s = 1.0;     ///< time between keyframes; every robot starts at t = 0
  double translation_sigma_m = 0.02;  ///< odometry noise per keyframe and axis, metres
  double rotation_sigma_rad = 0.005;  ///< odometry noise per keyframe and axis, radians
  int objects_per_class = 3;          ///< instances of each class
  double object_clearance_m = 0.3;    ///< free space between objects' footprints and paths
  std::vector<ObjectClassSpec> classes = BuiltinObjectClasses();
  int model_points = 500;     ///< surface samples per class model
  double comm_range_m = 3.0;  ///< robots closer than this can talk (rendezvous)
  CameraParams camera;
  DetectorParams detector;

  bool IsValid(std::string* why) const;
  /// Reads the simulator section: the fields above by name, `camera` and `detector` as
  /// sub-sections, `classes` as a list of {name} (a catalogue class) or {name, shape, size_x,
  /// size_y, size_z} (one primitive). Throws ConfigError naming the file, line and field.
  static ObjectWorldParams FromParams(const ParamNode& node);
};

struct Detection {
  uint32_t class_id = 0;  ///< index into ObjectWorld::classes
  double score = 0.0;     ///< true objects in [0.6, 1], false positives in [0.3, 0.7]
  PixelBox box;           ///< pixels of the rays that hit the object (or a random box)
  Eigen::Vector3d centroid_camera = Eigen::Vector3d::Zero();  ///< mean of the box's points
  int num_points = 0;      ///< cloud points on the object (false positive: in the box)
  int64_t object_id = -1;  ///< ground truth for evaluation only; -1 for false positives
};

struct Keyframe {
  double stamp_s = 0.0;
  /// Noisy odometry: this keyframe's pose in the previous one's frame (T_prev_this), with its
  /// information (tangent order x y z rx ry rz). Identity and zero information at k = 0.
  Pose3 T_prev_this;
  Matrix6 information = Matrix6::Zero();
  std::vector<Eigen::Vector3f> points;  ///< camera frame, metres
  std::vector<uint16_t> labels;         ///< per point: 0 floor or wall, k + 1 object k
  std::vector<Detection> detections;
};

struct RobotRun {
  uint32_t robot_id = 0;
  std::vector<Pose3> T_world_robot;  ///< ground truth per keyframe (robot on the floor, x ahead)
  std::vector<Keyframe> keyframes;
};

struct ObjectInstance {
  uint32_t id = 0;
  uint32_t class_id = 0;
  Pose3 T_world_object;  ///< object frame as in ObjectClass (bounding-box centre, z up)
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
};

/// Robots a < b can talk during [start_s, end_s).
struct RendezvousWindow {
  uint32_t robot_a = 0, robot_b = 0;
  double start_s = 0.0, end_s = 0.0;
};

struct ObjectWorld {
  ObjectWorldParams params;
  std::vector<ObjectClass> classes;
  std::vector<ObjectInstance> objects;
  std::vector<RobotRun> robots;
  /// The depth camera, the same on every robot, as a front-end publishes it
  /// (rt/rendezvous/camera_info): pinhole without distortion, cx = width / 2, cy = height / 2,
  /// T_robot_camera from CameraParams, frame_id empty. The depth image's pixel (i, j) covers
  /// [i, i + 1) x [j, j + 1) in image coordinates: its ray is camera.Ray(i + 0.5, j + 0.5).
  CameraInfo camera;
  std::vector<RendezvousWindow> rendezvous;  ///< RendezvousSchedule(*this, params.comm_range_m)
};

/// Generates the world. Throws ConfigError naming the invalid field, also when the objects do
/// not fit beside the robots' paths.
ObjectWorld MakeObjectWorld(const ObjectWorldParams& params);

/// Time windows in which two robots are within `range_m` (keyframes at the fixed period; a
/// robot that has finished stays at its last pose). Sorted by start, then robots.
std::vector<RendezvousWindow> RendezvousSchedule(const ObjectWorld& world, double range_m);

/// The run's odometry as factors Key::Pose(r, k - 1) -> Key::Pose(r, k).
std::vector<RelativePoseFactor> OdometryFactors(const RobotRun& run);

}  // namespace rendezvous::simulator
