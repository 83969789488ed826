// Scores of point-landmark maps (PyFG logs: MR.CLAM) against the log's truth: landmark count,
// position RMSE, and association accuracy within and across robots. Evaluation only: reads the
// log's true ids, which the robots never see when the player strips them.
#pragma once

#include <map>
#include <set>
#include <vector>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/interfaces/pyfg_io.h"

namespace rendezvous::eval {

/// The team graph `g` with estimate `est`; `frame` maps each robot's estimate into the world
/// (the alignment of its team); `teams` the connected teams. Per team, the landmark copies joined
/// by inter-robot object-object factors count once (their mean), and those landmarks are matched
/// one-to-one to the true landmarks by the Hungarian method on distance, gated at `gate_m`.
/// Returns {count, count_per_robot, true_count (distinct true ids observed), matched,
/// position_rmse_m (over the matched pairs, null without any), association_accuracy:
/// {within_robots: the fraction of the log's sightings whose factor goes to a landmark matched
/// to the sighting's true id (a sighting with no factor counts as wrong), sightings, correct,
/// unassociated, per_robot; within_robots_by_sightings: the same with each team's landmarks
/// matched one-to-one to true ids by their sightings (the matching with the most sightings
/// agreeing) instead of by position, so a map error larger than the landmarks' spacing does not
/// swap them; across_robots: the fraction of inter-robot joins of two landmark
/// copies whose sightings' majority true ids agree (null without joins), joins, correct}}.
/// A factor Pose(r, k) -> Object(r, j) is the log's sighting at pose k of robot r with the
/// nearest measured position.
Json ScorePointLandmarks(const PoseGraph& g, const std::vector<Pose3>& est, const PyfgDataset& d,
                         const std::map<uint32_t, Sim3>& frame,
                         const std::vector<std::set<uint32_t>>& teams, double gate_m = 1.0);

}  // namespace rendezvous::eval
