// rendezvous: command-line entry point. Subcommands live in their own files.
//
// This executable links only what `optimize`, `demo` and `generate-grid` need (the solvers,
// CHOLMOD, Spectra). The commands that need PCL, OpenCV, OctoMap or Fast DDS (`run`,
// `discover`, `catalogue`) live in `rendezvous_full` next to it, which this one execs with the
// same arguments: loading those ~200 shared libraries takes about 0.2 s, more than solving
// most benchmark graphs.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "commands.h"

namespace {

struct FullCommand {
  const char* name;
  const char* summary;
};
constexpr FullCommand kFullCommands[] = {{"run", rendezvous::cli::kRunSummary},
                                         {"discover", rendezvous::cli::kDiscoverSummary},
                                         {"catalogue", rendezvous::cli::kCatalogueSummary}};

// Replaces this process by rendezvous_full with the same arguments; returns only on failure.
int ExecFull(char** argv) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string full =
      (ec ? std::filesystem::path(".") : self.parent_path()) / "rendezvous_full";
  ::execv(full.c_str(), argv);
  std::cerr << "rendezvous: cannot start " << full << ": " << std::strerror(errno) << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rendezvous::cli;
  if (argc >= 2) {
    for (const auto& c : kFullCommands) {
      if (std::string(argv[1]) == c.name) return ExecFull(argv);
    }
  }
  CLI::App app("rendezvous: distributed, object-based SLAM for teams of robots", "rendezvous");
  Describe(&app, "rendezvous COMMAND [options]", "",
           "Run 'rendezvous COMMAND --help' for the options of a command.\n"
           "Exit codes: 0 success, 1 solver failure, 2 bad input or usage.");
  CommandRun run;
  AddOptimizeCommand(&app, &run);
  AddDemoCommand(&app, &run);
  AddGridCommand(&app, &run);
  // Listed for --help only: main() has execed rendezvous_full before parsing reaches them.
  for (const auto& c : kFullCommands) app.add_subcommand(c.name, c.summary);
  return RunCommandLine(app, run, argc, argv);
}
