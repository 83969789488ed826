#include "rendezvous/object_slam/symmetry.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace rendezvous::object_slam {
namespace {

// RMS distance from each rotated model point to its nearest model point (brute force: class
// models have a few hundred points and this runs once per class).
double RotatedRms(const std::vector<Eigen::Vector3f>& model, double angle) {
  const Eigen::Matrix3f R = Rz(angle).cast<float>();
  double sum = 0.0;
  for (const auto& p : model) {
    const Eigen::Vector3f q = R * p;
    float best = std::numeric_limits<float>::max();
    for (const auto& m : model) best = std::min(best, (q - m).squaredNorm());
    sum += best;
  }
  return std::sqrt(sum / static_cast<double>(model.size()));
}

}  // namespace

Matrix3 Rz(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

YawSymmetry DetectYawSymmetry(const std::vector<Eigen::Vector3f>& model, double tolerance_m) {
  YawSymmetry s;
  if (model.size() < 3) return s;
  // Random surface samples never coincide after a rotation: compare with the model's own
  // sampling density (RMS distance of each point to its nearest other point).
  double self = 0.0;
  for (size_t i = 0; i < model.size(); ++i) {
    float best = std::numeric_limits<float>::max();
    for (size_t j = 0; j < model.size(); ++j) {
      if (i != j) best = std::min(best, (model[i] - model[j]).squaredNorm());
    }
    self += best;
  }
  tolerance_m = std::max(tolerance_m, 2.0 * std::sqrt(self / static_cast<double>(model.size())));
  const bool half = RotatedRms(model, M_PI) < tolerance_m;
  const bool quarter = RotatedRms(model, M_PI / 2) < tolerance_m;
  const bool eighth = RotatedRms(model, M_PI / 4) < tolerance_m;
  const bool twelfth = RotatedRms(model, M_PI / 6) < tolerance_m;
  if (eighth && twelfth && quarter && half) {
    s.order = 0;
  } else if (quarter) {
    s.order = 4;
  } else if (half) {
    s.order = 2;
  }
  return s;
}

Matrix3 NearestEquivalent(const Matrix3& R, const Matrix3& target, const YawSymmetry& symmetry) {
  if (symmetry.continuous()) {
    // Maximise trace(target^T R Rz(theta)) = a cos(theta) + b sin(theta) with M = target^T R:
    // a = M00 + M11, b = M01 - M10 (trace of M Rz(theta)).
    const Matrix3 M = target.transpose() * R;
    const double a = M(0, 0) + M(1, 1);
    const double b = M(0, 1) - M(1, 0);
    return R * Rz(std::atan2(b, a));
  }
  Matrix3 best = R;
  double best_dist = (R - target).squaredNorm();
  for (int k = 1; k < symmetry.order; ++k) {
    const Matrix3 c = R * Rz(2.0 * M_PI * k / symmetry.order);
    const double d = (c - target).squaredNorm();
    if (d < best_dist) {
      best_dist = d;
      best = c;
    }
  }
  return best;
}

}  // namespace rendezvous::object_slam
