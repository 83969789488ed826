// optimizer.robust in object missions: wrong inter-robot constraints (look-alike objects align
// two robots' maps wrongly) rejected in process before the final team solve, and the rejection
// scored against the simulator's true relative poses.
#pragma once

#include "experiment.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/simulator/object_world.h"

namespace rendezvous::cli {

/// Whether an inter-robot pose-pose edge contradicts the truth: the chi-square of its geodesic
/// error against the true relative pose under its own information exceeds 16.81 (99 %, 6 dof).
/// `chi2` (optional) gets the value. False for any other factor or a keyframe without truth.
bool WrongPoseEdge(const RelativePoseFactor& f, const simulator::ObjectWorld& world,
                   double* chi2 = nullptr);

/// Runs cfg.robust (PCM on inter-robot pose-pose loop closures, GNC-TLS around in-process DGS
/// with cfg.dgs on the inter-robot factors: optimizer.robust_edges does not apply, the robots'
/// own factors are theirs) on each team of robots joined by inter-robot factors (`team[r]`: a
/// label per robot), removes what it rejects from `graph`, and returns the report fields
/// (`robust`, `rejected_edges` as GTSAM symbols, `rejected_count`, `loop_closures`,
/// `rejected_edges_per_robot_pair`, `pcm`, `gnc`, `robust_time_s`) plus `robust_truth`: the
/// inter-robot pose-pose edges `right` and `wrong` (WrongPoseEdge), `rejected_right`,
/// `rejected_wrong`, `precision` (right among the kept) and `recall` (kept among the right).
Json RejectMissionOutliers(const ExperimentConfig& cfg, const simulator::ObjectWorld& world,
                           const std::vector<int>& team, PoseGraph* graph);

}  // namespace rendezvous::cli
