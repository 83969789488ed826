#include "rendezvous/idl/graph_conversions.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::idl {
namespace {

PoseGraph TwoPosesAndAnObject() {
  PoseGraph g;
  const Key a = Key::Pose(3, 0), b = Key::Pose(3, 1), o = Key::Object(3, 7),
            theirs = Key::Object(5, 2);
  g.AddVariable(a, Pose3());
  g.AddVariable(b, Pose3(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                         Eigen::Vector3d(1, 2, 0)));
  g.AddVariable(o, Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(2, 0, 0.5)));
  g.AddVariable(theirs, Pose3());
  for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, o}, std::pair{o, theirs}}) {
    RelativePoseFactor f;
    f.from = from;
    f.to = to;
    f.T_from_to = Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, 0, 0));
    f.information = Matrix6::Identity() * 4.0;
    f.ComputeIsotropicWeights();
    g.AddFactor(f);
  }
  return g;
}

TEST(GraphConversions, RoundTripKeepsKeysEstimatesAndFactors) {
  const PoseGraph g = TwoPosesAndAnObject();
  const auto m = ToIdl(g, 3, 9, 42);
  EXPECT_EQ(m.version(), 9u);
  const PoseGraph back = CheckedGraph(m);
  ASSERT_EQ(back.NumVariables(), g.NumVariables());
  ASSERT_EQ(back.NumFactors(), g.NumFactors());
  for (size_t i = 0; i < g.NumVariables(); ++i) {
    EXPECT_EQ(back.KeyAt(i), g.KeyAt(i));
    EXPECT_LT((back.Estimate(i).t - g.Estimate(i).t).norm(), 1e-12);
    EXPECT_LT((back.Estimate(i).R - g.Estimate(i).R).norm(), 1e-12);
  }
  EXPECT_EQ(back.factors()[2].to, Key::Object(5, 2));
  EXPECT_EQ(back.NumInterRobotFactors(), 1u);
}

TEST(GraphConversions, HostileSamplesAreRefusedNamingTheField) {
  const auto good = ToIdl(TwoPosesAndAnObject(), 3, 1, 0);
  auto expect_error = [](const msg::dds_::LocalGraph_& m, const std::string& field) {
    try {
      CheckedGraph(m);
      ADD_FAILURE() << "accepted a sample with a bad " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  auto m = good;
  m.variables()[1].estimate().quaternion()[0] = 3.0;
  expect_error(m, "variables[1].estimate");
  m = good;
  m.factors()[0].to_key().index(99);
  expect_error(m, "factors[0]");
  m = good;
  m.factors()[1].information()[0] = std::nan("");
  expect_error(m, "factors[1].information");
  m = good;
  m.factors()[2].information()[0] = -1.0;
  expect_error(m, "factors[2].information");
  m = good;
  m.variables().push_back(m.variables()[0]);
  expect_error(m, "duplicate");
}

}  // namespace
}  // namespace rendezvous::idl
