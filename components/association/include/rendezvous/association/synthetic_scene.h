// Synthetic ambiguous scenes for the tests and the benchmark: a robot circling a cluster of
// objects (several of one class close together) with noisy odometry, and a simulated detector
// with misses, false positives and class confusion; plus the metrics against the truth.
#pragma once

#include <cstdint>
#include <vector>

#include "rendezvous/association/semantic_slam.h"

namespace rendezvous::association::synthetic {

struct SceneParams {
  int keyframes = 80;            ///< along one lap of the circle
  double circle_radius_m = 8.0;  ///< the robot's path around the objects' cluster
  int num_classes = 3;
  /// Objects: `pairs` pairs of one class `pair_separation_m` apart, and `singles` others,
  /// all within `cluster_radius_m` of the circle's centre.
  int pairs = 2;
  double pair_separation_m = 0.7;
  int singles = 2;
  double cluster_radius_m = 2.5;
  double object_size_m = 0.5;
  double odometry_sigma_t_m = 0.03;     ///< per keyframe, x and y
  double odometry_sigma_r_rad = 0.01;   ///< per keyframe, yaw
  double detection_probability = 0.85;  ///< of a visible object
  double class_correct = 0.9;           ///< a detection has the true class
  double false_positives = 0.3;         ///< per keyframe (Poisson mean)
  double box_sigma_fraction = 0.05;     ///< box-centre noise, fraction of the box size
  double depth_sigma_fraction = 0.05;   ///< depth noise, fraction of the depth
  uint32_t seed = 1;
};

struct Object {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  int class_id = 0;
};

struct Keyframe {
  Pose3 T_world_robot;  ///< the truth
  Pose3 T_prev_this;    ///< noisy odometry from the previous keyframe
  Matrix6 information = Matrix6::Identity();
  std::vector<Detection> detections;
  std::vector<int> truth;  ///< per detection: the object, or -1 for a false positive
};

struct Scene {
  CameraInfo camera;
  DetectorModel model;  ///< the detector's confusion, as the estimator knows it
  std::vector<Object> objects;
  std::vector<Keyframe> keyframes;
};

Scene MakeScene(const SceneParams& params);

/// Feeds the scene keyframe by keyframe, Solve(window) after every `solve_every` keyframes and
/// Solve() at the end.
SemanticSlamResults RunScene(const Scene& scene, const SemanticSlamParams& params,
                             int solve_every = 10, size_t window = 20);

struct Metrics {
  int true_landmarks = 0;
  int estimated_landmarks = 0;   ///< with at least min_detections most-likely detections
  int landmark_count_error = 0;  ///< |estimated - true|
  int matched = 0;               ///< one-to-one matches within max_match_m
  double position_rmse_m = 0.0;  ///< over the matched landmarks
  double ate_m = 0.0;            ///< RMSE of keyframe positions (the world frames coincide)
  /// Of the true detections, those whose most likely landmark is matched to their object.
  double association_accuracy = 0.0;
  /// Of the true detections, those whose most likely association is no landmark (EM's
  /// new/clutter column): a part of what association_accuracy misses.
  double true_as_clutter = 0.0;
  /// Of the false positives, those on no matched landmark.
  double false_positive_rejection = 0.0;
};

/// One-to-one match (SolveAssignment on distances, gated at max_match_m) of the estimated
/// landmarks with at least min_detections detections to the objects, and the metrics above.
Metrics Evaluate(const Scene& scene, const SemanticSlamResults& results, int min_detections = 3,
                 double max_match_m = 1.5);

}  // namespace rendezvous::association::synthetic
