// Faults injected on the wire of a DDS participant: every UDP datagram it sends may be lost,
// duplicated, held back behind the next one (reordered) or delayed. Fast DDS's reliable
// protocol must repair all of it; the team's result must not change. DDS-free, so the radio's
// params can carry it.
#pragma once

#include <cstdint>
#include <string>

#include "rendezvous/interfaces/json.h"

namespace rendezvous {

class ParamNode;

struct WireFaults {
  double loss = 0.0;       ///< probability that a datagram is dropped, [0, 0.9]
  double duplicate = 0.0;  ///< probability that a datagram is sent twice, [0, 1]
  double reorder = 0.0;    ///< probability that a datagram is held and sent after the next, [0, 1]
  uint32_t delay_ms = 0;   ///< every datagram waits this long before it leaves, [0, 1000]
  uint64_t seed = 1;       ///< the faults' random stream

  /// True when any fault is on.
  bool Any() const { return loss > 0 || duplicate > 0 || reorder > 0 || delay_ms > 0; }
  bool IsValid(std::string* why) const;
  /// Reads {loss, duplicate, reorder, delay_ms, seed}; a missing node gives no faults. Throws
  /// ConfigError naming the field.
  static WireFaults FromParams(const ParamNode& node);
  /// The same keys as YAML flow text, for a component's params file.
  std::string ToYaml() const;
};

/// What a faulty transport did, counted per datagram the participant asked to send.
struct WireFaultCounts {
  uint64_t datagrams = 0;  ///< asked to send
  uint64_t dropped = 0;
  uint64_t duplicated = 0;
  uint64_t reordered = 0;
  uint64_t delayed = 0;
};

/// {"loss", "duplicate", "reorder", "delay_ms", "seed", "datagrams", "dropped", "duplicated",
/// "reordered", "delayed"}: the settings and what they did, for reports.
Json WireFaultsJson(const WireFaults& faults, const WireFaultCounts& counts);

}  // namespace rendezvous
