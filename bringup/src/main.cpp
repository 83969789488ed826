// rendezvous: command-line entry point. Subcommands live in their own files.
#include <iostream>
#include <string>

#include "commands.h"
#include "rendezvous/interfaces/command_line.h"

int main(int argc, char** argv) {
  using namespace rendezvous::cli;
  CLI::App app("rendezvous: distributed, object-based SLAM for teams of robots", "rendezvous");
  Describe(&app, "rendezvous COMMAND [options]", "",
           "Run 'rendezvous COMMAND --help' for the options of a command.\n"
           "Exit codes: 0 success, 1 solver failure, 2 bad input or usage.");
  CommandRun run;
  AddOptimizeCommand(&app, &run);
  AddDemoCommand(&app, &run);
  AddGridCommand(&app, &run);
  AddRunCommand(&app, &run);
  AddDiscoverCommand(&app, &run);
  AddCatalogueCommand(&app, &run);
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
