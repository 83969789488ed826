// The online team protocol in one process (no transport): robots holding only their own parts
// of a grid world exchange beacons, the lowest id calls a run, every member builds its DgsNode
// from its part (RunGraph) with the call's order and gauge, and the run they do by messages
// equals the in-process Distributed Gauss-Seidel of the whole team graph.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/dgs_node.h"
#include "rendezvous/optimizer/objective.h"
#include "rendezvous/optimizer/team_session.h"
#include "rendezvous/simulator/grid_world.h"

namespace rendezvous::optimizer {
namespace {

TeamBeacon BeaconOf(uint32_t r, const PoseGraph& local, const std::vector<uint32_t>& team) {
  TeamBeacon b;
  b.robot = r;
  b.t_s = 1.0;
  for (uint32_t q : team) {
    if (q != r) b.links_up.push_back(q);
  }
  b.constraints = ConstraintVersions(local, r);
  b.graph_version = 1;
  return b;
}

// `messy`: every message is delivered twice, and odd robots' mail one exchange late.
void ExpectCalledRunMatchesInProcess(const DgsParams& params, uint32_t robots = 3,
                                     bool messy = false) {
  const PoseGraph team_graph = simulator::GridGraph(robots, 3, 7);
  const std::vector<uint32_t> team = team_graph.RobotIds();
  std::map<uint32_t, PoseGraph> local;
  for (uint32_t r : team) local[r] = LocalGraph(team_graph, r);

  // Beacons: everyone in range of everyone; robot 0 coordinates.
  std::map<uint32_t, TeamBeacon> peers;
  for (uint32_t r : team) peers[r] = BeaconOf(r, local[r], team);
  TeamCoordinator coordinator(0, {});
  std::map<uint32_t, TeamBeacon> others = peers;
  others.erase(0);
  const auto call = coordinator.Decide(peers.at(0), others, 1.0);
  ASSERT_TRUE(call) << coordinator.why_not();
  EXPECT_EQ(call->team, team);
  for (uint32_t r : team) {
    std::string why;
    EXPECT_TRUE(HoldsCallPairs(local[r], r, *call, &why)) << r << ": " << why;
    if (r == 0) continue;
    TeamCoordinator other(r, {});
    std::map<uint32_t, TeamBeacon> theirs = peers;
    theirs.erase(r);
    EXPECT_FALSE(other.Decide(peers.at(r), theirs, 1.0))
        << "robot " << r << " must not call a run of its own";
  }

  // The run, by messages between the members' nodes.
  DgsParams p = params;
  p.robot_order = call->order;
  std::map<uint32_t, std::unique_ptr<DgsNode>> nodes;
  for (uint32_t r : team) {
    nodes[r] = std::make_unique<DgsNode>(r, RunGraph(local[r], r, call->team), call->team,
                                         Key::Pose(call->team[0], 0), p);
  }
  // Synchronous exchanges: every node does what it can, then everything it sent is delivered.
  std::vector<std::pair<uint32_t, DgsOutbox>> late;
  for (int exchange = 0;
       std::any_of(nodes.begin(), nodes.end(), [](const auto& n) { return !n.second->done(); });
       ++exchange) {
    ASSERT_LT(exchange, 100000) << "the run did not finish";
    std::vector<std::pair<uint32_t, DgsOutbox>> mail = late;
    late.clear();
    for (auto& [r, n] : nodes) {
      DgsOutbox box = n->Step();
      if (messy && r % 2 == 1) {
        late.push_back({r, box});
        continue;
      }
      mail.push_back({r, box});
      if (messy) mail.push_back({r, box});
    }
    bool any = !late.empty();
    for (const auto& [from, box] : mail) {
      any = any || !box.empty();
      for (const auto& m : box.iterates) nodes.at(m.to_robot)->Receive(m);
      for (const auto& st : box.statuses) {
        for (auto& [r, n] : nodes) {
          if (r != from) n->Receive(st);
        }
      }
    }
    if (!any) {
      for (auto& [r, n] : nodes)
        ASSERT_TRUE(n->done()) << "robot " << r << " waits for " << n->WaitingFor();
    }
  }
  std::vector<Pose3> poses = team_graph.estimates();
  for (auto& [r, n] : nodes) {
    for (const auto& [key, pose] : n->Estimate()) poses[team_graph.IndexOf(key)] = pose;
  }
  std::vector<Pose3> reference;
  RunDistributedGaussSeidel(team_graph, p, &reference);
  double d = 0.0;
  for (size_t i = 0; i < poses.size(); ++i)
    d = std::max(d, (poses[i].Matrix() - reference[i].Matrix()).norm());
  EXPECT_LT(d, 1e-9);
  EXPECT_NEAR(ChordalCost(team_graph, poses), ChordalCost(team_graph, reference),
              1e-9 * ChordalCost(team_graph, reference));
  if (p.refine) {
    // Refined over messages: at the centralized optimum of the same graph.
    std::vector<Pose3> optimum = ChordalInitialization(team_graph);
    SolveCentralized(team_graph, &optimum, SolverParams());
    const double best = ChordalCost(team_graph, optimum);
    EXPECT_NEAR(ChordalCost(team_graph, poses), best, 1e-8 * best);
    for (auto& [r, n] : nodes) {
      EXPECT_TRUE(n->refined()) << "robot " << r;
      EXPECT_GT(n->refine_steps(), 0);
      EXPECT_GT(n->refine_exchanges(), 3 * n->refine_inner_iterations());
    }
  }
}

TEST(TeamRun, CalledRunMatchesInProcessGaussSeidel) {
  ExpectCalledRunMatchesInProcess(DgsParams());
}

TEST(TeamRun, CalledJacobiRunWithPassesMatchesInProcess) {
  DgsParams p;
  p.order = DgsOrder::kJacobi;
  p.pose_passes = 3;
  p.rotation_tolerance = 0.01;
  p.pose_tolerance = 0.01;
  ExpectCalledRunMatchesInProcess(p);
}

DgsParams Refining() {
  DgsParams p;
  p.refine = true;
  return p;
}

TEST(TeamRun, CalledRefiningRunMatchesInProcessAndReachesTheOptimum) {
  ExpectCalledRunMatchesInProcess(Refining());
}

TEST(TeamRun, RefinementInThePoseStagesPlaceMatchesInProcessAndReachesTheOptimum) {
  DgsParams p = Refining();
  p.pose_passes = 0;
  p.order = DgsOrder::kJacobi;
  ExpectCalledRunMatchesInProcess(p, 4);
  DgsParams no_refine;
  no_refine.pose_passes = 0;
  std::string why;
  EXPECT_FALSE(no_refine.IsValid(&why));
  EXPECT_NE(why.find("pose_passes"), std::string::npos) << why;
}

TEST(TeamRun, RefiningRunOfFourRobotsWithDuplicatedAndLateMessages) {
  ExpectCalledRunMatchesInProcess(Refining(), 4, /*messy=*/true);
}

TEST(TeamRun, JacobiRunWithLateMessagesMatchesInProcess) {
  DgsParams p;
  p.order = DgsOrder::kJacobi;
  ExpectCalledRunMatchesInProcess(p, 4, /*messy=*/true);
}

// Runs `nodes` by synchronous exchanges until all are done.
void RunToEnd(std::map<uint32_t, std::unique_ptr<DgsNode>>* nodes) {
  for (int exchange = 0;
       std::any_of(nodes->begin(), nodes->end(), [](const auto& n) { return !n.second->done(); });
       ++exchange) {
    ASSERT_LT(exchange, 100000) << "the run did not finish";
    std::vector<std::pair<uint32_t, DgsOutbox>> mail;
    for (auto& [r, n] : *nodes) mail.push_back({r, n->Step()});
    for (const auto& [from, box] : mail) {
      for (const auto& m : box.iterates) nodes->at(m.to_robot)->Receive(m);
      for (const auto& st : box.statuses) {
        for (auto& [r, n] : *nodes) {
          if (r != from) n->Receive(st);
        }
      }
    }
  }
}

TEST(TeamRun, WarmStartFromEstimatesInOwnFramesReachesTheOptimum) {
  // Each robot starts from the team optimum seen in a frame of its own, disturbed: what a robot
  // holds after an earlier run with others, or its odometry.
  const PoseGraph team_graph = simulator::GridGraph(4, 3, 7);
  const std::vector<uint32_t> team = team_graph.RobotIds();
  std::vector<Pose3> optimum = ChordalInitialization(team_graph);
  SolveCentralized(team_graph, &optimum, SolverParams());
  const double best = ChordalCost(team_graph, optimum);
  std::map<uint32_t, std::map<Key, Pose3>> warm;
  for (uint32_t r : team) {
    const Pose3 frame =
        se3::Exp((Vector6() << 3.0 * r, -2.0, 0.5, 0.1, -0.2, 0.7 * r + 0.3).finished());
    for (size_t v = 0; v < team_graph.NumVariables(); ++v) {
      const Key k = team_graph.KeyAt(v);
      if (k.robot_id != r) continue;
      const double e = 0.02 * std::sin(1.7 * static_cast<double>(v));
      warm[r][k] =
          frame * optimum[v] * se3::Exp((Vector6() << e, -e, e, e, 0.5 * e, -e).finished());
    }
  }
  DgsParams p = Refining();
  const Key anchor = TeamAnchor(team_graph);
  std::map<uint32_t, std::unique_ptr<DgsNode>> nodes;
  for (uint32_t r : team) {
    nodes[r] = std::make_unique<DgsNode>(r, LocalGraph(team_graph, r), team, anchor, p, &warm[r]);
  }
  RunToEnd(&nodes);
  std::vector<Pose3> poses = team_graph.estimates();
  for (auto& [r, n] : nodes) {
    EXPECT_EQ(n->rotation_rounds(), 0) << "a warm start skips the two stages";
    EXPECT_GE(n->warm_waves(), 2);
    EXPECT_TRUE(n->refined()) << "robot " << r;
    for (const auto& [key, pose] : n->Estimate()) poses[team_graph.IndexOf(key)] = pose;
  }
  EXPECT_NEAR(ChordalCost(team_graph, poses), best, 1e-8 * best);
  // Same gauge (the anchor at the identity): the same poses.
  const Pose3 g = optimum[team_graph.IndexOf(anchor)].Inverse();
  double d = 0.0;
  for (size_t i = 0; i < poses.size(); ++i)
    d = std::max(d, (poses[i].Matrix() - (g * optimum[i]).Matrix()).norm());
  EXPECT_LT(d, 1e-4);
}

TEST(TeamRun, MalformedRefinementSumsAreNamedNotTrusted) {
  const PoseGraph team_graph = simulator::GridGraph(2, 3, 7);
  const std::vector<uint32_t> team = team_graph.RobotIds();
  DgsParams p = Refining();
  std::map<uint32_t, std::unique_ptr<DgsNode>> nodes;
  for (uint32_t r : team)
    nodes[r] =
        std::make_unique<DgsNode>(r, LocalGraph(team_graph, r), team, TeamAnchor(team_graph), p);
  DgsStatusMessage stranger;
  stranger.robot = 9;
  stranger.stage = DgsStage::kRefine;
  stranger.round = 1;
  stranger.values = {1.0};
  EXPECT_THROW(nodes.at(0)->Receive(stranger), ProblemError);
  // Robot 1's second refinement exchange (the coarse rows) arrives truncated at robot 0.
  std::string error;
  for (int exchange = 0; exchange < 10000 && error.empty() && !nodes.at(0)->done(); ++exchange) {
    std::vector<std::pair<uint32_t, DgsOutbox>> mail;
    try {
      for (auto& [r, n] : nodes) mail.push_back({r, n->Step()});
    } catch (const ProblemError& e) {
      error = e.what();
    }
    for (auto& [from, box] : mail) {
      for (const auto& m : box.iterates) nodes.at(m.to_robot)->Receive(m);
      for (auto st : box.statuses) {
        if (st.stage == DgsStage::kRefine && st.round == 2 && from == 1) st.values.resize(3);
        nodes.at(1 - from)->Receive(st);
      }
    }
  }
  EXPECT_NE(error.find("refinement start from robot 1: 3 values"), std::string::npos) << error;
}

}  // namespace
}  // namespace rendezvous::optimizer
