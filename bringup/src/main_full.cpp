// rendezvous_full: the rendezvous commands that need PCL, OpenCV, OctoMap or Fast DDS. Users run
// them as `rendezvous COMMAND`, which execs this program with the same arguments (main.cpp).
#include "commands.h"

int main(int argc, char** argv) {
  using namespace rendezvous::cli;
  CLI::App app("rendezvous: distributed, object-based SLAM for teams of robots", "rendezvous");
  Describe(&app, "rendezvous COMMAND [options]", "",
           "The commands of rendezvous that need PCL, OpenCV, OctoMap or Fast DDS; 'rendezvous "
           "--help' lists all.\nExit codes: 0 success, 1 failure, 2 bad input or usage.");
  CommandRun run;
  AddRunCommand(&app, &run);
  AddDiscoverCommand(&app, &run);
  AddCatalogueCommand(&app, &run);
  return RunCommandLine(app, run, argc, argv);
}
