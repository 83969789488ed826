// The only file that decodes and encodes images (OpenCV imgcodecs).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rendezvous/frontend/image.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::frontend {

namespace {
void RequireFile(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw IoError(std::string("missing ") + what + " " + path);
  }
}

// OpenCV throws cv::Exception for some corrupt files and unknown extensions.
cv::Mat Read(const std::string& path, int flags) {
  try {
    return cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw IoError("cannot decode image " + path + ": " + e.what());
  }
}

void Write(const std::string& path, const cv::Mat& mat) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, mat);
  } catch (const cv::Exception& e) {
    throw IoError("cannot write image " + path + ": " + e.what());
  }
  if (!ok) throw IoError("cannot write image " + path);
}

}  // namespace

GrayImage LoadGrayImage(const std::string& path) {
  RequireFile(path, "image");
  const cv::Mat mat = Read(path, cv::IMREAD_GRAYSCALE);
  if (mat.empty()) throw IoError("cannot decode image " + path);
  GrayImage image(mat.cols, mat.rows);
  for (int v = 0; v < mat.rows; ++v) {
    std::copy(mat.ptr<uint8_t>(v), mat.ptr<uint8_t>(v) + mat.cols,
              image.pixels.begin() + static_cast<std::ptrdiff_t>(v) * mat.cols);
  }
  return image;
}

DepthImage LoadDepthImage(const std::string& path, double units_per_m) {
  RequireFile(path, "depth image");
  const cv::Mat mat = Read(path, cv::IMREAD_UNCHANGED);
  if (mat.empty()) throw IoError("cannot decode depth image " + path);
  if (mat.type() != CV_16UC1) {
    throw IoError("depth image " + path + " is not 16-bit single-channel");
  }
  DepthImage image(mat.cols, mat.rows);
  const float scale = static_cast<float>(1.0 / units_per_m);
  for (int v = 0; v < mat.rows; ++v) {
    const uint16_t* row = mat.ptr<uint16_t>(v);
    for (int u = 0; u < mat.cols; ++u) image.at(u, v) = static_cast<float>(row[u]) * scale;
  }
  return image;
}

void SaveGrayImage(const GrayImage& image, const std::string& path) {
  cv::Mat mat(image.height, image.width, CV_8UC1);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) mat.at<uint8_t>(v, u) = image.at(u, v);
  }
  Write(path, mat);
}

void SaveDepthImage(const DepthImage& image, double units_per_m, const std::string& path) {
  cv::Mat mat(image.height, image.width, CV_16UC1);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const double d = image.at(u, v);
      const double value = std::isfinite(d) && d > 0 ? std::round(d * units_per_m) : 0.0;
      mat.at<uint16_t>(v, u) = static_cast<uint16_t>(std::clamp(value, 0.0, 65535.0));
    }
  }
  Write(path, mat);
}

}  // namespace rendezvous::frontend
