// A team that shares condensed graphs (Lazaro et al., IROS 2013, Sec. IV-B), run with in-process
// agents on a multi-robot pose graph, as `rendezvous optimize --method condensed`. Each robot
// optimises its own graph plus the inter-robot edges to its peers' nodes and the condensed
// factors its peers sent about those nodes; the ideal variant (`condensed-ideal`) sends whole
// own graphs instead, the paper's reference "in which the robots share their whole graph".
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/optimizer/condensed_messages.h"

namespace rendezvous::optimizer {

enum class TeamSharing { kCondensed, kIdeal };
std::string ToString(TeamSharing sharing);

struct CondensedTeamParams {
  TeamSharing sharing = TeamSharing::kCondensed;
  /// The maps grow in this many steps: at step s each robot holds the first ceil(n s / steps)
  /// of its n poses (and the factors among them); every step the robots exchange and
  /// re-optimise, as the paper's robots do "whenever a new node is added".
  int steps = 10;
  size_t max_message_bytes = kEthernetPayloadBytes;  ///< payload bound of one sample
  int max_iterations = 100;  ///< Gauss-Newton iterations of each robot's solve
  bool IsValid(std::string* why) const;
};

/// One robot's solve at one step.
struct CondensedStepStats {
  int step = 0;
  uint32_t robot = 0;
  size_t own_poses = 0;
  size_t variables = 0;        ///< of the robot's optimisation (own and peers' nodes)
  size_t factors = 0;          ///< of the robot's optimisation
  double solve_time_s = 0.0;   ///< the robot's optimisation (initialisation and Gauss-Newton)
  double condense_time_s = 0;  ///< own-graph solve and condensation for its peers (condensed)
  size_t bytes_received = 0;   ///< payload bytes received at this step
};

struct CondensedRobotStats {
  uint32_t robot = 0;
  size_t poses = 0;
  size_t messages_sent = 0;
  size_t bytes_sent = 0;
  size_t max_message_bytes = 0;
  std::vector<uint32_t> peers;  ///< robots it shares inter-robot edges with
};

struct CondensedSummary {
  double cost = 0.0;           ///< SE-Sync objective of the team estimate (common frame)
  double geodesic_cost = 0.0;  ///< g2o chi-square of the same estimate
  size_t messages = 0;
  size_t bytes_sent = 0;
  size_t max_message_bytes = 0;
  std::map<std::pair<uint32_t, uint32_t>, size_t> link_bytes;  ///< (from, to) -> bytes
  std::vector<CondensedRobotStats> robots;
  std::vector<CondensedStepStats> timeline;
  bool converged = false;  ///< every robot's last solve converged
  std::string message;
  double wall_time_s = 0.0;
};

/// Runs the team on `graph` (pose variables only); `poses` receives the team estimate indexed
/// like graph variables: each robot's own poses as its last optimisation left them, carried
/// into the frame of the lowest robot id: each robot's frame first from the nodes it shares
/// with the peer that reached it from the lowest id (a rigid fit), then all frames refined on
/// the inter-robot edges with the robots' own poses held fixed. Throws ProblemError when the robots
/// are not all joined by inter-robot edges, ConfigError for bad
/// params.
CondensedSummary RunCondensedTeam(const PoseGraph& graph, const CondensedTeamParams& params,
                                  std::vector<Pose3>* poses);

}  // namespace rendezvous::optimizer
