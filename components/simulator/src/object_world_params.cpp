// ObjectWorldParams: validation and the YAML reader.
#include <cmath>
#include <set>

#include "object_world_internal.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/simulator/object_world.h"

namespace rendezvous::simulator {

namespace {

// Lane length left in the narrowest cell along one axis after the margins.
double LaneRoom(double size, int cells, double wall_margin, double corridor) {
  const double inset = cells == 1   ? 2 * wall_margin
                       : cells == 2 ? wall_margin + corridor / 2
                                    : std::max(wall_margin + corridor / 2, corridor);
  return size / cells - inset;
}

}  // namespace

bool FirstInvalidField(const ObjectWorldParams& p, std::string* field, std::string* reason) {
  auto fail = [&](const std::string& f, const std::string& r) {
    *field = f;
    *reason = r;
    return true;
  };
  if (p.num_robots < 1 || p.num_robots > 64) return fail("num_robots", "must be in [1, 64]");
  if (!(p.room_x_m > 0)) return fail("room_x_m", "must be > 0");
  if (!(p.room_y_m > 0)) return fail("room_y_m", "must be > 0");
  if (!(p.wall_height_m > 0)) return fail("wall_height_m", "must be > 0");
  if (!(p.corridor_width_m >= 0)) return fail("corridor_width_m", "must be >= 0");
  if (!(p.wall_margin_m >= 0)) return fail("wall_margin_m", "must be >= 0");
  const GridShape g = RobotGrid(p.num_robots);
  if (!(LaneRoom(p.room_x_m, g.cols, p.wall_margin_m, p.corridor_width_m) > 0)) {
    return fail("room_x_m", "leaves no room for lanes after wall_margin_m and corridor_width_m");
  }
  if (!(LaneRoom(p.room_y_m, g.rows, p.wall_margin_m, p.corridor_width_m) > 0)) {
    return fail("room_y_m", "leaves no room for lanes after wall_margin_m and corridor_width_m");
  }
  if (!(p.lane_spacing_m > 0)) return fail("lane_spacing_m", "must be > 0");
  if (p.hub_visits < 0) return fail("hub_visits", "must be >= 0");
  if (!(p.hub_offset_m >= 0)) return fail("hub_offset_m", "must be >= 0");
  if (!(p.keyframe_spacing_m > 0)) return fail("keyframe_spacing_m", "must be > 0");
  if (!(p.keyframe_turn_rad > 0 && p.keyframe_turn_rad <= M_PI)) {
    return fail("keyframe_turn_rad", "must be in (0, pi]");
  }
  if (!(p.keyframe_period_s > 0)) return fail("keyframe_period_s", "must be > 0");
  if (!(p.translation_sigma_m > 0)) return fail("translation_sigma_m", "must be > 0");
  if (!(p.rotation_sigma_rad > 0)) return fail("rotation_sigma_rad", "must be > 0");
  if (p.objects_per_class < 0) return fail("objects_per_class", "must be >= 0");
  if (!(p.object_clearance_m >= 0)) return fail("object_clearance_m", "must be >= 0");
  if (p.objects_per_class > 0 && p.classes.empty()) {
    return fail("classes", "must not be empty when objects_per_class > 0");
  }
  // Labels are uint16_t with 0 reserved for the room.
  if (static_cast<double>(p.objects_per_class) * p.classes.size() > 65534) {
    return fail("objects_per_class", "gives more than 65534 objects");
  }
  std::set<std::string> names;
  for (size_t i = 0; i < p.classes.size(); ++i) {
    const ObjectClassSpec& c = p.classes[i];
    const std::string at = "classes[" + std::to_string(i) + "]";
    if (c.name.empty()) return fail(at + ".name", "must not be empty");
    if (!names.insert(c.name).second) return fail(at + ".name", "repeats '" + c.name + "'");
    if (c.parts.empty()) return fail(at, "has no parts");
    for (const Primitive& part : c.parts) {
      for (int axis = 0; axis < 3; ++axis) {
        if (!(part.size[axis] > 0)) return fail(at + ".size_" + "xyz"[axis], "must be > 0");
      }
      if (part.shape == Shape::kCylinder && part.size.x() != part.size.y()) {
        return fail(at + ".size_y", "must equal size_x (the diameter) for a cylinder");
      }
    }
  }
  if (p.model_points < 0) return fail("model_points", "must be >= 0");
  if (!(p.comm_range_m >= 0)) return fail("comm_range_m", "must be >= 0");

  const CameraParams& c = p.camera;
  if (c.width < 1 || c.width > 4096) return fail("camera.width", "must be in [1, 4096]");
  if (c.height < 1 || c.height > 4096) return fail("camera.height", "must be in [1, 4096]");
  if (!(c.hfov_rad > 0 && c.hfov_rad < M_PI)) return fail("camera.hfov_rad", "must be in (0, pi)");
  if (!(c.min_range_m >= 0)) return fail("camera.min_range_m", "must be >= 0");
  if (!(c.max_range_m > c.min_range_m)) return fail("camera.max_range_m", "must be > min_range_m");
  if (!(c.range_sigma_m >= 0)) return fail("camera.range_sigma_m", "must be >= 0");
  if (!(c.height_m > 0 && c.height_m < p.wall_height_m)) {
    return fail("camera.height_m", "must be in (0, wall_height_m)");
  }
  if (!(std::abs(c.pitch_down_rad) < M_PI / 2)) {
    return fail("camera.pitch_down_rad", "must be in (-pi/2, pi/2)");
  }
  const DetectorParams& d = p.detector;
  if (!(d.miss_probability >= 0 && d.miss_probability <= 1)) {
    return fail("detector.miss_probability", "must be in [0, 1]");
  }
  if (!(d.false_positive_rate >= 0 && d.false_positive_rate <= 1)) {
    return fail("detector.false_positive_rate", "must be in [0, 1]");
  }
  if (d.min_points < 1) return fail("detector.min_points", "must be >= 1");
  return false;
}

bool ObjectWorldParams::IsValid(std::string* why) const {
  std::string field, reason;
  if (!FirstInvalidField(*this, &field, &reason)) return true;
  if (why) *why = field + " " + reason;
  return false;
}

namespace {

int ReadInt(const ParamNode& n, const std::string& name, int fallback) {
  const long v = n.GetInt(name, fallback);
  if (v < -(1l << 30) || v > (1l << 30)) throw ConfigError(n.Where(name), "is out of range");
  return static_cast<int>(v);
}

ObjectClassSpec ReadClass(const ParamNode& n) {
  n.RequireOnlyKeys({"name", "shape", "size_x", "size_y", "size_z"});
  const std::string name = n.RequireString("name");
  if (!n.Has("shape")) {
    if (n.Has("size_x") || n.Has("size_y") || n.Has("size_z")) {
      throw ConfigError(n.Where("shape"), "is required with size_x, size_y, size_z");
    }
    if (auto spec = BuiltinObjectClass(name)) return *spec;
    throw ConfigError(n.Where("name"), "'" + name + "' is not a built-in class; give its shape");
  }
  const auto shape = ShapeFromString(n.RequireString("shape"));
  if (!shape) throw ConfigError(n.Where("shape"), "must be box or cylinder");
  const double sx = n.RequireDouble("size_x");
  // A cylinder's diameter is size_x; size_y defaults to it.
  const double sy =
      *shape == Shape::kCylinder ? n.GetDouble("size_y", sx) : n.RequireDouble("size_y");
  const double sz = n.RequireDouble("size_z");
  return {name, {{*shape, Eigen::Vector3d::Zero(), Eigen::Vector3d(sx, sy, sz)}}};
}

}  // namespace

ObjectWorldParams ObjectWorldParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"seed",
                     "num_robots",
                     "room_x_m",
                     "room_y_m",
                     "wall_height_m",
                     "corridor_width_m",
                     "wall_margin_m",
                     "lane_spacing_m",
                     "hub_visits",
                     "hub_offset_m",
                     "keyframe_spacing_m",
                     "keyframe_turn_rad",
                     "keyframe_period_s",
                     "translation_sigma_m",
                     "rotation_sigma_rad",
                     "objects_per_class",
                     "object_clearance_m",
                     "classes",
                     "model_points",
                     "comm_range_m",
                     "camera",
                     "detector"});
  ObjectWorldParams p;
  const long seed = n.GetInt("seed", static_cast<long>(p.seed));
  if (seed < 0) throw ConfigError(n.Where("seed"), "must be >= 0");
  p.seed = static_cast<uint64_t>(seed);
  p.num_robots = ReadInt(n, "num_robots", p.num_robots);
  p.room_x_m = n.GetDouble("room_x_m", p.room_x_m);
  p.room_y_m = n.GetDouble("room_y_m", p.room_y_m);
  p.wall_height_m = n.GetDouble("wall_height_m", p.wall_height_m);
  p.corridor_width_m = n.GetDouble("corridor_width_m", p.corridor_width_m);
  p.wall_margin_m = n.GetDouble("wall_margin_m", p.wall_margin_m);
  p.lane_spacing_m = n.GetDouble("lane_spacing_m", p.lane_spacing_m);
  p.hub_visits = ReadInt(n, "hub_visits", p.hub_visits);
  p.hub_offset_m = n.GetDouble("hub_offset_m", p.hub_offset_m);
  p.keyframe_spacing_m = n.GetDouble("keyframe_spacing_m", p.keyframe_spacing_m);
  p.keyframe_turn_rad = n.GetDouble("keyframe_turn_rad", p.keyframe_turn_rad);
  p.keyframe_period_s = n.GetDouble("keyframe_period_s", p.keyframe_period_s);
  p.translation_sigma_m = n.GetDouble("translation_sigma_m", p.translation_sigma_m);
  p.rotation_sigma_rad = n.GetDouble("rotation_sigma_rad", p.rotation_sigma_rad);
  p.objects_per_class = ReadInt(n, "objects_per_class", p.objects_per_class);
  p.object_clearance_m = n.GetDouble("object_clearance_m", p.object_clearance_m);
  if (n.Has("classes")) {
    p.classes.clear();
    for (const ParamNode& c : n.Items("classes")) p.classes.push_back(ReadClass(c));
  }
  p.model_points = ReadInt(n, "model_points", p.model_points);
  p.comm_range_m = n.GetDouble("comm_range_m", p.comm_range_m);

  const ParamNode cam = n.Section("camera");
  cam.RequireOnlyKeys({"width", "height", "hfov_rad", "min_range_m", "max_range_m", "range_sigma_m",
                       "height_m", "pitch_down_rad"});
  CameraParams& c = p.camera;
  c.width = ReadInt(cam, "width", c.width);
  c.height = ReadInt(cam, "height", c.height);
  c.hfov_rad = cam.GetDouble("hfov_rad", c.hfov_rad);
  c.min_range_m = cam.GetDouble("min_range_m", c.min_range_m);
  c.max_range_m = cam.GetDouble("max_range_m", c.max_range_m);
  c.range_sigma_m = cam.GetDouble("range_sigma_m", c.range_sigma_m);
  c.height_m = cam.GetDouble("height_m", c.height_m);
  c.pitch_down_rad = cam.GetDouble("pitch_down_rad", c.pitch_down_rad);

  const ParamNode det = n.Section("detector");
  det.RequireOnlyKeys({"miss_probability", "false_positive_rate", "min_points"});
  DetectorParams& d = p.detector;
  d.miss_probability = det.GetDouble("miss_probability", d.miss_probability);
  d.false_positive_rate = det.GetDouble("false_positive_rate", d.false_positive_rate);
  d.min_points = ReadInt(det, "min_points", d.min_points);

  std::string field, reason;
  if (FirstInvalidField(p, &field, &reason)) {
    // Point at the line of the offending key where there is one.
    const size_t dot = field.find('.');
    const std::string head = field.substr(0, dot);
    if (head == "camera" || head == "detector") {
      throw ConfigError(n.Section(head).Where(field.substr(dot + 1)), reason);
    }
    if (field.rfind("classes[", 0) == 0) {
      const size_t close = field.find(']');
      const size_t i = std::stoul(field.substr(8, close - 8));
      const ParamNode item = n.Items("classes").at(i);
      const std::string leaf = dot == std::string::npos ? "" : field.substr(dot + 1);
      throw ConfigError(item.Where(leaf), reason);
    }
    throw ConfigError(n.Where(field), reason);
  }
  return p;
}

}  // namespace rendezvous::simulator
