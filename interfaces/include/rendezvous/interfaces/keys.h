// Keys of graph variables: {robot_id, index} for robot poses, a separate kind for objects.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace rendezvous {

enum class KeyKind : uint8_t { kPose = 0, kObject = 1 };

/// A variable of the team's graph: pose `index` of robot `robot_id`, or object landmark `index`
/// first mapped by robot `robot_id`.
struct Key {
  KeyKind kind = KeyKind::kPose;
  uint32_t robot_id = 0;
  uint64_t index = 0;

  static Key Pose(uint32_t robot, uint64_t index) { return {KeyKind::kPose, robot, index}; }
  static Key Object(uint32_t robot, uint64_t index) { return {KeyKind::kObject, robot, index}; }

  bool operator==(const Key& o) const {
    return kind == o.kind && robot_id == o.robot_id && index == o.index;
  }
  bool operator!=(const Key& o) const { return !(*this == o); }
  bool operator<(const Key& o) const {
    if (kind != o.kind) return kind < o.kind;
    if (robot_id != o.robot_id) return robot_id < o.robot_id;
    return index < o.index;
  }
  /// "a12" style for poses (robot 0 = 'a'), "o:r:i" for objects; for messages and logs.
  std::string ToString() const;
};

/// GTSAM Symbol keys as in distributed-mapper's g2o files: the robot character in the top 8
/// bits ('a' = robot 0), the index in the low 56 bits. Plain integers (top byte 0) map to
/// robot `default_robot`. Object landmarks set bit 55 of the index (kObjectSymbolBit), so
/// pose indices stay below 2^55.
inline constexpr uint64_t kObjectSymbolBit = uint64_t{1} << 55;
/// Throws ValueError when the top byte is neither 0 nor a letter.
Key KeyFromGtsamSymbol(uint64_t symbol, uint32_t default_robot = 0);
/// Inverse of KeyFromGtsamSymbol for robots 0..51 ('a'..'z', 'A'..'Z'), poses and objects.
/// Throws ValueError for a robot id >= 52 or an index >= kObjectSymbolBit.
uint64_t GtsamSymbolFromKey(const Key& key);

struct KeyHash {
  size_t operator()(const Key& k) const {
    uint64_t h = k.index * 0x9E3779B97F4A7C15ull;
    h ^= (static_cast<uint64_t>(k.robot_id) << 8 | static_cast<uint64_t>(k.kind)) +
         0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

}  // namespace rendezvous
