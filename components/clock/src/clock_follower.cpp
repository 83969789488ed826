// ClockFollower over Fast DDS (see clock_follower.h).
#include "rendezvous/clock/clock_follower.h"

#include <rendezvous/msg/clockPubSubTypes.h>

#include <chrono>
#include <mutex>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::clock {

using ClockType = msg::dds_::Clock_PubSubType;
using AckType = msg::dds_::ClockAck_PubSubType;

struct ClockFollower::Impl {
  uint32_t robot;
  std::string component;
  uint8_t mask = 0;
  int last_phase = 0;
  std::function<void()> wake;
  mutable std::mutex mutex;
  std::optional<Tick> latest;  // the clock's current tick
  std::optional<Tick> acked;
  uint64_t ticks = 0;
  bool hello = false;
  std::chrono::steady_clock::time_point hello_sent;
  dds::Writer<AckType> ack_writer;
  dds::Reader<ClockType> clock_reader;

  Impl(const dds::Participant& p, uint32_t r, const std::string& c,
       const std::vector<ClockPhase>& phases, std::function<void()> w)
      : robot(r),
        component(c),
        wake(std::move(w)),
        ack_writer(p, dds::kClockAckTopic),
        clock_reader(p, dds::kClockTopic, [this](const msg::dds_::Clock_& s) { OnClock(s); }) {
    for (ClockPhase ph : phases) {
      mask |= PhaseBit(ph);
      // The last step is a main tick: a phase only issued between main ticks is not its last.
      if (!SubstepOnly(ph)) last_phase = std::max(last_phase, static_cast<int>(ph));
    }
    if (mask == 0) throw ConfigError(component, "a clock follower needs at least one phase");
  }

  void OnClock(const msg::dds_::Clock_& s) {
    if (s.phase() >= kNumPhases || s.step() > s.last_step()) return;  // not a tick we understand
    Tick t;
    t.step = s.step();
    t.phase = static_cast<ClockPhase>(s.phase());
    t.stamp_ns = s.stamp_ns();
    t.last_step = s.last_step();
    t.main = s.main_tick();
    t.step_ns = s.step_ns();
    {
      std::lock_guard<std::mutex> lock(mutex);
      latest = t;
    }
    if (wake) wake();
  }

  void Write(const Tick* t, bool is_hello, bool busy = false) {
    msg::dds_::ClockAck_ a;
    a.robot_id(robot);
    a.component_name(component);
    a.step(t ? t->step : 0);
    a.phase(t ? static_cast<uint8_t>(t->phase) : 0);
    a.phase_mask(mask);
    a.hello(is_hello);
    a.busy(busy);
    if (!ack_writer.Write(a)) throw Error(component + ": DDS refused a clock acknowledgement");
  }
};

ClockFollower::ClockFollower(const dds::Participant& participant, uint32_t robot,
                             const std::string& component, std::vector<ClockPhase> phases,
                             std::function<void()> wake)
    : impl_(std::make_unique<Impl>(participant, robot, component, phases, std::move(wake))) {}

ClockFollower::~ClockFollower() = default;

void ClockFollower::SayHello() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->hello) return;
    impl_->hello = true;
    impl_->hello_sent = std::chrono::steady_clock::now();
  }
  impl_->Write(nullptr, true);
}

bool ClockFollower::said_hello() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->hello;
}

std::optional<Tick> ClockFollower::PendingWhenReady(const std::function<bool()>& ready) {
  if (!said_hello()) {
    if (!ready()) return std::nullopt;
    SayHello();
  }
  return Pending();
}

std::optional<Tick> ClockFollower::Pending() {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  if (!impl_->hello) return std::nullopt;
  if (!impl_->latest) {
    // Until the first tick: say hello again now and then (a reader that matched after the
    // first hello does not always get it, transient-local or not, inside one process).
    const auto now = std::chrono::steady_clock::now();
    if (now - impl_->hello_sent > std::chrono::milliseconds(200)) {
      impl_->hello_sent = now;
      lock.unlock();
      impl_->Write(nullptr, true);
    }
    return std::nullopt;
  }
  const Tick& t = *impl_->latest;
  if (!(impl_->mask & PhaseBit(t.phase))) return std::nullopt;
  if (impl_->acked && !(impl_->acked->step < t.step ||
                        (impl_->acked->step == t.step && impl_->acked->phase < t.phase))) {
    return std::nullopt;
  }
  return t;
}

void ClockFollower::Ack(const Tick& tick, bool busy) {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->acked = tick;
    ++impl_->ticks;
  }
  impl_->Write(&tick, false, busy);
}

double ClockFollower::now_s() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->acked ? impl_->acked->t_s() : 0.0;
}

bool ClockFollower::finished() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->acked && impl_->acked->step == impl_->acked->last_step &&
         static_cast<int>(impl_->acked->phase) == impl_->last_phase;
}

uint64_t ClockFollower::ticks() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->ticks;
}

}  // namespace rendezvous::clock
