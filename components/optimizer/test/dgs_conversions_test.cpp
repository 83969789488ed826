#include "dgs_conversions.h"

#include <gtest/gtest.h>

#include <limits>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {
namespace {

SeparatorMessage Sample() {
  SeparatorMessage m;
  m.from_robot = 3;
  m.to_robot = 1;
  m.stage = DgsStage::kPose;
  m.iteration = 17;
  m.initialized = true;
  m.converged = false;
  m.indices = {4, 9};
  m.values = {1, 2, 3, 4, 5, 6, -1, -2, -3, -4, -5, -6};
  return m;
}

TEST(DgsConversions, IterateRoundTrips) {
  const SeparatorMessage back = FromIdl(ToIdl(Sample()));
  const SeparatorMessage m = Sample();
  EXPECT_EQ(back.from_robot, m.from_robot);
  EXPECT_EQ(back.to_robot, m.to_robot);
  EXPECT_EQ(back.stage, m.stage);
  EXPECT_EQ(back.iteration, m.iteration);
  EXPECT_EQ(back.initialized, m.initialized);
  EXPECT_EQ(back.indices, m.indices);
  EXPECT_EQ(back.values, m.values);
}

TEST(DgsConversions, StatusRoundTrips) {
  DgsStatusMessage s;
  s.robot = 2;
  s.stage = DgsStage::kRotation;
  s.round = 5;
  s.converged = true;
  s.change = 0.25;
  const DgsStatusMessage back = FromIdl(ToIdl(s));
  EXPECT_EQ(back.robot, 2u);
  EXPECT_EQ(back.round, 5u);
  EXPECT_TRUE(back.converged);
  EXPECT_EQ(back.change, 0.25);
  EXPECT_TRUE(back.values.empty());
}

TEST(DgsConversions, RefinementSumsRoundTripAndHostileOnesAreRejected) {
  DgsStatusMessage s;
  s.robot = 1;
  s.stage = DgsStage::kRefine;
  s.round = 17;
  s.values = {1.0, 2.5, -3.0};
  EXPECT_EQ(FromIdl(ToIdl(s)).values, s.values);
  auto idl = ToIdl(s);
  idl.values()[1] = std::numeric_limits<double>::infinity();
  try {
    FromIdl(idl);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("robot 1: non-finite value"), std::string::npos)
        << e.what();
  }
  s.stage = DgsStage::kPose;  // only the refinement sends sums
  EXPECT_THROW(FromIdl(ToIdl(s)), Error);
}

TEST(DgsConversions, WarmStartPosesPassInTheRefinementStageOnly) {
  SeparatorMessage m = Sample();
  m.stage = DgsStage::kRefine;
  m.values.assign(12 * m.indices.size(), 0.5);
  EXPECT_EQ(FromIdl(ToIdl(m)).values.size(), 12 * m.indices.size());
  m.stage = DgsStage::kPose;
  EXPECT_THROW(FromIdl(ToIdl(m)), Error);
}

TEST(DgsConversions, HostileIterateIsRejectedWithReason) {
  auto idl = ToIdl(Sample());
  idl.values().pop_back();  // truncated
  try {
    FromIdl(idl);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("11 values for 2 poses"), std::string::npos) << e.what();
  }
  idl = ToIdl(Sample());
  idl.stage(9);
  EXPECT_THROW(FromIdl(idl), Error);
  idl = ToIdl(Sample());
  idl.values()[0] = std::nan("");
  EXPECT_THROW(FromIdl(idl), Error);
}

}  // namespace
}  // namespace rendezvous::optimizer
