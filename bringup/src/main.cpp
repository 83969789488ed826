// rendezvous: command-line entry point. Subcommands live in their own files.
#include <cstring>
#include <iostream>

#include "commands.h"

namespace {
const char* kUsage = R"(rendezvous: distributed, object-based SLAM for teams of robots

usage: rendezvous COMMAND [options]

commands:
  optimize INPUT       optimise a pose graph (g2o file, per-robot g2o folder, Kimera-Multi folder)
  demo                 generate a multi-robot grid world and optimise it (the README's main job)
  generate-grid        write a multi-robot grid world as per-robot g2o files
  run EXPERIMENT.yaml  run a multi-robot experiment over DDS (one process per robot + radios)
  discover INPUT.pcd   discover objects in a point cloud (labelled PCD, object list JSON)
  catalogue --out DIR  write the object catalogue of the simulator's world (YAML + PCD models)

Run 'rendezvous COMMAND --help' for the options of a command.
Exit codes: 0 success, 1 solver failure, 2 bad input or usage.
)";
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  if (cmd == "optimize") return rendezvous::cli::OptimizeCommand(argc, argv);
  if (cmd == "demo") return rendezvous::cli::DemoCommand(argc, argv);
  if (cmd == "generate-grid") return rendezvous::cli::GridCommand(argc, argv);
  if (cmd == "run") return rendezvous::cli::RunCommand(argc, argv);
  if (cmd == "discover") return rendezvous::cli::DiscoverCommand(argc, argv);
  if (cmd == "catalogue") return rendezvous::cli::CatalogueCommand(argc, argv);
  std::cerr << "rendezvous: unknown command '" << cmd << "'\n\n" << kUsage;
  return 2;
}
