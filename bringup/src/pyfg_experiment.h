// `rendezvous run` on a recorded PyFG log (MR.CLAM; experiment.dataset or --dataset: a .pyfg file
// or a folder holding one): every robot's log is played by its pyfg_player on the lockstep clock
// into its point_landmark_mapper, landmark lists cross the radio while links are up (range model
// on the motion-capture positions, or the log's own EDGE_RANGE times), then each connected team
// runs Distributed Gauss-Seidel over DDS; report.json and report.html score every estimate
// against the motion capture.
#pragma once

#include <string>

#include "experiment.h"

namespace rendezvous::cli {

/// True when `dataset` (a path, or a path under RENDEZVOUS_DATA) is a .pyfg file or a folder
/// holding one.
bool IsPyfgDataset(const std::string& dataset);

/// `experiment_path` is read again for the player, mapper, pyfg and radio sections. Returns the
/// process exit code (0 success, 1 a process failed or timed out); bad input throws Error.
int RunPyfgExperiment(const ExperimentConfig& cfg, const std::string& experiment_path,
                      const std::string& out, bool verbose);

}  // namespace rendezvous::cli
