// Reading point clouds from PCD files (real data: the PCL test scenes, segmented models).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace rendezvous::objects {

/// The x y z of every finite point of a PCD file (any field layout or encoding PCL reads),
/// metres, in the file's frame. Throws IoError naming the path when it cannot be read.
std::vector<Eigen::Vector3f> ReadPcdPoints(const std::string& path);

}  // namespace rendezvous::objects
