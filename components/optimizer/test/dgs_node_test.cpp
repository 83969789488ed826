// The message-driven DgsNode team over a simulated unreliable network reproduces the
// in-process Distributed Gauss-Seidel exactly.
#include "rendezvous/optimizer/dgs_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/optimizer/objective.h"
#include "rendezvous/simulator/grid_world.h"
#include "rendezvous/test_support/data.h"

namespace rendezvous::optimizer {
namespace {

struct Network {
  double loss = 0.0;       // probability that a message is dropped
  double duplicate = 0.0;  // probability that it is delivered twice
  double max_delay = 0.0;  // uniform delay in [0, max_delay] (reorders messages)
};

struct Envelope {
  double time;
  uint64_t seq;
  bool is_status;
  SeparatorMessage iterate;
  DgsStatusMessage status;
  uint32_t to;
  bool operator>(const Envelope& o) const { return time != o.time ? time > o.time : seq > o.seq; }
};

// A robot that dies at tick `at` and never returns; the others drop it `after` ticks later.
struct Death {
  uint32_t robot = 0;
  int at = -1;  // < 0: nobody dies
  int after = 50;
};

// Runs the nodes until all (living) are done; returns the team estimate indexed like `graph`.
std::vector<Pose3> RunTeam(const PoseGraph& graph, const DgsParams& base, const Network& net,
                           unsigned seed, int* ticks_out = nullptr, const Death& death = {},
                           std::map<uint32_t, std::unique_ptr<DgsNode>>* nodes_out = nullptr) {
  const auto team = graph.RobotIds();
  const Key anchor = TeamAnchor(graph);
  DgsParams params = base;
  if (params.robot_order.empty()) {
    params.robot_order = params.flagged_init ? FlaggedOrder(graph, anchor.robot_id) : team;
  }
  std::map<uint32_t, std::unique_ptr<DgsNode>> nodes;
  for (uint32_t r : team) {
    nodes[r] = std::make_unique<DgsNode>(r, LocalGraph(graph, r), team, anchor, params);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::priority_queue<Envelope, std::vector<Envelope>, std::greater<Envelope>> queue;
  uint64_t seq = 0;
  double now = 0.0;
  auto post = [&](const DgsOutbox& box) {
    auto send = [&](Envelope e) {
      if (u(rng) < net.loss) return;
      const int copies = u(rng) < net.duplicate ? 2 : 1;
      for (int c = 0; c < copies; ++c) {
        e.time = now + net.max_delay * u(rng);
        e.seq = seq++;
        queue.push(e);
      }
    };
    for (const auto& m : box.iterates) {
      Envelope e{};
      e.is_status = false;
      e.iterate = m;
      e.to = m.to_robot;
      send(e);
    }
    for (const auto& s : box.statuses) {
      for (uint32_t r : team) {
        if (r == s.robot) continue;
        Envelope e{};
        e.is_status = true;
        e.status = s;
        e.to = r;
        send(e);
      }
    }
  };
  for (auto& [r, n] : nodes) post(n->Step());
  int ticks = 0;
  auto dead = [&](uint32_t r, int tick) {
    return death.at >= 0 && r == death.robot && tick >= death.at;
  };
  auto all_done = [&] {
    for (auto& [r, n] : nodes)
      if (!n->done() && !dead(r, ticks)) return false;
    return true;
  };
  while (!all_done() && ticks < 200000) {
    ++ticks;
    now += 1.0;
    // Deliver what is due, then let every node act.
    while (!queue.empty() && queue.top().time <= now) {
      Envelope e = queue.top();
      queue.pop();
      if (dead(e.to, ticks)) continue;
      if (e.is_status)
        nodes[e.to]->Receive(e.status);
      else
        nodes[e.to]->Receive(e.iterate);
    }
    bool progressed = false;
    for (auto& [r, n] : nodes) {
      if (dead(r, ticks)) continue;
      if (death.at >= 0 && ticks == death.at + death.after) n->DropRobot(death.robot);
      DgsOutbox box = n->Step();
      progressed = progressed || !box.empty();
      post(box);
    }
    // A lossy link: when nothing moves and nothing is in flight, everyone resends.
    if (!progressed && queue.empty()) {
      for (auto& [r, n] : nodes) {
        if (!dead(r, ticks)) post(n->Republish());
      }
    }
  }
  if (ticks_out) *ticks_out = ticks;
  EXPECT_TRUE(all_done()) << "team did not finish";
  std::vector<Pose3> poses(graph.NumVariables());
  for (auto& [r, n] : nodes) {
    if (dead(r, ticks)) continue;
    for (const auto& [k, p] : n->Estimate()) poses[graph.IndexOf(k)] = p;
  }
  if (nodes_out) *nodes_out = std::move(nodes);
  return poses;
}

double MaxPoseDifference(const std::vector<Pose3>& a, const std::vector<Pose3>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i].Matrix() - b[i].Matrix()).norm());
  return d;
}

void ExpectSameAsInProcess(const PoseGraph& g, const DgsParams& p, const Network& net) {
  std::vector<Pose3> reference;
  RunDistributedGaussSeidel(g, p, &reference);
  const auto poses = RunTeam(g, p, net, 11);
  EXPECT_LT(MaxPoseDifference(poses, reference), 1e-9);
  EXPECT_NEAR(ChordalCost(g, poses), ChordalCost(g, reference), 1e-9 * ChordalCost(g, reference));
}

TEST(DgsNode, PerfectNetworkMatchesInProcessGaussSeidel) {
  ExpectSameAsInProcess(simulator::GridGraph(4, 3, 5), DgsParams(), Network{});
}

TEST(DgsNode, ReorderedDelayedMessagesMatchInProcess) {
  ExpectSameAsInProcess(simulator::GridGraph(4, 3, 5), DgsParams(), Network{0.0, 0.0, 5.0});
}

TEST(DgsNode, DuplicatedAndLostMessagesMatchInProcess) {
  ExpectSameAsInProcess(simulator::GridGraph(4, 3, 5), DgsParams(), Network{0.2, 0.3, 3.0});
}

TEST(DgsNode, JacobiOverLossyNetworkMatchesInProcess) {
  DgsParams p;
  p.order = DgsOrder::kJacobi;
  ExpectSameAsInProcess(simulator::GridGraph(3, 3, 5), p, Network{0.1, 0.1, 2.0});
}

TEST(DgsNode, GaussNewtonPassesOverLossyNetworkMatchInProcess) {
  DgsParams p;
  p.pose_passes = 3;
  ExpectSameAsInProcess(simulator::GridGraph(4, 3, 5), p, Network{0.2, 0.3, 3.0});
  p.order = DgsOrder::kJacobi;
  ExpectSameAsInProcess(simulator::GridGraph(3, 3, 5), p, Network{0.1, 0.1, 2.0});
}

TEST(DgsNode, WithoutFlaggedInitMatchesInProcess) {
  DgsParams p;
  p.flagged_init = false;
  ExpectSameAsInProcess(simulator::GridGraph(3, 3, 5), p, Network{0.0, 0.0, 2.0});
}

TEST(DgsNode, SixteenRobotSetOverLossyNetworkMatchesInProcess) {
  const std::string rel = "multi_robot/distributed_mapper/example_16robots";
  RENDEZVOUS_REQUIRE_DATA(rel);
  ExpectSameAsInProcess(LoadGraph(DataPath(rel)), DgsParams(), Network{0.15, 0.2, 4.0});
}

// The survivors' poses, their graph (their poses, the edges between them) and its optimum.
struct Survivors {
  PoseGraph graph;
  std::vector<Pose3> poses;
  double optimum = 0.0;
};
Survivors SurvivorsOf(const PoseGraph& g, const std::vector<Pose3>& team, uint32_t lost) {
  Survivors s;
  for (size_t v = 0; v < g.NumVariables(); ++v) {
    if (g.KeyAt(v).robot_id == lost) continue;
    s.graph.AddVariable(g.KeyAt(v), g.Estimate(v));
    s.poses.push_back(team[v]);
  }
  for (const auto& f : g.factors()) {
    if (f.from.robot_id != lost && f.to.robot_id != lost) s.graph.AddFactor(f);
  }
  std::vector<Pose3> best;
  RunDistributedGaussSeidel(s.graph, DgsParams(), &best);
  s.optimum = ChordalCost(s.graph, best);
  return s;
}

// A robot dies in the rotation stage and never returns: without DropRobot the others would wait
// for its next status for ever; with it they finish, and the survivors' map is near their own
// graph's optimum (the lost robot's separators stay at their last values).
TEST(DgsNode, TeamFinishesWithoutARobotThatNeverReturns) {
  const PoseGraph g = simulator::GridGraph(4, 3, 5);
  std::map<uint32_t, std::unique_ptr<DgsNode>> nodes;
  Death death;
  death.robot = 2;
  death.at = 6;
  int ticks = 0;
  const auto poses = RunTeam(g, DgsParams(), Network{}, 11, &ticks, death, &nodes);
  for (auto& [r, n] : nodes) {
    if (r == death.robot) {
      EXPECT_FALSE(n->done());
      continue;
    }
    EXPECT_TRUE(n->done()) << "robot " << r;
    EXPECT_EQ(n->lost_robots(), std::vector<uint32_t>{death.robot});
  }
  const Survivors s = SurvivorsOf(g, poses, death.robot);
  const double cost = ChordalCost(s.graph, s.poses);
  EXPECT_TRUE(std::isfinite(cost));
  EXPECT_LT(cost, 1.5 * s.optimum + 1e-6) << "optimum " << s.optimum;
}

// Lost during the refinement: it ends at the last accepted step, not refined.
TEST(DgsNode, RefinementEndsWithoutALostRobot) {
  const PoseGraph g = simulator::GridGraph(3, 3, 5);
  DgsParams p;
  p.refine = true;
  // Where the refinement starts: the ticks of a full run's two stages.
  std::map<uint32_t, std::unique_ptr<DgsNode>> full;
  int total = 0;
  RunTeam(g, p, Network{}, 11, &total, {}, &full);
  ASSERT_GT(full.begin()->second->refine_exchanges(), 4);
  Death death;
  death.robot = 1;
  death.at = total - 3;  // inside the refinement's last exchanges
  std::map<uint32_t, std::unique_ptr<DgsNode>> nodes;
  const auto poses = RunTeam(g, p, Network{}, 11, nullptr, death, &nodes);
  for (auto& [r, n] : nodes) {
    if (r == death.robot) continue;
    EXPECT_TRUE(n->done()) << "robot " << r;
    EXPECT_FALSE(n->refined());
    EXPECT_EQ(n->lost_robots(), std::vector<uint32_t>{death.robot});
  }
  const Survivors s = SurvivorsOf(g, poses, death.robot);
  EXPECT_LT(ChordalCost(s.graph, s.poses), 1.5 * s.optimum + 1e-6);
}

TEST(DgsNode, RobotWithoutInterRobotEdgeIsRejected) {
  PoseGraph g = simulator::GridGraph(2, 3, 5);
  RelativePoseFactor f;
  f.from = Key::Pose(5, 0);
  f.to = Key::Pose(5, 1);
  g.AddFactor(f);
  const auto team = g.RobotIds();
  const PoseGraph local = LocalGraph(g, 5);
  EXPECT_THROW(DgsNode node(5, local, team, TeamAnchor(g), DgsParams()), ProblemError);
}

}  // namespace
}  // namespace rendezvous::optimizer
