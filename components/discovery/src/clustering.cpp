// Euclidean clustering: connected components on the pixel grid for organised clouds (linear
// time), a kd-tree radius search (PCL) otherwise.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>

#include "discovery_internal.h"
#include "rendezvous/interfaces/union_find.h"

namespace rendezvous::discovery::internal {
namespace {

// Neighbouring pixels (right, below) closer than the tolerance are joined; the clusters come in
// order of their first pixel in `indices`.
std::vector<std::vector<uint32_t>> OrganisedClusters(const Cloud& cloud,
                                                     const std::vector<uint32_t>& indices,
                                                     float tolerance) {
  // slot[pixel] = position in `indices` + 1, 0 when the pixel is not in the set.
  std::vector<uint32_t> slot(cloud.size(), 0);
  for (size_t k = 0; k < indices.size(); ++k) slot[indices[k]] = static_cast<uint32_t>(k + 1);
  UnionFind joined(indices.size());
  const float tol2 = tolerance * tolerance;
  const uint32_t w = cloud.width;
  for (size_t k = 0; k < indices.size(); ++k) {
    const uint32_t i = indices[k];
    const uint32_t col = i % w;
    const uint32_t right = col + 1 < w ? i + 1 : 0;
    const uint32_t down = i + w < cloud.size() ? i + w : 0;
    for (uint32_t j : {right, down}) {
      if (j == 0 || slot[j] == 0) continue;
      if ((cloud.points[i] - cloud.points[j]).squaredNorm() > tol2) continue;
      joined.Union(k, slot[j] - 1);
    }
  }
  std::vector<std::vector<uint32_t>> groups;
  for (const std::vector<size_t>& members : joined.Groups()) {
    std::vector<uint32_t>& group = groups.emplace_back();
    group.reserve(members.size());
    for (size_t k : members) group.push_back(indices[k]);
  }
  return groups;
}

std::vector<std::vector<uint32_t>> KdTreeClusters(const Cloud& cloud,
                                                  const std::vector<uint32_t>& indices,
                                                  float tolerance) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr pts(new pcl::PointCloud<pcl::PointXYZ>);
  pts->reserve(indices.size());
  for (uint32_t i : indices) {
    const Eigen::Vector3f& p = cloud.points[i];
    pts->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  pcl::search::KdTree<pcl::PointXYZ> tree(false);
  tree.setInputCloud(pts);
  std::vector<char> seen(indices.size(), 0);
  std::vector<std::vector<uint32_t>> groups;
  pcl::Indices found;
  std::vector<float> dist2;
  for (size_t seed = 0; seed < indices.size(); ++seed) {
    if (seen[seed]) continue;
    std::vector<uint32_t> queue{static_cast<uint32_t>(seed)};
    seen[seed] = 1;
    for (size_t q = 0; q < queue.size(); ++q) {
      tree.radiusSearch(static_cast<pcl::index_t>(queue[q]), tolerance, found, dist2);
      for (const auto j : found) {
        if (!seen[j]) {
          seen[j] = 1;
          queue.push_back(static_cast<uint32_t>(j));
        }
      }
    }
    std::vector<uint32_t> group;
    group.reserve(queue.size());
    for (uint32_t q : queue) group.push_back(indices[q]);
    std::sort(group.begin(), group.end());
    groups.push_back(std::move(group));
  }
  return groups;
}

}  // namespace

std::vector<std::vector<uint32_t>> ClusterPoints(const Cloud& cloud,
                                                 const std::vector<uint32_t>& indices,
                                                 double tolerance) {
  if (indices.empty()) return {};
  const bool organised =
      cloud.IsOrganized() && static_cast<size_t>(cloud.width) * cloud.height == cloud.size();
  if (organised) {
    auto groups = OrganisedClusters(cloud, indices, static_cast<float>(tolerance));
    for (auto& g : groups) std::sort(g.begin(), g.end());
    return groups;
  }
  return KdTreeClusters(cloud, indices, static_cast<float>(tolerance));
}

}  // namespace rendezvous::discovery::internal
