#include "rendezvous/interfaces/camera_info.h"

#include <Eigen/LU>
#include <cmath>
#include <sstream>

namespace rendezvous {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Orthonormal with determinant +1, within `tol` per entry.
bool IsRotation(const Eigen::Matrix3d& R, double tol) {
  return R.allFinite() &&
         ((R * R.transpose()) - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= tol &&
         std::abs(R.determinant() - 1.0) <= tol;
}

template <size_t N>
bool AllFinite(const std::array<double, N>& a, const char* name, std::string* why) {
  for (size_t i = 0; i < N; ++i) {
    if (!std::isfinite(a[i])) {
      *why = std::string(name) + "[" + std::to_string(i) + "]: not finite";
      return false;
    }
  }
  return true;
}

size_t ExpectedCoefficients(const std::string& model, bool* known) {
  *known = true;
  if (model == "plumb_bob") return 5;
  if (model == "rational_polynomial") return 8;
  if (model == "equidistant") return 4;
  if (model.empty()) return 0;
  *known = false;
  return 0;
}

}  // namespace

CameraInfo CameraInfo::Pinhole(uint32_t width, uint32_t height, double fx, double fy, double cx,
                               double cy, const Pose3& T_robot_camera) {
  CameraInfo c;
  c.width = width;
  c.height = height;
  c.k = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
  c.p = {fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0};
  c.T_robot_camera = T_robot_camera;
  return c;
}

bool CameraInfo::HasDistortion() const {
  for (double v : d) {
    if (v != 0.0) return true;
  }
  return false;
}

bool CameraInfo::InImage(const Eigen::Vector2d& uv) const {
  return uv.x() >= 0 && uv.y() >= 0 && uv.x() < width && uv.y() < height;
}

bool CameraInfo::IsValid(std::string* why) const {
  std::string local;
  if (!why) why = &local;
  auto fail = [why](const std::string& message) {
    *why = message;
    return false;
  };
  const std::string max = std::to_string(kMaxImageSide);
  if (width == 0 || width > kMaxImageSide) {
    return fail("width: must be in [1, " + max + "], got " + std::to_string(width));
  }
  if (height == 0 || height > kMaxImageSide) {
    return fail("height: must be in [1, " + max + "], got " + std::to_string(height));
  }
  if (binning_x > kMaxImageSide) return fail("binning_x: must be at most " + max);
  if (binning_y > kMaxImageSide) return fail("binning_y: must be at most " + max);
  if (!AllFinite(k, "k", why) || !AllFinite(r, "r", why) || !AllFinite(p, "p", why)) return false;
  if (!(k[0] > 0)) return fail("k[0] (fx): must be > 0, got " + Num(k[0]));
  if (!(k[4] > 0)) return fail("k[4] (fy): must be > 0, got " + Num(k[4]));
  if (k[3] != 0 || k[6] != 0 || k[7] != 0 || k[8] != 1) {
    return fail("k: the rows below the first must be [0 fy cy; 0 0 1]");
  }
  if (!(p[0] > 0)) return fail("p[0] (fx'): must be > 0, got " + Num(p[0]));
  if (!(p[5] > 0)) return fail("p[5] (fy'): must be > 0, got " + Num(p[5]));
  if (p[4] != 0 || p[8] != 0 || p[9] != 0 || p[10] != 1 || p[11] != 0) {
    return fail("p: the rows below the first must be [0 fy' cy' Ty; 0 0 1 0]");
  }
  const Eigen::Matrix3d R =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.data());
  if (!IsRotation(R, 1e-6)) return fail("r: not a rotation matrix");
  bool known = false;
  const size_t n = ExpectedCoefficients(distortion_model, &known);
  if (!known)
    return fail("distortion_model: unknown '" + distortion_model +
                "' (known: plumb_bob, rational_polynomial, equidistant, empty)");
  if (d.size() != n) {
    return fail("d: " + std::to_string(d.size()) + " coefficients, '" + distortion_model +
                "' has " + std::to_string(n));
  }
  for (size_t i = 0; i < d.size(); ++i) {
    if (!std::isfinite(d[i])) return fail("d[" + std::to_string(i) + "]: not finite");
  }
  if (!T_robot_camera.t.allFinite()) return fail("T_robot_camera.t: not finite");
  if (!IsRotation(T_robot_camera.R, 1e-6)) return fail("T_robot_camera.R: not a rotation matrix");
  return true;
}

}  // namespace rendezvous
