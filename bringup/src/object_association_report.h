// Association accuracy of an object experiment: each robot's record of which landmark every
// detection went to (robotK/associations.json, written by its object mapper) against the
// simulator's truth of which object produced it (the world regenerated from the seed by the
// evaluation; never seen by a robot).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/simulator/object_world.h"

namespace rendezvous::cli {

/// Per robot r: its confirmed landmarks (Key::Object(r, index) of `graph` at `estimates`, mapped
/// into the world by S_world_team[r]) matched one-to-one to the true objects of their class
/// (eval::MatchObjects, Hungarian within gate_m). A true detection (one the simulator made of an
/// object, found in the world's keyframe by its class and box) is correct when its landmark is
/// the one matched to its object; one without a landmark (no measurement, clutter) is wrong.
/// Returns {within_robots (the share over all robots; null without true detections),
/// true_detections, correct, unassociated, false_positives, false_positives_on_landmarks,
/// measured: {true_detections, correct, within_robots} (only the detections that gave a
/// pose-object factor), per_robot: {robotK: share or null}}. Throws IoError / ParseError naming
/// a missing or malformed associations.json, or a detection the world does not hold.
Json ScoreObjectAssociations(const simulator::ObjectWorld& world, const PoseGraph& graph,
                             const std::vector<Pose3>& estimates,
                             const std::vector<eval::Sim3>& S_world_team, const std::string& out,
                             double gate_m);

}  // namespace rendezvous::cli
