// The object catalogue: the classes a robot knows (names, sizes, yaw symmetry, model clouds),
// read from a folder so that robots need no simulator. One reader and one writer.
//
// Format: a folder with catalogue.yaml and the model clouds it names, e.g.
//   classes:                    # in class-id order: classes[i] has class id i
//     - name: chair
//       extent: [0.5, 0.5, 0.9] # full bounding-box size x y z, metres, each > 0
//       yaw_symmetry: 1         # order about the object's z: 0 continuous, 1 none, 2, 4, ...
//       model: models/chair.pcd # relative to the folder; PCD (ascii or binary), x y z
// Model points are in the object frame: origin at the centre of the bounding box, z up.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace rendezvous::objects {

struct CatalogueClass {
  std::string name;                                  ///< unique, non-empty
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  ///< full bounding-box size, metres
  int yaw_symmetry_order = 1;  ///< 0 continuous, 1 none, k: the model repeats every 2 pi / k
  std::vector<Eigen::Vector3f> model_points;  ///< object frame, metres, finite, non-empty
};

struct ObjectCatalogue {
  std::vector<CatalogueClass> classes;  ///< class id = index

  /// Class id of `name`, or -1.
  int Find(const std::string& name) const;
  /// False, with `why` naming the class and field, for an empty name, a repeated name, an
  /// extent that is not finite and > 0, a symmetry order outside [0, kMaxYawSymmetryOrder], or
  /// a model without points or with a non-finite point.
  bool IsValid(std::string* why) const;
};

inline constexpr int kMaxYawSymmetryOrder = 360;
/// The catalogue's file inside its folder.
inline constexpr char kCatalogueFileName[] = "catalogue.yaml";

/// Reads `path` (catalogue.yaml or its folder). Throws IoError when catalogue.yaml cannot be
/// opened, ConfigError naming the file, line and field (classes[2].extent, ...) for a missing
/// field, an unknown key, a bad number, an extent <= 0, a repeated name, a bad symmetry order,
/// and for a model that is missing, unreadable, empty or has a non-finite point.
ObjectCatalogue ReadCatalogue(const std::string& path);

/// Writes `dir`/catalogue.yaml and `dir`/models/<name>.pcd (binary x y z float32), creating the
/// folders. Throws ConfigError when !catalogue.IsValid(), IoError when a file cannot be written.
void WriteCatalogue(const ObjectCatalogue& catalogue, const std::string& dir);

}  // namespace rendezvous::objects
