// Position-only object landmarks from per-frame box observations at given camera poses:
// nearest-landmark association per class in the world frame, position = mean of the per-frame
// centroids with its covariance, extent from the pooled points. No graph and no orientation:
// for objects without known models (TUM fr3/cabinet); object_slam::LandmarkMapper is the
// robot's mapper (6-DoF landmarks of catalogue classes, pose-object factors, optimisation).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include "rendezvous/frontend/backprojection.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::frontend {

struct CentroidLandmarkParams {
  /// An observation joins the nearest landmark of its class whose mean is closer than this
  /// (world frame), else starts a new landmark, m.
  double association_distance_m = 1.0;
  int min_observations = 3;  ///< landmarks seen fewer times are not Confirmed()
  /// Floor of the position standard deviation added to the covariance of the mean (the
  /// per-frame centroids share the pose errors, so they are not independent), m.
  double position_sigma_floor_m = 0.02;
  /// Position standard deviation of a landmark seen once (no scatter to measure), m.
  double single_observation_sigma_m = 0.5;
  double extent_quantile = 0.02;   ///< extent quantiles of the pooled world points, [0, 0.5)
  std::size_t max_points = 50000;  ///< world points pooled per landmark for its extent

  bool IsValid(std::string* why) const;
};

struct CentroidLandmark {
  std::size_t index = 0;  ///< 0-based, in creation order
  std::string class_name;
  /// Mean of the per-frame centroids, world frame, m.
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();
  /// Sample covariance of the per-frame centroids (n - 1 denominator; zero when n = 1), m^2.
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  /// Covariance of position_world: scatter / n + floor^2 I (single_observation_sigma^2 I when
  /// n = 1), m^2.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  /// Quantile range of the pooled world points along the world axes, m.
  Eigen::Vector3d extent_world_m = Eigen::Vector3d::Zero();
  double mean_score = 0.0;
  std::vector<std::size_t> frames;               ///< frames that observed it
  std::vector<Eigen::Vector3d> centroids_world;  ///< per observation, same order as frames
};

/// Builds object landmarks from observations and camera poses. Not thread-safe.
class CentroidLandmarkMap {
 public:
  /// Throws ConfigError naming the field for invalid params.
  explicit CentroidLandmarkMap(const CentroidLandmarkParams& params = {});

  /// Adds one observation made from T_world_camera; returns the index of its landmark.
  std::size_t Add(std::size_t frame, const Pose3& T_world_camera, const BoxPoints& observation);

  const std::vector<CentroidLandmark>& landmarks() const { return landmarks_; }
  /// Landmarks with at least min_observations observations.
  std::vector<CentroidLandmark> Confirmed() const;

 private:
  void Update(CentroidLandmark* landmark, std::vector<Eigen::Vector3d>* points) const;

  CentroidLandmarkParams params_;
  std::vector<CentroidLandmark> landmarks_;
  std::vector<std::vector<Eigen::Vector3d>> points_world_;  // per landmark, pooled
  std::vector<double> score_sum_;
  std::vector<std::size_t> points_seen_;
  std::mt19937_64 rng_{0x5eed};
};

}  // namespace rendezvous::frontend
