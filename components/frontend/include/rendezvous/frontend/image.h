// Images and the pinhole camera as plain structs (no OpenCV in headers), and their loaders.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace rendezvous::frontend {

/// Pinhole intrinsics. Camera frame: z forward, x right, y down (optical);
/// pixel (u, v) = (fx x / z + cx, fy y / z + cy), pixel centres at integer coordinates.
/// Defaults: TUM RGB-D freiburg3 (Sturm et al., IROS 2012), the fr3/cabinet keyframes.
struct CameraIntrinsics {
  double fx = 535.4;  ///< focal length along u, pixels
  double fy = 539.2;  ///< focal length along v, pixels
  double cx = 320.1;  ///< principal point u, pixels
  double cy = 247.6;  ///< principal point v, pixels

  bool IsValid(std::string* why) const;
  Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const {
    return {fx * p_camera.x() / p_camera.z() + cx, fy * p_camera.y() / p_camera.z() + cy};
  }
  /// The point at depth z (along the optical axis) seen at pixel (u, v).
  Eigen::Vector3d Backproject(double u, double v, double z) const {
    return {(u - cx) / fx * z, (v - cy) / fy * z, z};
  }
};

/// 8-bit grey image, row-major; empty when width or height is 0.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  ///< width * height values, row v at v * width

  GrayImage() = default;
  GrayImage(int w, int h, uint8_t value = 0)
      : width(w), height(h), pixels(static_cast<size_t>(w) * h, value) {}
  bool empty() const { return width <= 0 || height <= 0 || pixels.empty(); }
  uint8_t& at(int u, int v) { return pixels[static_cast<size_t>(v) * width + u]; }
  uint8_t at(int u, int v) const { return pixels[static_cast<size_t>(v) * width + u]; }
};

/// Depth image in metres along the optical axis, row-major; 0 (or non-finite) = no measurement.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;

  DepthImage() = default;
  DepthImage(int w, int h, float value = 0.0f)
      : width(w), height(h), depth_m(static_cast<size_t>(w) * h, value) {}
  bool empty() const { return width <= 0 || height <= 0 || depth_m.empty(); }
  float& at(int u, int v) { return depth_m[static_cast<size_t>(v) * width + u]; }
  float at(int u, int v) const { return depth_m[static_cast<size_t>(v) * width + u]; }
};

/// Reads any image OpenCV decodes (JPEG, PNG, ...) as grey. Throws IoError naming the path
/// when it is missing or cannot be decoded.
GrayImage LoadGrayImage(const std::string& path);
/// Reads a 16-bit single-channel PNG; metres = value / units_per_m (TUM: 5000, Redwood: 1000);
/// 0 stays "no measurement". Throws IoError naming the path when it is missing, cannot be
/// decoded or is not 16-bit single-channel.
DepthImage LoadDepthImage(const std::string& path, double units_per_m);

/// Writers for tests and tools: 8-bit PNG / 16-bit PNG (value = round(depth * units_per_m),
/// clamped to 65535). Throw IoError naming the path.
void SaveGrayImage(const GrayImage& image, const std::string& path);
void SaveDepthImage(const DepthImage& image, double units_per_m, const std::string& path);

}  // namespace rendezvous::frontend
