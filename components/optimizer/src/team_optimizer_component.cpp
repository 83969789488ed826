// The online team optimizer, one per robot, on the lockstep clock (optimize phase). It holds
// the robot's latest graph from its mapper (rt/rendezvous/local_graph) and the radio's link
// events, sends beacons to the robots in range (rt/rendezvous/team_beacon), and, as the lowest
// id of a team (see team_session.h), calls team runs (rt/rendezvous/team_run). In a run each
// robot is a DgsNode: its iterates and round statuses (rt/rendezvous/dgs_iterate, dgs_status,
// tagged with the run) cross the radio links like every other inter-robot sample, one hop per
// clock step, at the links' byte rate. While a run is in flight the component says busy, so
// the clock issues the steps between main ticks. Writes runs.json and runs/run<N>.g2o (the
// robot's part of the team graph with the run's estimate, in the team frame).
#include <rendezvous/msg/link_statusPubSubTypes.h>
#include <rendezvous/msg/solverPubSubTypes.h>
#include <rendezvous/msg/teamPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "dgs_conversions.h"
#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/inbox.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/idl/graph_conversions.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/optimizer/dgs_node.h"
#include "team_conversions.h"

namespace rendezvous::optimizer {

using GraphType = msg::dds_::LocalGraph_PubSubType;
using LinkType = msg::dds_::LinkStatus_PubSubType;
using BeaconType = msg::dds_::TeamBeacon_PubSubType;
using RunType = msg::dds_::TeamRun_PubSubType;
using IterateType = msg::dds_::DgsIterate_PubSubType;
using StatusType = msg::dds_::DgsStatus_PubSubType;
using EstimateType = msg::dds_::TeamEstimate_PubSubType;
using clock::ClockPhase;

namespace {

// Messages of runs this robot has not started yet, kept until it does (or the run is over).
constexpr size_t kMaxEarlyMessages = 100000;
constexpr auto kAckTimeout = std::chrono::seconds(60);

}  // namespace

using dds::Inbox;

namespace {

class TeamOptimizerComponent : public Component {
 public:
  uint32_t robot;
  std::string out_dir;
  std::function<void()> wake;
  TeamOptimizerParams params;
  TeamCoordinator coordinator;
  std::mutex mutex;
  Inbox<msg::dds_::LocalGraph_> graphs_in;
  Inbox<msg::dds_::LinkStatus_> links_in;
  Inbox<msg::dds_::TeamBeacon_> beacons_in;
  Inbox<msg::dds_::TeamRun_> calls_in;
  Inbox<msg::dds_::DgsIterate_> iterates_in;
  Inbox<msg::dds_::DgsStatus_> statuses_in;
  dds::Writer<BeaconType> beacon_writer;
  dds::Writer<RunType> run_writer;
  dds::Writer<IterateType> iterate_writer;
  dds::Writer<StatusType> status_writer;
  dds::Writer<EstimateType> estimate_writer;  // to this robot's map export
  dds::Reader<GraphType> graph_reader;
  dds::Reader<LinkType> link_reader;
  dds::Reader<BeaconType> beacon_reader;
  dds::Reader<RunType> run_reader;
  dds::Reader<IterateType> iterate_reader;
  dds::Reader<StatusType> status_reader;
  clock::ClockFollower clock;

  PoseGraph local;
  std::map<Key, Pose3> estimate;  // own variables at the latest team estimate (warm starts)
  uint32_t graph_version = 0;
  bool have_graph = false;
  std::set<uint32_t> links_up;
  std::map<uint32_t, TeamBeacon> peers;
  double last_beacon_s = -1e18;
  bool beacon_due = false;
  uint32_t declined = 0;  // the last run call this robot declined

  struct Run {
    TeamRunCall call;
    PoseGraph graph;
    std::unique_ptr<DgsNode> node;
    double started_s = 0, last_progress_s = 0, last_resend_s = 0;
    uint64_t messages = 0, bytes = 0;
  };
  std::optional<Run> run;
  std::set<uint32_t> over;  // runs done, abandoned or declined
  std::deque<msg::dds_::DgsIterate_> early_iterates;
  std::deque<msg::dds_::DgsStatus_> early_statuses;
  std::deque<msg::dds_::LocalGraph_> pending_graphs;  // not yet read (this tick's, or arrived)
  Json log = Json::array();
  size_t rejected = 0, runs_done = 0, runs_failed = 0;

  explicit TeamOptimizerComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        out_dir(o.output_dir),
        wake(o.wake),
        params(TeamOptimizerParams::FromParams(o.params)),
        coordinator(robot, params.team),
        beacon_writer(*o.participant, dds::kTeamBeaconTopic),
        run_writer(*o.participant, dds::kTeamRunTopic),
        iterate_writer(*o.participant, dds::kDgsIterateTopic),
        status_writer(*o.participant, dds::kDgsStatusTopic),
        estimate_writer(*o.participant, dds::kTeamEstimateTopic),
        graph_reader(*o.participant, dds::kLocalGraphTopic,
                     [this](const msg::dds_::LocalGraph_& s) {
                       if (s.robot_id() == robot) graphs_in.Push(&mutex, s, wake);
                     }),
        link_reader(*o.participant, dds::kLinkStatusTopic,
                    [this](const msg::dds_::LinkStatus_& s) { links_in.Push(&mutex, s, wake); }),
        beacon_reader(*o.participant, dds::kTeamBeaconTopic,
                      [this](const msg::dds_::TeamBeacon_& s) {
                        if (s.robot_id() != robot) beacons_in.Push(&mutex, s, wake);
                      }),
        run_reader(*o.participant, dds::kTeamRunTopic,
                   [this](const msg::dds_::TeamRun_& s) {
                     if (s.robot_id() != robot) calls_in.Push(&mutex, s, wake);
                   }),
        iterate_reader(*o.participant, dds::kDgsIterateTopic,
                       [this](const msg::dds_::DgsIterate_& s) {
                         if (s.robot_id() != robot && s.to_robot() == robot)
                           iterates_in.Push(&mutex, s, wake);
                       }),
        status_reader(*o.participant, dds::kDgsStatusTopic,
                      [this](const msg::dds_::DgsStatus_& s) {
                        if (s.robot_id() != robot) statuses_in.Push(&mutex, s, wake);
                      }),
        clock(*o.participant, robot, "team_optimizer", {ClockPhase::kMap, ClockPhase::kOptimize},
              o.wake) {
    std::filesystem::create_directories(out_dir + "/runs");
  }

  void Reject(const std::string& why) {
    ++rejected;
    if (rejected <= 20)
      std::fprintf(stderr, "[team_optimizer %u] rejected a sample: %s\n", robot, why.c_str());
  }

  bool Matched() const {
    // Each writer also matches this component's own reader of the topic.
    const size_t n = static_cast<size_t>(params.expect_readers) + 1;
    return beacon_writer.matched_readers() >= n && run_writer.matched_readers() >= n &&
           iterate_writer.matched_readers() >= n && status_writer.matched_readers() >= n;
  }

  TeamBeacon MyBeacon(double t) const {
    TeamBeacon b;
    b.robot = robot;
    b.t_s = t;
    b.links_up.assign(links_up.begin(), links_up.end());
    if (have_graph) b.constraints = ConstraintVersions(local, robot);
    b.graph_version = graph_version;
    b.in_run = run.has_value();
    b.run = run ? run->call.run : 0;
    b.has_estimate = !estimate.empty();
    b.declined = declined;
    return b;
  }

  void Publish(const DgsOutbox& box) {
    for (const auto& m : box.iterates) {
      auto s = ToIdl(m);
      s.run(run->call.run);
      if (!iterate_writer.Write(s)) throw Error("team_optimizer: DDS refused an iterate");
      ++run->messages;
    }
    for (const auto& m : box.statuses) {
      auto s = ToIdl(m);
      s.run(run->call.run);
      if (!status_writer.Write(s)) throw Error("team_optimizer: DDS refused a status");
      ++run->messages;
    }
  }

  void End(bool ok, const std::string& reason, double t) {
    Run& r = *run;
    Json e;
    e["run"] = r.call.run;
    e["coordinator"] = r.call.coordinator;
    e["team"] = r.call.team;
    e["t_call_s"] = r.call.t_s;
    e["t_start_s"] = r.started_s;
    e["t_end_s"] = t;
    e["ok"] = ok;
    e["reason"] = reason;
    e["rotation_rounds"] = r.node ? r.node->rotation_rounds() : 0;
    e["pose_rounds"] = r.node ? r.node->pose_rounds() : 0;
    e["refine_steps"] = r.node ? r.node->refine_steps() : 0;
    e["refine_inner_iterations"] = r.node ? r.node->refine_inner_iterations() : 0;
    e["refine_exchanges"] = r.node ? r.node->refine_exchanges() : 0;
    e["refined"] = r.node && r.node->refined();
    e["warm"] = r.call.warm && params.dgs.refine;
    e["warm_waves"] = r.node ? r.node->warm_waves() : 0;
    e["messages_sent"] = r.messages;
    e["graph_version"] = graph_version;
    e["inter_robot_factors"] = r.graph.NumInterRobotFactors();
    if (ok) {
      // The robot's part of the team graph: its poses at the run's estimate, and the other
      // robots' variables its constraints reference (at the identity: theirs are in their files).
      PoseGraph out;
      estimate.clear();
      for (const auto& [key, pose] : r.node->Estimate()) {
        out.AddVariable(key, pose);
        estimate[key] = pose;
      }
      for (const auto& f : r.graph.factors()) {
        for (const Key& k : {f.from, f.to}) {
          if (!out.HasVariable(k)) out.AddVariable(k, Pose3());
        }
        out.AddFactor(f);
      }
      const std::string file = "runs/run" + std::to_string(r.call.run) + ".g2o";
      WriteG2o(out, out_dir + "/" + file, G2oKeyFormat::kGtsamSymbol, static_cast<int>(robot));
      e["estimate"] = file;
      e["local_cost"] = r.node->LocalCost();
      msg::dds_::TeamEstimate_ est;
      est.robot_id(robot);
      est.run(r.call.run);
      est.stamp_ns(static_cast<uint64_t>(std::llround(t * 1e9)));
      est.team(r.call.team);
      const auto own = idl::ToIdl(out, robot, 0, 0);
      for (const auto& v : own.variables()) {
        if (v.key().robot_id() == robot) est.variables().push_back(v);
      }
      if (!estimate_writer.Write(est)) throw Error("team_optimizer: DDS refused the team estimate");
      ++runs_done;
    } else {
      ++runs_failed;
    }
    log.push_back(e);
    std::fprintf(stderr, "[team_optimizer %u] t = %.2f s: run %u with %zu robots %s (%s)\n", robot,
                 t, r.call.run, r.call.team.size(), ok ? "done" : "abandoned", reason.c_str());
    over.insert(r.call.run);
    run.reset();
    beacon_due = true;  // tell the others we are free again
  }

  void Start(const TeamRunCall& call, double t) {
    Run r;
    r.call = call;
    r.started_s = t;
    r.last_progress_s = t;
    r.last_resend_s = t;
    r.graph = RunGraph(local, robot, call.team);
    DgsParams p = params.dgs;
    p.robot_order = call.order;
    run = std::move(r);
    try {
      // A warm start begins where this robot's last team estimate left it (see WarmStart).
      const std::map<Key, Pose3> warm = WarmStart(local, robot, estimate);
      // What this robot optimises in the run, at the estimates it starts from (for replaying
      // a run offline: the run graph's own variables at the warm start, or at odometry).
      PoseGraph input = run->graph;
      for (size_t i = 0; i < input.NumVariables(); ++i) {
        auto it = warm.find(input.KeyAt(i));
        if (it != warm.end() && call.warm) input.SetEstimate(i, it->second);
      }
      WriteG2o(input, out_dir + "/runs/run" + std::to_string(call.run) + ".input.g2o",
               G2oKeyFormat::kGtsamSymbol, static_cast<int>(robot));
      run->node =
          std::make_unique<DgsNode>(robot, run->graph, call.team, Key::Pose(call.team.front(), 0),
                                    p, call.warm ? &warm : nullptr);
    } catch (const std::exception& e) {
      End(false, std::string("cannot start: ") + e.what(), t);
      return;
    }
    std::fprintf(stderr, "[team_optimizer %u] t = %.2f s: run %u with robots", robot, t, call.run);
    for (uint32_t m : call.team) std::fprintf(stderr, " %u", m);
    std::fprintf(stderr, " (%zu inter-robot factors here)\n", run->graph.NumInterRobotFactors());
    // What arrived for this run before we started it.
    for (auto it = early_iterates.begin(); it != early_iterates.end();) {
      if (it->run() == call.run) {
        Feed(*it);
        it = early_iterates.erase(it);
      } else {
        ++it;
      }
    }
    for (auto it = early_statuses.begin(); it != early_statuses.end();) {
      if (it->run() == call.run) {
        Feed(*it);
        it = early_statuses.erase(it);
      } else {
        ++it;
      }
    }
  }

  template <class Sample>
  void Feed(const Sample& s) {
    try {
      run->node->Receive(FromIdl(s));
    } catch (const std::exception& e) {
      Reject(e.what());
    }
  }

  template <class Sample>
  void Route(const Sample& s, std::deque<Sample>* early) {
    if (run && s.run() == run->call.run) {
      Feed(s);
    } else if (!over.count(s.run()) && early->size() < kMaxEarlyMessages) {
      early->push_back(s);
    }
  }

  void TakeInputs(const clock::Tick& tick) {
    const double t = tick.t_s();
    // The mapper writes its graph in the map phase, in which this component acts too on main
    // ticks: only graphs of earlier ticks are read, the others wait for the next tick, so what
    // we read never depends on which of the two was faster.
    for (auto& g : graphs_in.Take(&mutex)) pending_graphs.push_back(std::move(g));
    std::deque<msg::dds_::LocalGraph_> ready;  // the mapper writes them in stamp order
    while (!pending_graphs.empty() && pending_graphs.front().stamp_ns() < tick.stamp_ns) {
      ready.push_back(std::move(pending_graphs.front()));
      pending_graphs.pop_front();
    }
    for (const auto& g : ready) {
      try {
        local = idl::CheckedGraph(g);
        graph_version = g.version();
        have_graph = true;
      } catch (const std::exception& e) {
        Reject(e.what());
      }
    }
    for (const auto& l : links_in.Take(&mutex)) {
      if (l.robot_id() != robot || l.peer() == robot) {
        Reject("LinkStatus_ from robot " + std::to_string(l.robot_id()) + " on robot " +
               std::to_string(robot) + "'s domain");
        continue;
      }
      if (l.up()) {
        links_up.insert(l.peer());
        beacon_due = true;
      } else {
        links_up.erase(l.peer());
        peers.erase(l.peer());
        if (run && std::count(run->call.team.begin(), run->call.team.end(), l.peer())) {
          End(false, "the link to robot " + std::to_string(l.peer()) + " went down", t);
        }
      }
    }
    for (const auto& b : beacons_in.Take(&mutex)) {
      try {
        TeamBeacon x = FromIdl(b);
        if (!links_up.count(x.robot)) continue;
        peers[x.robot] = x;
        // A member that is busy with another run will not join ours (it declined our call).
        // (A run we abandoned ourselves does not count: the member has not heard our new call yet.)
        const bool member =
            run && std::count(run->call.team.begin(), run->call.team.end(), x.robot);
        if (member && x.in_run && x.run != run->call.run && !over.count(x.run)) {
          End(false, "robot " + std::to_string(x.robot) + " is in run " + std::to_string(x.run), t);
        } else if (member && x.declined == run->call.run) {
          // It will never take part: its constraint sets or graph differ from the call's.
          End(false, "robot " + std::to_string(x.robot) + " declined the run", t);
        }
      } catch (const std::exception& e) {
        Reject(e.what());
      }
    }
    for (const auto& c : calls_in.Take(&mutex)) {
      TeamRunCall call;
      try {
        call = FromIdl(c);
      } catch (const std::exception& e) {
        Reject(e.what());
        continue;
      }
      if (!std::count(call.team.begin(), call.team.end(), robot) || over.count(call.run)) continue;
      std::string why;
      if (run) {
        why = "busy with run " + std::to_string(run->call.run);
      } else if (!have_graph) {
        why = "no graph yet";
      } else if (!HoldsCallPairs(local, robot, call, &why)) {
      }
      if (!why.empty()) {
        std::fprintf(stderr, "[team_optimizer %u] t = %.2f s: declined run %u: %s\n", robot, t,
                     call.run, why.c_str());
        over.insert(call.run);
        declined = call.run;
        beacon_due = true;  // the coordinator learns from our beacon that we are not in its run
        continue;
      }
      Start(call, t);
    }
    for (const auto& s : iterates_in.Take(&mutex)) Route(s, &early_iterates);
    for (const auto& s : statuses_in.Take(&mutex)) Route(s, &early_statuses);
  }

  void Step(const clock::Tick& tick) {
    const double t = tick.t_s();
    TakeInputs(tick);
    if (tick.main && !run && have_graph) {
      if (auto call = coordinator.Decide(MyBeacon(t), peers, t)) {
        if (!run_writer.Write(ToIdl(*call))) throw Error("team_optimizer: DDS refused a team run");
        Start(*call, t);
      }
    }
    DgsOutbox box;
    if (run && run->node) {
      try {
        box = run->node->Step();
      } catch (const std::exception& e) {  // e.g. a member's malformed refinement sums
        End(false, std::string("failed: ") + e.what(), t);
      }
    }
    if (run && run->node) {
      if (!box.empty()) run->last_progress_s = t;
      Publish(box);
      if (run->node->done()) {
        End(true, "converged", t);
      } else if (t - run->last_progress_s > params.team.run_timeout_s) {
        End(false,
            "no progress for " + std::to_string(params.team.run_timeout_s) + " s, waiting for " +
                run->node->WaitingFor(),
            t);
      } else if (t - run->last_progress_s >= params.team.resend_s &&
                 t - run->last_resend_s >= params.team.resend_s) {
        Publish(run->node->Republish());  // a lossy link may have dropped our last round
        run->last_resend_s = t;
      }
    }
    if (tick.main && !links_up.empty() &&
        (beacon_due || t - last_beacon_s >= params.team.beacon_period_s - 1e-9)) {
      if (!beacon_writer.Write(ToIdl(MyBeacon(t))))
        throw Error("team_optimizer: DDS refused a beacon");
      last_beacon_s = t;
      beacon_due = false;
    }
    if (!dds::AllAcknowledged(kAckTimeout, beacon_writer, run_writer, iterate_writer, status_writer,
                              estimate_writer)) {
      throw Error("team_optimizer " + std::to_string(robot) +
                  ": the radio did not acknowledge within 60 s");
    }
  }

  void Spin() override {
    const auto tick = clock.PendingWhenReady([this] { return Matched(); });
    if (!tick) return;
    Step(*tick);
    clock.Ack(*tick, run.has_value());
  }

  void WriteResults() {
    Json r;
    r["robot"] = robot;
    r["runs"] = log;
    r["runs_done"] = runs_done;
    r["runs_abandoned"] = runs_failed;
    r["rejected_samples"] = rejected;
    r["messages_sent"] = iterate_writer.messages_sent() + status_writer.messages_sent() +
                         beacon_writer.messages_sent() + run_writer.messages_sent();
    r["bytes_sent"] = iterate_writer.bytes_sent() + status_writer.bytes_sent() +
                      beacon_writer.bytes_sent() + run_writer.bytes_sent();
    WriteJsonFile(r, out_dir + "/runs.json");
  }

  bool Done() const override { return clock.finished(); }

  std::string Status() const override {
    char line[200];
    std::snprintf(line, sizeof(line),
                  "team_optimizer robot %u: t = %.2f s, %zu runs done, %zu abandoned%s", robot,
                  clock.now_s(), runs_done, runs_failed,
                  run ? (", in run " + std::to_string(run->call.run)).c_str() : "");
    return line;
  }

  void Shutdown() override { WriteResults(); }
};

}  // namespace

}  // namespace rendezvous::optimizer

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::optimizer::TeamOptimizerComponent, "team_optimizer")
