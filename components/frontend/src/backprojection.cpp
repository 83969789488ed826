#include "rendezvous/frontend/backprojection.h"

#include <algorithm>
#include <cmath>

#include "quantiles.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::frontend {

bool CloudParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (stride < 1) return fail("stride must be >= 1");
  if (!(min_depth_m >= 0 && std::isfinite(min_depth_m))) return fail("min_depth_m must be >= 0");
  if (!(max_depth_m > min_depth_m && std::isfinite(max_depth_m))) {
    return fail("max_depth_m must be > min_depth_m");
  }
  return true;
}

bool BoxPointsParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (stride < 1) return fail("stride must be >= 1");
  if (!(shrink_fraction >= 0 && shrink_fraction < 0.5)) {
    return fail("shrink_fraction must be in [0, 0.5)");
  }
  if (!(depth_gate_m > 0 && std::isfinite(depth_gate_m))) return fail("depth_gate_m must be > 0");
  if (!(min_depth_m >= 0 && std::isfinite(min_depth_m))) return fail("min_depth_m must be >= 0");
  if (!(max_depth_m > min_depth_m && std::isfinite(max_depth_m))) {
    return fail("max_depth_m must be > min_depth_m");
  }
  if (min_points < 1) return fail("min_points must be >= 1");
  if (!(extent_quantile >= 0 && extent_quantile < 0.5)) {
    return fail("extent_quantile must be in [0, 0.5)");
  }
  if (max_points < 1) return fail("max_points must be >= 1");
  return true;
}

std::vector<Eigen::Vector3f> DepthToCloud(const DepthImage& depth, const CameraInfo& K,
                                          const CloudParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("cloud", why);
  std::vector<Eigen::Vector3f> cloud;
  if (depth.empty()) return cloud;
  for (int v = 0; v < depth.height; v += params.stride) {
    for (int u = 0; u < depth.width; u += params.stride) {
      const double z = depth.at(u, v);
      if (!(std::isfinite(z) && z >= params.min_depth_m && z <= params.max_depth_m)) continue;
      cloud.push_back(K.Backproject(u, v, z).cast<float>());
    }
  }
  return cloud;
}

std::optional<BoxPoints> ObserveObject(const DepthImage& depth, const CameraInfo& K,
                                       const Detection& detection, const BoxPointsParams& params,
                                       std::string* why) {
  std::string bad;
  if (!params.IsValid(&bad)) throw ConfigError("box_points", bad);
  auto none = [&](const std::string& reason) -> std::optional<BoxPoints> {
    if (why) *why = reason;
    return std::nullopt;
  };
  if (depth.empty()) return none("empty depth image");
  const PixelBox& b = detection.box;
  const double du = params.shrink_fraction * b.Width();
  const double dv = params.shrink_fraction * b.Height();
  const int u0 = std::max(0, static_cast<int>(std::ceil(b.u_min + du)));
  const int v0 = std::max(0, static_cast<int>(std::ceil(b.v_min + dv)));
  const int u1 = std::min(depth.width, static_cast<int>(std::ceil(b.u_max - du)));
  const int v1 = std::min(depth.height, static_cast<int>(std::ceil(b.v_max - dv)));
  if (u0 >= u1 || v0 >= v1) return none("box outside the image");

  struct Pixel {
    int u, v;
    double z;
  };
  std::vector<Pixel> pixels;
  for (int v = v0; v < v1; v += params.stride) {
    for (int u = u0; u < u1; u += params.stride) {
      const double z = depth.at(u, v);
      if (std::isfinite(z) && z >= params.min_depth_m && z <= params.max_depth_m) {
        pixels.push_back({u, v, z});
      }
    }
  }
  if (static_cast<int>(pixels.size()) < params.min_points) {
    return none("too few depth pixels in the box (" + std::to_string(pixels.size()) + ")");
  }
  std::vector<double> zs;
  for (const Pixel& p : pixels) zs.push_back(p.z);
  const double median = internal::Quantile(&zs, 0.5);

  BoxPoints obs;
  obs.class_name = detection.class_name;
  obs.score = detection.score;
  obs.median_depth_m = median;
  std::vector<Eigen::Vector3d> gated;
  for (const Pixel& p : pixels) {
    if (std::abs(p.z - median) <= params.depth_gate_m)
      gated.push_back(K.Backproject(p.u, p.v, p.z));
  }
  if (static_cast<int>(gated.size()) < params.min_points) {
    return none("too few points near the median depth (" + std::to_string(gated.size()) + ")");
  }
  obs.num_points = static_cast<int>(gated.size());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : gated) sum += p;
  obs.centroid_camera = sum / static_cast<double>(gated.size());
  obs.extent_camera_m = internal::QuantileExtent(gated, params.extent_quantile);
  const std::size_t step = (gated.size() + params.max_points - 1) / params.max_points;
  for (std::size_t i = 0; i < gated.size(); i += step) obs.points_camera.push_back(gated[i]);
  return obs;
}

}  // namespace rendezvous::frontend
