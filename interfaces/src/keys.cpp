#include "rendezvous/interfaces/keys.h"

#include <stdexcept>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous {

std::string Key::ToString() const {
  if (kind == KeyKind::kObject) {
    return "o" + std::to_string(robot_id) + ":" + std::to_string(index);
  }
  if (robot_id < 26)
    return std::string(1, static_cast<char>('a' + robot_id)) + std::to_string(index);
  return "r" + std::to_string(robot_id) + ":" + std::to_string(index);
}

Key KeyFromGtsamSymbol(uint64_t symbol, uint32_t default_robot) {
  const uint64_t chr = symbol >> 56;
  const uint64_t low = symbol & ((uint64_t{1} << 56) - 1);
  // Bit 55 of the index marks an object landmark of the robot (see keys.h).
  const bool object = chr != 0 && (low & kObjectSymbolBit) != 0;
  const uint64_t index = object ? low & ~kObjectSymbolBit : low;
  auto make = [&](uint32_t robot) {
    return object ? Key::Object(robot, index) : Key::Pose(robot, index);
  };
  if (chr == 0) return Key::Pose(default_robot, index);
  if (chr >= 'a' && chr <= 'z') return make(static_cast<uint32_t>(chr - 'a'));
  if (chr >= 'A' && chr <= 'Z') return make(static_cast<uint32_t>(chr - 'A' + 26));
  throw ValueError("GTSAM symbol " + std::to_string(symbol) +
                   " has a top byte that is not a letter");
}

uint64_t GtsamSymbolFromKey(const Key& key) {
  if (key.robot_id >= 52)
    throw ValueError("robot id " + std::to_string(key.robot_id) + " too large for a GTSAM symbol");
  const uint64_t chr = key.robot_id < 26 ? 'a' + key.robot_id : 'A' + (key.robot_id - 26);
  if (key.index >= kObjectSymbolBit)
    throw ValueError("key " + key.ToString() + ": index too large for a GTSAM symbol");
  const uint64_t object = key.kind == KeyKind::kObject ? kObjectSymbolBit : 0;
  return (chr << 56) | object | key.index;
}

}  // namespace rendezvous
