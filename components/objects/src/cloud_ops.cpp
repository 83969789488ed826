// PCL-free point-cloud operations.
#include "cloud_ops.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace rendezvous::objects {

Points FinitePoints(const Points& points) {
  Points out;
  out.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    if (p.allFinite()) out.push_back(p);
  }
  return out;
}

Points VoxelDownsample(const Points& points, double leaf) {
  if (!(leaf > 0) || points.empty()) return points;
  Eigen::Vector3f lo = points[0];
  for (const Eigen::Vector3f& p : points) lo = lo.cwiseMin(p);
  std::vector<std::pair<uint64_t, uint32_t>> keys(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f c = ((points[i] - lo) / static_cast<float>(leaf)).array().floor();
    const uint64_t x = static_cast<uint64_t>(std::min(c.x(), 2097151.0f));
    const uint64_t y = static_cast<uint64_t>(std::min(c.y(), 2097151.0f));
    const uint64_t z = static_cast<uint64_t>(std::min(c.z(), 2097151.0f));
    keys[i] = {(x << 42) | (y << 21) | z, static_cast<uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end());
  Points out;
  for (size_t a = 0; a < keys.size();) {
    size_t b = a;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (b < keys.size() && keys[b].first == keys[a].first)
      sum += points[keys[b++].second].cast<double>();
    out.push_back((sum / static_cast<double>(b - a)).cast<float>());
    a = b;
  }
  return out;
}

Points DownsampleTo(const Points& points, double leaf, size_t max_points, double* leaf_used) {
  Points out = VoxelDownsample(points, leaf);
  double l = leaf > 0 ? leaf : 1e-3;
  while (out.size() > max_points) {
    l *= 1.25;
    out = VoxelDownsample(points, l);
  }
  if (leaf_used) *leaf_used = out.size() == points.size() && leaf <= 0 ? 0.0 : l;
  return out;
}

double BoundingDiagonal(const Points& points) {
  if (points.empty()) return 0.0;
  Eigen::Vector3f lo = points[0], hi = points[0];
  for (const Eigen::Vector3f& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return static_cast<double>((hi - lo).norm());
}

Eigen::Vector3f Centroid(const Points& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : points) sum += p.cast<double>();
  return points.empty() ? Eigen::Vector3f::Zero()
                        : Eigen::Vector3f((sum / points.size()).cast<float>());
}

double MedianSpacing(const Points& points, const PointIndex& index) {
  if (points.size() < 2) return 0.0;
  std::vector<double> d;
  const size_t step = std::max<size_t>(1, points.size() / 500);  // a sample is enough
  for (size_t i = 0; i < points.size(); i += step) {
    const std::vector<int> nn = index.Knn(points[i], 2);
    if (nn.size() == 2) d.push_back((points[nn[1]] - points[i]).norm());
  }
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

Points EstimateNormals(const Points& points, const PointIndex& index, double radius) {
  Points normals(points.size(), Eigen::Vector3f::UnitZ());
  const Eigen::Vector3f centroid = Centroid(points);
  for (size_t i = 0; i < points.size(); ++i) {
    std::vector<int> nn = index.Radius(points[i], radius);
    if (nn.size() < 6) nn = index.Knn(points[i], 6);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j : nn) mean += points[j].cast<double>();
    mean /= std::max<size_t>(1, nn.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int j : nn) {
      const Eigen::Vector3d d = points[j].cast<double>() - mean;
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::Vector3d n = eig.eigenvectors().col(0);
    if (nn.size() < 3 || !n.allFinite() || eig.eigenvalues()(1) <= 1e-12) {
      n = (points[i] - centroid).cast<double>();
      if (n.norm() < 1e-9) n = Eigen::Vector3d::UnitZ();
    }
    normals[i] = n.normalized().cast<float>();
  }
  return normals;
}

void OrientOutward(const Points& points, Points* normals) {
  const Eigen::Vector3f c = Centroid(points);
  for (size_t i = 0; i < points.size(); ++i) {
    if ((*normals)[i].dot(points[i] - c) < 0) (*normals)[i] = -(*normals)[i];
  }
}

void OrientTowards(const Points& points, const Eigen::Vector3f& viewpoint, Points* normals) {
  for (size_t i = 0; i < points.size(); ++i) {
    if ((*normals)[i].dot(viewpoint - points[i]) < 0) (*normals)[i] = -(*normals)[i];
  }
}

namespace {

int RayHits(const Eigen::Vector3f& p, const Eigen::Vector3f& dir, const PointIndex& index,
            double step, int steps) {
  int hits = 0;
  for (int k = 2; k <= steps; ++k) {
    if (!index.Radius(p + dir * static_cast<float>(k * step), 0.75 * step).empty()) ++hits;
  }
  return hits;
}

}  // namespace

void OrientByRayEscape(const Points& points, const PointIndex& index, double step, double length,
                       Points* normals) {
  OrientOutward(points, normals);
  if (!(step > 0)) return;
  const int steps = std::max(2, static_cast<int>(length / step));
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f n = (*normals)[i];
    if (RayHits(points[i], -n, index, step, steps) < RayHits(points[i], n, index, step, steps))
      (*normals)[i] = -n;
  }
}

bool Occluded(const Eigen::Vector3f& p, const Eigen::Vector3f& from, const PointIndex& index,
              double radius, double max_length) {
  const Eigen::Vector3f d = from - p;
  const double len = std::min<double>(d.norm(), max_length);
  if (!(radius > 0) || len <= 2 * radius) return false;
  const Eigen::Vector3f u = d.normalized();
  for (double s = 2 * radius; s < len; s += radius) {
    float sq = 0;  // a point within radius: the nearest one is
    if (index.Nearest(p + u * static_cast<float>(s), &sq) >= 0 && sq <= radius * radius)
      return true;
  }
  return false;
}

}  // namespace rendezvous::objects
