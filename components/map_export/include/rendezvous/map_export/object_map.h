// The team's object map as files: JSON (lossless, read back) and PLY boxes (for MeshLab,
// CloudCompare).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/keys.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::map_export {

/// One object landmark of the map: an oriented box of a known class.
struct MapObject {
  Key id = Key::Object(0, 0);  ///< {robot that first mapped it, index}; kind kObject
  std::string class_name;
  Pose3 T_world_object;                                ///< box centre and axes in the world frame
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();  ///< full side lengths along the box axes
  /// Covariance of T_world_object in tangent order (x y z rx ry rz) with the optimizer's
  /// retraction: t <- t + dt (world frame), R <- R Exp(dtheta) (object frame).
  Matrix6 covariance = Matrix6::Zero();
  std::vector<uint32_t> observed_by;  ///< robots that detected it
};

/// Version of the JSON layout below; ReadObjectMap* rejects other versions.
inline constexpr int kObjectMapJsonVersion = 1;

/// {"format": "rendezvous.object_map", "version": 1, "frame": "world", "objects": [{"id":
/// {"robot", "index"}, "class", "pose": {"position": [x, y, z], "quaternion_xyzw": [x, y, z,
/// w]}, "extent": [x, y, z], "covariance": 6 rows of 6, "observed_by": [robots]}, ...]}.
/// Throws ValueError naming the object for a non-object key, a non-finite value or
/// a negative extent.
Json ObjectMapToJson(const std::vector<MapObject>& objects);
/// Inverse of ObjectMapToJson. Throws ParseError(source, 0, "objects[2].pose.position: ...")
/// naming the JSON path of the first missing, unknown, mistyped or out-of-range field;
/// quaternions with |1 - |q|| > 1e-3 are rejected, others normalised; ids must be unique.
std::vector<MapObject> ObjectMapFromJson(const Json& json, const std::string& source);

/// Throws IoError naming the path when it cannot be written.
void WriteObjectMapJson(const std::vector<MapObject>& objects, const std::string& path);
/// Throws IoError when unreadable, ParseError (JSON syntax with its line, or a field) otherwise.
std::vector<MapObject> ReadObjectMapJson(const std::string& path);

/// ASCII PLY mesh: per object 8 vertices (x y z, red green blue by class) and 12 triangles
/// wound counter-clockwise seen from outside; a `comment` line per class names its colour.
/// Throws IoError naming the path, ValueError as ObjectMapToJson.
void WriteObjectsPly(const std::vector<MapObject>& objects, const std::string& path);

/// The colour of a class in every export (stable across runs and platforms): a fixed palette
/// indexed by a hash of the name.
std::array<uint8_t, 3> ClassColor(const std::string& class_name);

/// Corners of the object's box in the world frame; corner k has the sign pattern of its bits
/// (bit 0: x, bit 1: y, bit 2: z; set = +extent/2).
std::array<Eigen::Vector3d, 8> BoxCorners(const MapObject& object);

}  // namespace rendezvous::map_export
