// `rendezvous run` on a recorded RGB-D sequence (an experiment with an `rgbd` section; the
// dataset a folder in the TUM or the keyframe layout): the sequence is split between the robots
// (consecutive frame ranges), each robot plays its share through rgbd_player (visual odometry)
// into object_discovery (mode models: floor, segments, object models, keyframe views) and its
// model_matcher, on the lockstep clock; models and views cross the radio while the robots are
// in range (range model on the ground-truth camera positions); at the end the lower id of each
// pair matches its models with the other's, and each connected team runs Distributed
// Gauss-Seidel over DDS. report.json scores the robots' relative pose and trajectories against
// the ground truth.
#pragma once

#include <string>

#include "experiment.h"
#include "rendezvous/interfaces/params.h"

namespace rendezvous::cli {

/// True when the experiment file has an `rgbd` section.
bool IsRgbdExperiment(const ParamNode& root);

/// `experiment_path` is read again for the rgbd, player, discovery, matcher and radio sections.
/// Returns the process exit code (0 success, 1 a process failed or timed out); bad input
/// throws Error naming the file and field.
int RunRgbdExperiment(const ExperimentConfig& cfg, const std::string& experiment_path,
                      const std::string& out, bool verbose);

}  // namespace rendezvous::cli
