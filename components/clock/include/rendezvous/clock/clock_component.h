// The `clock` component: the experiment's simulated clock (LockstepClock) on DDS. Runs in its
// own container on the team domain and opens one more participant per robot domain
// (ClockParams::domains); publishes each tick on all of them (rt/rendezvous/clock) and reads
// the consumers' acknowledgements (rt/rendezvous/clock_ack). Ticks come no faster than
// `speedup` simulated seconds per wall second (0: as fast as the acknowledgements allow).
#pragma once

#include <memory>

#include "rendezvous/interfaces/component.h"

namespace rendezvous::clock {

class ClockComponent : public Component {
 public:
  explicit ClockComponent(const ComponentOptions& options);
  ~ClockComponent() override;
  void Spin() override;
  bool Done() const override;
  std::string Status() const override;
  void Shutdown() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::clock
