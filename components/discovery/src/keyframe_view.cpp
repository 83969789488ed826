// Keyframe views for the match's verification (see keyframe_view.h).
#include "rendezvous/discovery/keyframe_view.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::discovery {

std::vector<Eigen::Vector3f> ThinEvenly(const std::vector<Eigen::Vector3f>& points, std::size_t n) {
  if (points.size() <= n || n == 0) return points;
  std::vector<Eigen::Vector3f> out;
  out.reserve(n);
  const double step = static_cast<double>(points.size()) / static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k)
    out.push_back(points[static_cast<std::size_t>(static_cast<double>(k) * step)]);
  return out;
}

KeyframeView MakeKeyframeView(const Cloud& cloud, const CameraInfo& camera, int view_stride,
                              double max_depth_m, const std::vector<Eigen::Vector3f>& segment) {
  if (cloud.width == 0 || cloud.height <= 1 ||
      static_cast<std::size_t>(cloud.width) * cloud.height != cloud.points.size())
    throw ValueError("MakeKeyframeView: the cloud is not organised");
  const uint32_t s = (camera.width + cloud.width - 1) / cloud.width;
  if (s == 0 || (camera.width + s - 1) / s != cloud.width ||
      (camera.height + s - 1) / s != cloud.height)
    throw ValueError("MakeKeyframeView: a " + std::to_string(cloud.width) + " x " +
                     std::to_string(cloud.height) + " cloud is not a strided grid of the " +
                     std::to_string(camera.width) + " x " + std::to_string(camera.height) +
                     " camera");
  if (view_stride <= 0 || view_stride % static_cast<int>(s) != 0)
    throw ValueError("MakeKeyframeView: view_stride " + std::to_string(view_stride) +
                     " is not a multiple of the cloud's stride " + std::to_string(s));
  const uint32_t step = static_cast<uint32_t>(view_stride) / s;
  KeyframeView v;
  v.stride = static_cast<uint32_t>(view_stride);
  v.width = camera.width / v.stride;
  v.height = camera.height / v.stride;
  if (static_cast<std::size_t>(v.width) * v.height > kMaxViewPixels)
    throw ValueError("MakeKeyframeView: " + std::to_string(v.width) + " x " +
                     std::to_string(v.height) + " pixels, above the limit " +
                     std::to_string(kMaxViewPixels));
  // Pixel (u, v) of the view is camera pixel (stride u, stride v): u_cam = fx x / z + cx, so
  // the view's pinhole is the camera's divided by the stride.
  const double inv = 1.0 / v.stride;
  v.fx = camera.fx() * inv;
  v.fy = camera.fy() * inv;
  v.cx = camera.cx() * inv;
  v.cy = camera.cy() * inv;
  v.depth_mm.assign(static_cast<std::size_t>(v.width) * v.height, 0);
  for (uint32_t r = 0; r < v.height; ++r) {
    for (uint32_t c = 0; c < v.width; ++c) {
      const Eigen::Vector3f& p =
          cloud.points[static_cast<std::size_t>(r * step) * cloud.width + c * step];
      const float z = p.z();
      if (!(std::isfinite(z) && z > 0.2f && z < max_depth_m)) continue;
      v.depth_mm[static_cast<std::size_t>(r) * v.width + c] =
          static_cast<uint16_t>(std::lround(std::min(z * 1000.0f, 65535.0f)));
    }
  }
  for (const Eigen::Vector3f& p : ThinEvenly(segment, kMaxViewSegmentPoints)) {
    const Eigen::Vector3f mm = p * 1000.0f;
    if (!mm.allFinite() || mm.cwiseAbs().maxCoeff() > 32767.0f) continue;
    for (int a = 0; a < 3; ++a) v.segment_mm.push_back(static_cast<int16_t>(std::lround(mm[a])));
  }
  return v;
}

CameraInfo ViewCamera(const KeyframeView& v) {
  return CameraInfo::Pinhole(v.width, v.height, v.fx, v.fy, v.cx, v.cy);
}

std::vector<float> DepthMetres(const KeyframeView& v) {
  std::vector<float> out(v.depth_mm.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(v.depth_mm[i]) * 1e-3f;
  return out;
}

std::vector<Eigen::Vector3f> SegmentPoints(const KeyframeView& v) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(v.NumSegmentPoints());
  for (std::size_t i = 0; i + 2 < v.segment_mm.size(); i += 3)
    out.emplace_back(v.segment_mm[i] * 1e-3f, v.segment_mm[i + 1] * 1e-3f,
                     v.segment_mm[i + 2] * 1e-3f);
  return out;
}

void Validate(const KeyframeView& v) {
  const std::string what = "view of keyframe " + std::to_string(v.keyframe) + ": ";
  if (v.stride == 0) throw MessageError(what + "stride 0");
  if (v.width == 0 || v.height == 0) throw MessageError(what + "empty view");
  const std::size_t pixels = static_cast<std::size_t>(v.width) * v.height;
  if (pixels > kMaxViewPixels)
    throw MessageError(what + std::to_string(pixels) + " pixels, above the limit " +
                       std::to_string(kMaxViewPixels));
  if (v.depth_mm.size() != pixels)
    throw MessageError(what + std::to_string(v.depth_mm.size()) + " depth values for " +
                       std::to_string(v.width) + " x " + std::to_string(v.height) + " pixels");
  if (v.segment_mm.size() % 3 != 0)
    throw MessageError(what + "segment has " + std::to_string(v.segment_mm.size()) +
                       " values, not a multiple of 3");
  if (v.NumSegmentPoints() > kMaxViewSegmentPoints)
    throw MessageError(what + std::to_string(v.NumSegmentPoints()) +
                       " segment points, above the limit " + std::to_string(kMaxViewSegmentPoints));
  for (double k : {v.fx, v.fy})
    if (!(std::isfinite(k) && k > 0)) throw MessageError(what + "focal length not finite and > 0");
  if (!std::isfinite(v.cx) || !std::isfinite(v.cy))
    throw MessageError(what + "non-finite principal point");
  if (!v.T_odom_camera.R.allFinite() || !v.T_odom_camera.t.allFinite())
    throw MessageError(what + "non-finite pose");
  const Eigen::Matrix3d RtR = v.T_odom_camera.R.transpose() * v.T_odom_camera.R;
  if (!RtR.isIdentity(1e-6) || !(v.T_odom_camera.R.determinant() > 0))
    throw MessageError(what + "pose rotation is not a rotation");
}

std::size_t PayloadBytes(const KeyframeView& v) {
  // robot, keyframe, stamp, model, pose (7 doubles), intrinsics (4), stride, width, height,
  // two sequence lengths.
  constexpr std::size_t kFixed = 4 + 8 + 8 + 4 + 7 * 8 + 4 * 8 + 3 * 4 + 2 * 4;
  return kFixed + v.depth_mm.size() * sizeof(uint16_t) + v.segment_mm.size() * sizeof(int16_t);
}

}  // namespace rendezvous::discovery
