// One robot of the Distributed Gauss-Seidel team as an asynchronous, message-driven node: the
// logic the DDS component runs, with no transport in it. Rounds are numbered; a robot does
// round i once it holds what the in-process team would have used (Gauss-Seidel: round-i values
// of the robots before it in the order, round i-1 of the others; Jacobi: round i-1 of all) and
// every robot's round-(i-1) status. Messages may come late, twice, out of order or not at all:
// duplicates and stale rounds are dropped, early ones are buffered, and Republish() resends the
// latest state for lossy links. The result equals RunDistributedGaussSeidel's: the two stages,
// then, with DgsParams::refine, the refinement (RefineProtocol: its team-wide sums travel in
// the statuses, sent to every robot of the team).
#pragma once

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "rendezvous/optimizer/dgs.h"

namespace rendezvous::optimizer {

/// A robot's progress, sent to the whole team every round.
struct DgsStatusMessage {
  uint32_t robot = 0;
  DgsStage stage = DgsStage::kRotation;
  uint32_t round = 0;
  bool converged = false;
  double change = 0.0;
  /// Refinement (stage kRefine): this robot's terms of the team-wide sums of the exchange
  /// numbered `round` (see RefineProtocol).
  std::vector<double> values;
  size_t EncodedSize() const { return 4 + 1 + 4 + 1 + 8 + 4 + 8 * values.size(); }
};

struct DgsOutbox {
  std::vector<SeparatorMessage> iterates;
  std::vector<DgsStatusMessage> statuses;
  bool empty() const { return iterates.empty() && statuses.empty(); }
};

class DgsAgent;
class RefineProtocol;

class DgsNode {
 public:
  /// `local_graph` holds the robot's poses and every factor touching one of them (other robots'
  /// keys appear as variables). `team` lists every robot id; `params.robot_order` must be the
  /// team's agreed order (see FlaggedOrder); `anchor` is the gauge pose.
  /// `warm` (with DgsParams::refine): start from these estimates of every own variable, in any
  /// frame (the robot's latest team estimate, or its odometry), instead of the two stages
  /// (see RefineProtocol::StartWarm); the robot that holds `anchor` also gives its pose.
  DgsNode(uint32_t robot, const PoseGraph& local_graph, const std::vector<uint32_t>& team,
          const Key& anchor, const DgsParams& params, const std::map<Key, Pose3>* warm = nullptr);
  ~DgsNode();

  void Receive(const SeparatorMessage& message);
  void Receive(const DgsStatusMessage& message);
  /// Does every round it can; returns what to publish.
  DgsOutbox Step();
  /// The two latest rounds' iterates and statuses of each stage again (call on a timer while
  /// nothing arrives; a neighbour may still need the round before the last).
  DgsOutbox Republish() const;
  /// A robot that is gone for good (its process died and will not return; the adapter decides,
  /// e.g. after DgsComponentParams::lost_after_s of silence): no round waits for its status or
  /// its iterates any more; its separators keep the last values received from it (or stay
  /// unused under flagged initialisation if none came). Refinement needs every robot's terms of
  /// its team-wide sums: a loss during it ends it at the last accepted step, and a loss before
  /// it skips it (refined() false). Unknown, own or already lost ids are ignored.
  void DropRobot(uint32_t lost);
  /// The robots dropped so far, ascending.
  std::vector<uint32_t> lost_robots() const { return {lost_.begin(), lost_.end()}; }
  /// Whether the next step waits for something from `robot` (a status or an iterate).
  bool WaitsFor(uint32_t robot) const;

  bool done() const { return stage_ == kDone; }
  /// What the next step waits for, e.g. "status r3 (rotation round 2), iterate from r1"; for
  /// progress lines.
  std::string WaitingFor() const;
  int rotation_rounds() const { return rounds_[0]; }
  int pose_rounds() const { return rounds_[1]; }
  /// Refinement: accepted outer steps, conjugate-gradient iterations, exchanges (0 without).
  int refine_steps() const;
  int refine_inner_iterations() const;
  int refine_exchanges() const;
  /// Warm start: the waves of exchanges until every robot had an estimate (0: cold start).
  int warm_waves() const;
  /// Refined to DgsParams::refine_relative_tolerance.
  bool refined() const;
  /// The robot's own poses, the gauge pose (identity) included (valid once done()).
  std::vector<std::pair<Key, Pose3>> Estimate() const;
  /// Share of the SE-Sync objective (factors whose `from` pose is this robot's).
  double LocalCost() const;
  const std::vector<uint32_t>& neighbours() const;

 private:
  static constexpr int kRefine = 2;
  static constexpr int kDone = 3;
  bool ReadyForRound() const;
  bool Lost(uint32_t robot) const { return lost_.count(robot) > 0; }
  bool StageFinished() const;
  void DoRound(DgsOutbox* out);
  void StartStage();

  uint32_t robot_;
  Key anchor_;
  std::vector<uint32_t> team_;
  std::vector<uint32_t> order_;
  std::set<uint32_t> lost_;  // DropRobot; no longer in team_
  DgsParams params_;
  std::unique_ptr<DgsAgent> agent_;
  std::unique_ptr<RefineProtocol> refine_;
  DgsOutbox pending_;   // sent by the first Step (a warm start's first wave)
  int stage_ = 0;       // 0 rotation, 1 pose, kRefine, kDone
  uint32_t round_ = 0;  // last round done in this stage
  // Gauss-Newton passes of the pose stage (DgsParams::pose_passes): rounds keep counting across
  // passes, so a late message of an earlier pass is never taken for one of this pass.
  int pose_pass_ = 0;
  uint32_t pass_start_round_ = 0;  // round_ when the current pass started (0 in the first)
  int rounds_[2] = {0, 0};
  // Buffered iterates per (stage, round, neighbour) and statuses per (stage, round, robot).
  std::map<std::tuple<int, uint32_t, uint32_t>, SeparatorMessage> iterates_;
  std::map<std::tuple<int, uint32_t, uint32_t>, DgsStatusMessage> statuses_;
  // Each stage's two latest rounds, for Republish: a neighbour can lag one round behind.
  std::map<int, std::vector<DgsOutbox>> last_by_stage_;
};

/// The Gauss-Seidel order that makes flagged initialisation effective (distributed-mapper's
/// orderRobots): from `first`, repeatedly the robots with most inter-robot edges to those
/// already ordered.
std::vector<uint32_t> FlaggedOrder(const PoseGraph& graph, uint32_t first);

/// The gauge pose of a team graph: the lowest index of the lowest robot id.
Key TeamAnchor(const PoseGraph& graph);

/// The part of `graph` that robot `robot` holds: its poses and the factors touching them.
PoseGraph LocalGraph(const PoseGraph& graph, uint32_t robot);

}  // namespace rendezvous::optimizer
