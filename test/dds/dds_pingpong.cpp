// dds_pingpong: two real processes exchange DgsIterate_ samples over the localhost-only profile
// (run `dds_pingpong --help`); also prints the CDR size of DgsIterate_ against its payload.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <rendezvous/msg/solverPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/errors.h"

namespace {

namespace dds = rendezvous::dds;
using rendezvous::msg::dds_::DgsIterate_;
using rendezvous::msg::dds_::DgsIterate_PubSubType;
using Clock = std::chrono::steady_clock;

constexpr char kModes[] = R"(modes:
  dds_pingpong pub   --domain D [options]   write --count samples, wait until all are acknowledged
  dds_pingpong sub   --domain D [options]   read --count samples, check every one is intact
  dds_pingpong probe --domain D             create a participant, writer and reader, then exit
  dds_pingpong sizes                        print the CDR size of DgsIterate_ vs 4*k + 8*values)";

struct Args {
  std::string mode;
  uint32_t domain = 0;
  int count = 50;
  int separators = 10;
  int values_per_pose = 9;
  int readers = 1;
  std::string partition;
  double timeout_s = 20.0;
  int limit_bytes = 0;
  int period_ms = 100;
  std::string flow_controller = "named";
  bool expect_none = false;
};

// Returns the exit code when the program should stop (after --help or a usage error).
std::optional<int> Parse(int argc, char** argv, Args* args) {
  CLI::App app("", "dds_pingpong");
  rendezvous::cli::Describe(
      &app, "dds_pingpong MODE [options]", kModes,
      "Exit codes: 0 success, 1 check failed, 2 usage or configuration error.");
  app.add_option("MODE", args->mode, "pub, sub, probe or sizes")
      ->required()
      ->check(CLI::IsMember({"pub", "sub", "probe", "sizes"}));
  CLI::Option* domain = app.add_option("--domain", args->domain, "DDS domain id")
                            ->option_text("D")
                            ->check(CLI::NonNegativeNumber);
  auto count = [&](const char* flag, int* value, const char* text, const char* name) {
    app.add_option(flag, *value, text)->option_text(name)->check(CLI::NonNegativeNumber);
  };
  count("--count", &args->count, "samples (default 50)", "N");
  count("--separators", &args->separators, "separator indices per sample (default 10)", "K");
  count("--values-per-pose", &args->values_per_pose,
        "values per separator (default 9, the rotation stage)", "V");
  count("--readers", &args->readers, "pub: wait for R matched readers before writing (default 1)",
        "R");
  app.add_option("--partition", args->partition, "put the participant in this partition")
      ->option_text("NAME");
  app.add_option("--timeout-s", args->timeout_s, "give up after T seconds (default 20)")
      ->option_text("T")
      ->check(rendezvous::cli::kFinite & CLI::NonNegativeNumber);
  count("--limit-bytes", &args->limit_bytes,
        "pub: flow-control the writer to B bytes per --period-ms", "B");
  count("--period-ms", &args->period_ms, "period of --limit-bytes (default 100)", "P");
  app.add_option("--flow-controller", args->flow_controller,
                 "pub: named (participant flow controller, default) or legacy\n"
                 "(per-writer throughput controller)")
      ->option_text("K")
      ->check(CLI::IsMember({"named", "legacy"}));
  app.add_flag("--expect-none", args->expect_none,
               "sub: succeed only if nothing arrives before the timeout");
  if (const auto code = rendezvous::cli::Parse(app, argc, argv)) return code;
  if (args->mode != "sizes" && domain->count() == 0) {
    std::cerr << "dds_pingpong: " << args->mode << " needs --domain (see --help)\n";
    return 2;
  }
  return std::nullopt;
}

// Sample i of a run: every field depends on i, the values are not round numbers, so a sample
// that arrives mixed up, truncated or reordered inside is caught.
DgsIterate_ Expected(int i, int separators, int values_per_pose) {
  DgsIterate_ sample;
  sample.robot_id(7);
  sample.to_robot(8);
  sample.stage(static_cast<uint8_t>(i % 3));
  sample.iteration(static_cast<uint32_t>(i));
  sample.initialized(i % 2 == 0);
  sample.converged(i % 5 == 4);
  for (int j = 0; j < separators; ++j) {
    sample.indices().push_back(static_cast<uint32_t>(i * 100003 + j));
  }
  const int values = separators * values_per_pose;
  for (int m = 0; m < values; ++m) {
    sample.values().push_back(std::sin(0.37 * i + 1.3 * m) * 1e3 + m / 7.0);
  }
  return sample;
}

dds::ParticipantOptions MakeParticipantOptions(const Args& args) {
  dds::ParticipantOptions options;
  options.domain_id = args.domain;
  options.name = "dds_pingpong_" + args.mode;
  if (!args.partition.empty()) options.partitions = {args.partition};
  if (args.limit_bytes > 0 && args.flow_controller == "named") {
    options.flow_controllers.push_back(
        {"radio", args.limit_bytes, static_cast<uint64_t>(args.period_ms)});
  }
  return options;
}

std::chrono::milliseconds Timeout(const Args& args) {
  return std::chrono::milliseconds(static_cast<int64_t>(args.timeout_s * 1000));
}

int RunPub(const Args& args) {
  dds::Participant participant(MakeParticipantOptions(args));
  dds::WriterOptions writer_options;
  if (args.limit_bytes > 0) {
    if (args.flow_controller == "named") {
      writer_options.flow_controller = "radio";
    } else {
      writer_options.max_bytes_per_period = args.limit_bytes;
      writer_options.period_ms = static_cast<uint64_t>(args.period_ms);
    }
  }
  dds::Writer<DgsIterate_PubSubType> writer(participant, dds::kDgsIterateTopic, writer_options);
  std::cout << "pub: domain " << args.domain << ", profile " << writer.profile() << ", qos "
            << participant.qos_file() << std::endl;
  if (!writer.WaitForReaders(static_cast<size_t>(args.readers), Timeout(args))) {
    std::cerr << "pub: no reader matched within " << args.timeout_s << " s ("
              << writer.matched_readers() << " of " << args.readers << ")" << std::endl;
    return 1;
  }
  std::vector<DgsIterate_> samples;
  for (int i = 0; i < args.count; ++i) {
    samples.push_back(Expected(i, args.separators, args.values_per_pose));
  }
  const auto start = Clock::now();
  for (const DgsIterate_& sample : samples) {
    if (!writer.Write(sample)) {
      std::cerr << "pub: write of iteration " << sample.iteration() << " failed" << std::endl;
      return 1;
    }
  }
  if (!writer.WaitForAcknowledgments(Timeout(args))) {
    std::cerr << "pub: samples not acknowledged within " << args.timeout_s << " s" << std::endl;
    return 1;
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf("pub: sent %llu samples, %llu bytes, all acknowledged after %.3f s\n",
              static_cast<unsigned long long>(writer.messages_sent()),
              static_cast<unsigned long long>(writer.bytes_sent()), elapsed);
  return 0;
}

int RunSub(const Args& args) {
  dds::Participant participant(MakeParticipantOptions(args));
  std::mutex mutex;
  std::condition_variable changed;
  std::map<uint32_t, bool> intact;  // iteration -> arrived equal to Expected
  int corrupt = 0;
  dds::Reader<DgsIterate_PubSubType> reader(
      participant, dds::kDgsIterateTopic, [&](const DgsIterate_& sample) {
        const int i = static_cast<int>(sample.iteration());
        const bool ok =
            i < args.count && sample == Expected(i, args.separators, args.values_per_pose);
        std::lock_guard<std::mutex> lock(mutex);
        if (!ok || intact.count(sample.iteration()) != 0) ++corrupt;  // wrong or duplicated
        intact[sample.iteration()] = ok;
        changed.notify_all();
      });
  std::cout << "sub: domain " << args.domain << ", profile " << reader.profile() << std::endl;
  std::unique_lock<std::mutex> lock(mutex);
  const bool all = changed.wait_for(lock, Timeout(args),
                                    [&] { return static_cast<int>(intact.size()) >= args.count; });
  int good = 0;
  for (const auto& [iteration, ok] : intact) good += ok ? 1 : 0;
  std::printf("sub: received %d/%d samples intact, %d corrupt or duplicated%s\n", good, args.count,
              corrupt, all ? "" : " (timed out)");
  lock.unlock();
  // Stay a moment so the last acknowledgements reach the writer.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  if (args.expect_none) return intact.empty() ? 0 : 1;
  return good == args.count && corrupt == 0 ? 0 : 1;
}

int RunProbe(const Args& args) {
  dds::Participant participant(MakeParticipantOptions(args));
  dds::Writer<DgsIterate_PubSubType> writer(participant, dds::kDgsIterateTopic);
  dds::Reader<DgsIterate_PubSubType> reader(participant, dds::kDgsIterateTopic);
  if (!writer.Write(Expected(0, 3, 9))) return 1;
  if (!reader.WaitForData(std::chrono::seconds(5))) return 1;
  const auto sample = reader.Take();
  const bool ok = sample && *sample == Expected(0, 3, 9);
  std::cout << "probe: participant on domain " << args.domain << " created, sample "
            << (ok ? "looped back intact" : "lost") << std::endl;
  return ok ? 0 : 1;
}

int RunSizes() {
  DgsIterate_PubSubType type;
  std::printf("%6s %4s %7s %9s %9s %9s %8s\n", "k", "V", "values", "cdr", "provider", "4k+8v",
              "overhead");
  for (int values_per_pose : {9, 6}) {
    for (int k : {0, 1, 2, 5, 10, 50, 100, 500, 1000}) {
      DgsIterate_ sample = Expected(1, k, values_per_pose);
      const uint32_t provider = type.getSerializedSizeProvider(&sample)();
      eprosima::fastrtps::rtps::SerializedPayload_t payload(provider);
      if (!type.serialize(&sample, &payload)) {
        std::cerr << "sizes: serialize failed for k=" << k << std::endl;
        return 1;
      }
      const size_t values = sample.values().size();
      const size_t minimum = 4 * static_cast<size_t>(k) + 8 * values;
      std::printf("%6d %4d %7zu %9u %9u %9zu %8zu\n", k, values_per_pose, values, payload.length,
                  provider, minimum, payload.length - minimum);
    }
  }
  std::printf(
      "cdr: serialized payload incl. 4-byte encapsulation (what DDS sends before RTPS "
      "headers)\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (const auto code = Parse(argc, argv, &args)) return *code;
  try {
    if (args.mode == "pub") return RunPub(args);
    if (args.mode == "sub") return RunSub(args);
    if (args.mode == "probe") return RunProbe(args);
    return RunSizes();
  } catch (const rendezvous::Error& error) {
    std::cerr << "dds_pingpong " << args.mode << ": " << error.what() << std::endl;
    return 2;
  }
}
