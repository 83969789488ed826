// The mission's processes (see mapping_run.h).
#include "mapping_run.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <thread>

#include "team_run.h"

namespace rendezvous::cli {

std::string ContainerFor(const std::string& components) {
  // What bringup/CMakeLists.txt links into the light and the radio containers.
  static const std::set<std::string> kLight = {"optimizer", "condensed", "radio", "mission_radio",
                                               "clock"};
  static const std::set<std::string> kRadio = {"radio", "mission_radio", "clock"};
  bool light = true, radio = true;
  size_t pos = 0;
  while (pos <= components.size()) {
    const size_t comma = std::min(components.find(',', pos), components.size());
    if (comma > pos) {
      const std::string name = components.substr(pos, comma - pos);
      light = light && kLight.count(name) > 0;
      radio = radio && kRadio.count(name) > 0;
    }
    pos = comma + 1;
  }
  const std::string radio_only = ExecutableDir() + "/radio/rendezvous_container";
  if (radio && ::access(radio_only.c_str(), X_OK) == 0) return radio_only;
  const std::string lean = ExecutableDir() + "/light/rendezvous_container";
  if (light && ::access(lean.c_str(), X_OK) == 0) return lean;
  return ExecutableDir() + "/rendezvous_container";
}

void ConfigureContainer(ChildProcess* c, const std::string& name, uint32_t robot, int domain,
                        const std::string& components, const std::string& dir,
                        const std::string& session, const std::string& log_name,
                        int status_period_s, const std::string& security_dir) {
  c->name = name;
  c->argv = {ContainerFor(components),
             "--robot",
             std::to_string(robot),
             "--domain",
             std::to_string(domain),
             "--components",
             components,
             "--params",
             dir + "/params.yaml",
             "--out",
             dir,
             "--status-period",
             std::to_string(status_period_s),
             "--partition",
             session};
  if (!security_dir.empty()) {
    c->argv.push_back("--security");
    c->argv.push_back(security_dir);
  }
  c->log_path = dir + "/" + log_name;
}

std::string WaitForMission(const std::vector<MissionProcesses>& robots, ChildProcess* clock,
                           double timeout_s, bool verbose) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto last = t0;
  std::string failure;
  auto exited = [&](const ChildProcess* c, const std::string& what) {
    if (failure.empty())
      failure =
          what + " exited with code " + std::to_string(c->exit_code) + " (see " + c->log_path + ")";
  };
  while (failure.empty()) {
    size_t running = 0;
    for (const MissionProcesses& m : robots) {
      if (Poll(m.mapper)) {
        ++running;
      } else if (m.mapper->exit_code != 0) {
        exited(m.mapper, m.mapper->name);
      }
      if (m.radio && !Poll(m.radio) && m.radio->exit_code != 0) exited(m.radio, m.radio->name);
    }
    if (clock && !Poll(clock) && clock->exit_code != 0) exited(clock, "the clock");
    if (!failure.empty() || running == 0) break;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    if (Interrupted()) failure = "interrupted";
    if (elapsed > timeout_s)
      failure = "mapping timed out after " + std::to_string(timeout_s) + " s";
    if (verbose && Clock::now() - last > std::chrono::seconds(5)) {
      std::fprintf(stderr, "[run] mapping %.0f s: %zu/%zu robots still mapping%s%s%s\n", elapsed,
                   running, robots.size(), clock ? " (clock: see " : "",
                   clock ? clock->log_path.c_str() : "", clock ? ")" : "");
      last = Clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (const MissionProcesses& m : robots) Stop(m.mapper, std::chrono::milliseconds(5000));
  for (const MissionProcesses& m : robots)
    if (m.radio) Stop(m.radio, std::chrono::milliseconds(3000));
  if (clock) Stop(clock, std::chrono::milliseconds(3000));
  return failure;
}

}  // namespace rendezvous::cli
