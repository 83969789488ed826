// rendezvous_container: loads a list of components into one process on one DDS participant
// (the robot's domain) and spins them until they are done or SIGINT/SIGTERM arrives.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "cli_args.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

const char* kHelp = R"(usage: rendezvous_container --robot R --domain D --components A[,B...] [options]

Loads the named components into this process, all on one DDS participant in domain D (the
localhost-only transport profile), and spins them until every component is done or the process
receives SIGINT/SIGTERM. Exit codes: 0 done or stopped, 1 a component failed, 2 bad arguments.

options:
  --robot R           robot id of this process
  --domain D          DDS domain id (0..232)
  --components LIST   comma-separated registered names
  --params FILE       YAML; each component reads the section named after it
  --out DIR           where components write results (default .)
  --status-period S   seconds between status lines on stderr (default 5; 0 = never)
  --partition NAME    DDS partition of the participant's publisher and subscriber (isolates
                      concurrent experiments that share domain ids)
  --list              print the registered components and exit
  --help              this text
)";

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
  try {
    cli::Args args(argc, argv, 1,
                   {"--robot", "--domain", "--components", "--params", "--out", "--status-period",
                    "--partition"},
                   {"--help", "--list"});
    if (args.Has("--help")) {
      std::cout << kHelp;
      return 0;
    }
    if (args.Has("--list")) {
      for (const auto& n : ComponentRegistry::Names()) std::cout << n << "\n";
      return 0;
    }
    for (const char* f : {"--robot", "--domain", "--components"}) {
      if (!args.Has(f)) throw cli::UsageError(std::string(f) + " is required (see --help)");
    }
    const long robot = args.GetInt("--robot", 0), domain = args.GetInt("--domain", 0);
    if (robot < 0) throw cli::UsageError("--robot must be >= 0");
    if (domain < 0 || domain > 232) throw cli::UsageError("--domain must be in [0, 232]");
    const ParamNode params =
        args.Has("--params") ? ParamNode::LoadFile(args.Get("--params", "")) : ParamNode();
    const std::string out = args.Get("--out", ".");
    std::filesystem::create_directories(out);
    const double status_period = args.GetDouble("--status-period", 5.0);

    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    dds::ParticipantOptions popt;
    popt.domain_id = static_cast<uint32_t>(domain);
    popt.name = "rendezvous_robot" + std::to_string(robot);
    if (args.Has("--partition")) popt.partitions = {args.Get("--partition", "")};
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
    for (const auto& name : Split(args.Get("--components", ""))) {
      ComponentOptions o;
      o.robot_id = static_cast<uint32_t>(robot);
      o.name = name;
      o.params = params.Section(name);
      o.participant = &participant;
      o.output_dir = out;
      o.wake = wake;
      components.push_back(ComponentRegistry::Create(name, o));
    }
    if (components.empty()) throw cli::UsageError("--components names no component");

    auto last_status = std::chrono::steady_clock::now();
    while (!g_stop) {
      bool all_done = true;
      for (auto& c : components) {
        c->Spin();
        all_done = all_done && c->Done();
      }
      const auto now = std::chrono::steady_clock::now();
      if (status_period > 0 && now - last_status > std::chrono::duration<double>(status_period)) {
        for (auto& c : components) std::fprintf(stderr, "[robot %ld] %s\n", robot, c->Status().c_str());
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
  } catch (const cli::UsageError& e) {
    std::cerr << "rendezvous_container: " << e.what() << "\n";
    return 2;
  } catch (const Error& e) {
    std::cerr << "rendezvous_container: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous_container: internal error: " << e.what() << "\n";
    return 1;
  }
}
