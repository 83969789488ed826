#include "rendezvous/idl/common_conversions.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::idl {

void PutPose(const Pose3& T, msg::dds_::Pose_* out) {
  const Eigen::Quaterniond q(T.R);
  out->position({T.t.x(), T.t.y(), T.t.z()});
  out->quaternion({q.x(), q.y(), q.z(), q.w()});
}

Pose3 CheckedPose(const msg::dds_::Pose_& p, const std::string& where) {
  for (double v : p.position()) {
    if (!std::isfinite(v)) throw Error(where + ".position: non-finite value");
  }
  const auto& q = p.quaternion();
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (!std::isfinite(quat.norm()) || std::abs(quat.norm() - 1.0) > 1e-6) {
    throw Error(where + ".quaternion: norm " + std::to_string(quat.norm()) + " is not 1");
  }
  return Pose3::FromQuaternion(quat,
                               Eigen::Vector3d(p.position()[0], p.position()[1], p.position()[2]));
}

void PutUpperTriangle(const Matrix6& m, std::array<double, 21>* out) {
  size_t k = 0;
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) (*out)[k++] = m(i, j);
  }
}

Matrix6 CheckedUpperTriangle(const std::array<double, 21>& a, const std::string& where,
                             bool require_positive_definite) {
  Matrix6 m;
  size_t k = 0;
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) {
      if (!std::isfinite(a[k])) throw Error(where + ": non-finite value");
      m(i, j) = m(j, i) = a[k++];
    }
  }
  if (require_positive_definite && Eigen::LLT<Matrix6>(m).info() != Eigen::Success) {
    throw Error(where + ": not positive definite");
  }
  return m;
}

}  // namespace rendezvous::idl
