// Map alignment on the simulator's object world: every robot pair, unrelated maps, and the
// constraints joining two robots' graphs.
#include <gtest/gtest.h>

#include <set>

#include "rendezvous/object_slam/map_alignment.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "sim_fixture.h"

namespace rendezvous::object_slam {
namespace {

std::vector<YawSymmetry> Symmetries(const simulator::ObjectWorld& w) {
  std::vector<YawSymmetry> s;
  for (const auto& c : testing::ClassInfos(w)) s.push_back(c.symmetry);
  return s;
}

double AngleOf(const Matrix3& R) { return so3::Log(R).norm(); }

TEST(MapAlignmentOnSimulatedWorld, AlignsEveryPairThatSharesObjects) {
  const auto& w = testing::World();
  const auto sym = Symmetries(w);
  std::vector<LandmarkMapper> maps;
  std::vector<std::map<uint64_t, int64_t>> truth(w.robots.size());
  for (size_t r = 0; r < w.robots.size(); ++r)
    maps.push_back(testing::BuildMap(w, r, 11 + r, &truth[r]));
  int accepted = 0;
  for (size_t a = 0; a < maps.size(); ++a) {
    for (size_t b = a + 1; b < maps.size(); ++b) {
      const auto la = testing::Shared(maps[a]), lb = testing::Shared(maps[b]);
      std::set<int64_t> ids_a, common;
      for (const auto& o : la) ids_a.insert(truth[a].at(o.index));
      for (const auto& o : lb) {
        if (ids_a.count(truth[b].at(o.index))) common.insert(truth[b].at(o.index));
      }
      const MapAlignmentSummary m = AlignObjectMaps(la, lb, sym);
      if (common.size() < 3) continue;
      ASSERT_EQ(m.termination, MapAlignmentTermination::kAligned)
          << a << "-" << b << ": " << m.message;
      ++accepted;
      const Pose3 truth_ab = w.robots[a].T_world_robot[0].Inverse() * w.robots[b].T_world_robot[0];
      // The frames' origins are far from the shared objects: odometry drift between them
      // (up to ~1 m here) shows at the origins; the constraints act at the objects.
      EXPECT_LT((m.T_a_b.t - truth_ab.t).norm(), 2.0) << a << "-" << b;
      EXPECT_LT(AngleOf(m.T_a_b.R.transpose() * truth_ab.R), 0.3) << a << "-" << b;
      for (const auto& p : m.inliers) {
        EXPECT_EQ(truth[a].at(p.a), truth[b].at(p.b)) << a << "-" << b << ": a wrong pair";
      }
      EXPECT_GE(m.inliers.size() + 1, common.size()) << a << "-" << b;
    }
  }
  EXPECT_GE(accepted, 3);
}

TEST(MapAlignmentOnSimulatedWorld, RejectsUnrelatedMaps) {
  const auto& w = testing::World();
  const auto sym = Symmetries(w);
  auto la = testing::Shared(testing::BuildMap(w, 0, 1));
  // A "map" of the same classes scattered at random: no consistent alignment of 3 objects.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-15, 15), yaw(-M_PI, M_PI);
  std::vector<SharedObject> lb = la;
  for (auto& o : lb)
    o.T_odom_object = Pose3(Rz(yaw(rng)), Eigen::Vector3d(u(rng), u(rng), o.T_odom_object.t.z()));
  const MapAlignmentSummary m = AlignObjectMaps(la, lb, sym);
  EXPECT_EQ(m.termination, MapAlignmentTermination::kTooFewInliers) << m.message;
  EXPECT_FALSE(m.message.empty());
  EXPECT_TRUE(ObjectConstraints(0, la, 1, lb, m, sym).empty());
  EXPECT_EQ(AlignObjectMaps({}, {}, sym).termination, MapAlignmentTermination::kNoCandidates);
}

TEST(MapAlignmentOnSimulatedWorld, ObjectConstraintsJoinTheRobotsFrames) {
  // Two robots' graphs plus the object constraints, solved together: robot 1's trajectory
  // lands in robot 0's frame as the ground truth says.
  const auto& w = testing::World();
  const auto sym = Symmetries(w);
  const LandmarkMapper m0 = testing::BuildMap(w, 0, 21), m1 = testing::BuildMap(w, 1, 22);
  const auto l0 = testing::Shared(m0), l1 = testing::Shared(m1);
  const MapAlignmentSummary al = AlignObjectMaps(l0, l1, sym);
  ASSERT_EQ(al.termination, MapAlignmentTermination::kAligned) << al.message;
  const auto constraints = ObjectConstraints(0, l0, 1, l1, al, sym);
  ASSERT_EQ(constraints.size(), al.inliers.size());
  PoseGraph team = m0.Graph();
  const PoseGraph g1 = m1.Graph();
  for (size_t i = 0; i < g1.NumVariables(); ++i) team.AddVariable(g1.KeyAt(i), g1.Estimate(i));
  for (const auto& f : g1.factors()) team.AddFactor(f);
  for (const auto& f : constraints) team.AddFactor(f);
  std::vector<Pose3> poses = optimizer::ChordalInitialization(team);
  optimizer::SolveCentralized(team, &poses);
  const Pose3 T_w_a0 = w.robots[0].T_world_robot[0];
  double sum = 0;
  const auto& run = w.robots[1];
  for (size_t k = 0; k < run.T_world_robot.size(); ++k) {
    const Pose3 est = poses[team.IndexOf(Key::Pose(1, k))];
    const Pose3 truth = T_w_a0.Inverse() * run.T_world_robot[k];
    sum += (est.t - truth.t).squaredNorm();
  }
  const double rmse = std::sqrt(sum / run.T_world_robot.size());
  EXPECT_LT(rmse, 0.5) << "robot 1 in robot 0's frame";
}

}  // namespace
}  // namespace rendezvous::object_slam
