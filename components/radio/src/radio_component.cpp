// The radio component: bridges one robot's DDS domain to the team domain (one partition per
// robot) for the Distributed Gauss-Seidel topics, only while a rendezvous is on, through a
// byte-limited asynchronous writer (Fast DDS flow control), with optional random loss. Writes
// radio_links.json (bytes and messages per link and direction) on shutdown.
#include <rendezvous/msg/condensedPubSubTypes.h>
#include <rendezvous/msg/loop_closurePubSubTypes.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>
#include <rendezvous/msg/solverPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/radio/link_model.h"

namespace rendezvous::radio {

using IterateType = msg::dds_::DgsIterate_PubSubType;
using StatusType = msg::dds_::DgsStatus_PubSubType;
using Iterate = msg::dds_::DgsIterate_;
using StatusMsg = msg::dds_::DgsStatus_;

namespace {
// Team-domain partitions: "<session>/robot_<id>", one per robot.
std::string Partition(const RadioParams& p, uint32_t robot) {
  return p.session + "/robot_" + std::to_string(robot);
}

// Fast DDS never sends a piece larger than the period's budget, so the period is stretched
// until the budget holds one RTPS message (1400 bytes on the radio's transports, see the
// rendezvous_localhost_radio profile) with headers.
constexpr double kMinBudgetBytes = 1500.0;

constexpr char kRadioFlowController[] = "rendezvous_radio_link";

// One flow controller per robot's radio: every team-domain writer shares its budget. The team
// participant carries the process's DDS Security files (none: security off).
dds::ParticipantOptions TeamParticipant(uint32_t robot, const RadioParams& p,
                                        const dds::SecurityFiles& security) {
  dds::ParticipantOptions o;
  o.security = security;
  o.domain_id = p.team_domain;
  o.name = "rendezvous_radio" + std::to_string(robot);
  o.profile = dds::kLocalhostRadioParticipantProfile;
  o.wire_faults = p.wire_faults;
  o.host_address = p.host_address;
  o.host_peers = p.host_peers;
  if (p.bytes_per_second > 0) {
    const double period_ms =
        std::max<double>(p.period_ms, std::ceil(1000.0 * kMinBudgetBytes / p.bytes_per_second));
    dds::FlowControllerSpec fc;
    fc.name = kRadioFlowController;
    fc.period_ms = static_cast<uint64_t>(period_ms);
    fc.max_bytes_per_period = static_cast<int32_t>(p.bytes_per_second * period_ms / 1000.0);
    o.flow_controllers.push_back(fc);
  }
  return o;
}

dds::WriterOptions LimitedWriter(uint32_t robot, const RadioParams& p) {
  dds::WriterOptions w;
  w.partitions = {Partition(p, robot)};
  if (p.bytes_per_second > 0) w.flow_controller = kRadioFlowController;
  return w;
}

// Per-destination iterate partitions (RadioParams::neighbours).
std::string IteratePartition(const RadioParams& p, uint32_t to) {
  return p.session + "/iterates_to_" + std::to_string(to);
}

dds::WriterOptions IterateWriter(uint32_t to, const RadioParams& p) {
  dds::WriterOptions w;
  w.partitions = {IteratePartition(p, to)};
  if (p.bytes_per_second > 0) w.flow_controller = kRadioFlowController;
  return w;
}

dds::ReaderOptions IterateReader(uint32_t robot, const RadioParams& p) {
  if (p.neighbours.empty()) {
    dds::ReaderOptions r;
    r.partitions = {p.session + "/robot_*"};
    return r;
  }
  dds::ReaderOptions r;
  r.partitions = {IteratePartition(p, robot)};
  return r;
}

dds::ReaderOptions TeamReader(const RadioParams& p) {
  dds::ReaderOptions r;
  r.partitions = {p.session + "/robot_*"};
  return r;
}

template <class T>
uint64_t SerializedSize(T& type, const typename T::type& sample) {
  return type.getSerializedSizeProvider(const_cast<typename T::type*>(&sample))();
}

// One topic across the radio: this robot's own samples go to the team (through the link
// model), the team's samples for this robot (all robots' when addressee() is -1) come in.
template <class Type>
struct Bridge {
  using Sample = typename Type::type;
  using Addressee = std::function<int64_t(const Sample&)>;
  Type type;
  Addressee addressee;
  std::deque<Sample> to_team, to_robot;
  dds::Writer<Type> robot_out, team_out;
  dds::Reader<Type> robot_in, team_in;

  Bridge(const char* topic, uint32_t robot, const dds::Participant& robot_domain,
         const dds::Participant& team, const RadioParams& p, std::mutex* mutex,
         std::function<void()> wake, Addressee to)
      : addressee(std::move(to)),
        robot_out(robot_domain, topic),
        team_out(team, topic, LimitedWriter(robot, p)),
        robot_in(robot_domain, topic,
                 [this, robot, mutex, wake](const Sample& s) {
                   if (s.robot_id() != robot) return;  // forwarded in by us
                   std::lock_guard<std::mutex> lock(*mutex);
                   to_team.push_back(s);
                   if (wake) wake();
                 }),
        team_in(
            team, topic,
            [this, robot, mutex, wake](const Sample& s) {
              const int64_t to = addressee(s);
              if (s.robot_id() == robot || (to >= 0 && to != robot)) return;
              std::lock_guard<std::mutex> lock(*mutex);
              to_robot.push_back(s);
              if (wake) wake();
            },
            TeamReader(p)) {}
};
}  // namespace

namespace {

class RadioComponent : public Component {
 public:
  uint32_t robot;
  std::string out_dir;
  std::function<void()> wake;
  RadioParams params;
  LinkModel model;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  dds::Participant team;
  IterateType iterate_type;
  StatusType status_type;
  mutable std::mutex mutex;
  // Robot domain.
  dds::Writer<IterateType> robot_iterates_out;
  dds::Writer<StatusType> robot_statuses_out;
  // Team domain.
  dds::Writer<IterateType> team_iterates_out;
  std::map<uint32_t, std::unique_ptr<dds::Writer<IterateType>>> iterates_out_to;  // by neighbour
  dds::Writer<StatusType> team_statuses_out;
  uint64_t forwarded_in = 0;
  uint64_t write_failures = 0;  // DDS refused a sample (history full past max_blocking_time)
  // Samples are queued by the DDS callbacks and written from Spin(): writing from inside a
  // listener deadlocks Fast DDS 2.9's intra-process delivery between the two participants.
  std::deque<Iterate> iterates_to_team, iterates_to_robot;
  std::deque<StatusMsg> statuses_to_team, statuses_to_robot;
  dds::Reader<IterateType> robot_iterates_in;
  dds::Reader<StatusType> robot_statuses_in;
  dds::Reader<IterateType> team_iterates_in;
  dds::Reader<StatusType> team_statuses_in;
  // Object lists (to every robot in range) and loop closures (to one robot); null when
  // RadioParams::object_bridges is off.
  std::unique_ptr<Bridge<msg::dds_::ObjectMapUpdate_PubSubType>> object_maps;
  std::unique_ptr<Bridge<msg::dds_::LoopClosures_PubSubType>> loop_closures;
  // Condensed measurements (Lazaro et al.): requests and condensed graphs, to one robot each;
  // null when RadioParams::condensed_bridges is off.
  std::unique_ptr<Bridge<msg::dds_::MatchedNodes_PubSubType>> matched_nodes;
  std::unique_ptr<Bridge<msg::dds_::CondensedGraph_PubSubType>> condensed_graphs;

  double Now() const {
    if (params.epoch_unix_s > 0) {
      return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
                 .count() -
             params.epoch_unix_s;
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  explicit RadioComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        out_dir(o.output_dir),
        wake(o.wake),
        params(RadioParams::FromParams(o.params)),
        model(robot, params),
        team(TeamParticipant(robot, params, o.participant->security())),
        robot_iterates_out(*o.participant, dds::kDgsIterateTopic),
        robot_statuses_out(*o.participant, dds::kDgsStatusTopic),
        team_iterates_out(team, dds::kDgsIterateTopic, LimitedWriter(robot, params)),
        team_statuses_out(team, dds::kDgsStatusTopic, LimitedWriter(robot, params)),
        robot_iterates_in(*o.participant, dds::kDgsIterateTopic,
                          [this](const Iterate& s) {
                            if (s.robot_id() != robot) return;  // forwarded in by us
                            std::lock_guard<std::mutex> lock(mutex);
                            iterates_to_team.push_back(s);
                            if (wake) wake();
                          }),
        robot_statuses_in(*o.participant, dds::kDgsStatusTopic,
                          [this](const StatusMsg& s) {
                            if (s.robot_id() != robot) return;
                            std::lock_guard<std::mutex> lock(mutex);
                            statuses_to_team.push_back(s);
                            if (wake) wake();
                          }),
        team_iterates_in(
            team, dds::kDgsIterateTopic,
            [this](const Iterate& s) {
              if (s.to_robot() != robot || s.robot_id() == robot) return;
              std::lock_guard<std::mutex> lock(mutex);
              iterates_to_robot.push_back(s);
              if (wake) wake();
            },
            IterateReader(robot, params)),
        team_statuses_in(
            team, dds::kDgsStatusTopic,
            [this](const StatusMsg& s) {
              if (s.robot_id() == robot) return;
              std::lock_guard<std::mutex> lock(mutex);
              statuses_to_robot.push_back(s);
              if (wake) wake();
            },
            TeamReader(params)) {
    if (params.object_bridges) {
      object_maps = std::make_unique<Bridge<msg::dds_::ObjectMapUpdate_PubSubType>>(
          dds::kObjectMapTopic, robot, *o.participant, team, params, &mutex, wake,
          [](const msg::dds_::ObjectMapUpdate_&) { return int64_t{-1}; });
      loop_closures = std::make_unique<Bridge<msg::dds_::LoopClosures_PubSubType>>(
          dds::kLoopClosuresTopic, robot, *o.participant, team, params, &mutex, wake,
          [](const msg::dds_::LoopClosures_& s) { return static_cast<int64_t>(s.to_robot()); });
    }
    if (params.condensed_bridges) {
      matched_nodes = std::make_unique<Bridge<msg::dds_::MatchedNodes_PubSubType>>(
          dds::kMatchedNodesTopic, robot, *o.participant, team, params, &mutex, wake,
          [](const msg::dds_::MatchedNodes_& s) { return static_cast<int64_t>(s.to_robot()); });
      condensed_graphs = std::make_unique<Bridge<msg::dds_::CondensedGraph_PubSubType>>(
          dds::kCondensedGraphTopic, robot, *o.participant, team, params, &mutex, wake,
          [](const msg::dds_::CondensedGraph_& s) { return static_cast<int64_t>(s.to_robot()); });
    }
    for (uint32_t to : params.neighbours) {
      if (to != robot && !iterates_out_to.count(to)) {
        iterates_out_to[to] = std::make_unique<dds::Writer<IterateType>>(
            team, dds::kDgsIterateTopic, IterateWriter(to, params));
      }
    }
  }

  template <class B>
  void ForwardBridge(B& b, double t) {
    std::deque<typename B::Sample> out, in;
    {
      std::lock_guard<std::mutex> lock(mutex);
      out.swap(b.to_team);
      in.swap(b.to_robot);
    }
    for (const auto& s : out) {
      bool admit;
      {
        std::lock_guard<std::mutex> lock(mutex);
        admit = model.Admit(b.addressee(s), SerializedSize(b.type, s), t);
      }
      if (admit && !b.team_out.Write(s)) {
        std::lock_guard<std::mutex> lock(mutex);
        model.Refused(b.addressee(s), SerializedSize(b.type, s), t);
        ++write_failures;
      }
    }
    size_t failed = 0;
    for (const auto& s : in) failed += !b.robot_out.Write(s);
    std::lock_guard<std::mutex> lock(mutex);
    forwarded_in += in.size();
    write_failures += failed;
  }

  void Forward() {
    std::deque<Iterate> it_team, it_robot;
    std::deque<StatusMsg> st_team, st_robot;
    {
      std::lock_guard<std::mutex> lock(mutex);
      it_team.swap(iterates_to_team);
      it_robot.swap(iterates_to_robot);
      st_team.swap(statuses_to_team);
      st_robot.swap(statuses_to_robot);
    }
    const double t = Now();
    if (object_maps) ForwardBridge(*object_maps, t);
    if (loop_closures) ForwardBridge(*loop_closures, t);
    if (matched_nodes) ForwardBridge(*matched_nodes, t);
    if (condensed_graphs) ForwardBridge(*condensed_graphs, t);
    for (const auto& s : it_team) {
      bool admit;
      {
        std::lock_guard<std::mutex> lock(mutex);
        admit = model.Admit(s.to_robot(), SerializedSize(iterate_type, s), t);
      }
      if (!admit) continue;
      const auto w = iterates_out_to.find(s.to_robot());
      if (!(w != iterates_out_to.end() ? w->second->Write(s) : team_iterates_out.Write(s))) {
        std::lock_guard<std::mutex> lock(mutex);
        model.Refused(s.to_robot(), SerializedSize(iterate_type, s), t);
        ++write_failures;
      }
    }
    for (const auto& s : st_team) {
      bool admit;
      {
        std::lock_guard<std::mutex> lock(mutex);
        admit = model.Admit(-1, SerializedSize(status_type, s), t);
      }
      if (admit && !team_statuses_out.Write(s)) {
        std::lock_guard<std::mutex> lock(mutex);
        model.Refused(-1, SerializedSize(status_type, s), t);
        ++write_failures;
      }
    }
    size_t failed = 0;
    for (const auto& s : it_robot) failed += !robot_iterates_out.Write(s);
    for (const auto& s : st_robot) failed += !robot_statuses_out.Write(s);
    std::lock_guard<std::mutex> lock(mutex);
    forwarded_in += it_robot.size() + st_robot.size();
    write_failures += failed;
  }

  void WriteLinks() {
    std::lock_guard<std::mutex> lock(mutex);
    WriteJsonFile(model.LinksJson(), out_dir + "/radio_links.json");
    if (params.wire_faults.Any()) {
      WriteJsonFile(WireFaultsJson(params.wire_faults, team.wire_fault_counts()),
                    out_dir + "/wire_faults.json");
    }
  }

  std::string Status() const override {
    // DDS calls (matched_writers) take the reader's lock, which the DDS thread holds while our
    // callback waits for `mutex`: never call into DDS with `mutex` held.
    uint64_t out = 0, dropped = 0, in = 0, failures = 0;
    bool up = false;
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (const auto& [to, l] : model.links()) {
        out += l.messages;
        dropped += l.dropped;
      }
      in = forwarded_in;
      failures = write_failures;
      up = model.LinkUp(Now());
    }
    const size_t matched_iterates = team_iterates_in.matched_writers();
    const size_t matched_statuses = team_statuses_in.matched_writers();
    char line[256];
    std::snprintf(line, sizeof(line),
                  "radio robot %u: %llu out, %llu dropped, %llu in, %llu write failures, link %s, "
                  "team writers matched %zu/%zu",
                  robot, static_cast<unsigned long long>(out),
                  static_cast<unsigned long long>(dropped), static_cast<unsigned long long>(in),
                  static_cast<unsigned long long>(failures), up ? "up" : "down", matched_iterates,
                  matched_statuses);
    return line;
  }

  void Shutdown() override { WriteLinks(); }

  void Spin() override { Forward(); }
};

}  // namespace

}  // namespace rendezvous::radio

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::radio::RadioComponent, "radio")
