// security_probe: a participant on a team domain that writes and reads DGS iterates and object
// lists in every partition ("*") for --seconds, then reports what it matched and received as
// JSON. Run with the team's certificates it is a member; with another CA's certificates or
// without security it is the intruder of the security test (run `security_probe --help`).
#include <rendezvous/msg/object_mapPubSubTypes.h>
#include <rendezvous/msg/solverPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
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
using rendezvous::msg::dds_::MapObject_;
using rendezvous::msg::dds_::ObjectMapUpdate_;
using rendezvous::msg::dds_::ObjectMapUpdate_PubSubType;

std::atomic<bool> g_probe_stop{false};
void OnProbeSignal(int) { g_probe_stop = true; }

const char* kProbeAbout =
    R"(Joins DDS domain D as "rendezvous_probe" (localhost-only profile; --udp: without shared
memory), writes a DgsIterate_ (claiming to come from robot --as to every robot 0..9) and an
ObjectMapUpdate_ (every pose and extent value --marker) every 100 ms in partition "*", which
matches every partition of the team, reads both topics in every partition, and after --seconds
(or SIGTERM) writes --report: matched_readers / matched_writers (the most seen at once per
topic), samples_sent, iterates_received, object_lists_received, marker_lists_received (object
lists whose values are all --marker). The probe's own reader and writer of a topic match each
other; the counts leave them out. With --security DIR it authenticates as DIR/robotR
(R = --robot) with DIR's CA, governance and permissions. Exit codes: 0 done, 1 DDS error,
2 bad arguments.)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("", "security_probe");
  rendezvous::cli::Describe(&app, "security_probe --domain D --report FILE [options]", kProbeAbout);
  int domain = 0;
  std::string report;
  std::string security_dir;
  long robot = 0;
  long as_robot = 0;
  double seconds = 10.0;
  double marker = 1234.5678125;
  bool udp = false;
  app.add_option("--domain", domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  app.add_option("--report", report, "JSON report written at the end")->required();
  app.add_option("--security", security_dir, "make_certificates.sh folder (default: no security)");
  app.add_option("--robot", robot, "identity DIR/robotR with --security (default 0)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--as", as_robot, "robot_id written into the samples (default 0)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seconds", seconds, "how long to write and read (default 10)")
      ->check(CLI::PositiveNumber);
  app.add_option("--marker", marker, "the value of every object-list number (default 1234.5678125)")
      ->check(rendezvous::cli::kFinite);
  app.add_flag("--udp", udp, "UDPv4 only (no shared memory), so a capture sees every byte");
  if (const auto code = rendezvous::cli::Parse(app, argc, argv)) return *code;
  try {
    std::signal(SIGINT, OnProbeSignal);
    std::signal(SIGTERM, OnProbeSignal);
    dds::ParticipantOptions po;
    po.domain_id = static_cast<uint32_t>(domain);
    po.name = "rendezvous_probe";
    if (udp) po.profile = dds::kLocalhostUdpParticipantProfile;
    if (!security_dir.empty()) {
      po.security = dds::TeamSecurityFiles(security_dir, static_cast<uint32_t>(robot));
    }
    dds::Participant participant(po);
    dds::WriterOptions wo;
    wo.partitions = {"*"};
    dds::ReaderOptions ro;
    ro.partitions = {"*"};
    std::atomic<uint64_t> iterates{0}, lists{0}, marker_lists{0};
    dds::Writer<DgsIterate_PubSubType> iterate_out(participant, dds::kDgsIterateTopic, wo);
    dds::Writer<ObjectMapUpdate_PubSubType> list_out(participant, dds::kObjectMapTopic, wo);
    dds::Reader<DgsIterate_PubSubType> iterate_in(
        participant, dds::kDgsIterateTopic,
        [&](const DgsIterate_& s) {
          if (s.robot_id() != static_cast<uint32_t>(as_robot)) ++iterates;
        },
        ro);
    dds::Reader<ObjectMapUpdate_PubSubType> list_in(
        participant, dds::kObjectMapTopic,
        [&](const ObjectMapUpdate_& s) {
          if (s.robot_id() == static_cast<uint32_t>(as_robot)) return;
          ++lists;
          bool all = !s.objects().empty();
          for (const MapObject_& o : s.objects()) {
            all = all && o.pose().position()[0] == marker && o.extent()[0] == marker;
          }
          if (all) ++marker_lists;
        },
        ro);
    // Its own endpoints of a topic match each other: count the others only.
    auto others = [](size_t matched) { return matched > 0 ? matched - 1 : 0; };
    size_t max_iterate_readers = 0, max_list_readers = 0, max_iterate_writers = 0,
           max_list_writers = 0;
    uint64_t sent = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!g_probe_stop && std::chrono::steady_clock::now() < end) {
      for (uint32_t to = 0; to < 10; ++to) {
        DgsIterate_ it;
        it.robot_id(static_cast<uint32_t>(as_robot));
        it.to_robot(to);
        it.stage(1);
        it.iteration(1);
        it.initialized(true);
        it.converged(true);
        it.indices({0, 1, 2});
        it.values(std::vector<double>(18, 100.0));  // three poses 100 m off
        sent += iterate_out.Write(it);
      }
      ObjectMapUpdate_ list;
      list.robot_id(static_cast<uint32_t>(as_robot));
      std::vector<MapObject_> objects(2);
      for (MapObject_& o : objects) {
        o.pose().position({marker, marker, marker});
        o.pose().quaternion({0.0, 0.0, 0.0, 1.0});
        o.extent({marker, marker, marker});
      }
      list.objects(objects);
      sent += list_out.Write(list);
      max_iterate_readers = std::max(max_iterate_readers, others(iterate_out.matched_readers()));
      max_list_readers = std::max(max_list_readers, others(list_out.matched_readers()));
      max_iterate_writers = std::max(max_iterate_writers, others(iterate_in.matched_writers()));
      max_list_writers = std::max(max_list_writers, others(list_in.matched_writers()));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    nlohmann::json r;
    r["matched_readers"] = {{"dgs_iterate", max_iterate_readers}, {"object_map", max_list_readers}};
    r["matched_writers"] = {{"dgs_iterate", max_iterate_writers}, {"object_map", max_list_writers}};
    r["samples_sent"] = sent;
    r["iterates_received"] = iterates.load();
    r["object_lists_received"] = lists.load();
    r["marker_lists_received"] = marker_lists.load();
    r["secured"] = !security_dir.empty();
    std::ofstream out(report);
    out << r.dump(2) << "\n";
    if (!out) throw rendezvous::IoError(report + ": cannot write the report");
    std::cout << r.dump() << "\n";
    return 0;
  } catch (const rendezvous::Error& e) {
    std::cerr << "security_probe: " << e.what() << "\n";
    return 1;
  }
}
