// The rendezvous subcommands. Each adds itself to the program's command line; when it is the
// one chosen, parsing sets `*run` to the command, which returns the process exit code.
#pragma once

#include <functional>

namespace CLI {
class App;
}  // namespace CLI

namespace rendezvous::cli {

using CommandRun = std::function<int()>;

void AddOptimizeCommand(CLI::App* app, CommandRun* run);   // rendezvous optimize ...
void AddDemoCommand(CLI::App* app, CommandRun* run);       // rendezvous demo ...
void AddGridCommand(CLI::App* app, CommandRun* run);       // rendezvous generate-grid ...
void AddRunCommand(CLI::App* app, CommandRun* run);        // rendezvous run ...
void AddDiscoverCommand(CLI::App* app, CommandRun* run);   // rendezvous discover ...
void AddCatalogueCommand(CLI::App* app, CommandRun* run);  // rendezvous catalogue ...

}  // namespace rendezvous::cli
