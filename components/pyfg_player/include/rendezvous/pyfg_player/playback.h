// What one robot's sensors report when a PyFG log (MR.CLAM) is played back: keyframes with
// odometry and point-landmark observations, on the log's own clock. Ground truth (VERTEX_SE2,
// VERTEX_XY) never enters a playback: it feeds the radio channel and the evaluation alone.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pyfg_io.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::pyfg_player {

struct PlayerParams {
  /// `dataset`: the .pyfg file, or a folder holding one (FindPyfgFile); required.
  std::string dataset;
  /// `strip_ids`: publish observations without the landmark's id (the mapper associates).
  bool strip_ids = false;
  /// `expect_readers`: readers of the keyframes and detections (the mapper) before the first tick.
  int expect_readers = 1;

  bool IsValid(std::string* why) const;
  /// Reads the fields above by name; errors name the field.
  static PlayerParams FromParams(const ParamNode& node);
};

/// A point landmark seen from a keyframe: class `landmark`, its position in the robot frame.
struct PlayedObservation {
  std::string label;  ///< the landmark's id ("8" for L8), empty with strip_ids
  Eigen::Vector2d t_robot_landmark = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  ///< m^2
};

struct PlayedKeyframe {
  double t_s = 0.0;      ///< clock time: the pose's timestamp minus the log's first timestamp
  Pose3 T_prev_this;     ///< odometry, lifted to 3D (rotation about z); identity at keyframe 0
  Matrix6 information =  ///< of T_prev_this (LiftPlanarInformation); zero at keyframe 0
      Matrix6::Zero();
  std::vector<PlayedObservation> observations;
};

/// The class name of every observation a player publishes.
inline constexpr const char* kLandmarkClass = "landmark";

/// Robot `robot`'s keyframes (one per pose of the log, in order). Throws ConfigError when the
/// log has no such robot.
std::vector<PlayedKeyframe> MakePlayback(const PyfgDataset& dataset, uint32_t robot,
                                         bool strip_ids);

}  // namespace rendezvous::pyfg_player
