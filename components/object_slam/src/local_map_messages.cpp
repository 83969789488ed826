#include "rendezvous/object_slam/local_map_messages.h"

#include <set>
#include <string>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::object_slam {
namespace {

// Running size of a classic CDR stream: each primitive aligned to its own size, counted from
// the first byte after the 4-byte encapsulation header (Fast CDR's rule).
class CdrSize {
 public:
  void Add(size_t size, size_t count = 1) {
    bytes_ = (bytes_ + size - 1) / size * size + size * count;
  }
  size_t total() const { return 4 + bytes_; }

 private:
  size_t bytes_ = 0;
};

size_t Size(size_t nodes, size_t objects) {
  CdrSize s;
  s.Add(4, 2);  // robot_id, version
  s.Add(2, 2);  // part, parts
  s.Add(8);     // stamp_ns
  s.Add(4);     // nodes length
  for (size_t i = 0; i < nodes; ++i) {
    s.Add(8);      // index
    s.Add(8, 7);   // pose
    s.Add(8, 21);  // covariance
  }
  s.Add(4);  // objects length
  for (size_t i = 0; i < objects; ++i) {
    s.Add(8, 2);   // node, landmark
    s.Add(4);      // class_id
    s.Add(8, 7);   // pose
    s.Add(8, 21);  // information
  }
  return s.total();
}

}  // namespace

size_t EncodedSize(const LocalMapPart& part) {
  return Size(part.nodes.size(), part.objects.size());
}

std::vector<LocalMapPart> SplitLocalMap(const SensedLocalMap& map, uint32_t version,
                                        uint64_t stamp_ns, size_t max_bytes) {
  if (Size(1, 0) > max_bytes || Size(0, 1) > max_bytes) {
    throw ValueError("local map of robot " + std::to_string(map.robot) + ": " +
                     std::to_string(max_bytes) + " bytes cannot hold one node or measurement");
  }
  std::vector<LocalMapPart> parts(1);
  auto fresh = [&] {
    LocalMapPart p;
    p.from_robot = map.robot;
    p.version = version;
    p.stamp_ns = stamp_ns;
    return p;
  };
  parts[0] = fresh();
  for (const auto& n : map.map.nodes) {
    if (Size(parts.back().nodes.size() + 1, 0) > max_bytes) parts.push_back(fresh());
    parts.back().nodes.push_back(n);
  }
  for (const auto& o : map.objects) {
    const LocalMapPart& p = parts.back();
    if (Size(p.nodes.size(), p.objects.size() + 1) > max_bytes) parts.push_back(fresh());
    parts.back().objects.push_back(o);
  }
  if (parts.size() > optimizer::kMaxParts) {
    throw ValueError("local map of robot " + std::to_string(map.robot) + ": " +
                     std::to_string(parts.size()) + " parts, more than " +
                     std::to_string(optimizer::kMaxParts));
  }
  for (size_t i = 0; i < parts.size(); ++i) {
    parts[i].part = static_cast<uint16_t>(i);
    parts[i].parts = static_cast<uint16_t>(parts.size());
  }
  return parts;
}

std::optional<SensedLocalMap> LocalMapAssembler::Add(const LocalMapPart& part) {
  if (has_latest_ && part.version <= latest_version_) return std::nullopt;
  std::optional<std::vector<LocalMapPart>> all = collector_.Add(part);
  if (!all) return std::nullopt;
  const std::string where = "local map of robot " + std::to_string(part.from_robot) + " version " +
                            std::to_string(part.version);
  SensedLocalMap map;
  map.robot = part.from_robot;
  std::set<uint64_t> nodes;
  for (const LocalMapPart& p : *all) {
    for (const auto& n : p.nodes) {
      if (!nodes.insert(n.index).second)
        throw ValueError(where + ": node " + std::to_string(n.index) + " twice");
      map.map.nodes.push_back(n);
    }
  }
  for (const LocalMapPart& p : *all) {
    for (const auto& o : p.objects) {
      if (!nodes.count(o.node))
        throw ValueError(where + ": a measurement at node " + std::to_string(o.node) +
                         ", which the map does not have");
      map.objects.push_back(o);
    }
  }
  latest_version_ = part.version;
  has_latest_ = true;
  collector_.DropUpTo(part.version);
  return map;
}

}  // namespace rendezvous::object_slam
