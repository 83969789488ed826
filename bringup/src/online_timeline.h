// The mission's online team runs, evaluated after the mission against ground truth: for each
// run every member completed (robotK/runs.json, robotK/runs/run<N>.g2o), the team graph the run
// optimised (the union of the members' parts), its centralized optimum from the chordal start,
// both costs, and the team ATE of both estimates. The robots never see any of this.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rendezvous/interfaces/json.h"
#include "rendezvous/simulator/object_world.h"

namespace rendezvous::cli {

struct OnlineTimeline {
  Json timeline = Json::array();   ///< report.json "timeline": one entry per completed run, by time
  Json abandoned = Json::array();  ///< runs some member did not complete, with the reasons
  double worst_ate_ratio = 0.0;    ///< max over the timeline of ate_m / ate_centralized_m
};

/// Reads the runs of robots 0 .. num_robots-1 under `out`/robotK. Throws IoError / ParseError
/// naming the file for unreadable results.
OnlineTimeline EvaluateOnlineRuns(const std::string& out, const simulator::ObjectWorld& world);

}  // namespace rendezvous::cli
