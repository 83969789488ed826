// Conversions between the geometry types and the common IDL fields (Pose_, upper-triangular
// 6x6 matrices), shared by every component that talks DDS. Include only from DDS .cpp files.
// The checked readers throw rendezvous::Error naming `where` and the bad field, for samples
// from other processes.
#pragma once

#include <rendezvous/msg/common.h>

#include <array>
#include <string>

#include "rendezvous/interfaces/se3.h"

namespace rendezvous::idl {

void PutPose(const Pose3& T, msg::dds_::Pose_* out);
/// Non-finite positions and quaternions whose norm is not 1 (within 1e-6) are errors.
Pose3 CheckedPose(const msg::dds_::Pose_& p, const std::string& where);

/// Upper triangle, row-major (order x y z rx ry rz, as g2o).
void PutUpperTriangle(const Matrix6& m, std::array<double, 21>* out);
/// Non-finite entries are errors; so is a matrix that is not positive definite when
/// `require_positive_definite`.
Matrix6 CheckedUpperTriangle(const std::array<double, 21>& a, const std::string& where,
                             bool require_positive_definite);

}  // namespace rendezvous::idl
