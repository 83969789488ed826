#include "simulator_catalogue.h"

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/object_slam/symmetry.h"

namespace rendezvous::cli {

objects::ObjectCatalogue SimulatorCatalogue(const simulator::ObjectWorldParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("simulator", why);
  objects::ObjectCatalogue catalogue;
  for (const simulator::ObjectClassSpec& spec : params.classes) {
    // The same call as MakeObjectWorld: the models depend only on the spec and point count.
    const simulator::ObjectClass c = simulator::BuildObjectClass(spec, params.model_points);
    const object_slam::YawSymmetry symmetry =
        object_slam::DetectYawSymmetry(c.model_points, kSimulatorSymmetryToleranceM);
    catalogue.classes.push_back({c.name, c.extent, symmetry.order, c.model_points});
  }
  return catalogue;
}

void WriteSimulatorCatalogue(const simulator::ObjectWorldParams& params, const std::string& dir) {
  objects::WriteCatalogue(SimulatorCatalogue(params), dir);
}

}  // namespace rendezvous::cli
