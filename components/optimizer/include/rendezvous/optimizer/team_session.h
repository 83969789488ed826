// Who optimises with whom during the mission, without DDS. Robots in radio range exchange small
// beacons (their links, the inter-robot constraint sets they hold, their graph version); the
// lowest id of a group of robots that are all in range of one another and joined by constraints
// calls a team run of Distributed Gauss-Seidel when the team's graph changed since its last run.
// Both ends of every constraint set must hold the same set (same count and key hash) first, so
// that every robot of a run optimises the same team graph.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/optimizer/dgs.h"

namespace rendezvous::optimizer {

/// The inter-robot constraints between robots a and b as robot a holds them.
struct PairVersion {
  uint32_t a = 0, b = 0;
  uint32_t count = 0;
  uint32_t hash = 0;  ///< of the factors' keys (both ends hold the same keys; values may differ in
                      ///< the last bits)
  bool operator==(const PairVersion& o) const {
    return a == o.a && b == o.b && count == o.count && hash == o.hash;
  }
};

/// Robot `owner`'s constraint sets in `graph`, one per other robot, ascending.
std::vector<PairVersion> ConstraintVersions(const PoseGraph& graph, uint32_t owner);

struct TeamBeacon {
  uint32_t robot = 0;
  double t_s = 0.0;
  std::vector<uint32_t> links_up;        ///< ascending
  std::vector<PairVersion> constraints;  ///< a == robot
  uint32_t graph_version = 0;
  bool in_run = false;
  uint32_t run = 0;           ///< the run it is in (0: none)
  bool has_estimate = false;  ///< holds a team estimate of its own variables from an earlier run
  uint32_t declined = 0;      ///< the last run it was called to and declined (0: none)
};

struct TeamRunCall {
  uint32_t coordinator = 0;
  uint32_t run = 0;
  double t_s = 0.0;
  std::vector<uint32_t> team;  ///< ascending; team[0] == coordinator
  std::vector<uint32_t>
      order;  ///< Gauss-Seidel order (flagged: most constraints to those placed first)
  std::vector<PairVersion> pairs;  ///< with a < b, every pair of the team that has constraints
  /// Start from the members' current estimates (DgsNode's warm start) instead of the two
  /// stages: some member holds a team estimate from an earlier run.
  bool warm = false;
};

/// The `team` YAML section of the team optimizer.
struct TeamSessionParams {
  double beacon_period_s = 2.0;   ///< clock seconds between beacons while a link is up
  double beacon_max_age_s = 6.0;  ///< a peer's beacon older than this does not count
  double run_timeout_s = 20.0;    ///< a run that makes no progress for this long is abandoned
  double resend_s = 1.0;          ///< resend the latest round after this long without progress
  /// Warm-start a run (with the solver's `refine`) when a member holds an earlier estimate.
  bool warm_start = true;

  bool IsValid(std::string* why) const;
  static TeamSessionParams FromParams(const ParamNode& node);
};

/// The `team_optimizer` YAML section.
struct TeamOptimizerParams {
  TeamSessionParams team;  ///< the `team` subsection
  DgsParams dgs;           ///< the solver keys (DgsParamKeys) at this section's top level
  int expect_readers = 1;  ///< readers of the inter-robot topics on the robot domain (the radio)

  /// Throws ConfigError naming the field.
  static TeamOptimizerParams FromParams(const ParamNode& node);
};

/// The coordinator's side: remembers its last call so that an unchanged team is not optimised
/// twice.
class TeamCoordinator {
 public:
  TeamCoordinator(uint32_t robot, const TeamSessionParams& params)
      : robot_(robot), params_(params) {}

  /// At clock time t, with this robot's own beacon and the latest beacon from each peer: a run
  /// to call, or nullopt (not the coordinator, nobody to optimise with, a constraint set still
  /// in flight, or nothing changed since the last run of the same team).
  std::optional<TeamRunCall> Decide(const TeamBeacon& mine,
                                    const std::map<uint32_t, TeamBeacon>& peers, double t);
  /// Why the last Decide returned nullopt (diagnostics).
  const std::string& why_not() const { return why_not_; }

 private:
  uint32_t robot_;
  TeamSessionParams params_;
  uint32_t runs_ = 0;
  std::optional<TeamRunCall> last_;
  std::map<uint32_t, uint32_t> last_versions_;  // graph version of each member at the last call
  std::string why_not_;
};

/// Whether `local` (this robot's graph) holds exactly the constraint sets `call` names for the
/// pairs this robot is part of; else `why` says which differs.
bool HoldsCallPairs(const PoseGraph& local, uint32_t robot, const TeamRunCall& call,
                    std::string* why);

/// Where a warm-started run begins (DgsNode's `warm`): each own variable of `local` at
/// `estimate` (the robot's latest team estimate) when it is there; the others (keyframes and
/// objects mapped since) carried by the local graph's estimates from the newest keyframe in
/// both. Without an estimate: the local graph's estimates (the robot's odometry frame).
std::map<Key, Pose3> WarmStart(const PoseGraph& local, uint32_t robot,
                               const std::map<Key, Pose3>& estimate);

/// The part of robot `robot`'s graph a run uses: its own variables and factors, and the
/// inter-robot factors to team members (their keys as variables at the identity).
PoseGraph RunGraph(const PoseGraph& local, uint32_t robot, const std::vector<uint32_t>& team);

}  // namespace rendezvous::optimizer
