// Child processes of an experiment: spawn with output to a log file, poll, stop, and collect
// exit status, wall time and peak memory.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace rendezvous::cli {

struct ChildProcess {
  std::string name;
  std::vector<std::string> argv;
  std::string log_path;
  pid_t pid = -1;
  bool running = false;
  int exit_code = -1;   ///< exit status, or 128 + signal
  long max_rss_kb = 0;  ///< peak resident memory
  double wall_s = 0.0;
  std::chrono::steady_clock::time_point started;
};

/// Starts the process; throws Error when it cannot.
void Spawn(ChildProcess* child);
/// Non-blocking: updates `child` if it has exited. Returns true if it is still running.
bool Poll(ChildProcess* child);
/// Sends `signal` if running.
void Signal(ChildProcess* child, int signal);
/// SIGTERM, then SIGKILL after `grace`; waits for it.
void Stop(ChildProcess* child, std::chrono::milliseconds grace);

/// Folder of the running executable (to find sibling executables).
std::string ExecutableDir();

}  // namespace rendezvous::cli
