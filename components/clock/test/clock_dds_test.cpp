// The clock component and two followers on two domains over in-process DDS: every tick is
// acknowledged before the next, in phase order, to the last step.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "rendezvous/clock/clock_follower.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/interfaces/component.h"

namespace rendezvous::clock {
namespace {

std::string Partition() { return "clock_test_" + std::to_string(::getpid()); }

std::unique_ptr<dds::Participant> MakeParticipant(uint32_t domain) {
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.partitions = {Partition()};
  return std::make_unique<dds::Participant>(o);
}

TEST(ClockOverDds, FollowersSeeEveryTickOfTheirPhasesInOrder) {
  constexpr uint32_t kTeam = 171, kRobot = 172;
  auto team = MakeParticipant(kTeam);
  auto robot = MakeParticipant(kRobot);
  ComponentOptions o;
  o.name = "clock";
  o.participant = team.get();
  o.output_dir = ::testing::TempDir();
  o.params = ParamNode::Parse(
      "step_s: 0.5\nend_s: 2.0\nconsumers: [0/mapper, 0/radio]\ndomains: [171, 172]\n");
  auto clock = ComponentRegistry::Create("clock", o);

  ClockFollower mapper(*robot, 0, "mapper", {ClockPhase::kMap}, {});
  ClockFollower radio(*robot, 0, "radio", {ClockPhase::kDeliver, ClockPhase::kSend}, {});
  mapper.SayHello();
  radio.SayHello();
  std::vector<std::string> order;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!clock->Done() && std::chrono::steady_clock::now() < deadline) {
    clock->Spin();
    for (auto* f : {&mapper, &radio}) {
      if (auto t = f->Pending()) {
        order.push_back(std::to_string(t->step) + ToString(t->phase));
        f->Ack(*t);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(clock->Done()) << clock->Status();
  // Steps 0..4 (0.5 s to 2.0 s), deliver, map, send each.
  ASSERT_EQ(order.size(), 15u);
  EXPECT_EQ(order[0], "0deliver");
  EXPECT_EQ(order[1], "0map");
  EXPECT_EQ(order[2], "0send");
  EXPECT_EQ(order[14], "4send");
  EXPECT_TRUE(mapper.finished());
  EXPECT_TRUE(radio.finished());
  EXPECT_DOUBLE_EQ(mapper.now_s(), 2.0);
  clock->Shutdown();
}

TEST(ClockOverDds, ATickNobodyAcknowledgesHoldsTheClock) {
  constexpr uint32_t kDomain = 173;
  auto p = MakeParticipant(kDomain);
  ComponentOptions o;
  o.name = "clock";
  o.participant = p.get();
  o.output_dir = ::testing::TempDir();
  o.params = ParamNode::Parse("step_s: 1\nend_s: 3\nconsumers: [0/slow]\n");
  auto clock = ComponentRegistry::Create("clock", o);
  ClockFollower slow(*p, 0, "slow", {ClockPhase::kSense}, {});
  slow.SayHello();
  std::optional<Tick> first;
  for (int i = 0; i < 500 && !first; ++i) {
    clock->Spin();
    first = slow.Pending();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(first);
  EXPECT_EQ(first->step, 0u);
  for (int i = 0; i < 50; ++i) {
    clock->Spin();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const auto still = slow.Pending();
  ASSERT_TRUE(still);
  EXPECT_EQ(still->step, 0u);  // without the acknowledgement the clock has not moved
  EXPECT_FALSE(clock->Done());
}

TEST(ClockOverDds, NoHelloAndNoTickUntilTheFollowerIsReady) {
  constexpr uint32_t kDomain = 174;
  auto p = MakeParticipant(kDomain);
  ComponentOptions o;
  o.name = "clock";
  o.participant = p.get();
  o.output_dir = ::testing::TempDir();
  o.params = ParamNode::Parse("step_s: 1\nend_s: 1\nconsumers: [0/late]\n");
  auto clock = ComponentRegistry::Create("clock", o);
  ClockFollower late(*p, 0, "late", {ClockPhase::kSense}, {});
  bool ready = false;
  int asked = 0;
  auto is_ready = [&] {
    ++asked;
    return ready;
  };
  for (int i = 0; i < 50; ++i) {
    clock->Spin();
    EXPECT_FALSE(late.PendingWhenReady(is_ready));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_FALSE(late.said_hello());
  EXPECT_EQ(asked, 50);
  ready = true;
  std::optional<Tick> first;
  for (int i = 0; i < 500 && !first; ++i) {
    clock->Spin();
    first = late.PendingWhenReady(is_ready);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_TRUE(late.said_hello());
  EXPECT_EQ(asked, 51);  // once it has said hello, readiness is not asked again
  ASSERT_TRUE(first);
  EXPECT_EQ(first->step, 0u);
}

}  // namespace
}  // namespace rendezvous::clock
