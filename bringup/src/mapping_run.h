// The mission's processes on this host, shared by the object, PyFG and RGB-D experiments: one
// rendezvous_container per robot process (its folder holds params.yaml and its outputs), and
// the wait for the robots' mapping containers with failures, time-out and progress.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "process.h"

namespace rendezvous::cli {

/// The container executable for a comma-separated component list: radio/rendezvous_container
/// (radio, mission_radio and clock only: no optimizer, CHOLMOD or BLAS) when it holds them all
/// and exists, else light/rendezvous_container (no PCL, OpenCV or OctoMap) when it holds them
/// all and exists, else rendezvous_container.
std::string ContainerFor(const std::string& components);

/// `c` runs `components` in a rendezvous_container for `robot` on DDS `domain`, reading
/// dir/params.yaml, writing into dir (its log: dir/log_name), on the DDS partition `session`,
/// printing its components' status every status_period_s; with DDS Security from the folder
/// `security_dir` (PrepareTeamSecurity) unless it is empty.
void ConfigureContainer(ChildProcess* c, const std::string& name, uint32_t robot, int domain,
                        const std::string& components, const std::string& dir,
                        const std::string& session, const std::string& log_name,
                        int status_period_s = 10, const std::string& security_dir = "");

/// One robot's mission processes: the mapping container (the mission ends when every robot's
/// has exited) and its radio.
struct MissionProcesses {
  ChildProcess* mapper = nullptr;
  ChildProcess* radio = nullptr;
};

/// Waits for every mapper to exit; a process that exits non-zero (the clock's too), an
/// interrupt or timeout_s (from now) ends the wait. Then stops the mappers, the radios and the
/// clock. Returns the failure ("" when every mapper finished).
std::string WaitForMission(const std::vector<MissionProcesses>& robots, ChildProcess* clock,
                           double timeout_s, bool verbose);

}  // namespace rendezvous::cli
