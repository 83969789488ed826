// SegmentDetection: box points, minus the support plane (RANSAC), then the Euclidean cluster
// of the object.
#include "rendezvous/objects/segmentation.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "cloud_ops.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::objects {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// RANSAC plane (Fischler and Bolles 1981) over `points`; returns the inlier mask of the best
// plane whose normal is within max_tilt of `up` (any normal when up is zero).
std::vector<bool> SupportPlane(const Points& points, const SegmentParams& p) {
  std::vector<bool> best(points.size(), false);
  if (points.size() < 3 || p.plane_iterations == 0) return best;
  const bool use_up = p.up_camera.norm() > 1e-9;
  const Eigen::Vector3f up =
      use_up ? Eigen::Vector3f(p.up_camera.normalized().cast<float>()) : Eigen::Vector3f::Zero();
  const float cos_tilt = static_cast<float>(std::cos(std::min(p.plane_max_tilt_rad, M_PI / 2)));
  std::mt19937 rng(12345);  // deterministic: the same cloud always gives the same segment
  std::uniform_int_distribution<size_t> pick(0, points.size() - 1);
  size_t best_count = 0;
  Eigen::Vector3f best_n = Eigen::Vector3f::Zero();
  float best_d = 0;
  for (int it = 0; it < p.plane_iterations; ++it) {
    const Eigen::Vector3f& a = points[pick(rng)];
    const Eigen::Vector3f& b = points[pick(rng)];
    const Eigen::Vector3f& c = points[pick(rng)];
    Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-9f) continue;
    n.normalize();
    if (use_up && std::abs(n.dot(up)) < cos_tilt) continue;
    const float d = -n.dot(a);
    size_t count = 0;
    for (const Eigen::Vector3f& q : points) count += std::abs(n.dot(q) + d) <= p.plane_distance_m;
    if (count > best_count) {
      best_count = count;
      best_n = n;
      best_d = d;
    }
  }
  if (best_count == 0) return best;
  for (size_t i = 0; i < points.size(); ++i)
    best[i] = std::abs(best_n.dot(points[i]) + best_d) <= p.plane_distance_m;
  return best;
}

// Connected components of the graph "closer than tolerance".
std::vector<std::vector<int>> EuclideanClusters(const Points& points, double tolerance) {
  const PointIndex index(points);
  std::vector<int> label(points.size(), -1);
  std::vector<std::vector<int>> clusters;
  for (size_t seed = 0; seed < points.size(); ++seed) {
    if (label[seed] >= 0) continue;
    const int id = static_cast<int>(clusters.size());
    clusters.emplace_back();
    std::vector<int> queue{static_cast<int>(seed)};
    label[seed] = id;
    while (!queue.empty()) {
      const int i = queue.back();
      queue.pop_back();
      clusters[id].push_back(i);
      for (int j : index.Radius(points[i], tolerance)) {
        if (label[j] < 0) {
          label[j] = id;
          queue.push_back(j);
        }
      }
    }
  }
  return clusters;
}

void CheckParams(const SegmentParams& params) {
  std::string why;
  if (params.IsValid(&why)) return;
  const size_t colon = why.find(": ");
  throw ConfigError("segment." + why.substr(0, colon), why.substr(colon + 2));
}

double AutoTolerance(const SegmentParams& params, const Points& points) {
  if (params.cluster_tolerance_m > 0) return params.cluster_tolerance_m;
  const PointIndex index(points);
  return std::max(0.02, 3.0 * MedianSpacing(points, index));
}

}  // namespace

std::string ToString(SegmentationTermination termination) {
  using T = SegmentationTermination;
  switch (termination) {
    case T::kSegmented:
      return "segmented";
    case T::kInvalidCamera:
      return "invalid_camera";
    case T::kInvalidBox:
      return "invalid_box";
    case T::kTooFewBoxPoints:
      return "too_few_box_points";
    case T::kTooFewOffPlanePoints:
      return "too_few_off_plane_points";
    case T::kNoCluster:
      return "no_cluster";
  }
  return "unknown";
}

Segment SegmentDetection(const std::vector<Eigen::Vector3f>& points_camera, const PixelBox& box,
                         const CameraInfo& camera, const SegmentParams& params) {
  using T = SegmentationTermination;
  CheckParams(params);
  Segment out;
  auto fail = [&](T termination, const std::string& message) {
    out.termination = termination;
    out.message = message;
    return out;
  };
  std::string why;
  if (!camera.IsValid(&why)) return fail(T::kInvalidCamera, "invalid camera: " + why);
  const double m = params.box_margin_px;
  const PixelBox grown{box.u_min - m, box.v_min - m, box.u_max + m, box.v_max + m};
  if (!(grown.Width() > 0) || !(grown.Height() > 0)) {
    return fail(T::kInvalidBox, "empty or invalid image box");
  }
  // 1. Points that project into the box.
  std::vector<int> in_box;
  Points box_points;
  for (size_t i = 0; i < points_camera.size(); ++i) {
    const Eigen::Vector3f& p = points_camera[i];
    if (!p.allFinite() || p.z() <= 0) continue;
    if (params.max_depth_m > 0 && p.z() > params.max_depth_m) continue;
    if (!grown.Contains(camera.Project(p.cast<double>()))) continue;
    in_box.push_back(static_cast<int>(i));
    box_points.push_back(p);
  }
  out.box_points = static_cast<int>(in_box.size());
  if (out.box_points < params.min_points) {
    return fail(T::kTooFewBoxPoints, "too few points in the box (" +
                                         std::to_string(out.box_points) + " < " +
                                         std::to_string(params.min_points) + ")");
  }
  // 2. The support plane (floor, table top), when it holds enough of the box.
  const std::vector<bool> plane = SupportPlane(box_points, params);
  const size_t n_plane = std::count(plane.begin(), plane.end(), true);
  std::vector<int> kept;
  Points kept_points;
  const bool remove_plane = n_plane >= params.plane_min_fraction * box_points.size();
  for (size_t i = 0; i < box_points.size(); ++i) {
    if (remove_plane && plane[i]) continue;
    kept.push_back(in_box[i]);
    kept_points.push_back(box_points[i]);
  }
  out.plane_points = remove_plane ? static_cast<int>(n_plane) : 0;
  if (static_cast<int>(kept.size()) < params.min_points) {
    return fail(T::kTooFewOffPlanePoints, "too few points off the support plane (" +
                                              std::to_string(kept.size()) + " < " +
                                              std::to_string(params.min_points) + ")");
  }
  // 3. Euclidean clusters; keep the large one nearest the box centre ray at the median depth.
  const std::vector<std::vector<int>> clusters =
      EuclideanClusters(kept_points, AutoTolerance(params, kept_points));
  std::vector<double> depths;
  for (const Eigen::Vector3f& p : kept_points) depths.push_back(p.norm());
  const double median_depth = Median(depths);
  const Eigen::Vector3d centre_ray =
      camera.Ray(0.5 * (grown.u_min + grown.u_max), 0.5 * (grown.v_min + grown.v_max));
  // Lateral scale: half the box's diagonal at the median depth.
  const double lateral =
      0.5 * median_depth * std::hypot(grown.Width() / camera.fx(), grown.Height() / camera.fy());
  double best_score = -1;
  int best = -1;
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (static_cast<int>(clusters[c].size()) < params.min_points) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    std::vector<double> d;
    for (int i : clusters[c]) {
      centroid += kept_points[i].cast<double>();
      d.push_back(kept_points[i].norm());
    }
    centroid /= clusters[c].size();
    const double off_ray = (centroid - centroid.dot(centre_ray) * centre_ray).norm();
    const double off_depth = std::abs(Median(d) - median_depth);
    const double score = static_cast<double>(clusters[c].size()) *
                         std::exp(-off_ray / std::max(lateral, 1e-3)) *
                         std::exp(-off_depth / std::max(0.1 * median_depth, 0.05));
    if (score > best_score) {
      best_score = score;
      best = static_cast<int>(c);
    }
  }
  if (best < 0) {
    return fail(T::kNoCluster,
                "no cluster of at least " + std::to_string(params.min_points) + " points");
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : clusters[best]) {
    out.indices.push_back(kept[i]);
    centroid += kept_points[i].cast<double>();
  }
  std::sort(out.indices.begin(), out.indices.end());
  out.centroid_camera = centroid / clusters[best].size();
  out.termination = T::kSegmented;
  return out;
}

std::vector<Segment> SegmentScene(const std::vector<Eigen::Vector3f>& points,
                                  const SegmentParams& params) {
  CheckParams(params);
  std::vector<int> finite;
  Points pts;
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite() || (params.max_depth_m > 0 && p.norm() > params.max_depth_m)) continue;
    finite.push_back(static_cast<int>(i));
    pts.push_back(p);
  }
  std::vector<Segment> out;
  if (static_cast<int>(pts.size()) < params.min_points) return out;
  const std::vector<bool> plane = SupportPlane(pts, params);
  const size_t n_plane = std::count(plane.begin(), plane.end(), true);
  const bool remove_plane = n_plane >= params.plane_min_fraction * pts.size();
  std::vector<int> kept;
  Points kept_points;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (remove_plane && plane[i]) continue;
    kept.push_back(finite[i]);
    kept_points.push_back(pts[i]);
  }
  for (const std::vector<int>& c :
       EuclideanClusters(kept_points, AutoTolerance(params, kept_points))) {
    if (static_cast<int>(c.size()) < params.min_points) continue;
    Segment s;
    s.termination = SegmentationTermination::kSegmented;
    s.box_points = static_cast<int>(pts.size());
    s.plane_points = remove_plane ? static_cast<int>(n_plane) : 0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int i : c) {
      s.indices.push_back(kept[i]);
      centroid += kept_points[i].cast<double>();
    }
    std::sort(s.indices.begin(), s.indices.end());
    s.centroid_camera = centroid / c.size();
    out.push_back(std::move(s));
  }
  std::stable_sort(out.begin(), out.end(), [](const Segment& a, const Segment& b) {
    return a.indices.size() > b.indices.size();
  });
  return out;
}

}  // namespace rendezvous::objects
