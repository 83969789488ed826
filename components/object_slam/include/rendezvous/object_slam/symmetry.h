// Yaw symmetry of an object class: which rotations about the object's z axis map its model onto
// itself. A box-like model looks the same after 180 degrees, a cylinder after any angle, so its
// estimated yaw from one view is only defined up to that group; landmarks and inter-robot
// constraints pick the equivalent rotation nearest to what they expect.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "rendezvous/interfaces/se3.h"

namespace rendezvous::object_slam {

using Matrix3 = Eigen::Matrix3d;

/// Order of the symmetry group about z: 1 (none), 2, 4, ... or 0 for continuous (a cylinder).
struct YawSymmetry {
  int order = 1;
  bool continuous() const { return order == 0; }
};

/// Tests rotations of 180, 90 and 45 degrees (and 30 for continuous) of the model about z:
/// a rotation is a symmetry when the RMS nearest-neighbour distance from the rotated model to
/// the model is below `tolerance_m` (at least twice the model's own nearest-neighbour RMS, so
/// that sampling density does not matter). Continuous when all tested angles pass.
YawSymmetry DetectYawSymmetry(const std::vector<Eigen::Vector3f>& model, double tolerance_m);

/// The rotation R * Rz(k 2 pi / order) (or R * Rz(theta) for continuous symmetry) closest to
/// `target` in the Frobenius norm: the representative of R's equivalence class nearest target.
Matrix3 NearestEquivalent(const Matrix3& R, const Matrix3& target, const YawSymmetry& symmetry);

/// Rotation about z by `angle` radians.
Matrix3 Rz(double angle);

}  // namespace rendezvous::object_slam
