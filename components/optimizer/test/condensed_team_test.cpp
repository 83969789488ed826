#include "rendezvous/optimizer/condensed_team.h"

#include <gtest/gtest.h>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/condensed_node.h"
#include "rendezvous/optimizer/dgs_node.h"
#include "rendezvous/optimizer/objective.h"
#include "rendezvous/simulator/grid_world.h"

namespace rendezvous::optimizer {
namespace {

// Mean chi-square per edge of the ground-truth graph (every factor's structure and information,
// its measurement replaced by the true relative pose), evaluated at `estimate`: the paper's
// Table I accuracy measure (Sec. V-B).
double MeanGroundTruthChi2(const simulator::GridWorld& world, const std::vector<Pose3>& estimate) {
  PoseGraph truth_graph = world.graph;
  for (auto& f : truth_graph.mutable_factors()) {
    const size_t i = truth_graph.IndexOf(f.from), j = truth_graph.IndexOf(f.to);
    f.T_from_to = world.ground_truth[i].Inverse() * world.ground_truth[j];
  }
  return GeodesicCost(truth_graph, estimate) / static_cast<double>(truth_graph.NumFactors());
}

simulator::GridWorld World(uint32_t robots, uint64_t seed) {
  simulator::GridWorldParams p;
  p.num_robots = robots;
  p.side = 4;
  p.seed = seed;
  return simulator::MakeGridWorld(p);
}

TEST(CondensedTeam, AsAccurateAsSharingWholeGraphsWithSmallMessages) {
  const simulator::GridWorld world = World(3, 2);
  CondensedTeamParams params;
  params.steps = 4;
  std::vector<Pose3> condensed_poses, ideal_poses;
  const CondensedSummary c = RunCondensedTeam(world.graph, params, &condensed_poses);
  params.sharing = TeamSharing::kIdeal;
  const CondensedSummary ideal = RunCondensedTeam(world.graph, params, &ideal_poses);
  EXPECT_TRUE(c.converged) << c.message;
  const double chi2_c = MeanGroundTruthChi2(world, condensed_poses);
  const double chi2_i = MeanGroundTruthChi2(world, ideal_poses);
  EXPECT_LT(chi2_c, 1.05 * chi2_i) << chi2_c << " vs ideal " << chi2_i;
  EXPECT_LE(c.max_message_bytes, kEthernetPayloadBytes);
  EXPECT_LT(c.bytes_sent, ideal.bytes_sent);
  // Neither beats the centralized optimum of the whole graph.
  std::vector<Pose3> central = ChordalInitialization(world.graph);
  SolverParams sp;
  sp.objective = Objective::kGeodesic;
  SolveCentralized(world.graph, &central, sp);
  EXPECT_GE(c.geodesic_cost, GeodesicCost(world.graph, central) * (1 - 1e-9));
  EXPECT_GE(ideal.geodesic_cost, GeodesicCost(world.graph, central) * (1 - 1e-9));
  // Every robot solved at every step its map grew, and the link bytes add up.
  EXPECT_EQ(c.timeline.size(), 3u * 4u);
  size_t links = 0;
  for (const auto& [ab, bytes] : c.link_bytes) links += bytes;
  EXPECT_EQ(links, c.bytes_sent);
}

TEST(CondensedTeam, CondensedFactorsCarryThePeersInformation) {
  // Without the peers' condensed factors (their nodes held only by the inter-robot edges), the
  // team estimate is worse than with them.
  const simulator::GridWorld world = World(2, 5);
  CondensedTeamParams params;
  params.steps = 1;
  std::vector<Pose3> with;
  RunCondensedTeam(world.graph, params, &with);
  PoseGraph no_loops;  // the same graph, inter-robot edges only between the first matched pair
  for (size_t v = 0; v < world.graph.NumVariables(); ++v)
    no_loops.AddVariable(world.graph.KeyAt(v));
  bool kept = false;
  for (const auto& f : world.graph.factors()) {
    if (f.IsInterRobot() && kept) continue;
    kept = kept || f.IsInterRobot();
    no_loops.AddFactor(f);
  }
  std::vector<Pose3> fewer;
  RunCondensedTeam(no_loops, params, &fewer);
  EXPECT_LT(MeanGroundTruthChi2(world, with), MeanGroundTruthChi2(world, fewer));
}

TEST(CondensedTeam, DisconnectedRobotsAreAnError) {
  PoseGraph g;
  g.AddVariable(Key::Pose(0, 0));
  g.AddVariable(Key::Pose(0, 1));
  g.AddVariable(Key::Pose(1, 0));
  g.AddVariable(Key::Pose(1, 1));
  RelativePoseFactor f;
  f.from = Key::Pose(0, 0);
  f.to = Key::Pose(0, 1);
  g.AddFactor(f);
  f.from = Key::Pose(1, 0);
  f.to = Key::Pose(1, 1);
  g.AddFactor(f);
  std::vector<Pose3> poses;
  EXPECT_THROW(RunCondensedTeam(g, {}, &poses), ProblemError);
  CondensedTeamParams bad;
  bad.steps = 0;
  EXPECT_THROW(RunCondensedTeam(g, bad, &poses), ConfigError);
}

TEST(CondensedNode, AnswersRequestsAndMatchesTheInProcessTeam) {
  const simulator::GridWorld world = World(3, 7);
  std::map<uint32_t, CondensedNode> nodes;
  for (uint32_t r : world.graph.RobotIds()) {
    nodes.emplace(r, CondensedNode(r, LocalGraph(world.graph, r)));
  }
  // Nothing is ready before the peers answer.
  for (auto& [r, node] : nodes) EXPECT_FALSE(node.ready());
  uint32_t last_version = 0;
  for (auto& [r, node] : nodes) {
    for (const auto& request : node.MatchedRequests()) {
      for (const auto& answer : nodes.at(request.to_robot).Receive(request)) {
        EXPECT_LE(EncodedSize(answer), kEthernetPayloadBytes);
        if (request.to_robot == 1 && answer.to_robot == 0) last_version = answer.version;
        nodes.at(answer.to_robot).Receive(answer);
      }
    }
  }
  for (auto& [r, node] : nodes) {
    EXPECT_TRUE(node.ready()) << r;
    EXPECT_TRUE(node.MatchedRequests().empty()) << r;  // ready robots stop asking
  }
  EXPECT_EQ(last_version, 1u);
  // A repeated request gets a newer version of the same answer.
  MatchedNodesPart again;
  again.from_robot = 0;
  again.to_robot = 1;
  again.version = 1;
  for (const auto& [peer, keys] : MatchedPeerNodes(LocalGraph(world.graph, 0), 0)) {
    if (peer == 1) again.nodes = keys;
  }
  ASSERT_FALSE(again.nodes.empty());
  const auto answer = nodes.at(1).Receive(again);
  ASSERT_FALSE(answer.empty());
  EXPECT_EQ(answer[0].version, 2u);

  std::map<uint32_t, RobotSolution> solutions;
  for (auto& [r, node] : nodes) {
    node.Optimise();
    EXPECT_TRUE(node.converged());
    solutions[r] = node.solution();
  }
  std::vector<RelativePoseFactor> inter;
  for (const auto& f : world.graph.factors()) {
    if (f.IsInterRobot()) inter.push_back(f);
  }
  const auto frames = FitTeamFrames(inter, solutions);
  std::vector<Pose3> team(world.graph.NumVariables());
  for (const auto& [r, s] : solutions) {
    for (size_t v = 0; v < s.graph.NumVariables(); ++v) {
      const Key& k = s.graph.KeyAt(v);
      if (k.robot_id == r) team[world.graph.IndexOf(k)] = frames.at(r) * s.estimate[v];
    }
  }
  CondensedTeamParams params;
  params.steps = 1;
  std::vector<Pose3> in_process;
  const CondensedSummary summary = RunCondensedTeam(world.graph, params, &in_process);
  EXPECT_NEAR(ChordalCost(world.graph, team), summary.cost, 1e-9 * summary.cost);
}

TEST(CondensedNode, HostileRequestsAndAnswersAreNamed) {
  const simulator::GridWorld world = World(2, 3);
  CondensedNode node(0, LocalGraph(world.graph, 0));
  MatchedNodesPart request;
  request.from_robot = 1;
  request.to_robot = 0;
  request.nodes = {Key::Pose(0, 10000)};
  try {
    node.Receive(request);
    FAIL();
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("a10000"), std::string::npos) << e.what();
  }
  request.to_robot = 3;
  EXPECT_THROW(node.Receive(request), ValueError);
  request.to_robot = 0;
  request.from_robot = 6;  // shares no edge with robot 0
  request.nodes = {Key::Pose(0, 1)};
  EXPECT_THROW(node.Receive(request), ValueError);
  CondensedPart stranger;
  stranger.from_robot = 5;
  stranger.to_robot = 0;
  stranger.gauge = Key::Pose(5, 0);
  EXPECT_THROW(node.Receive(stranger), ValueError);
  EXPECT_FALSE(node.ready());
}

}  // namespace
}  // namespace rendezvous::optimizer
