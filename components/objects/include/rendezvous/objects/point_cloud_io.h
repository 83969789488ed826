// Reading and writing point clouds as PCD files (real data: the PCL test scenes, segmented
// models; the object catalogue's model clouds).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace rendezvous::objects {

/// The x y z of every finite point of a PCD file (any field layout or encoding PCL reads),
/// metres, in the file's frame (ReadPcd's points). Throws IoError naming the path when it cannot
/// be opened, ParseError (file, line, reason) when it is malformed or has no x, y or z field.
std::vector<Eigen::Vector3f> ReadPcdPoints(const std::string& path);

/// As ReadPcdPoints, but every point in file order, non-finite ones included.
std::vector<Eigen::Vector3f> ReadAllPcdPoints(const std::string& path);

/// Writes `points` as an unorganised PCD (fields x y z, float32; WritePcd). Throws IoError
/// naming the path when the file cannot be written or `points` is empty.
void WritePcdPoints(const std::string& path, const std::vector<Eigen::Vector3f>& points);

}  // namespace rendezvous::objects
