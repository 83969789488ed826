// Point clouds as plain structs, and the one PCD reader and writer (PCL behind the .cpp).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rendezvous::objects {

/// A point cloud in file order. Organised clouds (height > 1) are row-major images of
/// width x height points; invalid pixels stay in place as NaN points.
struct Cloud {
  uint32_t width = 0;   ///< points per row (organised) or the point count (height == 1)
  uint32_t height = 0;  ///< rows; 1 for an unorganised cloud, 0 for an empty one
  std::vector<Eigen::Vector3f> points;  ///< metres, sensor frame; NaN marks an invalid point
  std::vector<uint32_t> labels;  ///< per-point `label` field, or empty when the file has none
  std::vector<uint32_t> rgba;    ///< packed 0xAARRGGBB per point, or empty without rgb/rgba

  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool IsOrganized() const { return height > 1; }
  /// Number of points with finite x, y and z.
  size_t NumValid() const;
};

/// An unorganised cloud (height 1) of the given points, no labels or colours.
Cloud MakeCloud(std::vector<Eigen::Vector3f> points);

/// Reads a PCD file (ascii, binary or binary_compressed; organised or not). x, y, z are
/// required; `label` and `rgb`/`rgba` are read when present, other fields are ignored.
/// Throws IoError when the file cannot be opened and ParseError (file, line, reason) when the
/// header or the data section is malformed.
Cloud ReadPcd(const std::string& path);

/// Writes `cloud`'s points (same order, same width and height, NaNs kept), its colours and its
/// labels (a uint32 `label` field) when it has one per point, binary_compressed (ascii when
/// empty). Throws IoError when the file cannot be written.
void WritePcd(const std::string& path, const Cloud& cloud);

/// WritePcd with `labels` (one per point) as the `label` field. Throws ProblemError when
/// labels.size() != cloud.size(), IoError when the file cannot be written.
void WriteLabelledPcd(const std::string& path, const Cloud& cloud,
                      const std::vector<uint32_t>& labels);

}  // namespace rendezvous::objects
