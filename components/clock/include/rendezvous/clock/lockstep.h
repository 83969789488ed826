// The experiment's simulated clock in lockstep, without DDS: ticks of a fixed step, each in up
// to four phases, and the bookkeeping of who has acknowledged the current tick. The clock moves
// to the next tick only when every component acting in the current phase has acknowledged it,
// so what each component sees at a tick is the same however fast the machine is.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"

namespace rendezvous::clock {

/// The phases of one tick, in order. A component acting in phase p reads only what was written
/// in earlier phases (of this tick or before), all of it acknowledged by its readers before the
/// phase began: radios deliver what crossed the links, front-ends sense, mappers map,
/// optimizers do the team optimisation's rounds, radios send what the others wrote.
///
/// Ticks come in two kinds. A main tick (every `substeps`-th step) has the deliver, sense, map
/// and send phases. The steps between main ticks are issued only while some consumer is busy (it
/// said so in its last acknowledgement: an optimisation round waits for its neighbours, a solver
/// message is on a link) and have the deliver, optimize and send phases: they let the
/// distributed optimizer exchange several rounds per main tick at the link rate, and cost
/// nothing while it is idle. (On main ticks the optimizer acts in the map phase.)
enum class ClockPhase : uint8_t { kDeliver = 0, kSense = 1, kMap = 2, kOptimize = 3, kSend = 4 };
inline constexpr int kNumPhases = 5;
/// Phases issued on main ticks only.
inline bool MainTickOnly(ClockPhase p) { return p == ClockPhase::kSense || p == ClockPhase::kMap; }
/// Phases issued between main ticks only.
inline bool SubstepOnly(ClockPhase p) { return p == ClockPhase::kOptimize; }
const char* ToString(ClockPhase phase);
inline uint8_t PhaseBit(ClockPhase p) { return static_cast<uint8_t>(1u << static_cast<int>(p)); }

struct Tick {
  uint64_t step = 0;
  ClockPhase phase = ClockPhase::kDeliver;
  uint64_t stamp_ns = 0;  ///< step * step_ns
  uint64_t last_step = 0;
  bool main = true;  ///< a main tick (step % substeps == 0), with sense and map phases
  uint64_t step_ns =
      0;  ///< from one step to the next (the next step, if issued, is at stamp_ns + step_ns)
  double t_s() const { return static_cast<double>(stamp_ns) * 1e-9; }
  /// True when time `t_s` (seconds, e.g. a keyframe's stamp) has come by this tick. Compared in
  /// whole nanoseconds, so a stamp equal to a tick's time is reached at that tick on any machine.
  bool Reached(double t_s) const {
    return std::llround(t_s * 1e9) <= static_cast<long long>(stamp_ns);
  }
  bool operator==(const Tick& o) const { return step == o.step && phase == o.phase; }
};

/// The `clock` YAML section.
struct ClockParams {
  double step_s = 0.25;  ///< simulated seconds between main ticks, > 0
  int substeps =
      1;  ///< steps per main tick (>= 1); those between main ticks run only while someone is busy
  double end_s = 0.0;  ///< simulated time of the last tick (the mission's end), >= 0
  double speedup =
      0.0;  ///< upper bound on simulated seconds per wall second; 0: as fast as possible
  double timeout_s =
      300;  ///< wall seconds one tick may wait for its acknowledgements before the clock fails
  /// Components that must acknowledge, as "robot/component" (e.g. "0/object_mapper").
  std::vector<std::string> consumers;
  /// DDS domains to publish the clock on besides the clock process's own (the robots' domains).
  std::vector<uint32_t> domains;

  bool IsValid(std::string* why) const;
  /// Throws ConfigError naming the field.
  static ClockParams FromParams(const ParamNode& node);
  /// Nanoseconds of one step (step_s / substeps).
  uint64_t step_ns() const;
  /// The last step (a main tick at or after end_s).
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
  /// A consumer acknowledged tick (step, phase); `busy`: it wants the next step even if that is
  /// not a main tick. Stale or unknown acknowledgements are ignored.
  void Ack(const std::string& consumer, uint64_t step, ClockPhase phase, bool busy = false);
  /// Some consumer's latest acknowledgement said busy.
  bool AnyBusy() const;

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
    bool busy = false;                              ///< with that acknowledgement
  };
  std::map<std::string, Consumer> consumers_;
  uint8_t phases_in_use_ = 0;
  std::optional<Tick> current_;
  size_t unexpected_ = 0;
};

}  // namespace rendezvous::clock
