// ReadPcdPoints on pcl::io::loadPCDFile.
#include "rendezvous/objects/point_cloud_io.h"

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::objects {

std::vector<Eigen::Vector3f> ReadPcdPoints(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (pcl::io::loadPCDFile<pcl::PointXYZ>(path, cloud) != 0) {
    throw IoError(path + ": cannot read PCD file");
  }
  std::vector<Eigen::Vector3f> out;
  out.reserve(cloud.size());
  for (const pcl::PointXYZ& p : cloud) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) out.emplace_back(p.x, p.y, p.z);
  }
  return out;
}

}  // namespace rendezvous::objects
