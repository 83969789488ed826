// The rendezvous subcommands. Each adds itself to the program's command line; when it is the
// one chosen, parsing sets `*run` to the command, which returns the process exit code.
#pragma once

#include <functional>
#include <iostream>
#include <string>

#include "rendezvous/interfaces/command_line.h"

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

/// Parses the command line into `app` (whose commands set `*run`) and runs the chosen command:
/// help without a command (exit 2, or 0 for `help`), usage errors exit 2.
inline int RunCommandLine(CLI::App& app, const CommandRun& run, int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "help") {
    std::cout << app.help();
    return argc < 2 ? 2 : 0;
  }
  if (const auto code = Parse(app, argc, argv)) return *code;
  if (!run) {  // only options, no command
    std::cout << app.help();
    return 2;
  }
  return run();
}

void AddOptimizeCommand(CLI::App* app, CommandRun* run);   // rendezvous optimize ...
void AddDemoCommand(CLI::App* app, CommandRun* run);       // rendezvous demo ...
void AddGridCommand(CLI::App* app, CommandRun* run);       // rendezvous generate-grid ...
void AddRunCommand(CLI::App* app, CommandRun* run);        // rendezvous run ...
void AddDiscoverCommand(CLI::App* app, CommandRun* run);   // rendezvous discover ...
void AddCatalogueCommand(CLI::App* app, CommandRun* run);  // rendezvous catalogue ...

}  // namespace rendezvous::cli
