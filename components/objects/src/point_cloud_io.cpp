// The points of PCD files, through the one PCD reader and writer (cloud.h).
#include "rendezvous/objects/point_cloud_io.h"

#include <algorithm>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/objects/cloud.h"

namespace rendezvous::objects {

std::vector<Eigen::Vector3f> ReadAllPcdPoints(const std::string& path) {
  return ReadPcd(path).points;
}

std::vector<Eigen::Vector3f> ReadPcdPoints(const std::string& path) {
  std::vector<Eigen::Vector3f> out = ReadAllPcdPoints(path);
  out.erase(std::remove_if(out.begin(), out.end(),
                           [](const Eigen::Vector3f& p) { return !p.allFinite(); }),
            out.end());
  return out;
}

void WritePcdPoints(const std::string& path, const std::vector<Eigen::Vector3f>& points) {
  if (points.empty()) throw IoError(path + ": cannot write an empty point cloud");
  WritePcd(path, MakeCloud(points));
}

}  // namespace rendezvous::objects
