// Two robots without known object models (thesis defence, part 3 "Distributed Object-based SLAM
// with Joint Object Modeling and Mapping"): each robot runs visual odometry on its share of an
// RGB-D sequence, models the object it sees from its own keyframes, and the two models are
// matched object to object to give the inter-robot constraint of the team's pose graph.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/discovery/object_modeler.h"
#include "rendezvous/frontend/dataset_player.h"
#include "rendezvous/frontend/visual_odometry.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/objects/model_alignment.h"
#include "rendezvous/objects/unknown_object_match.h"

namespace rendezvous::object_matching {

using objects::Points;

struct RobotParams {
  frontend::VoParams vo;
  int cloud_stride = 2;      ///< depth pixels used for segmentation, every stride-th in u and v
  double max_depth_m = 4.0;  ///< farther depth is dropped (noise grows as z^2), m
  /// Floor: the near-horizontal plane farthest below the camera in the robot's first frame
  /// (the camera is assumed roughly upright: the floor's normal has a component along the
  /// optical frame's -y), tracked frame to frame through the odometry and refitted locally.
  double floor_min_up = 0.5;         ///< |n . (-y_camera)| at least this for a floor candidate
  double floor_band_m = 0.03;        ///< points closer to the floor than this are floor, m
  double floor_refit_band_m = 0.08;  ///< predicted-floor band the per-frame refit uses, m
  double box_margin_px = 0.0;        ///< grows the detector box on every side, pixels
  discovery::ModelerParams modeler;  ///< voxel size, association of segments to models
  /// Pose-object factors measured by aligning each frame's segment onto the robot's own model
  /// (guided ICP from the odometry's guess); false: the odometry-consistent measurement only.
  bool align_observations = true;
  double observation_sigma_t_m = 0.05;    ///< fallback sigma of a pose-object factor, m
  double observation_sigma_r_rad = 0.05;  ///< fallback sigma of a pose-object factor, rad

  RobotParams();
  bool IsValid(std::string* why) const;
};

/// One robot's run on frames [first, last) of the dataset, in its own odometry frame (its first
/// camera at identity).
struct RobotRun {
  uint32_t robot = 0;
  std::size_t first = 0, last = 0;                       ///< dataset frame range
  std::vector<frontend::FrameResult> odometry;           ///< one per frame of the range
  std::vector<Pose3> T_odom_camera;                      ///< VO estimate per frame of the range
  Eigen::Vector4d floor_odom = Eigen::Vector4d::Zero();  ///< n, d of the floor, odom frame
  discovery::ObjectModeler modeler;
  int object_model = -1;  ///< index into modeler.models() of the object (most voxels)
  /// Camera-frame segment of the object per frame (empty when none), same order as odometry.
  std::vector<Points> segments;
  std::vector<std::string> segment_reasons;  ///< why a frame has no segment
  double vo_ms = 0.0, modeling_ms = 0.0;     ///< wall time

  std::size_t size() const { return last - first; }
  const discovery::ObjectModel* Model() const;
  /// Object model points in the object frame (ObjectModel convention: odom axes, origin at
  /// the first segment's centroid).
  Points ModelPoints() const;
};

/// VO on frames [first, last), floor, object segments from the detector boxes, the model.
/// Throws IoError for unreadable images, ConfigError for invalid params.
RobotRun RunRobot(const frontend::DatasetPlayer& player, uint32_t robot, std::size_t first,
                  std::size_t last, const RobotParams& params);

/// Pose-object observation factors of a robot: Key::Pose(robot, i) -> Key::Object(robot, 0),
/// T_camera_object (the object frame of its model) measured per frame with a segment.
struct ObservationStats {
  int frames = 0, aligned = 0, fallback = 0;
};
std::vector<RelativePoseFactor> ObservationFactors(const RobotRun& run, const RobotParams& params,
                                                   ObservationStats* stats = nullptr);

/// The team's graph: per robot the VO factors (frame -> its reference keyframe) and the
/// pose-object factors; plus one object-object factor Key::Object(0,0) -> Key::Object(1,0)
/// with T_a_b of `match`. Initial estimates: robot 0's odometry, robot 1's odometry moved into
/// robot 0's frame through the objects (T_odom0_odom1 = T_o0_a T_a_b T_o1_b^-1).
PoseGraph BuildTeamGraph(const RobotRun& r0, const RobotRun& r1,
                         const std::vector<RelativePoseFactor>& obs0,
                         const std::vector<RelativePoseFactor>& obs1,
                         const objects::ObjectMatchSummary& match);

// The match itself lives in components/objects (rendezvous/objects/unknown_object_match.h).
using objects::BoxSurface;
using objects::Hypothesis;
using objects::MatchUpright;
using objects::MatchVerified;
using objects::Scene;
using objects::SceneParams;
using objects::ScoreAt;
using objects::UprightMatch;
using objects::UprightMatchParams;
using objects::VerifiedMatch;
using objects::VerifiedMatchParams;

/// The scene of `run` around its object model (objects::BuildScene on its frames' depth).
Scene SceneCloud(const frontend::DatasetPlayer& player, const RobotRun& run,
                 const RobotParams& robot_params, const SceneParams& params = {});

/// A floor patch of `run`'s frame `i` (camera-frame points on the floor plane within
/// `radius_m` of the object's footprint), in the odom frame.
Points FloorPatch(const frontend::DatasetPlayer& player, const RobotRun& run, std::size_t i,
                  const RobotParams& params, double radius_m);

}  // namespace rendezvous::object_matching
