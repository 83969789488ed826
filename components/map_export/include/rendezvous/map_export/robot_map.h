// One robot's exportable map, kept during the mission: its own clouds (voxel-filtered, per
// keyframe) at its current pose estimate, and its object map (own objects plus the lists it
// received, joined by the inter-robot object constraints). Plain structs in, files out; no DDS.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/map_export/object_map.h"
#include "rendezvous/map_export/octomap_builder.h"

namespace rendezvous::map_export {

/// The `map_export` YAML section's map part.
struct RobotMapParams {
  double resolution_m = 0.1;  ///< OctoMap leaf edge and voxel filter of the stored clouds, m, > 0
  double max_range_m =
      6.0;  ///< rays longer than this add free space up to here only; 0 = no limit, m
  /// Stored points per keyframe after the voxel filter (bounds memory: a 64 x 48 depth image
  /// keeps a few hundred at 0.1 m); more are dropped, evenly. >= 1.
  int max_points_per_keyframe = 5000;

  bool IsValid(std::string* why) const;
  /// Keys as the field names; throws ConfigError naming the field.
  static RobotMapParams FromParams(const ParamNode& node);
  /// The OctoMap model these params give (OctoMap's probabilities, discretized rays).
  OctomapParams Octomap() const;
};

/// An object as a robot's mapper holds it, in that robot's odometry frame.
struct ObjectEstimate {
  Key id = Key::Object(0, 0);  ///< {owner, index}, kind kObject
  uint32_t class_id = 0;       ///< index into the catalogue's classes
  Pose3 T_odom_object;
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();
  Matrix6 covariance = Matrix6::Zero();  ///< of T_odom_object, tangent order x y z rx ry rz
};

/// The team optimizer's result for this robot after one team run.
struct TeamEstimate {
  uint32_t run = 0;
  std::vector<uint32_t> team;            ///< ascending; the frame is team[0]'s first keyframe
  std::map<Key, Pose3> T_team_variable;  ///< this robot's keyframes and objects, team frame
};

/// Which frame the map is in.
struct MapFrame {
  bool team = false;  ///< false: the robot's own odometry frame (no team run yet)
  uint32_t run = 0;
  std::vector<uint32_t> members;  ///< the team of that run (empty for the odometry frame)
  uint32_t anchor = 0;            ///< team[0], or the robot itself
};

struct RobotMapStats {
  std::size_t keyframes_posed = 0;  ///< own keyframes with an estimate
  std::size_t keyframes_team = 0;   ///< of those, estimated by the last team run
  std::size_t clouds = 0;           ///< clouds stored
  std::size_t clouds_waiting = 0;   ///< of those, without a pose yet (left out of the map)
  std::size_t points_stored = 0;    ///< after the voxel filter
  std::size_t own_objects = 0;
  std::size_t received_objects = 0;  ///< in the lists of other robots, latest list each
  std::size_t unplaced_objects = 0;  ///< received, of robots without a constraint to us: left out
};

/// What Write() wrote.
struct ExportResult {
  std::vector<std::string> files;
  OctomapStats octomap;
  std::size_t objects = 0;
};

/// Not thread-safe. Every setter replaces what the previous call of the same setter gave (the
/// latest snapshot wins); bad input throws rendezvous::Error naming the input and the field, and
/// leaves the map as it was.
class RobotMap {
 public:
  /// `class_names`: the catalogue's classes by id. Throws ConfigError for invalid params.
  RobotMap(uint32_t robot, std::vector<std::string> class_names, const RobotMapParams& params = {});

  /// The camera's pose on the robot (rt/rendezvous/camera_info); clouds are kept until it arrives.
  void SetCameraExtrinsics(const Pose3& T_robot_camera);
  /// One keyframe's cloud in the camera frame; stored voxel-filtered. Throws for a non-finite
  /// point (naming the keyframe and the point) and for a second cloud of the same keyframe.
  void AddCloud(uint64_t keyframe, double stamp_s,
                const std::vector<Eigen::Vector3f>& points_camera);
  /// The mapper's graph: own keyframes and objects at odometry-frame estimates, and the
  /// inter-robot constraints. Other robots' variables are only endpoints (their estimates are
  /// ignored).
  void SetLocalGraph(const PoseGraph& graph);
  /// Throws for a variable that is not this robot's or a team that does not hold this robot.
  void SetTeamEstimate(const TeamEstimate& estimate);
  /// The mapper's own object list. Throws for another robot's id or an unknown class.
  void SetOwnObjects(const std::vector<ObjectEstimate>& objects);
  /// The latest list of robot `from` (through the radio). Throws for `from` == this robot, an
  /// id of another robot than `from` or an unknown class.
  void SetReceivedObjects(uint32_t from, const std::vector<ObjectEstimate>& objects);

  /// Keyframe poses T_map_robot: the team estimate where it has the keyframe; newer keyframes
  /// carried by odometry from the last team-estimated one (T_team_j inv(T_odom_j) T_odom_k);
  /// without a team estimate the odometry frame.
  std::map<uint64_t, Pose3> KeyframePoses() const;
  /// The object map in the map frame: groups of objects joined by object-object constraints are
  /// one object (id: the smallest key, position: mean of its members, orientation: an own
  /// member's if any). Received objects are placed through the constraints between their
  /// robot's objects and ours: T_map_odomj is the rigid fit of the paired objects' positions
  /// from three pairs on (symmetric objects' orientations are arbitrary), else the chain
  /// T_map_a T_a_b inv(T_odomj_b) averaged over the pairs.
  std::vector<MapObject> Objects() const;
  /// Rebuilds the OctoMap from the stored clouds at KeyframePoses().
  OctomapBuilder BuildOctomap() const;
  /// Writes `dir`/map.bt, objects.json, objects.ply and map_trajectory.tum (own keyframes,
  /// stamps of their clouds). Throws IoError naming the file.
  ExportResult Write(const std::string& dir) const;

  MapFrame Frame() const;
  RobotMapStats Stats() const;
  uint32_t robot() const { return robot_; }
  const RobotMapParams& params() const { return params_; }

 private:
  struct Cloud {
    double stamp_s = 0.0;
    std::vector<Eigen::Vector3f> points;  // camera frame, voxel-filtered
  };
  // Map-frame pose of an own variable whose odometry-frame estimate is `T_odom`.
  Pose3 OwnToMap(const Key& key, const Pose3& T_odom) const;
  void CheckObjects(const std::vector<ObjectEstimate>& objects, uint32_t owner,
                    const std::string& what) const;

  uint32_t robot_;
  std::vector<std::string> class_names_;
  RobotMapParams params_;
  std::optional<Pose3> T_robot_camera_;
  std::map<uint64_t, Cloud> clouds_;
  std::map<Key, Pose3> T_odom_own_;              // own keyframes and objects, from the local graph
  std::vector<RelativePoseFactor> constraints_;  // object-object, between robots
  std::optional<TeamEstimate> team_;
  std::vector<ObjectEstimate> own_objects_;
  std::map<uint32_t, std::vector<ObjectEstimate>> received_;
};

}  // namespace rendezvous::map_export
