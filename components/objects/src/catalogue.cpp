// The object catalogue's reader and writer (catalogue.yaml through ParamNode, models as PCD).
#include "rendezvous/objects/catalogue.h"

#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/objects/point_cloud_io.h"

namespace rendezvous::objects {
namespace fs = std::filesystem;
namespace {

const std::set<std::string> kClassKeys = {"name", "extent", "yaw_symmetry", "model"};

// Shortest text that reads back as the same double.
std::string Number(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, result.ptr);
}

bool IsPlain(const std::string& s) {
  if (s == "null" || s == "Null" || s == "NULL") return false;  // YAML's null, not a string
  if (s.empty() || !(std::isalnum(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.' &&
        c != '/') {
      return false;
    }
  }
  return true;
}

// A YAML scalar that reads back as `s`: plain when it is a simple word, else double-quoted.
std::string YamlString(const std::string& s) {
  if (IsPlain(s)) return s;
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

// A file name for the class's model: its name with anything but [A-Za-z0-9_-] replaced.
std::string ModelFileName(const std::string& name, size_t id, std::set<std::string>* used) {
  std::string stem;
  for (unsigned char c : name) {
    stem += std::isalnum(c) || c == '_' || c == '-' ? static_cast<char>(c) : '_';
  }
  while (used->count(stem)) stem += "_" + std::to_string(id);
  used->insert(stem);
  return "models/" + stem + ".pcd";
}

CatalogueClass ReadClass(const ParamNode& item, const fs::path& folder) {
  item.RequireOnlyKeys(kClassKeys);
  for (const std::string& key : kClassKeys) {
    if (!item.Has(key)) throw ConfigError(item.Where(key), "is required");
  }
  CatalogueClass c;
  c.name = item.RequireString("name");
  if (c.name.empty()) throw ConfigError(item.Where("name"), "must not be empty");

  const std::vector<double> extent = item.GetDoubleList("extent", {});
  if (extent.size() != 3) {
    throw ConfigError(item.Where("extent"),
                      "expected [x, y, z], got " + std::to_string(extent.size()) + " numbers");
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (!(extent[axis] > 0)) {
      throw ConfigError(item.Where("extent"), std::string("the ") + "xyz"[axis] +
                                                  " size must be > 0 metres, got " +
                                                  Number(extent[axis]));
    }
    c.extent[axis] = extent[axis];
  }

  const long order = item.RequireInt("yaw_symmetry");
  if (order < 0 || order > kMaxYawSymmetryOrder) {
    throw ConfigError(item.Where("yaw_symmetry"),
                      "must be 0 (continuous), 1 (none) or an order up to " +
                          std::to_string(kMaxYawSymmetryOrder) + ", got " + std::to_string(order));
  }
  c.yaw_symmetry_order = static_cast<int>(order);

  const std::string model = item.RequireString("model");
  if (model.empty()) throw ConfigError(item.Where("model"), "must not be empty");
  if (fs::path(model).is_absolute()) {
    throw ConfigError(item.Where("model"),
                      "must be relative to the catalogue's folder, got " + model);
  }
  const fs::path file = folder / model;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw ConfigError(item.Where("model"), "no such file " + file.string());
  }
  try {
    c.model_points = ReadAllPcdPoints(file.string());
  } catch (const Error& e) {
    throw ConfigError(item.Where("model"), e.what());
  }
  if (c.model_points.empty()) {
    throw ConfigError(item.Where("model"), file.string() + " has no points");
  }
  for (size_t i = 0; i < c.model_points.size(); ++i) {
    if (!c.model_points[i].allFinite()) {
      throw ConfigError(item.Where("model"),
                        file.string() + ": point " + std::to_string(i) + " is not finite");
    }
  }
  return c;
}

}  // namespace

int ObjectCatalogue::Find(const std::string& name) const {
  for (size_t i = 0; i < classes.size(); ++i) {
    if (classes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

bool ObjectCatalogue::IsValid(std::string* why) const {
  std::string local;
  if (!why) why = &local;
  auto fail = [why](const std::string& message) {
    *why = message;
    return false;
  };
  std::set<std::string> names;
  for (size_t i = 0; i < classes.size(); ++i) {
    const CatalogueClass& c = classes[i];
    const std::string at = "classes[" + std::to_string(i) + "]";
    if (c.name.empty()) return fail(at + ".name: must not be empty");
    if (!names.insert(c.name).second) return fail(at + ".name: repeats '" + c.name + "'");
    if (!c.extent.allFinite() || !(c.extent.minCoeff() > 0)) {
      return fail(at + ".extent: must be finite and > 0");
    }
    if (c.yaw_symmetry_order < 0 || c.yaw_symmetry_order > kMaxYawSymmetryOrder) {
      return fail(at + ".yaw_symmetry: must be in [0, " + std::to_string(kMaxYawSymmetryOrder) +
                  "]");
    }
    if (c.model_points.empty()) return fail(at + ".model: has no points");
    for (const Eigen::Vector3f& p : c.model_points) {
      if (!p.allFinite()) return fail(at + ".model: has a non-finite point");
    }
  }
  return true;
}

ObjectCatalogue ReadCatalogue(const std::string& path) {
  std::error_code ec;
  const fs::path yaml =
      fs::is_directory(path, ec) ? fs::path(path) / kCatalogueFileName : fs::path(path);
  const ParamNode root = ParamNode::LoadFile(yaml.string());
  root.RequireOnlyKeys({"classes"});
  if (!root.Has("classes")) throw ConfigError(root.Where("classes"), "is required");
  const std::vector<ParamNode> items = root.Items("classes");
  if (items.empty()) throw ConfigError(root.Where("classes"), "must list at least one class");
  ObjectCatalogue catalogue;
  for (const ParamNode& item : items) {
    CatalogueClass c = ReadClass(item, yaml.parent_path());
    const int first = catalogue.Find(c.name);
    if (first >= 0) {
      throw ConfigError(item.Where("name"),
                        "repeats '" + c.name + "' (classes[" + std::to_string(first) + "])");
    }
    catalogue.classes.push_back(std::move(c));
  }
  return catalogue;
}

void WriteCatalogue(const ObjectCatalogue& catalogue, const std::string& dir) {
  std::string why;
  if (!catalogue.IsValid(&why)) throw ConfigError(dir, "invalid catalogue: " + why);
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "models", ec);
  if (ec) throw IoError(dir + ": cannot create the folder: " + ec.message());
  const fs::path yaml_path = fs::path(dir) / kCatalogueFileName;
  std::ofstream yaml(yaml_path);
  if (!yaml) throw IoError(yaml_path.string() + ": cannot write");
  yaml << "# Object catalogue: classes in class-id order. extent: full bounding-box size x y z,\n"
          "# metres; yaw_symmetry: order about the object's z (0 continuous, 1 none, 2, 4, ...);\n"
          "# model: PCD file of surface points in the object frame (bounding-box centre, z up).\n"
          "classes:\n";
  std::set<std::string> used;
  for (size_t i = 0; i < catalogue.classes.size(); ++i) {
    const CatalogueClass& c = catalogue.classes[i];
    const std::string model = ModelFileName(c.name, i, &used);
    WritePcdPoints((fs::path(dir) / model).string(), c.model_points);
    yaml << "  - name: " << YamlString(c.name) << "\n"
         << "    extent: [" << Number(c.extent.x()) << ", " << Number(c.extent.y()) << ", "
         << Number(c.extent.z()) << "]\n"
         << "    yaw_symmetry: " << c.yaw_symmetry_order << "\n"
         << "    model: " << YamlString(model) << "\n";
  }
  yaml.close();
  if (!yaml) throw IoError(yaml_path.string() + ": cannot write");
}

}  // namespace rendezvous::objects
