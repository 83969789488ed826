#include <Eigen/SVD>
#include <stdexcept>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::eval {

std::string ToString(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone:
      return "none";
    case Alignment::kSe3:
      return "se3";
    case Alignment::kSim3:
      return "sim3";
  }
  return "unknown";
}

Alignment AlignmentFromString(const std::string& text, const std::string& field) {
  if (text == "none") return Alignment::kNone;
  if (text == "se3") return Alignment::kSe3;
  if (text == "sim3") return Alignment::kSim3;
  throw ConfigError(field, "unknown alignment '" + text + "' (expected none, se3 or sim3)");
}

// Umeyama, PAMI 1991, with x = from, y = to and m = 3.
Sim3 UmeyamaAlignment(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to, bool with_scale) {
  if (from.cols() != to.cols()) {
    throw std::invalid_argument("UmeyamaAlignment: point sets differ in size");
  }
  const Eigen::Index n = from.cols();
  if (n < 3) {
    throw Error("Umeyama alignment needs at least 3 point pairs, got " + std::to_string(n));
  }
  const Eigen::Vector3d mu_x = from.rowwise().mean();  // Eq. 34
  const Eigen::Vector3d mu_y = to.rowwise().mean();    // Eq. 35
  const Eigen::Matrix3Xd x = from.colwise() - mu_x;
  const Eigen::Matrix3Xd y = to.colwise() - mu_y;
  const double sigma2_x = x.squaredNorm() / n;             // Eq. 36
  const Eigen::Matrix3d Sigma_xy = y * x.transpose() / n;  // Eq. 38

  Eigen::JacobiSVD<Eigen::Matrix3d> svd(Sigma_xy, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();  // descending
  // The rotation is unique only if rank(Sigma_xy) >= m - 1 = 2 (Umeyama, with Eq. 43).
  if (!(d(1) > 1e-12 * d(0))) {
    throw Error("Umeyama alignment: " + std::to_string(n) +
                " points are collinear or coincident, so the rotation is not unique");
  }
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  // Eq. 39 / 43: flip the smallest axis when U V^T would be a reflection.
  Eigen::Vector3d s_diag(1.0, 1.0, U.determinant() * V.determinant() < 0.0 ? -1.0 : 1.0);

  Sim3 S;
  S.R = U * s_diag.asDiagonal() * V.transpose();      // Eq. 40
  S.s = with_scale ? d.dot(s_diag) / sigma2_x : 1.0;  // Eq. 42: tr(DS) / sigma_x^2
  S.t = mu_y - S.s * S.R * mu_x;                      // Eq. 41
  return S;
}

}  // namespace rendezvous::eval
