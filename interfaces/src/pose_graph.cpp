#include "rendezvous/interfaces/pose_graph.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous {

void RelativePoseFactor::ComputeIsotropicWeights() {
  if (planar) {
    // Planar factor lifted to 3D: only x, y and yaw carry information (Rosen et al. 2D weights).
    const Eigen::Matrix2d omega_t = information.topLeftCorner<2, 2>();
    tau = 2.0 / omega_t.inverse().trace();
    kappa = information(5, 5);
  } else {
    tau = 3.0 / information.topLeftCorner<3, 3>().inverse().trace();
    kappa = 3.0 / (2.0 * information.bottomRightCorner<3, 3>().inverse().trace());
  }
}

Matrix6 LiftPlanarInformation(const Eigen::Matrix3d& info2) {
  constexpr int kPlanarAxes[3] = {0, 1, 5};  // x, y, yaw in the 6D tangent order
  Matrix6 info = Matrix6::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) info(kPlanarAxes[i], kPlanarAxes[j]) = info2(i, j);
  }
  info(2, 2) = 0.5 * (info2(0, 0) + info2(1, 1));
  info(3, 3) = info(4, 4) = info2(2, 2);
  return info;
}

size_t PoseGraph::AddVariable(const Key& key, std::optional<Pose3> estimate) {
  if (index_.count(key)) throw ValueError("duplicate variable " + key.ToString());
  const size_t i = keys_.size();
  keys_.push_back(key);
  estimates_.push_back(estimate.value_or(Pose3()));
  has_estimate_.push_back(estimate.has_value());
  index_.emplace(key, i);
  return i;
}

size_t PoseGraph::EnsureVariable(const Key& key) {
  auto it = index_.find(key);
  return it != index_.end() ? it->second : AddVariable(key);
}

void PoseGraph::AddFactor(const RelativePoseFactor& factor) {
  EnsureVariable(factor.from);
  EnsureVariable(factor.to);
  factors_.push_back(factor);
}

size_t PoseGraph::IndexOf(const Key& key) const {
  auto it = index_.find(key);
  if (it == index_.end()) throw ValueError("no variable " + key.ToString());
  return it->second;
}

bool PoseGraph::AllHaveEstimates() const {
  return std::all_of(has_estimate_.begin(), has_estimate_.end(), [](bool b) { return b; });
}

void PoseGraph::SetEstimate(size_t i, const Pose3& pose) {
  estimates_.at(i) = pose;
  has_estimate_[i] = true;
}

void PoseGraph::SetEstimates(const std::vector<Pose3>& poses) {
  if (poses.size() != keys_.size()) {
    throw ValueError(std::to_string(poses.size()) + " estimates for " +
                     std::to_string(keys_.size()) + " variables");
  }
  estimates_ = poses;
  std::fill(has_estimate_.begin(), has_estimate_.end(), true);
}

bool PoseGraph::IsPlanar() const {
  return !factors_.empty() &&
         std::all_of(factors_.begin(), factors_.end(), [](const auto& f) { return f.planar; });
}

std::vector<uint32_t> PoseGraph::RobotIds() const {
  std::set<uint32_t> ids;
  for (const auto& k : keys_) ids.insert(k.robot_id);
  return {ids.begin(), ids.end()};
}

size_t PoseGraph::NumInterRobotFactors() const {
  return std::count_if(factors_.begin(), factors_.end(),
                       [](const auto& f) { return f.IsInterRobot(); });
}

}  // namespace rendezvous
