// The experiment's simulated clock in lockstep, without DDS: ticks of a fixed step, each in up
// to four phases, and the bookkeeping of who has acknowledged the current tick. The clock moves
// to the next tick only when every component acting in the current phase has acknowledged it,
// so what each component sees at a tick is the same however fast the machine is.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"

namespace rendezvous::clock {

/// The phases of one tick, in order. A component acting in phase p reads only what was written
/// in earlier phases (of this tick or before), all of it acknowledged by its readers before the
/// phase began: radios deliver what crossed the links, front-ends sense, mappers map, radios
/// send what the mappers wrote.
enum class ClockPhase : uint8_t { kDeliver = 0, kSense = 1, kMap = 2, kSend = 3 };
inline constexpr int kNumPhases = 4;
const char* ToString(ClockPhase phase);
inline uint8_t PhaseBit(ClockPhase p) { return static_cast<uint8_t>(1u << static_cast<int>(p)); }

struct Tick {
  uint64_t step = 0;
  ClockPhase phase = ClockPhase::kDeliver;
  uint64_t stamp_ns = 0;  ///< step * step_ns
  uint64_t last_step = 0;
  double t_s() const { return static_cast<double>(stamp_ns) * 1e-9; }
  bool operator==(const Tick& o) const { return step == o.step && phase == o.phase; }
};

/// The `clock` YAML section.
struct ClockParams {
  double step_s = 0.25;   ///< simulated seconds between ticks, > 0
  double end_s = 0.0;     ///< simulated time of the last tick (the mission's end), >= 0
  double speedup = 0.0;   ///< upper bound on simulated seconds per wall second; 0: as fast as possible
  double timeout_s = 300; ///< wall seconds one tick may wait for its acknowledgements before the clock fails
  /// Components that must acknowledge, as "robot/component" (e.g. "0/object_mapper").
  std::vector<std::string> consumers;
  /// DDS domains to publish the clock on besides the clock process's own (the robots' domains).
  std::vector<uint32_t> domains;

  bool IsValid(std::string* why) const;
  /// Throws ConfigError naming the field.
  static ClockParams FromParams(const ParamNode& node);
  uint64_t step_ns() const;
  uint64_t last_step() const;
};

/// "robot/component", the name a consumer is known by.
std::string ConsumerName(uint32_t robot, const std::string& component);

class LockstepClock {
 public:
  explicit LockstepClock(const ClockParams& params);

  /// A consumer is ready and acts in the phases of `phase_mask` (bit p: phase p). Unknown
  /// consumers are ignored and counted (unexpected()).
  void Hello(const std::string& consumer, uint8_t phase_mask);
  /// A consumer acknowledged tick (step, phase). Stale or unknown acknowledgements are ignored.
  void Ack(const std::string& consumer, uint64_t step, ClockPhase phase);

  /// True once every consumer has said hello.
  bool Started() const;
  /// The tick being waited on (nullopt before the first one is issued).
  const std::optional<Tick>& current() const { return current_; }
  /// True when the current tick (if any) is acknowledged by every consumer of its phase and a
  /// next tick exists (or the first one is due).
  bool ReadyToAdvance() const;
  /// Issues the next tick (skipping phases in which no consumer acts). Call when ReadyToAdvance().
  Tick Advance();
  /// The last tick has been issued and acknowledged.
  bool Finished() const;
  /// Consumers the current tick waits for (diagnostics), or that have not said hello yet.
  std::vector<std::string> Waiting() const;
  size_t unexpected() const { return unexpected_; }
  const ClockParams& params() const { return params_; }

 private:
  std::optional<Tick> NextAfter(const std::optional<Tick>& t) const;
  bool Acked(const Tick& t) const;

  ClockParams params_;
  struct Consumer {
    bool hello = false;
    uint8_t mask = 0;
    std::optional<std::pair<uint64_t, int>> acked;  ///< latest (step, phase) acknowledged
  };
  std::map<std::string, Consumer> consumers_;
  uint8_t phases_in_use_ = 0;
  std::optional<Tick> current_;
  size_t unexpected_ = 0;
};

}  // namespace rendezvous::clock
