#include "rendezvous/clock/lockstep.h"

#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::clock {

const char* ToString(ClockPhase phase) {
  switch (phase) {
    case ClockPhase::kDeliver:
      return "deliver";
    case ClockPhase::kSense:
      return "sense";
    case ClockPhase::kMap:
      return "map";
    case ClockPhase::kOptimize:
      return "optimize";
    case ClockPhase::kSend:
      return "send";
  }
  return "?";
}

std::string ConsumerName(uint32_t robot, const std::string& component) {
  return std::to_string(robot) + "/" + component;
}

bool ClockParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(step_s > 0 && std::isfinite(step_s))) return fail("step_s must be > 0");
  if (!(end_s >= 0 && std::isfinite(end_s))) return fail("end_s must be >= 0");
  if (end_s / step_s > 1e8) return fail("end_s / step_s is above 1e8 ticks");
  if (!(speedup >= 0 && std::isfinite(speedup)))
    return fail("speedup must be >= 0 (0: as fast as possible)");
  if (!(timeout_s > 0)) return fail("timeout_s must be > 0");
  if (substeps < 1 || substeps > 1000) return fail("substeps must be in [1, 1000]");
  if (step_ns() % static_cast<uint64_t>(substeps) != 0)
    return fail("step_s must be a whole number of nanoseconds per substep");
  if (consumers.empty()) return fail("consumers must name at least one robot/component");
  for (const auto& c : consumers) {
    const size_t slash = c.find('/');
    if (slash == std::string::npos || slash == 0 || slash + 1 == c.size()) {
      return fail("consumer '" + c + "' is not robot/component");
    }
  }
  for (uint32_t d : domains) {
    if (d > 232) return fail("domains must be in [0, 232]");
  }
  return true;
}

ClockParams ClockParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys(
      {"step_s", "substeps", "end_s", "speedup", "timeout_s", "consumers", "domains"});
  ClockParams p;
  p.step_s = n.GetDouble("step_s", p.step_s);
  p.substeps = static_cast<int>(n.GetInt("substeps", p.substeps));
  p.end_s = n.GetDouble("end_s", p.end_s);
  p.speedup = n.GetDouble("speedup", p.speedup);
  p.timeout_s = n.GetDouble("timeout_s", p.timeout_s);
  p.consumers = n.GetStringList("consumers", {});
  for (long d : n.GetIntList("domains", {})) {
    if (d < 0) throw ConfigError(n.Where("domains"), "must be in [0, 232]");
    p.domains.push_back(static_cast<uint32_t>(d));
  }
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where(), why);
  return p;
}

uint64_t ClockParams::step_ns() const {
  return static_cast<uint64_t>(std::llround(step_s * 1e9)) /
         static_cast<uint64_t>(std::max(substeps, 1));
}

uint64_t ClockParams::last_step() const {
  return static_cast<uint64_t>(std::ceil(end_s / step_s - 1e-9)) *
         static_cast<uint64_t>(std::max(substeps, 1));
}

LockstepClock::LockstepClock(const ClockParams& params) : params_(params) {
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError("clock", why);
  for (const auto& c : params_.consumers) consumers_[c];
}

void LockstepClock::Hello(const std::string& consumer, uint8_t phase_mask) {
  auto it = consumers_.find(consumer);
  if (it == consumers_.end()) {
    ++unexpected_;
    return;
  }
  if (it->second.hello) return;
  it->second.hello = true;
  it->second.mask = phase_mask & ((1u << kNumPhases) - 1);
  phases_in_use_ = 0;
  for (const auto& [name, c] : consumers_) phases_in_use_ |= c.mask;
}

void LockstepClock::Ack(const std::string& consumer, uint64_t step, ClockPhase phase, bool busy) {
  auto it = consumers_.find(consumer);
  if (it == consumers_.end()) {
    ++unexpected_;
    return;
  }
  const std::pair<uint64_t, int> a{step, static_cast<int>(phase)};
  if (!it->second.acked || *it->second.acked < a) {
    it->second.acked = a;
    it->second.busy = busy;
  }
}

bool LockstepClock::AnyBusy() const {
  for (const auto& [name, c] : consumers_) {
    if (c.busy) return true;
  }
  return false;
}

bool LockstepClock::Started() const {
  for (const auto& [name, c] : consumers_) {
    if (!c.hello) return false;
  }
  return true;
}

bool LockstepClock::Acked(const Tick& t) const {
  const std::pair<uint64_t, int> need{t.step, static_cast<int>(t.phase)};
  for (const auto& [name, c] : consumers_) {
    if (!(c.mask & PhaseBit(t.phase))) continue;
    if (!c.acked || *c.acked < need) return false;
  }
  return true;
}

std::optional<Tick> LockstepClock::NextAfter(const std::optional<Tick>& t) const {
  if (phases_in_use_ == 0) return std::nullopt;
  const uint64_t sub = static_cast<uint64_t>(params_.substeps);
  uint64_t step = t ? t->step : 0;
  int phase = t ? static_cast<int>(t->phase) + 1 : 0;
  const uint64_t last = params_.last_step();
  // Only while someone is busy do the steps between main ticks run (decided once the current
  // step's phases are all acknowledged, so from what every consumer said at this step).
  const bool fine = AnyBusy();
  for (;;) {
    if (phase >= kNumPhases) {
      phase = 0;
      ++step;
      if (!fine && step % sub != 0) step += sub - step % sub;
    }
    if (step > last) return std::nullopt;
    const bool main = step % sub == 0;
    const ClockPhase ph = static_cast<ClockPhase>(phase);
    if ((phases_in_use_ & (1u << phase)) && (main ? !SubstepOnly(ph) : !MainTickOnly(ph))) break;
    ++phase;
  }
  Tick n;
  n.step = step;
  n.phase = static_cast<ClockPhase>(phase);
  n.stamp_ns = step * params_.step_ns();
  n.last_step = last;
  n.main = step % sub == 0;
  n.step_ns = params_.step_ns();
  return n;
}

bool LockstepClock::ReadyToAdvance() const {
  if (!Started()) return false;
  if (current_ && !Acked(*current_)) return false;
  return NextAfter(current_).has_value();
}

Tick LockstepClock::Advance() {
  const auto next = NextAfter(current_);
  if (!next) throw Error("clock: no tick after the last one");
  current_ = next;
  return *current_;
}

bool LockstepClock::Finished() const {
  return Started() && (current_ ? Acked(*current_) && !NextAfter(current_) : !NextAfter(current_));
}

std::vector<std::string> LockstepClock::Waiting() const {
  std::vector<std::string> out;
  for (const auto& [name, c] : consumers_) {
    if (!c.hello) {
      out.push_back(name + " (no hello)");
    } else if (current_ && (c.mask & PhaseBit(current_->phase))) {
      const std::pair<uint64_t, int> need{current_->step, static_cast<int>(current_->phase)};
      if (!c.acked || *c.acked < need) out.push_back(name);
    }
  }
  return out;
}

}  // namespace rendezvous::clock
