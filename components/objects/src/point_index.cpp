// PointIndex on pcl::KdTreeFLANN.
#include "point_index.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

namespace rendezvous::objects {

struct PointIndex::Impl {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  std::vector<int> idx;
  std::vector<float> sq;
};

PointIndex::PointIndex(const std::vector<Eigen::Vector3f>& points)
    : impl_(std::make_unique<Impl>()), size_(points.size()) {
  impl_->cloud->reserve(points.size());
  for (const Eigen::Vector3f& p : points)
    impl_->cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  if (!points.empty()) impl_->tree.setInputCloud(impl_->cloud);
}

PointIndex::~PointIndex() = default;

int PointIndex::Nearest(const Eigen::Vector3f& q, float* squared_distance) const {
  if (size_ == 0) return -1;
  std::vector<int> idx(1);
  std::vector<float> sq(1);
  if (impl_->tree.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, idx, sq) < 1) return -1;
  if (squared_distance) *squared_distance = sq[0];
  return idx[0];
}

std::vector<int> PointIndex::Knn(const Eigen::Vector3f& q, int k) const {
  std::vector<int> idx;
  if (size_ == 0 || k <= 0) return idx;
  std::vector<float> sq;
  impl_->tree.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), k, idx, sq);
  return idx;
}

std::vector<int> PointIndex::Radius(const Eigen::Vector3f& q, double radius) const {
  std::vector<int> idx;
  if (size_ == 0 || !(radius > 0)) return idx;
  std::vector<float> sq;
  impl_->tree.radiusSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), radius, idx, sq);
  return idx;
}

}  // namespace rendezvous::objects
