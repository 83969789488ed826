// The rendezvous subcommands; each returns the process exit code.
#pragma once

namespace rendezvous::cli {

int OptimizeCommand(int argc, char** argv);  // rendezvous optimize ...
int DemoCommand(int argc, char** argv);      // rendezvous demo ...
int GridCommand(int argc, char** argv);      // rendezvous generate-grid ...

}  // namespace rendezvous::cli
