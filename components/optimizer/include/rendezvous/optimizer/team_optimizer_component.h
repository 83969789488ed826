// The online team optimizer, one per robot, on the lockstep clock (optimize phase). It holds
// the robot's latest graph from its mapper (rt/rendezvous/local_graph) and the radio's link
// events, sends beacons to the robots in range (rt/rendezvous/team_beacon), and, as the lowest
// id of a team (see team_session.h), calls team runs (rt/rendezvous/team_run). In a run each
// robot is a DgsNode: its iterates and round statuses (rt/rendezvous/dgs_iterate, dgs_status,
// tagged with the run) cross the radio links like every other inter-robot sample, one hop per
// clock step, at the links' byte rate. While a run is in flight the component says busy, so
// the clock issues the steps between main ticks. Writes runs.json and runs/run<N>.g2o (the
// robot's part of the team graph with the run's estimate, in the team frame).
#pragma once

#include <memory>
#include <string>

#include "rendezvous/interfaces/component.h"
#include "rendezvous/optimizer/dgs.h"
#include "rendezvous/optimizer/team_session.h"

namespace rendezvous::optimizer {

class TeamOptimizerComponent : public Component {
 public:
  explicit TeamOptimizerComponent(const ComponentOptions& options);
  ~TeamOptimizerComponent() override;

  void Spin() override;
  bool Done() const override;
  std::string Status() const override;
  void Shutdown() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::optimizer
