// Point clouds as plain structs, and PCD files read and written behind PCL (a private dependency).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rendezvous::discovery {

/// A point cloud in file order. Organised clouds (height > 1) are row-major images of
/// width x height points; invalid pixels stay in place as NaN points.
struct Cloud {
  uint32_t width = 0;   ///< points per row (organised) or the point count (height == 1)
  uint32_t height = 0;  ///< rows; 1 for an unorganised cloud, 0 for an empty one
  std::vector<Eigen::Vector3f> points;  ///< metres, sensor frame; NaN marks an invalid point
  std::vector<uint32_t> labels;         ///< per-point `label` field, or empty when the file has none
  std::vector<uint32_t> rgba;           ///< packed 0xAARRGGBB per point, or empty without rgb/rgba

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

/// Writes `cloud`'s points (same order, same width and height, NaNs kept), its colours when it
/// has them, and a uint32 `label` field holding `labels` (one per point), binary_compressed.
/// Throws IoError when the file cannot be written; aborts when labels.size() != cloud.size().
void WriteLabelledPcd(const std::string& path, const Cloud& cloud,
                      const std::vector<uint32_t>& labels);

}  // namespace rendezvous::discovery
