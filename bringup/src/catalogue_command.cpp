// rendezvous catalogue: writes the object catalogue of the simulator's world for the robots.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/params.h"
#include "simulator_catalogue.h"

namespace rendezvous::cli {
namespace {

const char* kCatalogueAbout =
    R"(Writes the object catalogue of the simulator's world: DIR/catalogue.yaml lists the classes in
class-id order (name, extent x y z in metres, yaw_symmetry order: 0 continuous, 1 none, 2, 4,
...; model: the PCD file), DIR/models/NAME.pcd holds each class's model points (binary, x y z
float32, object frame: bounding-box centre, z up). Robots read this folder instead of building
the simulator's world.)";

struct CatalogueArgs {
  std::string out;
  std::string experiment;
  bool quiet = false;
};

int Catalogue(const CatalogueArgs& args) {
  try {
    simulator::ObjectWorldParams params;
    if (!args.experiment.empty()) {
      const ParamNode root = ParamNode::LoadFile(args.experiment);
      params = simulator::ObjectWorldParams::FromParams(root.Section("simulator"));
    }
    const std::string& out = args.out;
    const objects::ObjectCatalogue catalogue = SimulatorCatalogue(params);
    objects::WriteCatalogue(catalogue, out);
    if (!args.quiet) {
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

}  // namespace

void AddCatalogueCommand(CLI::App* app, CommandRun* run) {
  CLI::App* sub = app->add_subcommand("catalogue", kCatalogueSummary);
  Describe(sub, "rendezvous catalogue --out DIR [--experiment FILE]", kCatalogueAbout,
           "Exit codes: 0 success, 2 bad input or usage (the message names the file, line and "
           "field).");
  auto a = std::make_shared<CatalogueArgs>();
  sub->add_option("--out", a->out, "output folder (required; created, existing files overwritten)")
      ->option_text("DIR")
      ->required()
      ->check(CLI::Validator(
          [](std::string& dir) { return dir.empty() ? std::string("must not be empty") : ""; }, "",
          "NONEMPTY"));
  sub->add_option("--experiment", a->experiment,
                  "an experiment file: its simulator section (classes, model_points) sets the\n"
                  "world; without it, the built-in classes")
      ->option_text("FILE");
  sub->add_flag("--quiet", a->quiet, "no summary line");
  sub->callback([a, run] { *run = [a] { return Catalogue(*a); }; });
}

}  // namespace rendezvous::cli
