// Timestamp association: nearest stamp within max_dt, offsets, gaps, one-to-one matching.
#include <gtest/gtest.h>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::eval {
namespace {

Trajectory AtStamps(const std::vector<double>& stamps) {
  Trajectory trajectory;
  for (double t : stamps) trajectory.push_back({t, Pose3()});
  return trajectory;
}

AssociationParams Within(double max_dt, double offset = 0.0) {
  AssociationParams params;
  params.max_dt = max_dt;
  params.offset = offset;
  return params;
}

TEST(Association, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(AssociationParams().IsValid(&why)) << why;
}

TEST(Association, PairsEachEstimateWithTheNearestReferenceStamp) {
  const Trajectory reference = AtStamps({0.0, 0.1, 0.2, 0.3});
  const Trajectory estimate = AtStamps({0.104, 0.196});
  const std::vector<IndexPair> expected = {{1, 0}, {2, 1}};
  EXPECT_EQ(Associate(reference, estimate, Within(0.01)), expected);
}

TEST(Association, SkipsStampsWithoutAPartnerWithinMaxDt) {
  // The reference misses 0.2 (a gap in motion capture) and the estimate misses 0.1.
  const Trajectory reference = AtStamps({0.0, 0.1, 0.3});
  const Trajectory estimate = AtStamps({0.001, 0.2, 0.299});
  const std::vector<IndexPair> expected = {{0, 0}, {2, 2}};
  EXPECT_EQ(Associate(reference, estimate, Within(0.01)), expected);
}

TEST(Association, AddsTheOffsetToEstimateStamps) {
  // The estimate's clock runs 10 s behind.
  const Trajectory reference = AtStamps({10.0, 10.1, 10.2});
  const Trajectory estimate = AtStamps({0.0, 0.1, 0.2});
  EXPECT_TRUE(Associate(reference, estimate, Within(0.01)).empty());
  const std::vector<IndexPair> expected = {{0, 0}, {1, 1}, {2, 2}};
  EXPECT_EQ(Associate(reference, estimate, Within(0.01, 10.0)), expected);
}

TEST(Association, UsesEachPoseAtMostOnce) {
  // Both estimates are nearest to reference 1.0; the closer one gets it and the other falls
  // back to its next candidate, as in associate.py.
  const Trajectory reference = AtStamps({0.97, 1.0});
  const Trajectory estimate = AtStamps({0.99, 1.005});
  const std::vector<IndexPair> expected = {{0, 0}, {1, 1}};
  EXPECT_EQ(Associate(reference, estimate, Within(0.03)), expected);
}

TEST(Association, DropsTheFartherOfTwoEstimatesCompetingForOneReference) {
  const Trajectory reference = AtStamps({1.0});
  const Trajectory estimate = AtStamps({0.995, 1.002});
  const std::vector<IndexPair> expected = {{0, 1}};
  EXPECT_EQ(Associate(reference, estimate, Within(0.01)), expected);
}

TEST(Association, ReturnsPairsInReferenceTimeOrderForUnsortedInput) {
  const Trajectory reference = AtStamps({0.3, 0.1, 0.2});
  const Trajectory estimate = AtStamps({0.2, 0.3, 0.1});
  const std::vector<IndexPair> expected = {{1, 2}, {2, 0}, {0, 1}};
  EXPECT_EQ(Associate(reference, estimate, Within(0.01)), expected);
}

TEST(Association, NegativeMaxDtThrowsConfigError) {
  EXPECT_THROW(Associate(AtStamps({0}), AtStamps({0}), Within(-1.0)), ConfigError);
}

}  // namespace
}  // namespace rendezvous::eval
