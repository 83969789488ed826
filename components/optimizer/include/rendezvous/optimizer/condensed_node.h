// One robot of the condensed-measurement protocol (Lazaro et al., IROS 2013, Sec. IV-A/B) on
// its local graph, without DDS: the component (condensed_component.cpp) and the in-process
// team share these pieces.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/optimizer/condensed_messages.h"

namespace rendezvous::optimizer {

/// Moves the median of `nodes` (ascending by index) to the front, where Condense takes its
/// gauge: no factor of the star then spans more than half of the matched stretch of the
/// trajectory. The star's factors share the gauge's uncertainty, which the receiver counts once
/// per factor, and shorter factors share less: on the grid worlds the team stays within 1-2 %
/// of the ideal's chi-square per edge, against 2-4 % with the first node as gauge.
void MedianFirst(std::vector<Key>* nodes);

/// For every peer of `robot` in `local` (its own poses and factors and the inter-robot edges it
/// holds), the peer's nodes those edges reach: ascending by index, then MedianFirst.
std::map<uint32_t, std::vector<Key>> MatchedPeerNodes(const PoseGraph& local, uint32_t robot);

/// The part of `local` from robot's own sensors: its own poses and the factors among them.
PoseGraph OwnPart(const PoseGraph& local, uint32_t robot);

/// What a robot optimises: `local` plus the condensed factors of its peers (their variables
/// added where missing).
PoseGraph WithCondensed(const PoseGraph& local, const std::vector<CondensedGraph>& condensed);

/// Chordal initialisation, then Gauss-Newton on the g2o chi-square (condensed factors carry
/// full information matrices, which the isotropic SE-Sync weights would discard). Variable 0
/// is the gauge.
std::vector<Pose3> OptimiseGraph(const PoseGraph& graph, int max_iterations, bool* converged);

/// One robot's last optimisation: its graph and estimate (own poses and peers' nodes).
struct RobotSolution {
  PoseGraph graph;
  std::vector<Pose3> estimate;
};

/// The frames of the robots in the lowest id's frame, from their solutions and the team's
/// inter-robot edges: each robot first by a rigid fit (se3::FitRigid) of the nodes it shares
/// with the robot that reached it from the lowest id, then all refined by Gauss-Newton on the
/// inter-robot edges' chi-square with every robot's own poses held fixed. Throws ProblemError
/// when a robot is not reached.
std::map<uint32_t, Pose3> FitTeamFrames(const std::vector<RelativePoseFactor>& inter,
                                        const std::map<uint32_t, RobotSolution>& robots);

class CondensedNode {
 public:
  /// `local`: own variables (poses and object landmarks) and factors, the inter-robot edges it
  /// holds and the peers' variables they reach. Throws ValueError when robot has no variable.
  CondensedNode(uint32_t robot, const PoseGraph& local, int max_iterations = 100);

  const std::vector<uint32_t>& peers() const { return peers_; }
  /// The matched-node lists for every peer whose condensed graph has not arrived (version 1:
  /// the local graph is fixed), every part.
  std::vector<MatchedNodesPart> MatchedRequests() const;
  /// A part of a peer's list of our nodes it matched; when the list is complete, the parts of
  /// our condensed graph for that peer (a repeated list is answered again). Throws ValueError
  /// for a hostile part (a node we do not have, a list not addressed to us or from a robot that
  /// shares no inter-robot edge with us).
  std::vector<CondensedPart> Receive(const MatchedNodesPart& part);
  /// A part of a peer's condensed graph for us. Throws ValueError for a hostile part or one
  /// from a robot that is not a peer.
  void Receive(const CondensedPart& part);
  /// Condensed graphs from every peer arrived.
  bool ready() const;
  /// Optimises the local graph with the peers' condensed factors.
  void Optimise();
  bool optimised() const { return optimised_; }
  bool converged() const { return converged_; }
  const RobotSolution& solution() const { return solution_; }
  double solve_time_s() const { return solve_time_s_; }
  double condense_time_s() const { return condense_time_s_; }
  size_t answered() const { return answered_; }

 private:
  uint32_t robot_;
  PoseGraph local_, own_;
  int max_iterations_;
  std::vector<uint32_t> peers_;
  std::map<uint32_t, std::vector<Key>> matched_;  // peer -> its nodes we matched
  std::vector<Pose3> own_estimate_;
  bool own_solved_ = false;
  std::map<uint32_t, PartCollector<MatchedNodesPart>> requests_;
  std::map<uint32_t, CondensedAssembler> condensed_;
  std::map<uint32_t, uint32_t> sent_version_;
  RobotSolution solution_;
  bool optimised_ = false, converged_ = false;
  double solve_time_s_ = 0.0, condense_time_s_ = 0.0;
  size_t answered_ = 0;
};

}  // namespace rendezvous::optimizer
