// The team's factor graph: pose and object variables with estimates, and relative-pose factors.
#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "rendezvous/interfaces/keys.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous {

/// Relative pose measurement between two variables.
/// Frame convention: T_from_to is the pose of `to` expressed in the frame of `from`, i.e. the
/// measurement of T_world_from^-1 * T_world_to (g2o's EDGE_SE3:QUAT convention).
/// `information` is the 6x6 inverse covariance in tangent order (x y z rx ry rz).
struct RelativePoseFactor {
  Key from;
  Key to;
  Pose3 T_from_to;
  Matrix6 information = Matrix6::Identity();

  /// Isotropic weights of the SE-Sync / Distributed Gauss-Seidel objective (Rosen et al.
  /// IJRR 2019, Eq. 11-12; data README): tau = 3 / tr(Omega_t^-1), kappa = 3 / (2 tr(Omega_R^-1))
  /// for 3D, tau = 2 / tr(Omega_t^-1), kappa = Omega_theta for planar factors.
  double tau = 1.0;
  double kappa = 1.0;
  bool planar = false;  ///< came from a 2D file (EDGE_SE2), lifted to 3D

  /// Sets tau and kappa from `information` (and `planar`).
  void ComputeIsotropicWeights();
  bool IsInterRobot() const { return from.robot_id != to.robot_id; }
};

/// The information of a planar measurement (order x y theta) lifted to 3D (tangent order x y z rx
/// ry rz), as the g2o reader lifts EDGE_SE2: a 2D measurement says nothing about z, roll and
/// pitch, so they get the stiffness of the observed directions (the mean x/y information for z,
/// the yaw information for roll and pitch). A 3D solver then keeps the graph planar without the
/// ill-conditioning a huge constant would cause; the planar isotropic weights ignore them.
Matrix6 LiftPlanarInformation(const Eigen::Matrix3d& info_xy_theta);

/// Variables (with optional initial estimates) and factors of a pose graph. Keeps insertion
/// order; lookup by key is O(1).
class PoseGraph {
 public:
  /// Adds a variable; returns its dense index. Throws ValueError on a duplicate key.
  size_t AddVariable(const Key& key, std::optional<Pose3> estimate = std::nullopt);
  /// Adds a variable if it is missing; returns its dense index.
  size_t EnsureVariable(const Key& key);
  void AddFactor(const RelativePoseFactor& factor);

  size_t NumVariables() const { return keys_.size(); }
  size_t NumFactors() const { return factors_.size(); }
  bool HasVariable(const Key& key) const { return index_.count(key) != 0; }
  /// Dense index of a key; throws ValueError when absent.
  size_t IndexOf(const Key& key) const;
  const Key& KeyAt(size_t i) const { return keys_[i]; }
  const std::vector<Key>& keys() const { return keys_; }

  bool HasEstimate(size_t i) const { return has_estimate_[i]; }
  bool AllHaveEstimates() const;
  const Pose3& Estimate(size_t i) const { return estimates_[i]; }
  void SetEstimate(size_t i, const Pose3& pose);
  const std::vector<Pose3>& estimates() const { return estimates_; }
  void SetEstimates(const std::vector<Pose3>& poses);

  const std::vector<RelativePoseFactor>& factors() const { return factors_; }
  std::vector<RelativePoseFactor>& mutable_factors() { return factors_; }

  /// True when every factor came from a 2D file.
  bool IsPlanar() const;
  /// Robot ids that own at least one variable, sorted.
  std::vector<uint32_t> RobotIds() const;
  size_t NumInterRobotFactors() const;

 private:
  std::vector<Key> keys_;
  std::vector<Pose3> estimates_;
  std::vector<bool> has_estimate_;
  std::unordered_map<Key, size_t, KeyHash> index_;
  std::vector<RelativePoseFactor> factors_;
};

}  // namespace rendezvous
