// rendezvous_container: loads a list of components into one process on one DDS participant
// (the robot's domain) and spins them until they are done or SIGINT/SIGTERM arrives.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include "rendezvous/dds/participant.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

const char* kAbout =
    R"(Loads the named components into this process, all on one DDS participant in domain D (the
localhost-only transport profile), and spins them until every component is done or the process
receives SIGINT/SIGTERM. Exit codes: 0 done or stopped, 1 a component failed, 2 bad arguments.)";

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  size_t pos = 0;
  while (pos <= s.size()) {
    const size_t comma = std::min(s.find(',', pos), s.size());
    if (comma > pos) out.push_back(s.substr(pos, comma - pos));
    pos = comma + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rendezvous;
  CLI::App app("", "rendezvous_container");
  cli::Describe(&app, "rendezvous_container --robot R --domain D --components A[,B...] [options]",
                kAbout);
  long robot = 0;
  int domain = 0;
  std::string components_list;
  std::string params_file;
  std::string out = ".";
  double status_period = 5.0;
  std::string partition;
  std::string security_dir;
  app.add_option("--robot", robot, "robot id of this process")
      ->option_text("R")
      ->required()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--domain", domain, "DDS domain id (0..232)")
      ->option_text("D")
      ->required()
      ->check(CLI::Range(0, 232));
  app.add_option("--components", components_list, "comma-separated registered names")
      ->option_text("LIST")
      ->required()
      ->check([](const std::string& names) {
        return Split(names).empty() ? std::string("names no component") : std::string();
      });
  app.add_option("--params", params_file, "YAML; each component reads the section named after it")
      ->option_text("FILE");
  app.add_option("--out", out, "where components write results (default .)")->option_text("DIR");
  app.add_option("--status-period", status_period,
                 "seconds between status lines on stderr (default 5; 0 = never)")
      ->option_text("S")
      ->check(cli::kFinite);
  app.add_option("--partition", partition,
                 "DDS partition of the participant's publisher and subscriber (isolates\n"
                 "concurrent experiments that share domain ids)")
      ->option_text("NAME");
  app.add_option("--security", security_dir,
                 "DDS Security: the folder bringup/scripts/make_certificates.sh wrote; this\n"
                 "process's participants authenticate as DIR/robotR (R = --robot), trust\n"
                 "DIR/ca.pem and load DIR/governance.p7s and DIR/permissions.p7s")
      ->option_text("DIR");
  // Runs before the required options are checked, as --help does.
  app.add_flag_callback(
      "--list",
      [] {
        for (const auto& n : ComponentRegistry::Names()) std::cout << n << "\n";
        throw CLI::Success();
      },
      "print the registered components and exit");
  if (const auto code = cli::Parse(app, argc, argv)) return *code;
  try {
    const ParamNode params = params_file.empty() ? ParamNode() : ParamNode::LoadFile(params_file);
    std::filesystem::create_directories(out);

    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    dds::ParticipantOptions popt;
    popt.domain_id = static_cast<uint32_t>(domain);
    popt.name = "rendezvous_robot" + std::to_string(robot);
    if (!partition.empty()) popt.partitions = {partition};
    if (!security_dir.empty()) {
      popt.security = dds::TeamSecurityFiles(security_dir, static_cast<uint32_t>(robot));
      std::fprintf(stderr, "[robot %ld] DDS Security on: %s/robot%ld, CA %s/ca.pem\n", robot,
                   security_dir.c_str(), robot, security_dir.c_str());
    }
    dds::Participant participant(popt);

    // Components wake the loop when data arrives; otherwise it ticks every few milliseconds
    // for their timers. (Busy-polling 98 processes on 2 cores starved the 49-robot team.)
    std::mutex wake_mutex;
    std::condition_variable wake_cv;
    bool woken = false;
    auto wake = [&] {
      {
        std::lock_guard<std::mutex> lock(wake_mutex);
        woken = true;
      }
      wake_cv.notify_one();
    };
    std::vector<std::unique_ptr<Component>> components;
    for (const auto& name : Split(components_list)) {
      ComponentOptions o;
      o.robot_id = static_cast<uint32_t>(robot);
      o.name = name;
      o.params = params.Section(name);
      o.participant = &participant;
      o.output_dir = out;
      o.wake = wake;
      components.push_back(ComponentRegistry::Create(name, o));
    }

    auto last_status = std::chrono::steady_clock::now();
    while (!g_stop) {
      bool all_done = true;
      for (auto& c : components) {
        c->Spin();
        all_done = all_done && c->Done();
      }
      const auto now = std::chrono::steady_clock::now();
      if (status_period > 0 && now - last_status > std::chrono::duration<double>(status_period)) {
        for (auto& c : components)
          std::fprintf(stderr, "[robot %ld] %s\n", robot, c->Status().c_str());
        last_status = now;
      }
      if (all_done) break;
      std::unique_lock<std::mutex> lock(wake_mutex);
      wake_cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return woken; });
      woken = false;
    }
    for (auto& c : components) c->Shutdown();
    for (auto& c : components) std::fprintf(stderr, "[robot %ld] %s\n", robot, c->Status().c_str());
    return 0;
  } catch (const Error& e) {
    std::cerr << "rendezvous_container: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous_container: internal error: " << e.what() << "\n";
    return 1;
  }
}
