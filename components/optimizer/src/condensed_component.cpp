// DDS adapter of CondensedNode (registered as "condensed"): one robot of the condensed-
// measurement team (Lazaro et al., IROS 2013) on its robot domain. It reads its local graph,
// asks every peer for a condensed graph of the peer's nodes it matched (rt/rendezvous/
// matched_nodes, resent until answered), answers the peers' requests with its own condensed
// graphs (rt/rendezvous/condensed_graph, samples of at most 1400 bytes), optimises once every
// peer answered and writes result.g2o (its graph with the peers' nodes) and result.json. The
// radio carries both topics between robots.
#include <rendezvous/msg/condensedPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "condensed_conversions.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/inbox.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/optimizer/condensed_node.h"

namespace rendezvous::optimizer {

namespace {

using CondensedType = msg::dds_::CondensedGraph_PubSubType;
using MatchedType = msg::dds_::MatchedNodes_PubSubType;
using SteadyClock = std::chrono::steady_clock;

/// The `condensed` YAML section.
struct CondensedComponentParams {
  std::string graph;           ///< the robot's g2o file (GTSAM symbol keys), required
  int max_iterations = 100;    ///< Gauss-Newton iterations of each solve
  int resend_period_ms = 200;  ///< resend unanswered requests after this long, ms
  double linger_s = 30.0;      ///< keep answering this long after finishing, s

  static CondensedComponentParams FromParams(const ParamNode& n) {
    n.RequireOnlyKeys({"graph", "max_iterations", "resend_period_ms", "linger_s"});
    CondensedComponentParams p;
    p.graph = n.RequireString("graph");
    p.max_iterations = static_cast<int>(n.GetInt("max_iterations", p.max_iterations));
    if (p.max_iterations < 1) throw ConfigError(n.Where("max_iterations"), "must be >= 1");
    p.resend_period_ms = static_cast<int>(n.GetInt("resend_period_ms", p.resend_period_ms));
    if (p.resend_period_ms < 1) throw ConfigError(n.Where("resend_period_ms"), "must be >= 1");
    p.linger_s = n.GetDouble("linger_s", p.linger_s);
    if (!(p.linger_s >= 0)) throw ConfigError(n.Where("linger_s"), "must be >= 0");
    return p;
  }
};

class CondensedComponent : public Component {
 public:
  explicit CondensedComponent(const ComponentOptions& o)
      : robot_(o.robot_id),
        out_dir_(o.output_dir),
        params_(CondensedComponentParams::FromParams(o.params)),
        local_(ReadG2o(params_.graph, {G2oKeyFormat::kGtsamSymbol, o.robot_id})),
        node_(robot_, local_, params_.max_iterations),
        matched_in_(o.wake),
        condensed_in_(o.wake),
        matched_out_(*o.participant, dds::kMatchedNodesTopic),
        condensed_out_(*o.participant, dds::kCondensedGraphTopic),
        matched_reader_(*o.participant, dds::kMatchedNodesTopic,
                        [this](const msg::dds_::MatchedNodes_& s) {
                          if (s.to_robot() == robot_ && s.robot_id() != robot_) matched_in_.Push(s);
                        }),
        condensed_reader_(*o.participant, dds::kCondensedGraphTopic,
                          [this](const msg::dds_::CondensedGraph_& s) {
                            if (s.to_robot() == robot_ && s.robot_id() != robot_) {
                              condensed_in_.Push(s);
                            }
                          }) {
    resend_ms_ = params_.resend_period_ms;
  }

  void Spin() override {
    for (const auto& s : matched_in_.Take()) {
      try {
        for (const auto& part : node_.Receive(FromIdl(s))) Write(ToIdl(part));
      } catch (const std::exception& e) {
        Reject(e);
      }
    }
    for (const auto& s : condensed_in_.Take()) {
      try {
        node_.Receive(FromIdl(s));
      } catch (const std::exception& e) {
        Reject(e);
      }
    }
    const auto now = SteadyClock::now();
    if (!node_.ready() && (!asked_ || now - last_ask_ > std::chrono::milliseconds(resend_ms_))) {
      // Unanswered requests again, backing off so that a slow link is not flooded.
      for (const auto& part : node_.MatchedRequests()) matched_out_.Write(ToIdl(part));
      if (asked_) resend_ms_ = std::min(resend_ms_ * 2, 10000);
      asked_ = true;
      last_ask_ = now;
      ++requests_;
    }
    if (node_.ready() && !written_) {
      node_.Optimise();
      WriteResults();
    }
  }

  bool Done() const override {
    // Peers may still ask for our condensed graph: stay a while (the runner stops us first).
    return written_ &&
           SteadyClock::now() - written_at_ > std::chrono::duration<double>(params_.linger_s);
  }

  std::string Status() const override {
    char line[200];
    std::snprintf(line, sizeof(line),
                  "condensed robot %u: %s, %zu peers, %zu requests answered, %zu rejected", robot_,
                  written_ ? "done" : (node_.ready() ? "optimising" : "waiting for peers"),
                  node_.peers().size(), node_.answered(), rejected_);
    return line;
  }

 private:
  void Write(const msg::dds_::CondensedGraph_& sample) {
    CondensedType type;
    max_message_bytes_ = std::max<uint64_t>(
        max_message_bytes_,
        type.getSerializedSizeProvider(const_cast<msg::dds_::CondensedGraph_*>(&sample))());
    condensed_out_.Write(sample);
  }

  void Reject(const std::exception& e) {
    if (++rejected_ == 1) {
      std::fprintf(stderr, "[condensed %u] rejected a sample: %s\n", robot_, e.what());
    }
    last_rejection_ = e.what();
  }

  void WriteResults() {
    written_ = true;
    written_at_ = SteadyClock::now();
    PoseGraph out = node_.solution().graph;
    out.SetEstimates(node_.solution().estimate);
    // Every vertex, the peers' nodes too: the runner fits the team frames on them.
    WriteG2o(out, out_dir_ + "/result.g2o", G2oKeyFormat::kGtsamSymbol);
    Json r;
    r["robot"] = robot_;
    r["poses"] = OwnPart(local_, robot_).NumVariables();
    r["variables"] = out.NumVariables();
    r["factors"] = out.NumFactors();
    r["peers"] = node_.peers();
    r["converged"] = node_.converged();
    r["solve_time_s"] = node_.solve_time_s();
    r["condense_time_s"] = node_.condense_time_s();
    r["requests_sent"] = requests_;
    r["requests_answered"] = node_.answered();
    r["messages_sent"] = matched_out_.messages_sent() + condensed_out_.messages_sent();
    r["bytes_sent"] = matched_out_.bytes_sent() + condensed_out_.bytes_sent();
    r["max_message_bytes"] = max_message_bytes_;
    r["rejected_samples"] = rejected_;
    if (!last_rejection_.empty()) r["last_rejection"] = last_rejection_;
    r["wall_time_s"] = std::chrono::duration<double>(SteadyClock::now() - start_).count();
    WriteJsonFile(r, out_dir_ + "/result.json");
  }

  uint32_t robot_;
  std::string out_dir_;
  CondensedComponentParams params_;
  PoseGraph local_;
  CondensedNode node_;
  Inbox<msg::dds_::MatchedNodes_> matched_in_;
  Inbox<msg::dds_::CondensedGraph_> condensed_in_;
  dds::Writer<MatchedType> matched_out_;
  dds::Writer<CondensedType> condensed_out_;
  dds::Reader<MatchedType> matched_reader_;
  dds::Reader<CondensedType> condensed_reader_;
  SteadyClock::time_point start_ = SteadyClock::now(), last_ask_, written_at_;
  bool asked_ = false, written_ = false;
  int resend_ms_ = 200;
  size_t requests_ = 0, rejected_ = 0;
  uint64_t max_message_bytes_ = 0;
  std::string last_rejection_;
};

}  // namespace

}  // namespace rendezvous::optimizer

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::optimizer::CondensedComponent, "condensed")
