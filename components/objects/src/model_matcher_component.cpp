// The `model_matcher` component: one robot's objects modelled without known models, and their
// match with other robots'. It reads the robot's keyframes (rt/rendezvous/keyframes), its
// object_discovery's models and keyframe views (rt/rendezvous/object_models, object_views), and
// keeps the robot's graph (objects::ModelMatcher). While a radio link is up it shares its latest
// models and its first `share_views` keyframe views (rt/rendezvous/shared_object_models,
// shared_object_views), and keeps what peers shared. At the end of the mission the robot with
// the lower id of each pair matches its models with the peer's (MatchVerified) and writes
// graph.g2o (own graph plus the object-object constraints) and mission.json.
//
// On the lockstep clock (map phase): keyframes are taken as they arrive (the front-end's sense
// phase comes first), the robot's own models and views only once their keyframe's tick has
// been acknowledged (stamp before the current tick), so what is shared when does not depend on
// the order in which the map-phase components run.
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/link_statusPubSubTypes.h>
#include <rendezvous/msg/loop_closurePubSubTypes.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>
#include <rendezvous/msg/object_modelsPubSubTypes.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/discovery/model_conversions.h"
#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/inbox.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/objects/model_matcher.h"
#include "rendezvous/radio/link_events.h"

namespace rendezvous::objects {
namespace {

using KeyframeType = msg::dds_::Keyframe_PubSubType;
using LinkType = msg::dds_::LinkStatus_PubSubType;
using MapType = msg::dds_::ObjectMapUpdate_PubSubType;
using ClosureType = msg::dds_::LoopClosures_PubSubType;
using ModelListType = msg::dds_::ObjectModelList_PubSubType;
using ViewType = msg::dds_::ObjectView_PubSubType;
using Clock = std::chrono::steady_clock;

struct Params {
  ModelMatcherParams matcher;
  double share_period_s = 2.0;  ///< clock seconds between shares while a link is up
  int expect_readers = 1;       ///< readers of the shared models and views (the radio)
  static Params FromParams(const ParamNode& n) {
    n.RequireOnlyKeys({"matcher", "share_period_s", "expect_readers"});
    Params p;
    p.matcher = ModelMatcherParams::FromParams(n.Section("matcher"));
    p.share_period_s = n.GetDouble("share_period_s", p.share_period_s);
    p.expect_readers = static_cast<int>(n.GetInt("expect_readers", p.expect_readers));
    if (!(p.share_period_s > 0)) throw ConfigError(n.Where("share_period_s"), "must be > 0");
    if (p.expect_readers < 0) throw ConfigError(n.Where("expect_readers"), "must be >= 0");
    return p;
  }
};

class ModelMatcherComponent : public Component {
 public:
  uint32_t robot;
  std::string out_dir;
  Params params;
  ModelMatcher matcher;
  dds::Writer<ModelListType> model_writer;
  dds::Writer<ViewType> view_writer;
  // Filled by the readers' callbacks, taken in Spin().
  Inbox<msg::dds_::Keyframe_> keyframes_in;
  Inbox<msg::dds_::ObjectModelList_> own_models_in, peer_models_in;
  Inbox<msg::dds_::ObjectView_> own_views_in, peer_views_in;
  Inbox<msg::dds_::LinkStatus_> links_in;
  dds::Reader<KeyframeType> keyframe_reader;
  dds::Reader<ModelListType> own_model_reader, peer_model_reader;
  dds::Reader<ViewType> own_view_reader, peer_view_reader;
  dds::Reader<LinkType> link_reader;
  // Unused but matched: the radio carries object lists and loop closures too and waits for
  // readers of every topic it carries.
  dds::Reader<MapType> map_reader;
  dds::Reader<ClosureType> closure_reader;
  clock::ClockFollower clock;
  std::map<uint64_t, msg::dds_::Keyframe_> pending_keyframes;
  uint64_t next_keyframe = 0;
  radio::LinkEvents links;
  std::set<uint64_t> views_sent;  // keyframes whose view was shared since the last new peer
  uint64_t list_sent_for = ~uint64_t(0);
  double last_share_s = -1e9;
  size_t lists_sent = 0, views_shared = 0, rejected = 0;
  std::map<uint32_t, size_t> lists_received, views_received;
  const Clock::time_point start = Clock::now();

  explicit ModelMatcherComponent(const ComponentOptions& o)
      : robot(o.robot_id),
        out_dir(o.output_dir),
        params(Params::FromParams(o.params)),
        matcher(robot, params.matcher),
        model_writer(*o.participant, dds::kSharedModelsTopic),
        view_writer(*o.participant, dds::kSharedViewsTopic),
        keyframes_in(o.wake),
        own_models_in(o.wake),
        peer_models_in(o.wake),
        own_views_in(o.wake),
        peer_views_in(o.wake),
        links_in(o.wake),
        keyframe_reader(*o.participant, dds::kKeyframesTopic,
                        [this](const msg::dds_::Keyframe_& s) { keyframes_in.Push(s); }),
        own_model_reader(*o.participant, dds::kObjectModelsTopic,
                         [this](const msg::dds_::ObjectModelList_& s) { own_models_in.Push(s); }),
        peer_model_reader(*o.participant, dds::kSharedModelsTopic,
                          [this](const msg::dds_::ObjectModelList_& s) {
                            if (s.robot_id() != robot) peer_models_in.Push(s);
                          }),
        own_view_reader(*o.participant, dds::kObjectViewsTopic,
                        [this](const msg::dds_::ObjectView_& s) { own_views_in.Push(s); }),
        peer_view_reader(*o.participant, dds::kSharedViewsTopic,
                         [this](const msg::dds_::ObjectView_& s) {
                           if (s.robot_id() != robot) peer_views_in.Push(s);
                         }),
        link_reader(*o.participant, dds::kLinkStatusTopic,
                    [this](const msg::dds_::LinkStatus_& s) { links_in.Push(s); }),
        map_reader(*o.participant, dds::kObjectMapTopic, [](const msg::dds_::ObjectMapUpdate_&) {}),
        closure_reader(*o.participant, dds::kLoopClosuresTopic,
                       [](const msg::dds_::LoopClosures_&) {}),
        clock(*o.participant, robot, "model_matcher", {clock::ClockPhase::kMap}, o.wake),
        links(robot) {}

  void Reject(const std::string& why) {
    if (++rejected <= 20)
      std::fprintf(stderr, "[model_matcher %u] rejected a sample: %s\n", robot, why.c_str());
  }

  void TakeKeyframes() {
    for (const auto& m : keyframes_in.Take()) {
      if (m.robot_id() != robot) {
        Reject("Keyframe_ from robot " + std::to_string(m.robot_id()));
      } else if (m.index() < next_keyframe) {
        Reject("Keyframe_ " + std::to_string(m.index()) + " already processed");
      } else {
        pending_keyframes[m.index()] = m;
      }
    }
    for (auto it = pending_keyframes.find(next_keyframe); it != pending_keyframes.end();
         it = pending_keyframes.find(next_keyframe)) {
      const std::string where = "Keyframe_ " + std::to_string(next_keyframe);
      try {
        const Pose3 pose = idl::CheckedPose(it->second.pose(), where + ": pose");
        const Pose3 odometry = idl::CheckedPose(it->second.odometry(), where + ": odometry");
        const Matrix6 info = idl::CheckedUpperTriangle(it->second.information(),
                                                       where + ": information", next_keyframe > 0);
        matcher.AddKeyframe(next_keyframe, pose, odometry, info);
      } catch (const Error& e) {
        // A keyframe the graph cannot hold ends the chain here (later ones would be cut off).
        Reject(e.what());
        pending_keyframes.clear();
        return;
      }
      pending_keyframes.erase(it);
      ++next_keyframe;
    }
  }

  // The robot's own models and views stamped before `before_ns` (all when `all`).
  void TakeOwn(uint64_t before_ns, bool all) {
    auto due = [&](const auto& s) { return all || s.stamp_ns() < before_ns; };
    for (const auto& m : own_models_in.TakeIf(due)) {
      try {
        if (m.robot_id() != robot)
          throw MessageError("object models of robot " + std::to_string(m.robot_id()));
        matcher.SetOwnModels(discovery::CheckedModelList(m));
      } catch (const Error& e) {
        Reject(e.what());
      }
    }
    for (const auto& m : own_views_in.TakeIf(due)) {
      try {
        if (m.robot_id() != robot)
          throw MessageError("a view of robot " + std::to_string(m.robot_id()));
        matcher.AddOwnView(discovery::CheckedKeyframeView(m));
      } catch (const Error& e) {
        Reject(e.what());
      }
    }
  }

  void TakePeers() {
    for (const auto& m : peer_models_in.Take()) {
      try {
        matcher.SetPeerModels(discovery::CheckedModelList(m));
        ++lists_received[m.robot_id()];
      } catch (const Error& e) {
        Reject(e.what());
      }
    }
    for (const auto& m : peer_views_in.Take()) {
      try {
        matcher.AddPeerView(discovery::CheckedKeyframeView(m));
        ++views_received[m.robot_id()];
      } catch (const Error& e) {
        Reject(e.what());
      }
    }
  }

  void TakeLinkEvents() {
    for (const auto& e : links_in.Take()) links.Apply(e.robot_id(), e.peer(), e.up(), e.stamp_ns());
  }

  // While a link is up: the latest models when they changed, and the views not yet shared; a
  // peer new in range gets everything again (what it missed while out of range).
  void Share(double t) {
    if (!links.AnyInRange() || t - last_share_s < params.share_period_s - 1e-9) return;
    last_share_s = t;
    if (links.SomeoneNew()) {
      views_sent.clear();
      list_sent_for = ~uint64_t(0);
    }
    const discovery::ModelList* own = matcher.own_models();
    if (own && own->keyframe != list_sent_for) {
      if (!model_writer.Write(discovery::ToIdl(*own)))
        throw Error("model_matcher " + std::to_string(robot) + ": DDS refused the models");
      ++lists_sent;
      list_sent_for = own->keyframe;
    }
    for (const discovery::KeyframeView* v : matcher.ViewsToShare()) {
      if (views_sent.count(v->keyframe)) continue;
      if (!view_writer.Write(discovery::ToIdl(*v)))
        throw Error("model_matcher " + std::to_string(robot) + ": DDS refused a view");
      views_sent.insert(v->keyframe);
      ++views_shared;
    }
    links.ToldAll();
  }

  bool Matched() const {
    // The writers also match this component's own readers of the same topics.
    const size_t n = static_cast<size_t>(params.expect_readers) + 1;
    return model_writer.matched_readers() >= n && view_writer.matched_readers() >= n;
  }

  void Spin() override {
    const auto tick = clock.PendingWhenReady([this] { return Matched(); });
    if (!tick) return;
    TakeKeyframes();
    TakeOwn(tick->stamp_ns, false);
    TakeLinkEvents();
    TakePeers();
    Share(tick->t_s());
    if (!dds::AllAcknowledged(std::chrono::seconds(60), model_writer, view_writer))
      throw Error("model_matcher " + std::to_string(robot) +
                  ": the radio did not acknowledge within 60 s");
    clock.Ack(*tick);
  }

  bool Done() const override { return clock.finished(); }

  std::string Status() const override {
    char line[240];
    std::snprintf(line, sizeof(line),
                  "model_matcher robot %u: %llu keyframes, %zu own models, %zu peers with "
                  "models, %zu in range, %zu views shared, %zu rejected samples",
                  robot, static_cast<unsigned long long>(next_keyframe),
                  matcher.own_models() ? matcher.own_models()->objects.size() : 0,
                  matcher.Peers().size(), links.in_range().size(), views_shared, rejected);
    return line;
  }

  void Shutdown() override {
    TakeKeyframes();
    TakeOwn(0, true);
    TakePeers();
    std::vector<ModelPairMatch> matches;
    Json pairs = Json::array();
    for (uint32_t peer : matcher.Peers()) {
      if (peer < robot) continue;  // the lower id of a pair matches
      std::fprintf(stderr, "[model_matcher %u] matching with robot %u (%zu views)\n", robot, peer,
                   matcher.PeerViews(peer));
      for (ModelPairMatch& m : matcher.MatchPeer(peer)) {
        const ObjectMatchSummary& s = m.verified.match;
        std::fprintf(stderr,
                     "[model_matcher %u] model %d vs robot %u's model %d: %s (%s), ratio %.2f\n",
                     robot, m.own_model, peer, m.peer_model, ToString(s.termination).c_str(),
                     s.message.c_str(), m.verified.ratio);
        Json j{{"peer", peer},
               {"own_model", m.own_model},
               {"peer_model", m.peer_model},
               {"matched", m.matched()},
               {"termination", ToString(s.termination)},
               {"message", s.message},
               {"hypotheses", m.verified.hypotheses.size()},
               {"ratio", m.verified.ratio},
               {"candidates_ms", m.verified.candidates_ms},
               {"verify_ms", m.verified.verify_ms}};
        if (m.verified.chosen >= 0)
          j["score"] = m.verified.hypotheses[static_cast<size_t>(m.verified.chosen)].score;
        if (m.matched()) j["T_own_peer_object"] = PoseToJson(s.T_a_b);
        pairs.push_back(std::move(j));
        matches.push_back(std::move(m));
      }
    }
    const PoseGraph g = matcher.Graph(matches);
    WriteG2o(g, out_dir + "/graph.g2o", G2oKeyFormat::kGtsamSymbol, static_cast<int>(robot));
    Json r;
    r["robot"] = robot;
    r["keyframes"] = matcher.num_keyframes();
    const discovery::ModelList* own = matcher.own_models();
    r["models"] = own ? own->objects.size() : 0;
    r["observation_factors"] = matcher.num_observation_factors();
    r["observation_factors_aligned"] = matcher.aligned_observations();
    r["inter_robot_constraints"] = g.NumInterRobotFactors();
    r["matches"] = std::move(pairs);
    Json peers = Json::array();
    for (uint32_t p : matcher.Peers())
      peers.push_back(Json{{"robot", p},
                           {"lists_received", lists_received[p]},
                           {"views_received", views_received[p]}});
    r["peers"] = std::move(peers);
    r["model_lists_sent"] = lists_sent;
    r["model_list_bytes_sent"] = model_writer.bytes_sent();
    r["views_shared"] = views_shared;
    r["view_bytes_sent"] = view_writer.bytes_sent();
    r["rejected_samples"] = rejected;
    r["link_events"] = links.log();
    r["clock_ticks"] = clock.ticks();
    r["wall_time_s"] = std::chrono::duration<double>(Clock::now() - start).count();
    WriteJsonFile(r, out_dir + "/mission.json");
  }
};

}  // namespace
}  // namespace rendezvous::objects

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::objects::ModelMatcherComponent, "model_matcher")
