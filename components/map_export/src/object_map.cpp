#include "rendezvous/map_export/object_map.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::map_export {

namespace {

constexpr const char* kFormat = "rendezvous.object_map";

void CheckObject(const MapObject& o) {
  const std::string who = "object " + o.id.ToString();
  if (o.id.kind != KeyKind::kObject) {
    throw ValueError("object id " + o.id.ToString() + " is not an object key");
  }
  if (!o.T_world_object.R.allFinite() || !o.T_world_object.t.allFinite()) {
    throw ValueError(who + ": non-finite pose");
  }
  if (!o.extent_m.allFinite() || (o.extent_m.array() < 0).any()) {
    throw ValueError(who + ": extent must be finite and >= 0");
  }
  if (!o.covariance.allFinite()) throw ValueError(who + ": non-finite covariance");
}

Json Vector(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Reads typed fields and names the JSON path of the first one that is wrong.
class Fields {
 public:
  explicit Fields(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& why) const {
    throw ParseError(source_, 0, path + ": " + why);
  }
  const Json& Member(const Json& object, const std::string& path, const std::string& key) const {
    const Json* v = JsonFind(object, key);
    if (v == nullptr) Fail(Join(path, key), "missing");
    return *v;
  }
  void OnlyKeys(const Json& object, const std::string& path,
                const std::set<std::string>& known) const {
    for (const auto& member : object.items()) {
      if (known.count(member.key()) == 0) Fail(Join(path, member.key()), "unknown field");
    }
  }
  const Json& Object(const Json& v, const std::string& path) const {
    if (!v.is_object()) Fail(path, "expected an object");
    return v;
  }
  const Json& Array(const Json& v, const std::string& path) const {
    if (!v.is_array()) Fail(path, "expected an array");
    return v;
  }
  double Number(const Json& v, const std::string& path) const {
    if (!v.is_number()) Fail(path, "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(path, "non-finite number");
    return d;
  }
  uint64_t Integer(const Json& v, const std::string& path, double max) const {
    const double d = Number(v, path);
    if (d < 0 || d != std::floor(d) || d > max) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "expected an integer in [0, %.0f]", max);
      Fail(path, buf);
    }
    return static_cast<uint64_t>(d);
  }
  std::string String(const Json& v, const std::string& path) const {
    if (!v.is_string()) Fail(path, "expected a string");
    return v.get<std::string>();
  }
  Eigen::VectorXd Numbers(const Json& v, const std::string& path, size_t n) const {
    if (!v.is_array() || v.size() != n) {
      Fail(path, "expected an array of " + std::to_string(n) + " numbers");
    }
    Eigen::VectorXd out(static_cast<Eigen::Index>(n));
    for (size_t i = 0; i < n; ++i) out[i] = Number(v[i], Index(path, i));
    return out;
  }
  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string Index(const std::string& path, size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

 private:
  std::string source_;
};

MapObject ParseObject(const Json& j, const std::string& at, const Fields& f) {
  f.Object(j, at);
  f.OnlyKeys(j, at, {"id", "class", "pose", "extent", "covariance", "observed_by"});
  MapObject o;

  const std::string id_at = Fields::Join(at, "id");
  const Json& id = f.Object(f.Member(j, at, "id"), id_at);
  f.OnlyKeys(id, id_at, {"robot", "index"});
  const auto robot =
      f.Integer(f.Member(id, id_at, "robot"), Fields::Join(id_at, "robot"), 4294967295.0);
  // Indices above 2^53 would not survive the trip through a JSON double.
  const auto index =
      f.Integer(f.Member(id, id_at, "index"), Fields::Join(id_at, "index"), 9007199254740992.0);
  o.id = Key::Object(static_cast<uint32_t>(robot), index);

  o.class_name = f.String(f.Member(j, at, "class"), Fields::Join(at, "class"));
  if (o.class_name.empty()) f.Fail(Fields::Join(at, "class"), "empty class name");

  const std::string pose_at = Fields::Join(at, "pose");
  const Json& pose = f.Object(f.Member(j, at, "pose"), pose_at);
  f.OnlyKeys(pose, pose_at, {"position", "quaternion_xyzw"});
  const Eigen::VectorXd t =
      f.Numbers(f.Member(pose, pose_at, "position"), Fields::Join(pose_at, "position"), 3);
  const std::string q_at = Fields::Join(pose_at, "quaternion_xyzw");
  const Eigen::VectorXd q = f.Numbers(f.Member(pose, pose_at, "quaternion_xyzw"), q_at, 4);
  if (std::abs(1.0 - q.norm()) > 1e-3) {
    f.Fail(q_at, "quaternion norm " + std::to_string(q.norm()) + " is not 1");
  }
  o.T_world_object = Pose3::FromQuaternion(Eigen::Quaterniond(q[3], q[0], q[1], q[2]), t);

  const std::string extent_at = Fields::Join(at, "extent");
  o.extent_m = f.Numbers(f.Member(j, at, "extent"), extent_at, 3);
  for (int i = 0; i < 3; ++i) {
    if (o.extent_m[i] < 0) f.Fail(Fields::Index(extent_at, i), "extent must be >= 0");
  }

  const std::string cov_at = Fields::Join(at, "covariance");
  const Json& cov = f.Member(j, at, "covariance");
  if (!cov.is_array() || cov.size() != 6) {
    f.Fail(cov_at, "expected 6 rows of 6 numbers");
  }
  for (size_t r = 0; r < 6; ++r) {
    o.covariance.row(static_cast<Eigen::Index>(r)) =
        f.Numbers(cov[r], Fields::Index(cov_at, r), 6).transpose();
  }

  const std::string seen_at = Fields::Join(at, "observed_by");
  const Json& seen = f.Array(f.Member(j, at, "observed_by"), seen_at);
  std::set<uint32_t> robots;
  for (size_t i = 0; i < seen.size(); ++i) {
    const auto r =
        static_cast<uint32_t>(f.Integer(seen[i], Fields::Index(seen_at, i), 4294967295.0));
    if (!robots.insert(r).second) {
      f.Fail(Fields::Index(seen_at, i), "robot " + std::to_string(r) + " listed twice");
    }
    o.observed_by.push_back(r);
  }
  return o;
}

}  // namespace

Json ObjectMapToJson(const std::vector<MapObject>& objects) {
  Json list = Json::array();
  for (const MapObject& o : objects) {
    CheckObject(o);
    Json j = Json::object();
    j["id"]["robot"] = o.id.robot_id;
    j["id"]["index"] = o.id.index;
    j["class"] = o.class_name;
    const Eigen::Quaterniond q = o.T_world_object.Quaternion();
    j["pose"]["position"] = Vector(o.T_world_object.t);
    j["pose"]["quaternion_xyzw"] = Vector(Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()));
    j["extent"] = Vector(o.extent_m);
    Json cov = Json::array();
    for (int r = 0; r < 6; ++r) cov.push_back(Vector(o.covariance.row(r).transpose()));
    j["covariance"] = std::move(cov);
    Json seen = Json::array();
    for (uint32_t r : o.observed_by) seen.push_back(r);
    j["observed_by"] = std::move(seen);
    list.push_back(std::move(j));
  }
  Json root = Json::object();
  root["format"] = kFormat;
  root["version"] = kObjectMapJsonVersion;
  root["frame"] = "world";
  root["objects"] = std::move(list);
  return root;
}

std::vector<MapObject> ObjectMapFromJson(const Json& json, const std::string& source) {
  const Fields f(source);
  f.Object(json, "(root)");
  f.OnlyKeys(json, "", {"format", "version", "frame", "objects"});
  if (f.String(f.Member(json, "", "format"), "format") != kFormat) {
    f.Fail("format", std::string("expected \"") + kFormat + "\"");
  }
  const auto version = f.Integer(f.Member(json, "", "version"), "version", 1e9);
  if (version != kObjectMapJsonVersion) {
    f.Fail("version", "unsupported version " + std::to_string(version) + " (expected " +
                          std::to_string(kObjectMapJsonVersion) + ")");
  }
  if (f.String(f.Member(json, "", "frame"), "frame") != "world") {
    f.Fail("frame", "expected \"world\"");
  }
  const Json& list = f.Array(f.Member(json, "", "objects"), "objects");
  std::vector<MapObject> objects;
  std::set<Key> ids;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = Fields::Index("objects", i);
    objects.push_back(ParseObject(list[i], at, f));
    if (!ids.insert(objects.back().id).second) {
      f.Fail(Fields::Join(at, "id"), "duplicate id " + objects.back().id.ToString());
    }
  }
  return objects;
}

void WriteObjectMapJson(const std::vector<MapObject>& objects, const std::string& path) {
  WriteJsonFile(ObjectMapToJson(objects), path);
}

std::vector<MapObject> ReadObjectMapJson(const std::string& path) {
  return ObjectMapFromJson(ReadJsonFile(path), path);
}

std::array<uint8_t, 3> ClassColor(const std::string& class_name) {
  // Sasha Trubetskoy's 20 distinct colours, most distinguishable first.
  static constexpr uint8_t kPalette[][3] = {
      {230, 25, 75},   {60, 180, 75},   {255, 225, 25},  {0, 130, 200},   {245, 130, 48},
      {145, 30, 180},  {70, 240, 240},  {240, 50, 230},  {210, 245, 60},  {250, 190, 212},
      {0, 128, 128},   {220, 190, 255}, {170, 110, 40},  {255, 250, 200}, {128, 0, 0},
      {170, 255, 195}, {128, 128, 0},   {255, 215, 180}, {0, 0, 128},     {128, 128, 128}};
  constexpr size_t kColors = sizeof(kPalette) / sizeof(kPalette[0]);
  uint32_t hash = 2166136261u;  // FNV-1a: std::hash differs between standard libraries
  for (unsigned char c : class_name) {
    hash ^= c;
    hash *= 16777619u;
  }
  const uint8_t* c = kPalette[hash % kColors];
  return {c[0], c[1], c[2]};
}

std::array<Eigen::Vector3d, 8> BoxCorners(const MapObject& object) {
  std::array<Eigen::Vector3d, 8> corners;
  const Eigen::Vector3d half = 0.5 * object.extent_m;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p_object((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(),
                                   (k & 4) ? half.z() : -half.z());
    corners[k] = object.T_world_object * p_object;
  }
  return corners;
}

void WriteObjectsPly(const std::vector<MapObject>& objects, const std::string& path) {
  for (const MapObject& o : objects) CheckObject(o);
  // The six faces as quads of corner indices, counter-clockwise seen from outside
  // (-z, +z, -y, +y, -x, +x); each is split into two triangles because CloudCompare reads
  // triangle meshes only.
  static constexpr int kQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  out << "ply\nformat ascii 1.0\n";
  out << "comment rendezvous object map: " << objects.size()
      << " oriented boxes, 8 vertices and 12 triangles each, world frame, metres\n";
  std::set<std::string> classes;
  for (const MapObject& o : objects) classes.insert(o.class_name);
  for (const std::string& name : classes) {
    const auto c = ClassColor(name);
    std::string printable = name;  // a newline would end the comment and break the header
    for (char& ch : printable) {
      if (static_cast<unsigned char>(ch) < 0x20) ch = '_';
    }
    out << "comment class " << printable << " color " << int{c[0]} << ' ' << int{c[1]} << ' '
        << int{c[2]} << '\n';
  }
  out << "element vertex " << 8 * objects.size() << '\n'
      << "property float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "element face " << 12 * objects.size() << '\n'
      << "property list uchar int vertex_indices\n"
      << "end_header\n";
  char line[128];
  for (const MapObject& o : objects) {
    const auto c = ClassColor(o.class_name);
    for (const Eigen::Vector3d& p : BoxCorners(o)) {
      std::snprintf(line, sizeof(line), "%.9g %.9g %.9g %d %d %d\n", p.x(), p.y(), p.z(), c[0],
                    c[1], c[2]);
      out << line;
    }
  }
  for (size_t i = 0; i < objects.size(); ++i) {
    const size_t base = 8 * i;
    for (const auto& q : kQuads) {
      out << "3 " << base + q[0] << ' ' << base + q[1] << ' ' << base + q[2] << '\n';
      out << "3 " << base + q[0] << ' ' << base + q[2] << ' ' << base + q[3] << '\n';
    }
  }
  out.flush();
  if (!out) throw IoError("error while writing " + path);
}

}  // namespace rendezvous::map_export
