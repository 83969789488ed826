// `rendezvous run` on the built-in object world (experiment.dataset: objects): mapping over DDS
// (an object_mapper container and a radio per robot; object lists cross the radio during the
// simulator's rendezvous), then the Distributed Gauss-Seidel team over the poses and objects,
// then the exports (map.bt, objects.json/ply, robotK.tum, report.json, report.html).
#pragma once

#include <string>

#include "experiment.h"

namespace rendezvous::cli {

/// `experiment_path` is read again for the simulator, mapper, alignment and objects sections.
/// `reuse_mapping`: take DIR/robotK/ from an earlier run's mapping phase (same experiment and
/// seed) and only optimise and export again. Returns the process exit code (0 success, 1 a
/// process failed or timed out).
int RunObjectExperiment(const ExperimentConfig& cfg, const std::string& experiment_path,
                        const std::string& out, bool verbose, bool reuse_mapping);

}  // namespace rendezvous::cli
