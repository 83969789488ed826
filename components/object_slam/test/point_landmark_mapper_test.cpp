// Tests of the point-landmark mapper: association, same-landmark constraints, and a two-robot
// team solved centrally and by in-process Distributed Gauss-Seidel.
#include "rendezvous/object_slam/point_landmark_mapper.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/dgs.h"
#include "rendezvous/optimizer/objective.h"

namespace rendezvous::object_slam {
namespace {

Matrix6 OdometryInformation() {
  return LiftPlanarInformation(Eigen::Vector3d(2500, 2500, 10000).asDiagonal());
}

PointObservation Seen(uint64_t k, const std::string& label, double x, double y) {
  PointObservation o;
  o.keyframe = k;
  o.label = label;
  o.t_robot_landmark = Eigen::Vector2d(x, y);
  o.covariance = Eigen::Matrix2d::Identity() * 0.01;
  return o;
}

TEST(PointMapperParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(PointMapperParams().IsValid(&why)) << why;
}

TEST(PointMapperParams, FromParamsNamesTheField) {
  try {
    PointMapperParams::FromParams(ParamNode::Parse("same_landmark_sigma_m: 0\n"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("same_landmark_sigma_m"), std::string::npos);
  }
}

TEST(PointMapperParams, ReadsEveryField) {
  const PointMapperParams p = PointMapperParams::FromParams(
      ParamNode::Parse("min_shared_spread_m: 2.5\nodometry_rotation_variance_scale: 14\n"));
  EXPECT_EQ(p.min_shared_spread_m, 2.5);
  EXPECT_EQ(p.odometry_rotation_variance_scale, 14.0);
  for (const char* bad : {"odometry_rotation_variance_scale: 0\n",
                          "odometry_rotation_variance_scale: -1\n", "min_shared_spread_m: -1\n"}) {
    try {
      PointMapperParams::FromParams(ParamNode::Parse(bad));
      FAIL() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(bad).substr(0, 10)), std::string::npos)
          << e.what();
    }
  }
  PointMapperParams q;
  q.odometry_rotation_variance_scale = 0;
  EXPECT_THROW(PointLandmarkMapper(0, q), ConfigError);
}

// The odometry's rotation variance times the scale: the information's rotation block over it,
// the rotation-translation coupling over its square root, the translation block unchanged.
TEST(PointLandmarkMapper, OdometryRotationVarianceScale) {
  PointMapperParams p;
  p.odometry_rotation_variance_scale = 4.0;
  PointLandmarkMapper m(0, p), plain(0);
  Matrix6 info = OdometryInformation();
  info(0, 5) = info(5, 0) = 100.0;  // a coupling of x and yaw
  for (auto* mapper : {&m, &plain}) {
    mapper->AddKeyframe(0, Pose3(), Matrix6::Zero());
    mapper->AddKeyframe(1, Pose3::FromPlanar(1, 0, 0.1), info);
  }
  const PoseGraph g = m.Graph(), h = plain.Graph();
  ASSERT_EQ(g.factors().size(), 1u);
  ASSERT_EQ(h.factors().size(), 1u);
  const Matrix6& a = g.factors()[0].information;
  const Matrix6& b = h.factors()[0].information;
  const Eigen::Matrix3d a_t = a.topLeftCorner<3, 3>(), a_r = a.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d i_t = info.topLeftCorner<3, 3>(), i_r = info.bottomRightCorner<3, 3>();
  EXPECT_TRUE(b.isApprox(info));
  EXPECT_TRUE(a_t.isApprox(i_t));
  EXPECT_TRUE(a_r.isApprox(i_r / 4.0));
  EXPECT_DOUBLE_EQ(a(0, 5), 50.0);
  EXPECT_DOUBLE_EQ(a(5, 0), 50.0);
  // The weights follow: the rotation weight a quarter, the translation weight unchanged.
  EXPECT_NEAR(g.factors()[0].kappa, h.factors()[0].kappa / 4.0, 1e-9 * h.factors()[0].kappa);
  EXPECT_NEAR(g.factors()[0].tau, h.factors()[0].tau, 1e-9 * h.factors()[0].tau);
}

TEST(PointLandmarkMapper, LabelsAreLandmarkIds) {
  PointLandmarkMapper m(0);
  m.AddKeyframe(0, Pose3(), Matrix6::Zero());
  m.AddKeyframe(1, Pose3::FromPlanar(1, 0, 0), OdometryInformation());
  EXPECT_EQ(m.AddObservation(Seen(0, "8", 2, 0)), 8u);
  EXPECT_EQ(m.AddObservation(Seen(1, "8", 1, 0.1)), 8u);
  ASSERT_EQ(m.landmarks().size(), 1u);
  EXPECT_NEAR(m.landmarks()[0].t_odom.y(), 0.05, 1e-12);
  EXPECT_THROW(m.AddObservation(Seen(1, "L8", 1, 0)), ValueError);
  EXPECT_THROW(m.AddObservation(Seen(5, "8", 1, 0)), ValueError);
}

TEST(PointLandmarkMapper, UnlabelledObservationsAssociateByDistance) {
  PointLandmarkMapper m(0);
  m.AddKeyframe(0, Pose3(), Matrix6::Zero());
  const uint64_t a = m.AddObservation(Seen(0, "", 2, 0));
  EXPECT_EQ(a, kUnlabelledLandmarkBase);
  EXPECT_EQ(m.AddObservation(Seen(0, "", 2.2, 0)), a);
  EXPECT_EQ(m.AddObservation(Seen(0, "", 4, 0)), a + 1);
}

TEST(PointLandmarkMapper, SameLandmarkConstraintsAgreeAtBothEnds) {
  PointMapperParams p;
  p.min_shared_landmarks = 2;
  p.min_shared_spread_m = 1.0;
  PointLandmarkMapper a(0, p), b(1, p);
  for (auto* m : {&a, &b}) {
    m->AddKeyframe(0, Pose3(), Matrix6::Zero());
    m->AddObservation(Seen(0, "3", 1, 0));
    m->AddObservation(Seen(0, "4", 0, 1));
  }
  b.AddObservation(Seen(0, "5", 1, 1));
  const auto ab = a.SameLandmarkConstraints(1, {3, 4, 5});
  const auto ba = b.SameLandmarkConstraints(0, {3, 4});
  ASSERT_EQ(ab.size(), 2u);
  ASSERT_EQ(ba.size(), 2u);
  EXPECT_TRUE(a.SameLandmarkConstraints(1, {3}).empty());  // one shared point: no constraint
  p.min_shared_spread_m = 2.0;                             // landmarks 3 and 4 are 1.4 m apart
  EXPECT_TRUE(PointLandmarkMapper(a).SameLandmarkConstraints(1, {3, 4}).size() == 2u);
  PointLandmarkMapper c(0, p);
  c.AddKeyframe(0, Pose3(), Matrix6::Zero());
  c.AddObservation(Seen(0, "3", 1, 0));
  c.AddObservation(Seen(0, "4", 0, 1));
  EXPECT_TRUE(c.SameLandmarkConstraints(1, {3, 4}).empty());
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(ab[i].from, ba[i].from);
    EXPECT_EQ(ab[i].to, ba[i].to);
    EXPECT_EQ(ab[i].from, Key::Object(0, ab[i].to.index));
    EXPECT_EQ(ab[i].to.robot_id, 1u);
  }
}

// Two robots drive squares in one world from different starts; landmark ids join their maps.
TEST(PointLandmarkMapper, TwoRobotTeamSolvesCentrallyAndDistributed) {
  const std::vector<Eigen::Vector2d> landmarks = {{0, 3}, {3, 3}, {3, 0}, {1.5, -1}};
  const Pose3 starts[2] = {Pose3::FromPlanar(0, 0, 0), Pose3::FromPlanar(2, 2, 1.0)};
  PointMapperParams mp;
  mp.min_shared_landmarks = 2;
  PointLandmarkMapper mappers[2] = {PointLandmarkMapper(0, mp), PointLandmarkMapper(1, mp)};
  std::vector<Pose3> truth[2];
  for (int r = 0; r < 2; ++r) {
    Pose3 T = starts[r];
    for (uint64_t k = 0; k < 24; ++k) {
      // A slightly biased odometry: the team must correct it through the landmarks.
      const Pose3 step = Pose3::FromPlanar(0.5, 0, k % 6 == 5 ? 1.0 : 0.0);
      if (k > 0) T = T * step;
      truth[r].push_back(T);
      mappers[r].AddKeyframe(k, Pose3::FromPlanar(0.52, 0.01, k % 6 == 5 ? 1.02 : 0.0),
                             OdometryInformation());
      for (size_t l = 0; l < landmarks.size(); ++l) {
        const Eigen::Vector3d p =
            T.Inverse() * Eigen::Vector3d(landmarks[l].x(), landmarks[l].y(), 0);
        if (p.head<2>().norm() < 4)
          mappers[r].AddObservation(Seen(k, std::to_string(l), p.x(), p.y()));
      }
    }
  }
  PoseGraph team;
  for (int r = 0; r < 2; ++r) {
    const PoseGraph g = mappers[r].Graph();
    for (size_t i = 0; i < g.NumVariables(); ++i) team.AddVariable(g.KeyAt(i), g.Estimate(i));
    for (const auto& f : g.factors()) team.AddFactor(f);
  }
  std::vector<uint64_t> ids;
  for (const auto& l : mappers[1].landmarks()) ids.push_back(l.index);
  for (const auto& f : mappers[0].SameLandmarkConstraints(1, ids)) team.AddFactor(f);
  ASSERT_GT(team.NumInterRobotFactors(), 0u);

  std::vector<Pose3> central = optimizer::ChordalInitialization(team);
  ASSERT_TRUE(optimizer::SolveCentralized(team, &central).converged());
  optimizer::DgsParams p;
  p.refine = true;
  std::vector<Pose3> dist;
  const optimizer::DgsSummary s = optimizer::RunDistributedGaussSeidel(team, p, &dist);
  EXPECT_TRUE(s.converged) << s.message;
  const double fc = optimizer::ChordalCost(team, central), fd = optimizer::ChordalCost(team, dist);
  EXPECT_NEAR(fd, fc, 1e-6 * fc);
  // Robot 1's start, in robot 0's frame (the gauge), is recovered from the shared landmarks.
  const Pose3 rel =
      central[team.IndexOf(Key::Pose(0, 0))].Inverse() * central[team.IndexOf(Key::Pose(1, 0))];
  const Pose3 true_rel = starts[0].Inverse() * starts[1];
  EXPECT_NEAR((rel.t - true_rel.t).norm(), 0.0, 0.05);
}

}  // namespace
}  // namespace rendezvous::object_slam
