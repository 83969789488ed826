// Test helper: renders grey and depth images of a textured synthetic room (back wall, floor,
// side wall) from any camera pose, so VO can be checked against exactly known motion.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "rendezvous/frontend/image.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::frontend::test {

/// Deterministic pseudo-random grey level of an integer cell.
inline double CellValue(int64_t i, int64_t j, uint64_t salt) {
  uint64_t h = static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ull ^
               (static_cast<uint64_t>(j) + 0x7F4A7C159E3779B9ull + salt) * 0xBF58476D1CE4E5B9ull;
  h ^= h >> 31;
  h *= 0x94D049BB133111EBull;
  h ^= h >> 29;
  return static_cast<double>(h % 1000) / 999.0;
}

/// Multi-scale blocky texture on a plane's 2D coordinates (metres): corners for FAST, varied
/// patches for distinct ORB descriptors.
inline double Texture(double a, double b, uint64_t salt) {
  double v = 0.0;
  const double cells[3] = {0.16, 0.06, 0.025};
  const double weights[3] = {0.5, 0.3, 0.2};
  for (int k = 0; k < 3; ++k) {
    v += weights[k] * CellValue(static_cast<int64_t>(std::floor(a / cells[k])),
                                static_cast<int64_t>(std::floor(b / cells[k])), salt + k);
  }
  return v;
}

/// World frame = optical frame of the reference camera: wall z = 3, floor y = 1.2 (y down),
/// side wall x = side_wall_x
/// (-1.8: just outside the reference view; nearer makes all 6 DoF observable for ICP). Renders with
/// 2x2 supersampling.
inline void RenderRoom(const Pose3& T_world_camera, const CameraInfo& K, int width, int height,
                       GrayImage* gray, DepthImage* depth, double side_wall_x = -1.8) {
  *gray = GrayImage(width, height);
  *depth = DepthImage(width, height);
  struct Plane {
    Eigen::Vector3d n;
    double c;  // n . x = c
    int axis_a, axis_b;
    uint64_t salt;
  };
  const Plane planes[3] = {
      {{0, 0, 1}, 3.0, 0, 1, 11}, {{0, 1, 0}, 1.2, 0, 2, 23}, {{1, 0, 0}, side_wall_x, 2, 1, 37}};
  const Eigen::Vector3d o = T_world_camera.t;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      double sum = 0.0, z_center = 0.0;
      for (int s = 0; s < 5; ++s) {
        // Four sub-pixel samples for the grey value, the pixel centre (s = 4) for depth.
        const double du = s == 4 ? 0.0 : ((s & 1) ? 0.25 : -0.25);
        const double dv = s == 4 ? 0.0 : ((s & 2) ? 0.25 : -0.25);
        const Eigen::Vector3d d_cam = K.Backproject(u + du, v + dv, 1.0);
        const Eigen::Vector3d d = T_world_camera.R * d_cam;
        double best = std::numeric_limits<double>::infinity();
        double value = 0.0;
        for (const Plane& p : planes) {
          const double denom = p.n.dot(d);
          if (std::abs(denom) < 1e-9) continue;
          const double lambda = (p.c - p.n.dot(o)) / denom;
          if (lambda <= 0.05 || lambda >= best) continue;
          best = lambda;
          const Eigen::Vector3d x = o + lambda * d;
          value = Texture(x[p.axis_a], x[p.axis_b], p.salt);
        }
        if (s == 4) {
          z_center = std::isfinite(best) ? best : 0.0;  // camera z of the point (d_cam.z = 1)
        } else {
          sum += value;
        }
      }
      gray->at(u, v) = static_cast<uint8_t>(std::lround(20.0 + 215.0 * sum / 4.0));
      depth->at(u, v) = static_cast<float>(z_center);
    }
  }
}

}  // namespace rendezvous::frontend::test
