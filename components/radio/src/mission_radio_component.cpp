// DDS side of the mission radio (see mission_radio_component.h). Deliver phase: link events,
// then what crossed the links since the last tick goes to the robot. Send phase: what the robot
// wrote this tick joins the link queues; what has been transmitted by now goes to the peers.
#include "rendezvous/radio/mission_radio_component.h"

#include <rendezvous/msg/cloud_chunkPubSubTypes.h>
#include <rendezvous/msg/link_statusPubSubTypes.h>
#include <rendezvous/msg/local_mapPubSubTypes.h>
#include <rendezvous/msg/loop_closurePubSubTypes.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>
#include <rendezvous/msg/object_modelsPubSubTypes.h>
#include <rendezvous/msg/solverPubSubTypes.h>
#include <rendezvous/msg/teamPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/radio/channel.h"
#include "rendezvous/radio/link_model.h"

namespace rendezvous::radio {

using MapType = msg::dds_::ObjectMapUpdate_PubSubType;
using ClosureType = msg::dds_::LoopClosures_PubSubType;
using LocalMapType = msg::dds_::LocalMap_PubSubType;
using LinkType = msg::dds_::LinkStatus_PubSubType;
using ChunkType = msg::dds_::CloudChunk_PubSubType;
using ModelListType = msg::dds_::ObjectModelList_PubSubType;
using ViewType = msg::dds_::ObjectView_PubSubType;
using IterateType = msg::dds_::DgsIterate_PubSubType;
using StatusType = msg::dds_::DgsStatus_PubSubType;
using BeaconType = msg::dds_::TeamBeacon_PubSubType;
using RunType = msg::dds_::TeamRun_PubSubType;
using clock::ClockPhase;

bool MissionRadioParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (team_domain > 232) return fail("team_domain must be in [0, 232]");
  if (team.empty()) return fail("team is required");
  if (!(bytes_per_second >= 0)) return fail("bytes_per_second must be >= 0");
  if (!(loss >= 0 && loss < 1)) return fail("loss must be in [0, 1)");
  if (channel.empty()) return fail("channel is required");
  if (!(range_m >= 0)) return fail("range_m must be >= 0");
  if (expect_readers < 0) return fail("expect_readers must be >= 0");
  if (expect_optimizer < 0) return fail("expect_optimizer must be >= 0");
  return true;
}

MissionRadioParams MissionRadioParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"team_domain", "session", "team", "bytes_per_second", "loss", "seed",
                     "channel", "range_m", "expect_readers", "cloud_chunks", "expect_optimizer",
                     "object_models", "local_maps", "wire_faults"});
  MissionRadioParams p;
  p.team_domain = static_cast<uint32_t>(n.GetInt("team_domain", p.team_domain));
  p.session = n.GetString("session", p.session);
  for (long r : n.GetIntList("team", {})) {
    if (r < 0) throw ConfigError(n.Where("team"), "robot ids must be >= 0");
    p.team.push_back(static_cast<uint32_t>(r));
  }
  p.bytes_per_second = n.GetDouble("bytes_per_second", p.bytes_per_second);
  p.loss = n.GetDouble("loss", p.loss);
  p.seed = static_cast<uint64_t>(n.GetInt("seed", 1));
  p.channel = n.GetString("channel", p.channel);
  p.range_m = n.GetDouble("range_m", p.range_m);
  p.expect_readers = static_cast<int>(n.GetInt("expect_readers", p.expect_readers));
  p.cloud_chunks = n.GetBool("cloud_chunks", p.cloud_chunks);
  p.object_models = n.GetBool("object_models", p.object_models);
  p.local_maps = n.GetBool("local_maps", p.local_maps);
  p.wire_faults = WireFaults::FromParams(n.Section("wire_faults"));
  p.expect_optimizer = static_cast<int>(n.GetInt("expect_optimizer", p.expect_optimizer));
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where(), why);
  return p;
}

namespace {

// The team-domain participant's name: how a radio recognises its peers' radios on the wire.
std::string RadioName(uint32_t robot) { return "rendezvous_radio" + std::to_string(robot); }

std::string InboxPartition(const MissionRadioParams& p, uint32_t robot) {
  return p.session + "/to_" + std::to_string(robot);
}

template <class T>
uint64_t SerializedSize(const typename T::type& sample) {
  T type;
  return type.getSerializedSizeProvider(const_cast<typename T::type*>(&sample))();
}

constexpr auto kAckTimeout = std::chrono::seconds(60);

// One topic across the links: the robot's samples out, the peers' samples in.
template <class Type>
struct Path {
  using Sample = typename Type::type;
  std::deque<Sample> from_robot, from_team;  // filled by DDS callbacks
  dds::Writer<Type> to_robot;
  std::map<uint32_t, std::unique_ptr<dds::Writer<Type>>> to_peer;
  std::map<uint32_t, LinkQueue<Sample>> queue;  // by peer
  // What crossed: serialized bytes and samples written to each peer, and what peers' radios
  // handed us (by sender) with the clock time of the first one.
  struct Count {
    uint64_t bytes = 0, samples = 0;
    double first_s = -1.0;
  };
  std::map<uint32_t, Count> crossed, delivered;
  dds::Reader<Type> robot_in, team_in;

  Path(const char* topic, uint32_t robot, const dds::Participant& robot_domain,
       const dds::Participant& team, const MissionRadioParams& p,
       std::map<uint32_t, std::shared_ptr<double>>* link_free_at, std::mutex* mutex,
       std::function<void()> wake)
      : to_robot(robot_domain, topic),
        robot_in(robot_domain, topic,
                 [this, robot, mutex, wake](const Sample& s) {
                   if (s.robot_id() != robot) return;  // what we handed in ourselves
                   std::lock_guard<std::mutex> lock(*mutex);
                   from_robot.push_back(s);
                   if (wake) wake();
                 }),
        team_in(
            team, topic,
            [this, robot, mutex, wake](const Sample& s) {
              std::lock_guard<std::mutex> lock(*mutex);
              from_team.push_back(s);
              if (wake) wake();
            },
            dds::ReaderOptions{"", {InboxPartition(p, robot)}}) {
    for (uint32_t peer : p.team) {
      if (peer == robot) continue;
      dds::WriterOptions w;
      w.partitions = {InboxPartition(p, peer)};
      to_peer[peer] = std::make_unique<dds::Writer<Type>>(team, topic, w);
      auto& free_at = (*link_free_at)[peer];
      if (!free_at) free_at = std::make_shared<double>(0.0);
      queue.emplace(peer, LinkQueue<Sample>(p.bytes_per_second, free_at));
    }
  }

  bool Matched(int expect_readers) const {
    // to_robot also matches our own robot_in reader.
    if (static_cast<int>(to_robot.matched_readers()) < expect_readers + 1) return false;
    for (const auto& [peer, w] : to_peer) {
      if (w->matched_readers() < 1) return false;
    }
    return true;
  }

  // Samples still on a link or waiting to be handed in.
  bool InFlight(std::mutex* mutex) const {
    for (const auto& [peer, q] : queue) {
      if (q.size() > 0) return true;
    }
    std::lock_guard<std::mutex> lock(*mutex);
    return !from_robot.empty() || !from_team.empty();
  }

  bool WaitTeam() const {
    for (const auto& [peer, w] : to_peer) {
      if (!w->WaitForAcknowledgments(kAckTimeout)) return false;
    }
    return true;
  }
};

}  // namespace

namespace {

class MissionRadioComponent : public Component {
 public:
  uint32_t robot;
  std::string out_dir;
  MissionRadioParams params;
  Channel channel;
  LinkModel accounting;  // bytes, messages and drops per link (always up: the channel decides)
  dds::Participant team;
  std::mutex mutex;
  std::map<uint32_t, std::shared_ptr<double>>
      link_free_at;  // one transmitter per link, all kinds share it
  Path<MapType> maps;
  Path<ClosureType> closures;
  std::unique_ptr<Path<ChunkType>> chunks;         // params.cloud_chunks
  std::unique_ptr<Path<ModelListType>> models;     // params.object_models
  std::unique_ptr<Path<ViewType>> views;           // params.object_models
  std::unique_ptr<Path<LocalMapType>> local_maps;  // params.local_maps
  // The team optimizer's traffic (components/optimizer team_optimizer).
  Path<IterateType> iterates;
  Path<StatusType> statuses;
  Path<BeaconType> beacons;
  Path<RunType> runs;
  bool solver_sent = false;  // solver samples left for a peer in this step
  dds::Writer<LinkType> link_writer;
  clock::ClockFollower clock;
  std::map<uint32_t, bool> up;            // by peer
  std::map<uint32_t, double> first_up_s;  // by peer
  // Wire bytes to each peer's radio while the link was up (discovery and protocol traffic
  // flow on the team domain whether or not the simulated link is up).
  std::map<uint32_t, uint64_t> wire_while_up, wire_at_up;
  Json events = Json::array();
  uint64_t delivered = 0, lost = 0, dropped_down = 0, refused = 0;

  static RadioParams AccountingParams(const MissionRadioParams& p) {
    RadioParams r;
    r.team = p.team;
    r.bytes_per_second = p.bytes_per_second;
    r.loss = p.loss;
    r.seed = p.seed;
    return r;
  }

  // The team participant carries the process's DDS Security files (none: security off).
  static dds::ParticipantOptions TeamOptions(uint32_t robot, const MissionRadioParams& p,
                                             const dds::SecurityFiles& security) {
    dds::ParticipantOptions o;
    o.security = security;
    o.domain_id = p.team_domain;
    o.name = RadioName(robot);
    // Inter-robot traffic, counted on the wire: UDPv4 only (shared memory would bypass the count).
    o.profile = dds::kLocalhostUdpParticipantProfile;
    o.count_wire_bytes = true;
    o.wire_faults = p.wire_faults;
    return o;
  }

  explicit MissionRadioComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        out_dir(o.output_dir),
        params(MissionRadioParams::FromParams(o.params)),
        channel(Channel::FromFile(params.channel, params.range_m)),
        accounting(robot, AccountingParams(params)),
        team(TeamOptions(robot, params, o.participant->security())),
        maps(dds::kObjectMapTopic, robot, *o.participant, team, params, &link_free_at, &mutex,
             o.wake),
        closures(dds::kLoopClosuresTopic, robot, *o.participant, team, params, &link_free_at,
                 &mutex, o.wake),
        chunks(params.cloud_chunks
                   ? std::make_unique<Path<ChunkType>>(dds::kCloudChunkTopic, robot, *o.participant,
                                                       team, params, &link_free_at, &mutex, o.wake)
                   : nullptr),
        models(params.object_models ? std::make_unique<Path<ModelListType>>(
                                          dds::kSharedModelsTopic, robot, *o.participant, team,
                                          params, &link_free_at, &mutex, o.wake)
                                    : nullptr),
        views(params.object_models
                  ? std::make_unique<Path<ViewType>>(dds::kSharedViewsTopic, robot, *o.participant,
                                                     team, params, &link_free_at, &mutex, o.wake)
                  : nullptr),
        local_maps(params.local_maps ? std::make_unique<Path<LocalMapType>>(
                                           dds::kLocalMapTopic, robot, *o.participant, team, params,
                                           &link_free_at, &mutex, o.wake)
                                     : nullptr),
        iterates(dds::kDgsIterateTopic, robot, *o.participant, team, params, &link_free_at, &mutex,
                 o.wake),
        statuses(dds::kDgsStatusTopic, robot, *o.participant, team, params, &link_free_at, &mutex,
                 o.wake),
        beacons(dds::kTeamBeaconTopic, robot, *o.participant, team, params, &link_free_at, &mutex,
                o.wake),
        runs(dds::kTeamRunTopic, robot, *o.participant, team, params, &link_free_at, &mutex,
             o.wake),
        link_writer(*o.participant, dds::kLinkStatusTopic),
        clock(*o.participant, robot, "mission_radio", {ClockPhase::kDeliver, ClockPhase::kSend},
              o.wake) {
    for (uint32_t peer : params.team) {
      if (peer != robot) up[peer] = false;
    }
  }

  // Every topic the radio carries, with its name in radio_links.json, in delivery order.
  template <class F>
  void ForEachPath(F&& f) {
    f("object_map", maps);
    f("loop_closures", closures);
    if (chunks) f("cloud_chunk", *chunks);
    if (models) f("object_models", *models);
    if (views) f("object_views", *views);
    if (local_maps) f("local_map", *local_maps);
    f("dgs_iterate", iterates);
    f("dgs_status", statuses);
    f("team_beacon", beacons);
    f("team_run", runs);
  }

  void Fail(const std::string& what) {
    throw Error("mission_radio " + std::to_string(robot) + ": " + what);
  }

  void Deliver(double t) {
    for (auto& [peer, is_up] : up) {
      const bool now_up = channel.Up(robot, peer, t);
      if (now_up == is_up) continue;
      is_up = now_up;
      const uint64_t wire_now = WireTo(team.wire_traffic(), peer);
      if (now_up) {
        wire_at_up[peer] = wire_now;
      } else {
        wire_while_up[peer] += wire_now - wire_at_up[peer];
      }
      if (!now_up) {
        ForEachPath([&](const char*, auto& path) { dropped_down += path.queue.at(peer).Drop(t); });
      } else if (!first_up_s.count(peer)) {
        first_up_s[peer] = t;
      }
      msg::dds_::LinkStatus_ s;
      s.robot_id(robot);
      s.peer(peer);
      s.up(now_up);
      s.stamp_ns(static_cast<uint64_t>(std::llround(t * 1e9)));
      s.bytes_per_second(now_up ? params.bytes_per_second : 0.0);
      if (!link_writer.Write(s)) Fail("DDS refused a link event");
      Json e;
      e["t_s"] = t;
      e["peer"] = peer;
      e["up"] = now_up;
      events.push_back(std::move(e));
      std::fprintf(stderr, "[mission_radio %u] t = %.2f s: link to robot %u %s\n", robot, t, peer,
                   now_up ? "up" : "down");
    }
    ForEachPath([&](const char*, auto& path) { DeliverPath(&path, t); });
    if (!link_writer.WaitForAcknowledgments(kAckTimeout))
      Fail("the robot's readers did not acknowledge link_status within 60 s");
    ForEachPath([&](const char* name, auto& path) {
      if (!path.to_robot.WaitForAcknowledgments(kAckTimeout))
        Fail(std::string("the robot's readers did not acknowledge ") + name + " within 60 s");
    });
  }

  template <class P>
  void DeliverPath(P* path, double t) {
    std::deque<typename P::Sample> in;
    {
      std::lock_guard<std::mutex> lock(mutex);
      in.swap(path->from_team);
    }
    for (const auto& s : in) {
      // Only robots of the team, never ourselves, reach the robot.
      if (s.robot_id() == robot || !up.count(s.robot_id())) {
        ++refused;
        continue;
      }
      if (!path->to_robot.Write(s)) Fail("DDS refused a sample for the robot");
      ++delivered;
      auto& c = path->delivered[s.robot_id()];
      c.bytes += Size(s);
      ++c.samples;
      if (c.first_s < 0) c.first_s = t;
    }
  }

  // Loop closures go to their addressee; object lists to every robot in range.
  static int64_t Addressee(const msg::dds_::LoopClosures_& s) { return s.to_robot(); }
  static int64_t Addressee(const msg::dds_::ObjectMapUpdate_&) { return -1; }
  static int64_t Addressee(const msg::dds_::CloudChunk_& s) { return s.to_robot(); }
  static int64_t Addressee(const msg::dds_::DgsIterate_& s) { return s.to_robot(); }
  template <class S>
  static int64_t Addressee(const S&) {
    return -1;
  }  // statuses, beacons, run calls: every robot in range

  // What has crossed by `until` (the next step: a sample handed over now whose bytes take less
  // than one step arrives at the next step's deliver phase) leaves for the peer. Returns whether
  // any sample left.
  template <class P>
  bool SendPath(P* path, double t, double until) {
    bool sent = false;
    std::deque<typename P::Sample> out;
    {
      std::lock_guard<std::mutex> lock(mutex);
      out.swap(path->from_robot);
    }
    for (const auto& s : out) {
      const int64_t to = Addressee(s);
      for (auto& [peer, q] : path->queue) {
        if ((to >= 0 && peer != to) || !up.at(peer)) {
          if (to >= 0 && peer == to) ++dropped_down;  // addressed to a robot out of range
          continue;
        }
        q.Push(s, Size(s), t);
      }
    }
    for (auto& [peer, q] : path->queue) {
      for (auto& item : q.Ready(until)) {
        // Random loss (seeded: the same samples are lost on every run) and the byte counts.
        if (!accounting.Admit(peer, item.bytes, t)) {
          ++lost;
          continue;
        }
        if (!path->to_peer.at(peer)->Write(item.sample))
          Fail("DDS refused a sample for robot " + std::to_string(peer));
        auto& c = path->crossed[peer];
        c.bytes += item.bytes;
        ++c.samples;
        if (c.first_s < 0) c.first_s = t;
        sent = true;
      }
    }
    return sent;
  }

  static uint64_t Size(const msg::dds_::LoopClosures_& s) { return SerializedSize<ClosureType>(s); }
  static uint64_t Size(const msg::dds_::ObjectMapUpdate_& s) { return SerializedSize<MapType>(s); }
  static uint64_t Size(const msg::dds_::CloudChunk_& s) { return SerializedSize<ChunkType>(s); }
  static uint64_t Size(const msg::dds_::ObjectModelList_& s) {
    return SerializedSize<ModelListType>(s);
  }
  static uint64_t Size(const msg::dds_::ObjectView_& s) { return SerializedSize<ViewType>(s); }
  static uint64_t Size(const msg::dds_::LocalMap_& s) { return SerializedSize<LocalMapType>(s); }
  static uint64_t Size(const msg::dds_::DgsIterate_& s) { return SerializedSize<IterateType>(s); }
  static uint64_t Size(const msg::dds_::DgsStatus_& s) { return SerializedSize<StatusType>(s); }
  static uint64_t Size(const msg::dds_::TeamBeacon_& s) { return SerializedSize<BeaconType>(s); }
  static uint64_t Size(const msg::dds_::TeamRun_& s) { return SerializedSize<RunType>(s); }

  void Send(const clock::Tick& tick) {
    const double t = tick.t_s(), until = t + static_cast<double>(tick.step_ns) * 1e-9;
    SendPath(&maps, t, until);
    SendPath(&closures, t, until);
    if (chunks) SendPath(chunks.get(), t, until);
    if (models) SendPath(models.get(), t, until);
    if (views) SendPath(views.get(), t, until);
    if (local_maps) SendPath(local_maps.get(), t, until);
    SendPath(&beacons, t, until);
    // The team optimisation's samples keep the clock on its fine steps until they are across.
    solver_sent = SendPath(&runs, t, until);
    solver_sent = SendPath(&iterates, t, until) || solver_sent;
    solver_sent = SendPath(&statuses, t, until) || solver_sent;
    bool acked = true;
    ForEachPath([&](const char*, auto& path) { acked = acked && path.WaitTeam(); });
    if (!acked) Fail("a peer's radio did not acknowledge within 60 s");
  }

  bool Busy() {
    return solver_sent || iterates.InFlight(&mutex) || statuses.InFlight(&mutex) ||
           runs.InFlight(&mutex);
  }

  void Spin() override {
    const auto tick = clock.PendingWhenReady([this] {
      const int o = params.expect_optimizer;
      return maps.Matched(params.expect_readers) && closures.Matched(params.expect_readers) &&
             (!chunks || chunks->Matched(params.expect_readers)) &&
             (!models || models->Matched(params.expect_readers)) &&
             (!views || views->Matched(params.expect_readers)) &&
             (!local_maps || local_maps->Matched(params.expect_readers)) && iterates.Matched(o) &&
             statuses.Matched(o) && beacons.Matched(o) && runs.Matched(o) &&
             static_cast<int>(link_writer.matched_readers()) >= params.expect_readers + o;
    });
    if (!tick) return;
    if (tick->phase == ClockPhase::kDeliver) {
      Deliver(tick->t_s());
    } else {
      Send(*tick);
    }
    clock.Ack(*tick, Busy());
  }

  static uint64_t WireTo(const dds::WireTraffic& w, uint32_t peer) {
    uint64_t n = 0;
    for (const auto& d : w.destinations) {
      if (d.participant == RadioName(peer)) n += d.bytes;
    }
    return n;
  }

  template <class P>
  static Json CountJson(const P& path, uint32_t robot, bool sent) {
    const auto& m = sent ? path.crossed : path.delivered;
    auto it = m.find(robot);
    Json j;
    j["bytes"] = it == m.end() ? uint64_t{0} : it->second.bytes;
    j["samples"] = it == m.end() ? uint64_t{0} : it->second.samples;
    j["first_s"] = it == m.end() ? -1.0 : it->second.first_s;
    return j;
  }

  // Per peer: payload that crossed by topic (both directions) and the wire bytes this radio
  // sent to the peer's radio; the whole participant's wire traffic apart.
  void WriteLinks() {
    const dds::WireTraffic wire = team.wire_traffic();
    std::map<uint32_t, std::pair<uint64_t, uint64_t>> wire_to;  // peer: bytes, datagrams
    uint64_t wire_other = 0, wire_unknown = 0;
    Json destinations = Json::array();
    for (const auto& d : wire.destinations) {
      int64_t peer = -1;
      for (const auto& [p, u] : up) {
        if (d.participant == RadioName(p)) peer = p;
      }
      if (peer >= 0) {
        wire_to[static_cast<uint32_t>(peer)].first += d.bytes;
        wire_to[static_cast<uint32_t>(peer)].second += d.datagrams;
      } else if (d.participant.empty()) {
        wire_unknown += d.bytes;
      } else {
        wire_other += d.bytes;
      }
      Json j;
      j["to"] = d.address + ":" + std::to_string(d.port);
      j["participant"] = d.participant;
      j["bytes"] = d.bytes;
      j["datagrams"] = d.datagrams;
      destinations.push_back(std::move(j));
    }
    Json links = Json::array();
    std::set<uint32_t> listed;
    auto augment = [&](Json j, uint32_t peer) {
      Json sent, got;
      ForEachPath([&](const char* name, auto& path) {
        sent[name] = CountJson(path, peer, true);
        got[name] = CountJson(path, peer, false);
      });
      j["payload_sent"] = std::move(sent);
      j["payload_received"] = std::move(got);
      j["first_up_s"] = first_up_s.count(peer) ? first_up_s.at(peer) : -1.0;
      j["wire_bytes"] = wire_to[peer].first;
      j["wire_datagrams"] = wire_to[peer].second;
      uint64_t while_up = wire_while_up[peer];
      if (up.at(peer)) while_up += wire_to[peer].first - wire_at_up[peer];  // still up at the end
      j["wire_bytes_while_up"] = while_up;
      links.push_back(std::move(j));
      listed.insert(peer);
    };
    for (Json& l : accounting.LinksJson()) {
      // "to" is a robot id, or "team" for what went to the whole team.
      if (l["to"].is_number()) {
        const auto peer = l["to"].get<uint32_t>();
        augment(std::move(l), peer);
      } else {
        links.push_back(std::move(l));
      }
    }
    for (const auto& [peer, u] : up) {
      if (listed.count(peer)) continue;
      Json j;  // nothing admitted: only discovery and protocol traffic, if any
      j["from"] = robot;
      j["to"] = peer;
      j["bytes"] = 0;
      j["messages"] = 0;
      j["dropped"] = 0;
      j["refused"] = 0;
      j["seconds"] = 0.0;
      j["limit_bytes_per_s"] = params.bytes_per_second;
      augment(std::move(j), peer);
    }
    WriteJsonFile(links, out_dir + "/radio_links.json");
    Json w;
    w["sent_bytes"] = wire.sent_bytes;
    w["sent_datagrams"] = wire.sent_datagrams;
    w["received_bytes"] = wire.received_bytes;
    w["received_datagrams"] = wire.received_datagrams;
    w["sent_to_other_participants_bytes"] = wire_other;
    w["sent_to_unknown_bytes"] = wire_unknown;
    w["destinations"] = std::move(destinations);
    w["note"] = "UDP payloads (RTPS messages); add 28 bytes per datagram for IPv4 and UDP headers";
    Json e;
    e["robot"] = robot;
    e["events"] = std::move(events);
    e["delivered"] = delivered;
    e["lost"] = lost;
    e["dropped_link_down"] = dropped_down;
    e["refused"] = refused;
    e["wire"] = std::move(w);
    if (params.wire_faults.Any()) {
      e["wire_faults"] = WireFaultsJson(params.wire_faults, team.wire_fault_counts());
    }
    WriteJsonFile(e, out_dir + "/link_events.json");
  }

  bool Done() const override { return clock.finished(); }

  std::string Status() const override {
    std::string links;
    for (const auto& [peer, u] : up) {
      if (u) links += (links.empty() ? "" : ",") + std::to_string(peer);
    }
    char line[256];
    std::snprintf(line, sizeof(line),
                  "mission_radio robot %u: t = %.2f s, links up to [%s], %llu delivered, %llu lost",
                  robot, clock.now_s(), links.c_str(), static_cast<unsigned long long>(delivered),
                  static_cast<unsigned long long>(lost));
    return line;
  }

  void Shutdown() override { WriteLinks(); }
};

}  // namespace

}  // namespace rendezvous::radio

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::radio::MissionRadioComponent, "mission_radio")
