// A component's side of the lockstep clock: reads rt/rendezvous/clock on the component's
// participant and acknowledges ticks on rt/rendezvous/clock_ack. Pattern in Spin():
//   if (auto tick = clock.PendingWhenReady([&] { return my writers are matched; })) {
//     act at tick->t_s(); wait for my writers' acks; clock.Ack(*tick);
//   }
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/clock/lockstep.h"

namespace rendezvous::dds {
class Participant;
}

namespace rendezvous::clock {

class ClockFollower {
 public:
  /// `phases`: the phases this component acts in. `wake` (may be empty) runs on a DDS thread
  /// when a tick arrives.
  ClockFollower(const dds::Participant& participant, uint32_t robot, const std::string& component,
                std::vector<ClockPhase> phases, std::function<void()> wake);
  ~ClockFollower();
  ClockFollower(const ClockFollower&) = delete;
  ClockFollower& operator=(const ClockFollower&) = delete;

  /// Tells the clock this component is ready (its endpoints matched); the clock starts once
  /// every consumer has said so. Repeated calls do nothing.
  void SayHello();
  bool said_hello() const;
  /// The tick to act on now: the clock's current tick when it is one of this component's
  /// phases and not yet acknowledged. Call it often: until the first tick it repeats the hello.
  std::optional<Tick> Pending();
  /// Pending() once the component is ready: while it has not said hello, asks `ready` (e.g. "my
  /// endpoints are matched") and returns nullopt unless it holds, then says hello.
  std::optional<Tick> PendingWhenReady(const std::function<bool()>& ready);
  /// `busy`: this component has work in flight and wants the next step even between main ticks.
  void Ack(const Tick& tick, bool busy = false);
  /// Time of the latest tick acknowledged, seconds (0 before the first).
  double now_s() const;
  /// The component's last phase of the last step has been acknowledged.
  bool finished() const;
  /// Ticks acknowledged so far.
  uint64_t ticks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::clock
