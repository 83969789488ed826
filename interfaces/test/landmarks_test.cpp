#include "rendezvous/interfaces/landmarks.h"

#include <gtest/gtest.h>

#include <limits>

namespace rendezvous {
namespace {

TEST(NearestWithinGate, TakesTheNearestBelowTheGateAndSkipsRuledOut) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> d = {0.8, inf, 0.3, 0.3, 1.0};
  auto distance = [&](size_t i) { return d[i]; };
  EXPECT_EQ(NearestWithinGate(d.size(), 1.0, distance), 2u);        // the lower index among equals
  EXPECT_EQ(NearestWithinGate(d.size(), 0.3, distance), d.size());  // the gate is strict
  EXPECT_EQ(NearestWithinGate(0, 1.0, distance), 0u);
}

TEST(Statistics, MeanScatterAndSampleCovariance) {
  const std::vector<Eigen::Vector3d> p = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(3, 0, 0),
                                          Eigen::Vector3d(2, 3, 0)};
  const PointStatistics s = Statistics(p);
  EXPECT_EQ(s.count, 3u);
  EXPECT_TRUE(s.mean.isApprox(Eigen::Vector3d(2, 1, 0)));
  EXPECT_NEAR(s.scatter(0, 0), 2.0, 1e-12);
  EXPECT_NEAR(s.scatter(1, 1), 6.0, 1e-12);
  EXPECT_NEAR(s.SampleCovariance()(1, 1), 3.0, 1e-12);
  const std::vector<Eigen::Vector3d> one = {Eigen::Vector3d(1, 2, 3)};
  EXPECT_TRUE(Statistics(one).SampleCovariance().isZero());
  EXPECT_EQ(Statistics(std::vector<Eigen::Vector3d>()).count, 0u);
}

}  // namespace
}  // namespace rendezvous
