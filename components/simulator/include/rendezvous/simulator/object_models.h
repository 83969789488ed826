// Parametric object models for the simulator: boxes and upright cylinders, unions of them per
// class, ray intersection and surface sampling.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace rendezvous::simulator {

enum class Shape { kBox, kCylinder };

std::string ToString(Shape shape);
/// "box" or "cylinder"; nullopt otherwise.
std::optional<Shape> ShapeFromString(const std::string& text);

/// An axis-aligned solid in its parent's frame: a box of full sizes `size`, or a cylinder with
/// its axis along z, diameter size.x() and height size.z() (size.y() must equal size.x()).
struct Primitive {
  Shape shape = Shape::kBox;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();

  Eigen::Vector3d Min() const { return center - 0.5 * size; }
  Eigen::Vector3d Max() const { return center + 0.5 * size; }
  /// Whether p is inside, grown by `margin` (negative: shrunk).
  bool Contains(const Eigen::Vector3d& p, double margin = 0.0) const;
  double SurfaceArea() const;
  /// A point uniformly distributed over the surface.
  Eigen::Vector3d SampleSurface(std::mt19937_64& rng) const;
};

/// Smallest t in [t_min, t_max] at which origin + t * dir crosses the surface of `part`
/// (entry, or exit when the origin is inside); nullopt when it does not. `dir` need not be unit.
std::optional<double> IntersectRay(const Primitive& part, const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& dir, double t_min, double t_max);

/// A class as configured: a name and its parts in any frame (BuildObjectClass recentres them).
struct ObjectClassSpec {
  std::string name;
  std::vector<Primitive> parts;
};

/// A class ready for use. Object frame: origin at the centre of the bounding box, z up, x along
/// the object's front (a chair's backrest is at -x).
struct ObjectClass {
  std::string name;
  std::vector<Primitive> parts;                      ///< object frame
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  ///< full bounding-box size, metres
  std::vector<Eigen::Vector3f> model_points;         ///< surface samples, object frame
};

/// Recentres the parts on their bounding box and samples `num_model_points` surface points. The
/// samples depend only on the spec (seeded by the class name), so every world shares the model.
/// Points that fall inside another part (faces where parts touch) are left out.
ObjectClass BuildObjectClass(const ObjectClassSpec& spec, int num_model_points);

/// The catalogue: chair (seat and backrest), table (top and four legs), bin (cylinder), box,
/// cabinet. Sizes are typical furniture, metres.
std::vector<ObjectClassSpec> BuiltinObjectClasses();
/// The catalogue entry called `name`, or nullopt.
std::optional<ObjectClassSpec> BuiltinObjectClass(const std::string& name);

}  // namespace rendezvous::simulator
