// Object discovery (Choudhary et al., IROS 2014, Sec. "Object discovery"; thesis defence part 3):
// the dominant planes are segmented and removed, what stands on them (above a plane, inside its
// convex hull) is clustered, and clusters of plausible size become object candidates. Stacked
// objects (one standing on a horizontal face of another) are split at that face.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "discovery_internal.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::discovery {
namespace {

using internal::ClusterPoints;
using internal::PlaneHull;

constexpr size_t kMaxHullPoints = 20000;  // plane inliers used for a hull (strided)
constexpr int kMaxStackDepth = 4;         // stack levels split at most
constexpr double kFaceBin = 0.005;        // height histogram bin (m)

std::vector<uint32_t> Strided(const std::vector<uint32_t>& v, size_t at_most) {
  if (v.size() <= at_most) return v;
  std::vector<uint32_t> out;
  const double step = static_cast<double>(v.size()) / at_most;
  for (size_t k = 0; k < at_most; ++k) out.push_back(v[static_cast<size_t>(k * step)]);
  out.push_back(v.back());
  return out;
}

float Height(const Plane& plane, const Eigen::Vector3f& p) { return plane.normal.dot(p) + plane.d; }

// Height (above `plane`) where the cluster widens by overhang_ratio from one slice to the next
// (both parts large and tall enough), or NaN.
float OverhangHeight(const Cloud& cloud, const Plane& plane, const std::vector<uint32_t>& cluster,
                     const std::vector<float>& h, float h_min, float h_max,
                     const DiscoveryParams& params) {
  constexpr double kSlice = 0.01;  // slice thickness (m)
  constexpr size_t kMinSlicePoints = 30;
  const int slices = static_cast<int>((h_max - h_min) / kSlice) + 1;
  if (slices < 6) return std::numeric_limits<float>::quiet_NaN();
  std::vector<std::vector<uint32_t>> slice(slices);
  for (size_t k = 0; k < cluster.size(); ++k)
    slice[static_cast<int>((h[k] - h_min) / kSlice)].push_back(cluster[k]);
  std::vector<double> diameter(slices, 0.0);
  std::vector<size_t> cumulative(slices + 1, 0);
  for (int i = 0; i < slices; ++i) {
    cumulative[i + 1] = cumulative[i] + slice[i].size();
    if (slice[i].size() >= kMinSlicePoints)
      diameter[i] = PlaneHull(plane, cloud, slice[i]).Diameter();
  }
  const int min_slices = static_cast<int>(std::ceil(params.min_extent_m / kSlice));
  for (int i = std::max(2, min_slices - 1); i + 3 < slices; ++i) {
    const double below = std::max({diameter[i - 2], diameter[i - 1], diameter[i]});
    const double above = std::min({diameter[i + 1], diameter[i + 2], diameter[i + 3]});
    if (below <= 0.0 || above < params.overhang_ratio * below) continue;
    const size_t lower_points = cumulative[i + 1];
    const size_t upper_points = cluster.size() - lower_points;
    if (lower_points < params.min_points || upper_points < params.min_points) continue;
    if ((slices - i - 1) * kSlice < params.min_extent_m) continue;
    return h_min + static_cast<float>((i + 1) * kSlice);
  }
  return std::numeric_limits<float>::quiet_NaN();
}

// Splits a cluster standing on `plane` at its lowest horizontal face that carries another
// connected part (the part's base lying over the face's hull); recurses into the parts.
void SplitStacks(const Cloud& cloud, const Plane& plane, std::vector<uint32_t> cluster,
                 const DiscoveryParams& params, int depth,
                 std::vector<std::vector<uint32_t>>* out) {
  if (!params.split_stacks || depth >= kMaxStackDepth || cluster.size() < 2 * params.min_points) {
    out->push_back(std::move(cluster));
    return;
  }
  std::vector<float> h(cluster.size());
  float h_min = std::numeric_limits<float>::max(), h_max = -h_min;
  for (size_t k = 0; k < cluster.size(); ++k) {
    h[k] = Height(plane, cloud.points[cluster[k]]);
    h_min = std::min(h_min, h[k]);
    h_max = std::max(h_max, h[k]);
  }
  const int bins = static_cast<int>((h_max - h_min) / kFaceBin) + 1;
  std::vector<size_t> count(bins, 0);
  for (float v : h) ++count[static_cast<int>((v - h_min) / kFaceBin)];
  const int half = std::max(1, static_cast<int>(std::lround(params.face_band_m / kFaceBin)));
  auto window = [&](int b) {
    size_t s = 0;
    for (int j = std::max(0, b - half); j <= std::min(bins - 1, b + half); ++j) s += count[j];
    return s;
  };
  const float band = static_cast<float>(params.face_band_m);
  for (int b = 0; b < bins; ++b) {
    const size_t w = window(b);
    // A horizontal face is a sharp peak of the height histogram: well above the slices just
    // below and above it (where a vertical face would give about the same count).
    const size_t below = b - 2 * half - 1 >= 0 ? window(b - 2 * half - 1) : 0;
    const size_t above = b + 2 * half + 1 < bins ? window(b + 2 * half + 1) : 0;
    if (w < params.min_face_points || w < window(std::max(0, b - 1)) ||
        w < window(std::min(bins - 1, b + 1)) ||
        static_cast<double>(w) <
            params.face_peak_ratio * static_cast<double>(std::max(below, above))) {
      continue;
    }
    const float face_h = h_min + (b + 0.5f) * static_cast<float>(kFaceBin);
    std::vector<uint32_t> face, upper, lower;
    for (size_t k = 0; k < cluster.size(); ++k) {
      if (h[k] > face_h + band) {
        upper.push_back(cluster[k]);
      } else {
        lower.push_back(cluster[k]);
        if (h[k] >= face_h - band) face.push_back(cluster[k]);
      }
    }
    if (upper.size() < params.min_points) continue;
    const PlaneHull face_hull(plane, cloud, face);
    std::vector<std::vector<uint32_t>> carried;
    for (auto& part : ClusterPoints(cloud, upper, params.cluster_tolerance_m)) {
      float base = std::numeric_limits<float>::max(), top = -base;
      for (uint32_t i : part) {
        base = std::min(base, Height(plane, cloud.points[i]));
        top = std::max(top, Height(plane, cloud.points[i]));
      }
      size_t base_points = 0, inside = 0;
      for (uint32_t i : part) {
        if (Height(plane, cloud.points[i]) > base + 2 * band) continue;
        ++base_points;
        inside += face_hull.Contains(cloud.points[i], band) ? 1 : 0;
      }
      // A carried object rises above the face (a face's own noisy upper half does not).
      const bool rests_on_face = part.size() >= params.min_points && base_points > 0 &&
                                 top - face_h >= band + params.min_extent_m &&
                                 inside >= params.min_face_inside * base_points;
      if (rests_on_face) {
        carried.push_back(std::move(part));
      } else {
        lower.insert(lower.end(), part.begin(), part.end());
      }
    }
    if (carried.empty()) continue;
    std::sort(lower.begin(), lower.end());
    for (auto& part : ClusterPoints(cloud, lower, params.cluster_tolerance_m)) {
      out->push_back(std::move(part));
    }
    for (auto& part : carried) SplitStacks(cloud, plane, std::move(part), params, depth + 1, out);
    return;
  }
  // No visible supporting face: an object lying on a narrower one shows as an overhang, the
  // cluster's horizontal diameter growing abruptly upwards.
  const float cut = OverhangHeight(cloud, plane, cluster, h, h_min, h_max, params);
  if (std::isfinite(cut)) {
    std::vector<uint32_t> upper, lower;
    for (size_t k = 0; k < cluster.size(); ++k) (h[k] > cut ? upper : lower).push_back(cluster[k]);
    for (auto& part : ClusterPoints(cloud, lower, params.cluster_tolerance_m))
      out->push_back(std::move(part));
    for (auto& part : ClusterPoints(cloud, upper, params.cluster_tolerance_m)) {
      SplitStacks(cloud, plane, std::move(part), params, depth + 1, out);
    }
    return;
  }
  out->push_back(std::move(cluster));
}

}  // namespace

bool DiscoveryParams::IsValid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(plane_distance_m > 0)) return fail("plane_distance_m must be > 0");
  if (!(min_plane_fraction > 0 && min_plane_fraction <= 1))
    return fail("min_plane_fraction must be in (0, 1]");
  if (max_planes < 0) return fail("max_planes must be >= 0");
  if (ransac_iterations < 1) return fail("ransac_iterations must be >= 1");
  if (ransac_sample_points < 3) return fail("ransac_sample_points must be >= 3");
  if (!(min_height_m >= 0 && max_height_m > min_height_m))
    return fail("need 0 <= min_height_m < max_height_m");
  if (!(cluster_tolerance_m > 0)) return fail("cluster_tolerance_m must be > 0");
  if (!(face_band_m > 0)) return fail("face_band_m must be > 0");
  if (!(overhang_ratio > 1)) return fail("overhang_ratio must be > 1");
  if (!(face_peak_ratio >= 1)) return fail("face_peak_ratio must be >= 1");
  if (!(min_face_inside >= 0 && min_face_inside <= 1))
    return fail("min_face_inside must be in [0, 1]");
  if (min_points < 1 || max_points < min_points) return fail("need 1 <= min_points <= max_points");
  if (!(min_extent_m >= 0 && max_extent_m > min_extent_m))
    return fail("need 0 <= min_extent_m < max_extent_m");
  return true;
}

void ComputeSegmentGeometry(const Cloud& cloud, Segment* s) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  s->bbox_min.setConstant(std::numeric_limits<float>::max());
  s->bbox_max.setConstant(-std::numeric_limits<float>::max());
  for (uint32_t i : s->indices) {
    const Eigen::Vector3f& p = cloud.points[i];
    sum += p.cast<double>();
    s->bbox_min = s->bbox_min.cwiseMin(p);
    s->bbox_max = s->bbox_max.cwiseMax(p);
  }
  if (s->indices.empty()) {
    s->bbox_min.setZero();
    s->bbox_max.setZero();
    s->centroid.setZero();
  } else {
    s->centroid = (sum / static_cast<double>(s->indices.size())).cast<float>();
  }
}

DiscoveryResult Discover(const Cloud& cloud, const DiscoveryParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("discovery", why);
  DiscoveryResult result;
  std::vector<uint32_t> remaining;
  remaining.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.points[i].allFinite()) remaining.push_back(static_cast<uint32_t>(i));
  }
  result.num_valid = remaining.size();
  if (remaining.empty()) return result;

  // 1. Remove the dominant planes until the next one is small.
  const size_t min_plane_points = std::max<size_t>(
      3, static_cast<size_t>(std::ceil(params.min_plane_fraction * result.num_valid)));
  std::vector<PlaneHull> hulls;
  std::vector<char> is_plane(cloud.size(), 0);
  for (int k = 0; k < params.max_planes && remaining.size() >= min_plane_points; ++k) {
    Plane plane;
    std::vector<uint32_t> inliers;
    if (!internal::FitPlane(cloud, remaining, params, &plane, &inliers)) break;
    if (inliers.size() < min_plane_points) break;
    for (uint32_t i : inliers) is_plane[i] = 1;
    hulls.emplace_back(plane, cloud, Strided(inliers, kMaxHullPoints));
    result.planes.push_back(plane);
    std::vector<uint32_t> rest;
    rest.reserve(remaining.size() - inliers.size());
    for (uint32_t i : remaining) {
      if (!is_plane[i]) rest.push_back(i);
    }
    remaining.swap(rest);
  }
  if (result.planes.empty()) return result;

  // 2. Object candidates: on the sensor side of a support plane, within its hull.
  std::vector<uint32_t> candidates;
  std::vector<int8_t> support(cloud.size(), -1);
  for (uint32_t i : remaining) {
    const Eigen::Vector3f& p = cloud.points[i];
    for (size_t k = 0; k < result.planes.size(); ++k) {
      const float h = Height(result.planes[k], p);
      if (h > params.min_height_m && h < params.max_height_m && hulls[k].Contains(p)) {
        support[i] = static_cast<int8_t>(k);
        candidates.push_back(i);
        break;
      }
    }
  }

  // 3. Cluster, split stacks, filter by size.
  for (auto& cluster : ClusterPoints(cloud, candidates, params.cluster_tolerance_m)) {
    if (cluster.size() < params.min_points) continue;
    std::vector<size_t> votes(result.planes.size(), 0);
    for (uint32_t i : cluster) ++votes[support[i]];
    const int plane =
        static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    std::vector<std::vector<uint32_t>> parts;
    SplitStacks(cloud, result.planes[plane], std::move(cluster), params, 0, &parts);
    for (auto& part : parts) {
      if (part.size() < params.min_points || part.size() > params.max_points) continue;
      Segment s;
      s.indices = std::move(part);
      s.support_plane = plane;
      ComputeSegmentGeometry(cloud, &s);
      const float extent = s.extent().maxCoeff();
      if (extent < params.min_extent_m || extent > params.max_extent_m) continue;
      result.segments.push_back(std::move(s));
    }
  }
  std::stable_sort(result.segments.begin(), result.segments.end(),
                   [](const Segment& a, const Segment& b) { return a.size() > b.size(); });
  return result;
}

std::vector<uint32_t> SegmentLabels(const std::vector<Segment>& segments, size_t num_points) {
  std::vector<uint32_t> labels(num_points, 0);
  for (size_t k = 0; k < segments.size(); ++k) {
    for (uint32_t i : segments[k].indices) {
      if (i < num_points) labels[i] = static_cast<uint32_t>(k + 1);
    }
  }
  return labels;
}

}  // namespace rendezvous::discovery
