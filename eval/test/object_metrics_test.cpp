// Object matching on hand-made maps: duplicates, class mismatches and the gate.
#include "rendezvous/eval/object_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::eval {
namespace {

ClassifiedPoint At(uint32_t cls, double x, double y) { return {cls, Eigen::Vector3d(x, y, 0.0)}; }

TEST(ObjectMatchParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(ObjectMatchParams{}.IsValid(&why)) << why;
  EXPECT_DOUBLE_EQ(ObjectMatchParams{}.gate_m, 1.0);
}

TEST(ObjectMatchParams, NegativeGateThrowsNamingTheField) {
  ObjectMatchParams p;
  p.gate_m = -1.0;
  try {
    MatchObjects({}, {}, p);
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gate_m"), std::string::npos) << e.what();
  }
}

TEST(ObjectMatch, PerfectMapHasFullPrecisionAndRecall) {
  const std::vector<ClassifiedPoint> truth = {At(0, 0, 0), At(1, 3, 0), At(0, 6, 0)};
  const ObjectMatch m = MatchObjects(truth, truth);
  EXPECT_EQ(m.matched, 3u);
  EXPECT_EQ(m.truth_of_mapped, (std::vector<int>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(m.rmse_m, 0.0);
  EXPECT_DOUBLE_EQ(m.precision, 1.0);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
}

TEST(ObjectMatch, DuplicateIsAFalsePositive) {
  // Two mapped chairs at one true chair: the closer one is matched, the other is not.
  const std::vector<ClassifiedPoint> truth = {At(0, 0, 0), At(1, 5, 0)};
  const std::vector<ClassifiedPoint> mapped = {At(0, 0.3, 0), At(0, 0.1, 0), At(1, 5, 0.2)};
  const ObjectMatch m = MatchObjects(mapped, truth);
  EXPECT_EQ(m.truth_of_mapped, (std::vector<int>{-1, 0, 1}));
  EXPECT_EQ(m.matched, 2u);
  EXPECT_NEAR(m.rmse_m, std::sqrt((0.01 + 0.04) / 2), 1e-12);
  EXPECT_DOUBLE_EQ(m.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
  EXPECT_NEAR(m.error_m[0], 0.3, 1e-12);  // unmatched: distance to the nearest of its class
}

TEST(ObjectMatch, OtherClassesAndFarObjectsAreNeverMatched) {
  const std::vector<ClassifiedPoint> truth = {At(0, 0, 0), At(1, 10, 0)};
  const std::vector<ClassifiedPoint> mapped = {At(1, 0, 0), At(1, 11.5, 0)};
  const ObjectMatch m = MatchObjects(mapped, truth);
  EXPECT_EQ(m.matched, 0u);
  EXPECT_EQ(m.truth_of_mapped, (std::vector<int>{-1, -1}));
  EXPECT_DOUBLE_EQ(m.rmse_m, 0.0);
  EXPECT_DOUBLE_EQ(m.precision, 0.0);
  EXPECT_DOUBLE_EQ(m.recall, 0.0);
  EXPECT_NEAR(m.error_m[0], 10.0, 1e-12);
  EXPECT_NEAR(m.error_m[1], 1.5, 1e-12);
}

TEST(ObjectMatch, OneToOneBeatsNearestNeighbour) {
  // Nearest-neighbour would give both mapped objects to true object 0 (0.4 m and 0.5 m); the
  // assignment sends the second to true object 1 (0.9 m) and finds both.
  const std::vector<ClassifiedPoint> truth = {At(0, 0, 0), At(0, 1.4, 0)};
  const std::vector<ClassifiedPoint> mapped = {At(0, -0.4, 0), At(0, 0.5, 0)};
  const ObjectMatch m = MatchObjects(mapped, truth);
  EXPECT_EQ(m.truth_of_mapped, (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
  EXPECT_NEAR(m.rmse_m, std::sqrt((0.16 + 0.81) / 2), 1e-12);
}

TEST(ObjectMatch, EmptyListsGiveZeros) {
  const ObjectMatch none = MatchObjects({}, {});
  EXPECT_EQ(none.matched, 0u);
  EXPECT_DOUBLE_EQ(none.precision, 0.0);
  EXPECT_DOUBLE_EQ(none.recall, 0.0);
  const ObjectMatch no_truth = MatchObjects({At(0, 0, 0)}, {});
  EXPECT_TRUE(std::isinf(no_truth.error_m[0]));
  EXPECT_DOUBLE_EQ(MatchObjects({}, {At(0, 0, 0)}).recall, 0.0);
}

}  // namespace
}  // namespace rendezvous::eval
