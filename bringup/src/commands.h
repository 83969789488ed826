// The rendezvous subcommands. Each adds itself to the program's command line; when it is the
// one chosen, parsing sets `*run` to the command, which returns the process exit code.
#pragma once

#include <functional>

namespace CLI {
class App;
}  // namespace CLI

namespace rendezvous::cli {

using CommandRun = std::function<int()>;

// One-line summaries, shared by the command itself and the lean `rendezvous` that lists the
// commands living in `rendezvous_full` (see main.cpp).
inline constexpr char kRunSummary[] =
    "run a multi-robot experiment over DDS (one process per robot + radios)";
inline constexpr char kDiscoverSummary[] =
    "discover objects in a point cloud (labelled PCD, object list JSON)";
inline constexpr char kCatalogueSummary[] =
    "write the object catalogue of the simulator's world (YAML + PCD models)";

void AddOptimizeCommand(CLI::App* app, CommandRun* run);   // rendezvous optimize ...
void AddDemoCommand(CLI::App* app, CommandRun* run);       // rendezvous demo ...
void AddGridCommand(CLI::App* app, CommandRun* run);       // rendezvous generate-grid ...
void AddRunCommand(CLI::App* app, CommandRun* run);        // rendezvous run ...
void AddDiscoverCommand(CLI::App* app, CommandRun* run);   // rendezvous discover ...
void AddCatalogueCommand(CLI::App* app, CommandRun* run);  // rendezvous catalogue ...

}  // namespace rendezvous::cli
