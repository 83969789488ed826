// PCD reading and writing on pcl::io.
#include "rendezvous/objects/point_cloud_io.h"

#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::objects {

std::vector<Eigen::Vector3f> ReadAllPcdPoints(const std::string& path) {
  // PCL 1.13 crashes reading the data of a file whose header is not a PCD header: read and
  // check the header alone first. A missing field would also be filled with zeros.
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 raw;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  if (reader.readHeader(path, raw, origin, orientation, version, data_type, data_index) != 0) {
    throw IoError(path + ": cannot read PCD file (bad header)");
  }
  for (const char* axis : {"x", "y", "z"}) {
    if (pcl::getFieldIndex(raw, axis) < 0) {
      throw IoError(path + ": cannot read PCD file (no '" + axis + "' field)");
    }
  }
  if (raw.point_step == 0) throw IoError(path + ": cannot read PCD file (bad header)");
  if (static_cast<uint64_t>(raw.width) * raw.height == 0) return {};
  if (reader.read(path, raw) != 0) throw IoError(path + ": cannot read PCD file (bad data)");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(raw, cloud);
  std::vector<Eigen::Vector3f> out;
  out.reserve(cloud.size());
  for (const pcl::PointXYZ& p : cloud) out.emplace_back(p.x, p.y, p.z);
  return out;
}

std::vector<Eigen::Vector3f> ReadPcdPoints(const std::string& path) {
  std::vector<Eigen::Vector3f> out = ReadAllPcdPoints(path);
  out.erase(std::remove_if(out.begin(), out.end(),
                           [](const Eigen::Vector3f& p) { return !p.allFinite(); }),
            out.end());
  return out;
}

void WritePcdPoints(const std::string& path, const std::vector<Eigen::Vector3f>& points) {
  if (points.empty()) throw IoError(path + ": cannot write an empty binary PCD file");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.reserve(points.size());
  for (const Eigen::Vector3f& p : points) cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  cloud.is_dense = std::all_of(points.begin(), points.end(),
                               [](const Eigen::Vector3f& p) { return p.allFinite(); });
  int rc = -1;
  try {
    rc = pcl::io::savePCDFileBinary(path, cloud);
  } catch (const std::exception& e) {
    throw IoError(path + ": cannot write PCD file: " + e.what());
  }
  if (rc != 0) throw IoError(path + ": cannot write PCD file");
}

}  // namespace rendezvous::objects
