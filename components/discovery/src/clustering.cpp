// Euclidean clustering: connected components on the pixel grid for organised clouds (linear
// time), a kd-tree radius search (PCL) otherwise.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <numeric>

#include "discovery_internal.h"

namespace rendezvous::discovery::internal {
namespace {

uint32_t Find(std::vector<uint32_t>& parent, uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

std::vector<std::vector<uint32_t>> OrganisedComponents(const Cloud& cloud,
                                                       const std::vector<uint32_t>& indices,
                                                       float tolerance) {
  // slot[pixel] = position in `indices` + 1, 0 when the pixel is not in the set.
  std::vector<uint32_t> slot(cloud.size(), 0);
  for (size_t k = 0; k < indices.size(); ++k) slot[indices[k]] = static_cast<uint32_t>(k + 1);
  std::vector<uint32_t> parent(indices.size());
  std::iota(parent.begin(), parent.end(), 0u);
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
      const uint32_t a = Find(parent, static_cast<uint32_t>(k));
      const uint32_t b = Find(parent, slot[j] - 1);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<int> group_of_root(indices.size(), -1);
  std::vector<std::vector<uint32_t>> groups;
  for (size_t k = 0; k < indices.size(); ++k) {
    const uint32_t r = Find(parent, static_cast<uint32_t>(k));
    if (group_of_root[r] < 0) {
      group_of_root[r] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[group_of_root[r]].push_back(indices[k]);
  }
  return groups;
}

std::vector<std::vector<uint32_t>> KdTreeComponents(const Cloud& cloud,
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
    auto groups = OrganisedComponents(cloud, indices, static_cast<float>(tolerance));
    for (auto& g : groups) std::sort(g.begin(), g.end());
    return groups;
  }
  return KdTreeComponents(cloud, indices, static_cast<float>(tolerance));
}

}  // namespace rendezvous::discovery::internal
