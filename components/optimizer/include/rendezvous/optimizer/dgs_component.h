// The Distributed Gauss-Seidel optimizer as a component: one robot's DgsNode on its robot
// domain. It reads its local graph (own poses, own and inter-robot factors), publishes its
// iterates and round statuses, takes the neighbours' (forwarded by the radio), and writes
// result.g2o and result.json to the output folder when the team's two stages are done.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/optimizer/dgs.h"

namespace rendezvous::optimizer {

struct DgsComponentParams {
  std::string graph;           ///< the robot's g2o file (GTSAM symbol keys), required
  std::vector<uint32_t> team;  ///< every robot id of the team, required
  uint32_t anchor_robot = 0;   ///< gauge pose: robot ...
  uint64_t anchor_index = 0;   ///< ... and index
  DgsParams dgs;               ///< solver settings (robot_order = the team's order)
  int resend_period_ms = 200;  ///< republish the latest round when nothing arrives, ms
  double linger_s = 30.0;      ///< keep answering this long after finishing, s
  /// Where to persist every message received (DgsJournal); a process started again with the
  /// same file replays it and resumes where it was killed. Empty: no journal.
  std::string journal;
  /// A robot that the next round waits for and that sent nothing (no iterate, no status) for
  /// this long is lost for good (DgsNode::DropRobot): the rest of the team finishes without it
  /// and result.json lists it in `lost_robots`. Wall-clock seconds, so only for robots that
  /// really died; it must exceed the longest silence of a live robot (rendezvous windows,
  /// startup); republishing backs off to at most a quarter of it. 0 (default): wait forever.
  double lost_after_s = 0.0;

  bool IsValid(std::string* why) const;
  /// Reads the "optimizer" section; throws ConfigError naming the field.
  static DgsComponentParams FromParams(const ParamNode& node);
};

}  // namespace rendezvous::optimizer
