// RANSAC plane fitting (PCL sample_consensus) and the planes' convex hulls.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <algorithm>
#include <cmath>

#include "discovery_internal.h"

namespace rendezvous::discovery::internal {

bool FitPlane(const Cloud& cloud, const std::vector<uint32_t>& indices,
              const DiscoveryParams& params, Plane* plane, std::vector<uint32_t>* inliers) {
  inliers->clear();
  if (indices.size() < 3) return false;
  const size_t stride =
      std::max<size_t>(1, indices.size() / std::max<size_t>(1, params.ransac_sample_points));
  pcl::PointCloud<pcl::PointXYZ>::Ptr sample(new pcl::PointCloud<pcl::PointXYZ>);
  sample->reserve(indices.size() / stride + 1);
  for (size_t i = 0; i < indices.size(); i += stride) {
    const Eigen::Vector3f& p = cloud.points[indices[i]];
    sample->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  if (sample->size() < 3) return false;
  // random = false: PCL seeds its sampler with a constant, so results are repeatable.
  auto model = std::make_shared<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>(sample, false);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, params.plane_distance_m);
  ransac.setMaxIterations(params.ransac_iterations);
  if (!ransac.computeModel()) return false;
  pcl::Indices sample_inliers;
  ransac.getInliers(sample_inliers);
  Eigen::VectorXf coefficients;
  ransac.getModelCoefficients(coefficients);
  if (sample_inliers.size() >= 3) {
    Eigen::VectorXf refined;
    model->optimizeModelCoefficients(sample_inliers, coefficients, refined);
    if (refined.size() == 4 && refined.allFinite()) coefficients = refined;
  }
  Eigen::Vector3f n = coefficients.head<3>();
  float d = coefficients[3];
  const float norm = n.norm();
  if (!(norm > 0.f) || !std::isfinite(d)) return false;
  n /= norm;
  d /= norm;
  if (d < 0.f) {  // the sensor (the origin) is on the positive side
    n = -n;
    d = -d;
  }
  const float threshold = static_cast<float>(params.plane_distance_m);
  for (uint32_t i : indices) {
    if (std::abs(n.dot(cloud.points[i]) + d) <= threshold) inliers->push_back(i);
  }
  plane->normal = n;
  plane->d = d;
  plane->num_inliers = inliers->size();
  return true;
}

namespace {
float Cross(const Eigen::Vector2f& o, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}
}  // namespace

PlaneHull::PlaneHull(const Plane& plane, const Cloud& cloud, const std::vector<uint32_t>& indices) {
  if (indices.empty()) return;
  origin_ = -plane.d * plane.normal;
  const Eigen::Vector3f helper =
      std::abs(plane.normal.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  u_ = plane.normal.cross(helper).normalized();
  v_ = plane.normal.cross(u_);
  std::vector<Eigen::Vector2f> pts;
  pts.reserve(indices.size());
  for (uint32_t i : indices) pts.push_back(Project(cloud.points[i]));
  // Andrew's monotone chain.
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2f> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k > 0 ? k - 1 : 0);
  vertices_ = std::move(hull);
}

double PlaneHull::Diameter() const {
  float best = 0.f;
  for (size_t i = 0; i < vertices_.size(); ++i) {
    for (size_t j = i + 1; j < vertices_.size(); ++j) {
      best = std::max(best, (vertices_[i] - vertices_[j]).squaredNorm());
    }
  }
  return std::sqrt(best);
}

Eigen::Vector2f PlaneHull::Project(const Eigen::Vector3f& p) const {
  const Eigen::Vector3f q = p - origin_;
  return Eigen::Vector2f(u_.dot(q), v_.dot(q));
}

bool PlaneHull::Contains(const Eigen::Vector3f& p, float margin) const {
  if (empty()) return false;
  const Eigen::Vector2f q = Project(p);
  for (size_t i = 0; i < vertices_.size(); ++i) {
    const Eigen::Vector2f& a = vertices_[i];
    const Eigen::Vector2f& b = vertices_[(i + 1) % vertices_.size()];
    const Eigen::Vector2f edge = b - a;
    const float len = edge.norm();
    if (len <= 0.f) continue;
    // Signed distance of q to the left of edge a->b (inside is left for a CCW polygon).
    if ((edge.x() * (q - a).y() - edge.y() * (q - a).x()) / len < -margin) return false;
  }
  return true;
}

}  // namespace rendezvous::discovery::internal
