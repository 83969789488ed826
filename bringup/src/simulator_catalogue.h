// The object catalogue of a simulator world: what robots know about its classes, as the files
// they read (objects::ReadCatalogue) instead of the simulator itself.
#pragma once

#include <string>

#include "rendezvous/objects/catalogue.h"
#include "rendezvous/simulator/object_world.h"

namespace rendezvous::cli {

/// Tolerance of DetectYawSymmetry on the simulator's models, metres.
inline constexpr double kSimulatorSymmetryToleranceM = 0.01;

/// The world's classes in class-id order: name, extent and model points as MakeObjectWorld
/// builds them, yaw symmetry detected on the model. Throws ConfigError for invalid params.
objects::ObjectCatalogue SimulatorCatalogue(const simulator::ObjectWorldParams& params);

/// Writes SimulatorCatalogue(params) to `dir` (objects::WriteCatalogue).
void WriteSimulatorCatalogue(const simulator::ObjectWorldParams& params, const std::string& dir);

}  // namespace rendezvous::cli
