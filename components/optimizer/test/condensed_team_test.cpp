#include "rendezvous/optimizer/condensed_team.h"

#include <gtest/gtest.h>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/centralized_solver.h"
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

}  // namespace
}  // namespace rendezvous::optimizer
