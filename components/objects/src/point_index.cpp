// PointIndex on pcl::KdTreeFLANN.
#include "point_index.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <flann/flann.hpp>

namespace rendezvous::objects {

struct PointIndex::Impl {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  // Nearest goes to the same FLANN tree type (single kd-tree, leaf size 15, exact search) but
  // directly: KdTreeFLANN's single query opens an OpenMP region per call, which dominated the
  // cost of alignment (ICP and the coverage tests make hundreds of thousands of queries).
  std::vector<float> data;
  std::unique_ptr<flann::KDTreeSingleIndex<flann::L2_Simple<float>>> nearest;
  flann::SearchParams params{-1, 0.0f, true};
};

PointIndex::PointIndex(const std::vector<Eigen::Vector3f>& points)
    : impl_(std::make_unique<Impl>()), size_(points.size()) {
  impl_->cloud->reserve(points.size());
  for (const Eigen::Vector3f& p : points)
    impl_->cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  if (points.empty()) return;
  impl_->tree.setInputCloud(impl_->cloud);
  impl_->data.reserve(3 * points.size());
  for (const Eigen::Vector3f& p : points)
    impl_->data.insert(impl_->data.end(), {p.x(), p.y(), p.z()});
  impl_->nearest = std::make_unique<flann::KDTreeSingleIndex<flann::L2_Simple<float>>>(
      flann::Matrix<float>(impl_->data.data(), points.size(), 3),
      flann::KDTreeSingleIndexParams(15));
  impl_->nearest->buildIndex();
}

PointIndex::~PointIndex() = default;

int PointIndex::Nearest(const Eigen::Vector3f& q, float* squared_distance) const {
  if (size_ == 0 || !q.allFinite()) return -1;
  size_t index = 0;
  float sq = 0;
  thread_local flann::KNNSimpleResultSet<float> result(1);
  result.clear();
  const float query[3] = {q.x(), q.y(), q.z()};
  impl_->nearest->findNeighbors(result, query, impl_->params);
  if (result.size() < 1) return -1;
  result.copy(&index, &sq, 1);
  if (squared_distance) *squared_distance = sq;
  return static_cast<int>(index);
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
