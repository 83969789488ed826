// DDS adapter of the Distributed Gauss-Seidel node. All the algorithm is in DgsNode.
#include "rendezvous/optimizer/dgs_component.h"

#include <rendezvous/msg/solverPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "dgs_conversions.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/optimizer/dgs_journal.h"
#include "rendezvous/optimizer/dgs_node.h"

namespace rendezvous::optimizer {

using IterateType = msg::dds_::DgsIterate_PubSubType;
using StatusType = msg::dds_::DgsStatus_PubSubType;
using Clock = std::chrono::steady_clock;

bool DgsComponentParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (graph.empty()) return fail("graph is required");
  if (team.empty()) return fail("team is required");
  if (resend_period_ms < 1) return fail("resend_period_ms must be >= 1");
  if (!(linger_s >= 0)) return fail("linger_s must be >= 0");
  if (!(lost_after_s >= 0) || !std::isfinite(lost_after_s))
    return fail("lost_after_s must be >= 0 (0: never)");
  return dgs.IsValid(why);
}

DgsComponentParams DgsComponentParams::FromParams(const ParamNode& n) {
  std::set<std::string> keys = DgsParamKeys();
  keys.insert({"graph", "team", "anchor_robot", "anchor_index", "order", "resend_period_ms",
               "linger_s", "journal", "lost_after_s"});
  n.RequireOnlyKeys(keys);
  DgsComponentParams p;
  p.dgs = ReadDgsParams(n);
  p.graph = n.RequireString("graph");
  for (long r : n.GetIntList("team", {})) {
    if (r < 0) throw ConfigError(n.Where("team"), "robot ids must be >= 0");
    p.team.push_back(static_cast<uint32_t>(r));
  }
  if (p.team.empty()) throw ConfigError(n.Where("team"), "is required (every robot id)");
  p.anchor_robot = static_cast<uint32_t>(n.GetInt("anchor_robot", 0));
  p.anchor_index = static_cast<uint64_t>(n.GetInt("anchor_index", 0));
  for (long r : n.GetIntList("order", {})) p.dgs.robot_order.push_back(static_cast<uint32_t>(r));
  p.resend_period_ms = static_cast<int>(n.GetInt("resend_period_ms", p.resend_period_ms));
  p.linger_s = n.GetDouble("linger_s", p.linger_s);
  p.journal = n.GetString("journal", p.journal);
  p.lost_after_s = n.GetDouble("lost_after_s", p.lost_after_s);
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where(), why);
  return p;
}

namespace {

class DgsComponent : public Component {
 public:
  uint32_t robot;
  std::string out_dir;
  std::function<void()> wake;
  DgsComponentParams params;
  PoseGraph local;
  std::unique_ptr<DgsNode> node;
  std::unique_ptr<DgsJournal> journal;  // params.journal
  DgsOutbox resumed;                    // what replaying the journal gave, sent first
  size_t resumed_iterates = 0, resumed_statuses = 0;
  dds::Writer<IterateType> iterate_writer;
  dds::Writer<StatusType> status_writer;
  std::mutex mutex;
  std::deque<msg::dds_::DgsIterate_> iterates_in;
  std::deque<msg::dds_::DgsStatus_> statuses_in;
  dds::Reader<IterateType> iterate_reader;
  dds::Reader<StatusType> status_reader;
  Clock::time_point start = Clock::now(), last_activity = Clock::now();
  bool written = false;
  Clock::time_point written_at;
  int resend_ms = 200;
  size_t republished = 0;
  size_t rejected = 0;
  std::string last_rejection;
  struct Round {
    DgsStage stage;
    uint32_t round;
    double change;
  };
  std::vector<Round> convergence;  // this robot's change (max |dy|) after each of its rounds
  std::map<uint32_t, Clock::time_point> last_heard;  // per other robot: its latest sample

  explicit DgsComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        out_dir(o.output_dir),
        wake(o.wake),
        params(DgsComponentParams::FromParams(o.params)),
        local(ReadG2o(params.graph, {G2oKeyFormat::kGtsamSymbol, o.robot_id})),
        node(std::make_unique<DgsNode>(robot, local, params.team,
                                       Key::Pose(params.anchor_robot, params.anchor_index),
                                       params.dgs)),
        iterate_writer(*o.participant, dds::kDgsIterateTopic),
        status_writer(*o.participant, dds::kDgsStatusTopic),
        iterate_reader(*o.participant, dds::kDgsIterateTopic,
                       [this](const msg::dds_::DgsIterate_& s) {
                         if (s.to_robot() != robot) return;  // ours, or another robot's
                         {
                           std::lock_guard<std::mutex> lock(mutex);
                           iterates_in.push_back(s);
                         }
                         if (wake) wake();
                       }),
        status_reader(*o.participant, dds::kDgsStatusTopic, [this](const msg::dds_::DgsStatus_& s) {
          if (s.robot_id() == robot) return;
          {
            std::lock_guard<std::mutex> lock(mutex);
            statuses_in.push_back(s);
          }
          if (wake) wake();
        }) {
    resend_ms = params.resend_period_ms;
    for (uint32_t r : params.team) {
      if (r != robot) last_heard[r] = start;
    }
    if (!params.journal.empty()) Resume();
  }

  // Replays what an earlier life of this process received: the node redoes every round it had
  // done (DgsNode is deterministic in its messages), and its last rounds go out again.
  void Resume() {
    journal = std::make_unique<DgsJournal>(params.journal);
    const DgsJournalContents& old = journal->recovered();
    if (old.entries.empty()) return;
    resumed = ReplayJournal(old, node.get());
    resumed_iterates = old.iterates;
    resumed_statuses = old.statuses;
    std::fprintf(stderr,
                 "[optimizer %u] resumed from %s: %zu iterates, %zu statuses replayed%s; rotation "
                 "round %d, pose round %d\n",
                 robot, params.journal.c_str(), resumed_iterates, resumed_statuses,
                 old.torn_tail ? " (a torn last record dropped)" : "", node->rotation_rounds(),
                 node->pose_rounds());
  }

  void Publish(const DgsOutbox& box) {
    for (const auto& m : box.iterates) iterate_writer.Write(ToIdl(m));
    for (const auto& s : box.statuses) status_writer.Write(ToIdl(s));
  }

  void Reject(const std::exception& e) {
    ++rejected;
    if (rejected == 1)
      std::fprintf(stderr, "[optimizer %u] rejected a sample: %s\n", robot, e.what());
    last_rejection = e.what();
  }

  void Spin() override {
    std::deque<msg::dds_::DgsIterate_> its;
    std::deque<msg::dds_::DgsStatus_> sts;
    {
      std::lock_guard<std::mutex> lock(mutex);
      its.swap(iterates_in);
      sts.swap(statuses_in);
    }
    const auto heard = Clock::now();
    for (const auto& s : its) last_heard[s.robot_id()] = heard;
    for (const auto& s : sts) last_heard[s.robot_id()] = heard;
    for (const auto& s : its) {
      SeparatorMessage m;
      try {
        m = FromIdl(s);
        node->Receive(m);
      } catch (const std::exception& e) {
        Reject(e);
        continue;
      }
      if (journal) journal->Append(m);
    }
    for (const auto& s : sts) {
      DgsStatusMessage m;
      try {
        m = FromIdl(s);
        node->Receive(m);
      } catch (const std::exception& e) {
        Reject(e);
        continue;
      }
      if (journal) journal->Append(m);
    }
    // What is published next derives only from what the journal holds.
    if (journal && !(its.empty() && sts.empty())) journal->Flush();
    if (!resumed.empty()) {
      Publish(resumed);
      resumed = {};
    }
    DgsOutbox box = node->Step();
    if (params.lost_after_s > 0 && DropSilentRobots()) {
      const DgsOutbox more = node->Step();
      box.iterates.insert(box.iterates.end(), more.iterates.begin(), more.iterates.end());
      box.statuses.insert(box.statuses.end(), more.statuses.begin(), more.statuses.end());
    }
    for (const auto& st : box.statuses) convergence.push_back({st.stage, st.round, st.change});
    const auto now = Clock::now();
    if (!box.empty()) {  // progress: a round was done
      last_activity = now;
      resend_ms = params.resend_period_ms;
    }
    Publish(box);
    if (now - last_activity > std::chrono::milliseconds(resend_ms)) {
      // A lossy link may have dropped our last round: resend it, backing off exponentially so
      // that a slow (flow-controlled) link is not flooded with copies.
      Publish(node->Republish());
      last_activity = now;
      resend_ms = std::min(resend_ms * 2, MaxResendMs());
      ++republished;
    }
    if (node->done() && !written) WriteResults();
  }

  // Republishing backs off to 10 s, or to a quarter of lost_after_s, so that a live robot that
  // waits is never silent long enough to be taken for lost.
  int MaxResendMs() const {
    if (params.lost_after_s <= 0) return 10000;
    return std::max(params.resend_period_ms,
                    std::min(10000, static_cast<int>(params.lost_after_s * 1000.0 / 4.0)));
  }

  // params.lost_after_s: robots the node waits for that have been silent that long.
  bool DropSilentRobots() {
    if (node->done()) return false;
    const auto now = Clock::now();
    bool dropped = false;
    for (const auto& [r, t] : last_heard) {
      if (!node->WaitsFor(r)) continue;
      const double silent = std::chrono::duration<double>(now - t).count();
      if (silent <= params.lost_after_s) continue;
      node->DropRobot(r);
      dropped = true;
      std::fprintf(stderr,
                   "[optimizer %u] robot %u sent nothing for %.1f s (lost_after_s %.1f): lost, "
                   "the team goes on without it\n",
                   robot, r, silent, params.lost_after_s);
    }
    return dropped;
  }

  void WriteResults() {
    written = true;
    written_at = Clock::now();
    PoseGraph out = local;
    for (const auto& [key, pose] : node->Estimate()) out.SetEstimate(out.IndexOf(key), pose);
    WriteG2o(out, out_dir + "/result.g2o", G2oKeyFormat::kGtsamSymbol, static_cast<int>(robot));
    Json r;
    r["robot"] = robot;
    r["poses"] = node->Estimate().size();
    Json iterations;
    iterations["rotation"] = node->rotation_rounds();
    iterations["pose"] = node->pose_rounds();
    iterations["refine_steps"] = node->refine_steps();
    iterations["refine_inner_iterations"] = node->refine_inner_iterations();
    iterations["refine_exchanges"] = node->refine_exchanges();
    r["iterations"] = std::move(iterations);
    r["local_cost"] = node->LocalCost();
    r["messages_sent"] = iterate_writer.messages_sent() + status_writer.messages_sent();
    r["bytes_sent"] = iterate_writer.bytes_sent() + status_writer.bytes_sent();
    r["rejected_samples"] = rejected;
    r["republished"] = republished;
    r["lost_robots"] = node->lost_robots();
    r["refined"] = node->refined();
    if (resumed_iterates + resumed_statuses > 0) {
      Json j;
      j["iterates"] = resumed_iterates;
      j["statuses"] = resumed_statuses;
      r["resumed_from_journal"] = std::move(j);
    }
    r["wall_time_s"] = std::chrono::duration<double>(Clock::now() - start).count();
    Json conv = Json::array();
    for (const auto& c : convergence) {
      Json j;
      j["stage"] = ToString(c.stage);
      j["round"] = c.round;
      j["change"] = c.change;
      conv.push_back(std::move(j));
    }
    r["convergence"] = std::move(conv);
    WriteJsonFile(r, out_dir + "/result.json");
  }

  bool Done() const override {
    // Stay a while after finishing: neighbours may still need our last round (republished on
    // lossy links). The experiment runner stops every process once all robots are done.
    return written && Clock::now() - written_at > std::chrono::duration<double>(params.linger_s);
  }

  std::string Status() const override {
    char line[160];
    std::snprintf(line, sizeof(line), "optimizer robot %u: %s, rotation rounds %d, pose rounds %d",
                  robot, node->done() ? "done" : "running", node->rotation_rounds(),
                  node->pose_rounds());
    std::string s = line;
    if (!node->done()) s += "; waiting for " + node->WaitingFor();
    return s;
  }

  void Shutdown() override {}
};

}  // namespace

}  // namespace rendezvous::optimizer

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::optimizer::DgsComponent, "optimizer")
