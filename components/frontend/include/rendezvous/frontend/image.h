// Images as plain structs (no OpenCV in headers), their loaders, and the TUM camera.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "rendezvous/interfaces/camera_info.h"

namespace rendezvous::frontend {

/// The TUM RGB-D freiburg3 camera (Sturm et al., IROS 2012; the fr3/cabinet keyframes): 640 x 480,
/// fx 535.4, fy 539.2, cx 320.1, cy 247.6 pixels, pixel centres at integer coordinates, images
/// already undistorted.
CameraInfo TumFreiburg3Camera();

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
