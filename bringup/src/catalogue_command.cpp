// rendezvous catalogue: writes the object catalogue of the simulator's world for the robots.
#include <cstdio>
#include <iostream>

#include "cli_args.h"
#include "commands.h"
#include "rendezvous/interfaces/params.h"
#include "simulator_catalogue.h"

namespace rendezvous::cli {
namespace {

const char* kHelp = R"(usage: rendezvous catalogue --out DIR [--experiment FILE]

Writes the object catalogue of the simulator's world: DIR/catalogue.yaml lists the classes in
class-id order (name, extent x y z in metres, yaw_symmetry order: 0 continuous, 1 none, 2, 4,
...; model: the PCD file), DIR/models/NAME.pcd holds each class's model points (binary, x y z
float32, object frame: bounding-box centre, z up). Robots read this folder instead of building
the simulator's world.

options:
  --out DIR          output folder (required; created, existing files overwritten)
  --experiment FILE  an experiment file: its simulator section (classes, model_points) sets the
                     world; without it, the built-in classes
  --quiet            no summary line
  --help             this text
Exit codes: 0 success, 2 bad input or usage (the message names the file, line and field).
)";

}  // namespace

int CatalogueCommand(int argc, char** argv) {
  try {
    Args args(argc, argv, 2, {"--out", "--experiment"}, {"--help", "--quiet"});
    if (args.Has("--help")) {
      std::cout << kHelp;
      return 0;
    }
    if (!args.positional().empty()) throw UsageError("catalogue takes no positional arguments");
    if (!args.Has("--out") || args.Get("--out", "").empty()) {
      throw UsageError("--out DIR is required");
    }
    simulator::ObjectWorldParams params;
    if (args.Has("--experiment")) {
      const ParamNode root = ParamNode::LoadFile(args.Get("--experiment", ""));
      params = simulator::ObjectWorldParams::FromParams(root.Section("simulator"));
    }
    const std::string out = args.Get("--out", "");
    const objects::ObjectCatalogue catalogue = SimulatorCatalogue(params);
    objects::WriteCatalogue(catalogue, out);
    if (!args.Has("--quiet")) {
      std::printf("%s: %zu classes\n", out.c_str(), catalogue.classes.size());
    }
    return 0;
  } catch (const Error& e) {
    std::cerr << "rendezvous catalogue: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous catalogue: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rendezvous::cli
