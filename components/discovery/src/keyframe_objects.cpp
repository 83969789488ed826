// Per-keyframe object modelling: floor found and tracked, best detection segmented above it,
// segments aggregated into models (see keyframe_objects.h).
#include "rendezvous/discovery/keyframe_objects.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "rendezvous/discovery/discovery.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/objects/segmentation.h"

namespace rendezvous::discovery {
namespace {

// The floor of one camera-frame cloud: among the dominant planes that face up in a roughly
// upright camera, the one farthest below it.
std::optional<PlaneCoefficients> FindFloorPlane(const Cloud& cloud, double min_up) {
  DiscoveryParams dp;
  dp.min_plane_fraction = 0.05;
  dp.max_planes = 4;
  dp.plane_distance_m = 0.02;
  const DiscoveryResult r = Discover(cloud, dp);
  std::optional<PlaneCoefficients> best;
  for (const auto& plane : r.planes) {
    const PlaneCoefficients p = OrientedPlane(plane.normal.cast<double>(), plane.d);
    if (-p.y() < min_up) continue;  // optical y points down
    if (!best || p[3] > (*best)[3]) best = p;
  }
  return best;
}

}  // namespace

PlaneCoefficients OrientedPlane(Eigen::Vector3d n, double d) {
  const double s = n.norm();
  n /= s;
  d /= s;
  if (d < 0) return {-n.x(), -n.y(), -n.z(), -d};
  return {n.x(), n.y(), n.z(), d};
}

PlaneCoefficients TransformPlane(const Pose3& T_a_c, const PlaneCoefficients& plane_c) {
  const Eigen::Vector3d n = T_a_c.R * plane_c.head<3>();
  return {n.x(), n.y(), n.z(), plane_c[3] - n.dot(T_a_c.t)};
}

PlaneCoefficients RefitPlane(const std::vector<Eigen::Vector3f>& points, PlaneCoefficients plane,
                             double band_m, std::size_t min_points) {
  for (int pass = 0; pass < 2; ++pass, band_m *= 0.5) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    std::size_t n = 0;
    for (const auto& pf : points) {
      const Eigen::Vector3d p = pf.cast<double>();
      if (!p.allFinite() || std::abs(plane.head<3>().dot(p) + plane[3]) > band_m) continue;
      sum += p;
      outer += p * p.transpose();
      ++n;
    }
    if (n < min_points) return plane;
    const Eigen::Vector3d mean = sum / static_cast<double>(n);
    const Eigen::Matrix3d cov = outer / static_cast<double>(n) - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    Eigen::Vector3d normal = es.eigenvectors().col(0);
    if (normal.dot(plane.head<3>()) < 0) normal = -normal;
    plane = OrientedPlane(normal, -normal.dot(mean));
  }
  return plane;
}

ModelerParams KeyframeObjectsParams::DefaultModeler() {
  ModelerParams m;
  m.voxel_size_m = 0.01;
  m.association_distance_m = 0.5;
  return m;
}

bool KeyframeObjectsParams::IsValid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!modeler.IsValid(why)) return false;
  if (!(floor_min_up > 0 && floor_min_up <= 1)) return fail("floor_min_up: must be in (0, 1]");
  if (!(floor_band_m > 0)) return fail("floor_band_m: must be > 0");
  if (!(floor_refit_band_m > 0)) return fail("floor_refit_band_m: must be > 0");
  if (!(box_margin_px >= 0)) return fail("box_margin_px: must be >= 0");
  if (min_segment_points < 1) return fail("min_segment_points: must be >= 1");
  if (!(max_depth_m > 0.2)) return fail("max_depth_m: must be > 0.2");
  return true;
}

KeyframeObjects::KeyframeObjects(const CameraInfo& camera, KeyframeObjectsParams params)
    : camera_(camera), params_(std::move(params)), modeler_(params_.modeler) {
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError(why.substr(0, why.find(':')), why);
  if (!camera_.IsValid(&why)) throw ConfigError("camera", why);
}

KeyframeOutcome KeyframeObjects::Add(const Pose3& T_odom_camera, const Cloud& cloud,
                                     const std::vector<BoxDetection>& detections, int keyframe) {
  ++keyframes_;
  KeyframeOutcome out;
  std::vector<Eigen::Vector3f> points;
  points.reserve(cloud.points.size());
  for (const auto& p : cloud.points)
    if (p.allFinite()) points.push_back(p);
  if (!floor_odom_) {
    if (const auto f = FindFloorPlane(cloud, params_.floor_min_up))
      floor_odom_ = TransformPlane(T_odom_camera, *f);
  }
  if (!floor_odom_) {
    out.reason = "no floor found yet";
    return out;
  }
  // Track the floor: predicted from the keyframe pose, refitted in this keyframe.
  const PlaneCoefficients floor_c = RefitPlane(
      points, TransformPlane(T_odom_camera.Inverse(), *floor_odom_), params_.floor_refit_band_m);
  floor_odom_ = TransformPlane(T_odom_camera, floor_c);
  out.floor_camera = floor_c;
  if (detections.empty()) {
    out.reason = "no detection";
    return out;
  }
  const auto det = std::max_element(
      detections.begin(), detections.end(),
      [](const BoxDetection& a, const BoxDetection& b) { return a.score < b.score; });
  std::vector<Eigen::Vector3f> above;
  for (const auto& p : points)
    if (floor_c.head<3>().dot(p.cast<double>()) + floor_c[3] > params_.floor_band_m)
      above.push_back(p);
  objects::SegmentParams sp;
  sp.box_margin_px = params_.box_margin_px;
  sp.plane_iterations = 0;  // the floor is removed beforehand, from the whole image
  sp.min_points = params_.min_segment_points;
  sp.max_depth_m = params_.max_depth_m;
  const objects::Segment s = objects::SegmentDetection(above, det->box, camera_, sp);
  if (s.termination != objects::SegmentationTermination::kSegmented) {
    out.reason = s.message.empty() ? objects::ToString(s.termination) : s.message;
    return out;
  }
  out.segment.reserve(s.indices.size());
  for (int j : s.indices) out.segment.push_back(above[static_cast<std::size_t>(j)]);
  out.model = modeler_.AddSegment(T_odom_camera, out.segment, keyframe);
  out.segmented = true;
  return out;
}

int KeyframeObjects::LargestModel() const {
  int best_index = -1;
  std::size_t best = 0;
  for (std::size_t m = 0; m < modeler_.models().size(); ++m) {
    if (modeler_.models()[m].NumVoxels() > best) {
      best = modeler_.models()[m].NumVoxels();
      best_index = static_cast<int>(m);
    }
  }
  return best_index;
}

}  // namespace rendezvous::discovery
