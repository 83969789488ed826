// Two condensed components over in-process DDS (one domain, no radio) on a two-robot grid
// world, with a hostile writer on the same topics: non-finite information, a part beyond its
// count, a condensed graph from a robot that is no peer. Every hostile sample is refused and
// counted, and both robots still finish with the in-process CondensedNode result.
#include <gtest/gtest.h>
#include <rendezvous/msg/condensedPubSubTypes.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "condensed_conversions.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/optimizer/condensed_node.h"
#include "rendezvous/optimizer/dgs_node.h"
#include "rendezvous/simulator/grid_world.h"

namespace rendezvous::optimizer {
namespace {

constexpr uint32_t kDomain = 89;

TEST(CondensedComponent, RefusesHostileSamplesAndMatchesTheInProcessNodes) {
  const PoseGraph graph = simulator::GridGraph(2, 3, 4);
  const std::string dir = std::filesystem::temp_directory_path().string() +
                          "/condensed_component_" + std::to_string(::getpid());
  dds::ParticipantOptions po;
  po.domain_id = kDomain;
  po.partitions = {"condensed_component_test_" + std::to_string(::getpid())};
  dds::Participant participant(po);

  std::map<uint32_t, CondensedNode> nodes;  // the in-process reference
  std::vector<std::unique_ptr<Component>> components;
  for (uint32_t r : {0u, 1u}) {
    const std::string rdir = dir + "/robot" + std::to_string(r);
    std::filesystem::create_directories(rdir);
    const PoseGraph local = LocalGraph(graph, r);
    WriteG2o(local, rdir + "/graph.g2o", G2oKeyFormat::kGtsamSymbol, static_cast<int>(r));
    nodes.emplace(r,
                  CondensedNode(r, ReadG2o(rdir + "/graph.g2o", {G2oKeyFormat::kGtsamSymbol, r})));
    ComponentOptions o;
    o.robot_id = r;
    o.name = "condensed";
    o.participant = &participant;
    o.output_dir = rdir;
    o.params = ParamNode::Parse("graph: " + rdir + "/graph.g2o\nresend_period_ms: 50\n");
    components.push_back(ComponentRegistry::Create("condensed", o));
  }
  // Reference: requests and answers exchanged directly.
  for (auto& [r, node] : nodes) {
    for (const auto& request : node.MatchedRequests()) {
      for (const auto& answer : nodes.at(request.to_robot).Receive(request)) {
        nodes.at(answer.to_robot).Receive(answer);
      }
    }
  }
  for (auto& [r, node] : nodes) {
    ASSERT_TRUE(node.ready());
    node.Optimise();
  }

  // Hostile samples addressed to robot 0.
  dds::Writer<msg::dds_::CondensedGraph_PubSubType> hostile(participant, dds::kCondensedGraphTopic);
  CondensedPart good;
  good.from_robot = 1;
  good.to_robot = 0;
  good.version = 1000;
  good.gauge = Key::Pose(1, 0);
  RelativePoseFactor f;
  f.from = good.gauge;
  f.to = Key::Pose(1, 1);
  good.factors = {f};
  msg::dds_::CondensedGraph_ nan_info = ToIdl(good);
  nan_info.factors()[0].information()[3] = std::nan("");
  msg::dds_::CondensedGraph_ beyond = ToIdl(good);
  beyond.part(5);
  beyond.parts(2);
  CondensedPart stranger = good;
  stranger.from_robot = 7;
  stranger.gauge = f.from = Key::Pose(7, 0);
  f.to = Key::Pose(7, 1);
  stranger.factors = {f};

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  bool sent = false;
  auto finished = [&] {
    return std::filesystem::exists(dir + "/robot0/result.json") &&
           std::filesystem::exists(dir + "/robot1/result.json");
  };
  while (std::chrono::steady_clock::now() < deadline &&
         !(finished() && components[0]->Status().find("3 rejected") != std::string::npos)) {
    if (!sent) {
      sent = hostile.Write(nan_info) && hostile.Write(beyond) && hostile.Write(ToIdl(stranger));
    }
    for (auto& c : components) c->Spin();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(finished()) << components[0]->Status() << " / " << components[1]->Status();
  EXPECT_NE(components[0]->Status().find("3 rejected"), std::string::npos)
      << components[0]->Status();
  for (uint32_t r : {0u, 1u}) {
    const std::string rdir = dir + "/robot" + std::to_string(r);
    const Json res = ReadJsonFile(rdir + "/result.json");
    EXPECT_TRUE(res["converged"].get<bool>());
    EXPECT_LE(res["max_message_bytes"].get<int>(), 1400);
    EXPECT_GT(res["bytes_sent"].get<int>(), 0);
    const PoseGraph solved = ReadG2o(rdir + "/result.g2o", {G2oKeyFormat::kGtsamSymbol, r});
    const RobotSolution& want = nodes.at(r).solution();
    ASSERT_EQ(solved.NumVariables(), want.graph.NumVariables());
    for (size_t v = 0; v < solved.NumVariables(); ++v) {
      const Pose3& got = solved.Estimate(v);
      const Pose3& ref = want.estimate[want.graph.IndexOf(solved.KeyAt(v))];
      EXPECT_LT((got.t - ref.t).norm(), 1e-6) << solved.KeyAt(v).ToString();
    }
  }
  components.clear();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rendezvous::optimizer
