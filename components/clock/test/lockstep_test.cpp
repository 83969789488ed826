#include "rendezvous/clock/lockstep.h"

#include <gtest/gtest.h>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::clock {
namespace {

ClockParams TwoConsumers() {
  ClockParams p;
  p.step_s = 0.5;
  p.end_s = 1.0;
  p.consumers = {"0/radio", "0/object_mapper"};
  return p;
}

TEST(ClockParams, DefaultsAreValidOnceConsumersAreNamed) {
  ClockParams p;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("consumers"), std::string::npos);
  p.consumers = {"0/object_mapper"};
  EXPECT_TRUE(p.IsValid(&why)) << why;
}

TEST(ClockParams, BadFieldsAreNamed) {
  const ParamNode n = ParamNode::Parse("step_s: 0\nconsumers: [0/a]\n", "clock.yaml");
  try {
    ClockParams::FromParams(n);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("step_s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ClockParams::FromParams(ParamNode::Parse("consumers: [nobody]\n")), ConfigError);
  EXPECT_THROW(ClockParams::FromParams(ParamNode::Parse("consumers: [0/a]\nspeed: 2\n")),
               ConfigError);
}

TEST(LockstepClock, WaitsForEveryHelloBeforeTheFirstTick) {
  LockstepClock c(TwoConsumers());
  EXPECT_FALSE(c.ReadyToAdvance());
  c.Hello("0/radio", PhaseBit(ClockPhase::kDeliver) | PhaseBit(ClockPhase::kSend));
  EXPECT_FALSE(c.ReadyToAdvance());
  c.Hello("9/stranger", 0xf);
  EXPECT_EQ(c.unexpected(), 1u);
  c.Hello("0/object_mapper", PhaseBit(ClockPhase::kMap));
  EXPECT_TRUE(c.ReadyToAdvance());
}

TEST(LockstepClock, IssuesOnlyPhasesSomeoneActsInAndWaitsForTheirAcks) {
  LockstepClock c(TwoConsumers());
  c.Hello("0/radio", PhaseBit(ClockPhase::kDeliver) | PhaseBit(ClockPhase::kSend));
  c.Hello("0/object_mapper", PhaseBit(ClockPhase::kMap));
  std::vector<std::pair<uint64_t, ClockPhase>> seen;
  while (!c.Finished()) {
    ASSERT_TRUE(c.ReadyToAdvance());
    const Tick t = c.Advance();
    seen.push_back({t.step, t.phase});
    EXPECT_EQ(t.last_step, 2u);
    EXPECT_EQ(t.stamp_ns, t.step * 500000000ull);
    EXPECT_FALSE(c.ReadyToAdvance());  // nobody acknowledged yet
    if (t.phase == ClockPhase::kMap) {
      c.Ack("0/radio", t.step, t.phase);  // not its phase: still waiting
      EXPECT_FALSE(c.ReadyToAdvance());
      EXPECT_EQ(c.Waiting(), std::vector<std::string>{"0/object_mapper"});
      c.Ack("0/object_mapper", t.step, t.phase);
    } else {
      c.Ack("0/radio", t.step, t.phase);
    }
  }
  // Steps 0, 0.5 and 1.0 s, three phases each (nobody senses).
  ASSERT_EQ(seen.size(), 9u);
  EXPECT_EQ(seen[0], std::make_pair(uint64_t{0}, ClockPhase::kDeliver));
  EXPECT_EQ(seen[1], std::make_pair(uint64_t{0}, ClockPhase::kMap));
  EXPECT_EQ(seen[2], std::make_pair(uint64_t{0}, ClockPhase::kSend));
  EXPECT_EQ(seen[8], std::make_pair(uint64_t{2}, ClockPhase::kSend));
  EXPECT_FALSE(c.ReadyToAdvance());
}

TEST(LockstepClock, StaleAcknowledgementsDoNotCount) {
  LockstepClock c(TwoConsumers());
  c.Hello("0/radio", PhaseBit(ClockPhase::kDeliver));
  c.Hello("0/object_mapper", PhaseBit(ClockPhase::kDeliver));
  Tick t = c.Advance();
  c.Ack("0/radio", t.step, t.phase);
  c.Ack("0/object_mapper", t.step, t.phase);
  t = c.Advance();
  ASSERT_EQ(t.step, 1u);
  c.Ack("0/radio", 0, ClockPhase::kDeliver);  // a repeat of the old one
  c.Ack("0/object_mapper", 1, ClockPhase::kDeliver);
  EXPECT_FALSE(c.ReadyToAdvance());
  EXPECT_EQ(c.Waiting(), std::vector<std::string>{"0/radio"});
}

// Steps between main ticks run only while a consumer said busy, and have no sense or map phase.
TEST(LockstepClock, SubstepsRunOnlyWhileSomeoneIsBusy) {
  ClockParams p;
  p.step_s = 1.0;
  p.substeps = 4;
  p.end_s = 2.0;
  p.consumers = {"0/mapper", "0/optimizer"};
  LockstepClock c(p);
  c.Hello("0/mapper", PhaseBit(ClockPhase::kMap));
  c.Hello("0/optimizer", PhaseBit(ClockPhase::kMap) | PhaseBit(ClockPhase::kOptimize));
  EXPECT_EQ(c.params().step_ns(), 250000000ull);
  EXPECT_EQ(c.params().last_step(), 8u);
  std::vector<std::pair<uint64_t, ClockPhase>> seen;
  while (!c.Finished()) {
    ASSERT_TRUE(c.ReadyToAdvance());
    const Tick t = c.Advance();
    seen.push_back({t.step, t.phase});
    EXPECT_EQ(t.main, t.step % 4 == 0);
    EXPECT_EQ(t.stamp_ns, t.step * 250000000ull);
    if (t.phase == ClockPhase::kMap) c.Ack("0/mapper", t.step, t.phase);
    // The optimizer is busy at step 4 and 5 only: steps 5 and 6 run, then the clock jumps to 8.
    c.Ack("0/optimizer", t.step, t.phase, t.step == 4 || t.step == 5);
  }
  const std::vector<std::pair<uint64_t, ClockPhase>> want = {{0, ClockPhase::kMap},
                                                             {4, ClockPhase::kMap},
                                                             {5, ClockPhase::kOptimize},
                                                             {6, ClockPhase::kOptimize},
                                                             {8, ClockPhase::kMap}};
  EXPECT_EQ(seen, want);
}

TEST(ClockParams, SubstepsAreChecked) {
  EXPECT_THROW(ClockParams::FromParams(ParamNode::Parse("consumers: [0/a]\nsubsteps: 0\n")),
               ConfigError);
  EXPECT_NO_THROW(ClockParams::FromParams(ParamNode::Parse("consumers: [0/a]\nsubsteps: 10\n")));
}

TEST(Tick, ReachedComparesWholeNanoseconds) {
  Tick t;
  t.stamp_ns = 250'000'000;
  EXPECT_TRUE(t.Reached(0.25));
  EXPECT_TRUE(t.Reached(0.2499999999));  // rounds to the tick's nanosecond
  EXPECT_FALSE(t.Reached(0.250000001));
  EXPECT_TRUE(t.Reached(0.0));
}

}  // namespace
}  // namespace rendezvous::clock
