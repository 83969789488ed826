#include "rendezvous/simulator/object_models.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rendezvous::simulator {

std::string ToString(Shape shape) { return shape == Shape::kBox ? "box" : "cylinder"; }

std::optional<Shape> ShapeFromString(const std::string& text) {
  if (text == "box") return Shape::kBox;
  if (text == "cylinder") return Shape::kCylinder;
  return std::nullopt;
}

bool Primitive::Contains(const Eigen::Vector3d& p, double margin) const {
  const Eigen::Vector3d d = (p - center).cwiseAbs();
  const Eigen::Vector3d half = 0.5 * size + Eigen::Vector3d::Constant(margin);
  if (d.z() > half.z()) return false;
  if (shape == Shape::kBox) return d.x() <= half.x() && d.y() <= half.y();
  return std::hypot(d.x(), d.y()) <= half.x();
}

double Primitive::SurfaceArea() const {
  if (shape == Shape::kBox) {
    return 2.0 * (size.x() * size.y() + size.y() * size.z() + size.x() * size.z());
  }
  const double r = 0.5 * size.x();
  return 2.0 * M_PI * r * size.z() + 2.0 * M_PI * r * r;
}

Eigen::Vector3d Primitive::SampleSurface(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d h = 0.5 * size;
  if (shape == Shape::kBox) {
    // Pick a face pair by area, then a side, then a point on the face.
    const double axy = size.x() * size.y(), ayz = size.y() * size.z(), axz = size.x() * size.z();
    const double pick = u(rng) * (axy + ayz + axz);
    const double sign = u(rng) < 0.5 ? -1.0 : 1.0;
    Eigen::Vector3d p(h.x() * (2 * u(rng) - 1), h.y() * (2 * u(rng) - 1), h.z() * (2 * u(rng) - 1));
    if (pick < axy) {
      p.z() = sign * h.z();
    } else if (pick < axy + ayz) {
      p.x() = sign * h.x();
    } else {
      p.y() = sign * h.y();
    }
    return center + p;
  }
  const double r = h.x();
  const double side = 2.0 * M_PI * r * size.z(), cap = M_PI * r * r;
  const double phi = 2.0 * M_PI * u(rng);
  if (u(rng) * (side + 2.0 * cap) < side) {
    return center + Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), h.z() * (2 * u(rng) - 1));
  }
  const double rho = r * std::sqrt(u(rng));  // uniform over the disc
  const double z = u(rng) < 0.5 ? -h.z() : h.z();
  return center + Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z);
}

namespace {

// First crossing of [t_near, t_far] with [t_min, t_max]: entry if ahead, else exit (inside).
std::optional<double> FirstCrossing(double t_near, double t_far, double t_min, double t_max) {
  if (t_near > t_far) return std::nullopt;
  if (t_near >= t_min && t_near <= t_max) return t_near;
  if (t_far >= t_min && t_far <= t_max && t_near < t_min) return t_far;
  return std::nullopt;
}

// Slab interval of a ray within [lo, hi] along one axis.
void Slab(double o, double d, double lo, double hi, double* t_near, double* t_far) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (std::abs(d) < 1e-15) {
    if (o < lo || o > hi) *t_near = kInf;  // parallel and outside: empty
    return;
  }
  double a = (lo - o) / d, b = (hi - o) / d;
  if (a > b) std::swap(a, b);
  *t_near = std::max(*t_near, a);
  *t_far = std::min(*t_far, b);
}

}  // namespace

std::optional<double> IntersectRay(const Primitive& part, const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& dir, double t_min, double t_max) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d lo = part.Min(), hi = part.Max();
  double t_near = -kInf, t_far = kInf;
  Slab(origin.z(), dir.z(), lo.z(), hi.z(), &t_near, &t_far);
  if (part.shape == Shape::kBox) {
    Slab(origin.x(), dir.x(), lo.x(), hi.x(), &t_near, &t_far);
    Slab(origin.y(), dir.y(), lo.y(), hi.y(), &t_near, &t_far);
    return FirstCrossing(t_near, t_far, t_min, t_max);
  }
  // Infinite upright cylinder in x-y, intersected with the z slab.
  const double r = 0.5 * part.size.x();
  const double ox = origin.x() - part.center.x(), oy = origin.y() - part.center.y();
  const double a = dir.x() * dir.x() + dir.y() * dir.y();
  const double c = ox * ox + oy * oy - r * r;
  if (a < 1e-15) {
    if (c > 0) return std::nullopt;  // vertical ray outside the disc
  } else {
    const double b = ox * dir.x() + oy * dir.y();
    const double disc = b * b - a * c;
    if (disc < 0) return std::nullopt;
    const double s = std::sqrt(disc);
    t_near = std::max(t_near, (-b - s) / a);
    t_far = std::min(t_far, (-b + s) / a);
  }
  return FirstCrossing(t_near, t_far, t_min, t_max);
}

ObjectClass BuildObjectClass(const ObjectClassSpec& spec, int num_model_points) {
  ObjectClass c;
  c.name = spec.name;
  c.parts = spec.parts;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Primitive& p : c.parts) {
    lo = lo.cwiseMin(p.Min());
    hi = hi.cwiseMax(p.Max());
  }
  if (c.parts.empty()) return c;
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  for (Primitive& p : c.parts) p.center -= mid;
  c.extent = hi - lo;

  // FNV-1a of the name: the model is a property of the class, not of the world's seed.
  uint64_t seed = 1469598103934665603ull;
  for (char ch : c.name) seed = (seed ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  std::mt19937_64 rng(seed);
  std::vector<double> area;
  for (const Primitive& p : c.parts) area.push_back(p.SurfaceArea());
  std::discrete_distribution<size_t> pick(area.begin(), area.end());
  // Bounded attempts: a part buried in others contributes nothing but must not hang us.
  for (int attempt = 0; attempt < 100 * num_model_points &&
                        static_cast<int>(c.model_points.size()) < num_model_points;
       ++attempt) {
    const size_t i = pick(rng);
    const Eigen::Vector3d p = c.parts[i].SampleSurface(rng);
    bool buried = false;
    for (size_t j = 0; j < c.parts.size() && !buried; ++j) {
      buried = j != i && c.parts[j].Contains(p, -1e-6);
    }
    if (!buried) c.model_points.push_back(p.cast<float>());
  }
  return c;
}

namespace {
Primitive Box(double cx, double cy, double cz, double sx, double sy, double sz) {
  return {Shape::kBox, Eigen::Vector3d(cx, cy, cz), Eigen::Vector3d(sx, sy, sz)};
}
}  // namespace

std::vector<ObjectClassSpec> BuiltinObjectClasses() {
  // Parts are written with the floor at z = 0; BuildObjectClass recentres them.
  std::vector<ObjectClassSpec> out;
  out.push_back(
      {"chair", {Box(0, 0, 0.225, 0.5, 0.5, 0.45), Box(-0.21, 0, 0.675, 0.08, 0.5, 0.45)}});
  ObjectClassSpec table{"table", {Box(0, 0, 0.725, 1.2, 0.8, 0.05)}};
  for (double sx : {-0.55, 0.55}) {
    for (double sy : {-0.35, 0.35}) table.parts.push_back(Box(sx, sy, 0.35, 0.06, 0.06, 0.7));
  }
  out.push_back(table);
  out.push_back(
      {"bin", {{Shape::kCylinder, Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0.4, 0.4, 0.6)}}});
  out.push_back({"box", {Box(0, 0, 0.2, 0.6, 0.4, 0.4)}});
  out.push_back({"cabinet", {Box(0, 0, 0.6, 0.8, 0.4, 1.2)}});
  return out;
}

std::optional<ObjectClassSpec> BuiltinObjectClass(const std::string& name) {
  for (const ObjectClassSpec& s : BuiltinObjectClasses()) {
    if (s.name == name) return s;
  }
  return std::nullopt;
}

}  // namespace rendezvous::simulator
