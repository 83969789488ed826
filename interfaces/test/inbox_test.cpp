// The inbox between DDS callbacks and a component's Spin().
#include "rendezvous/interfaces/inbox.h"

#include <gtest/gtest.h>

#include <thread>

namespace rendezvous {
namespace {

TEST(Inbox, TakesAllOrTheSelectedInOrderAndWakes) {
  int wakes = 0;
  Inbox<int> inbox([&] { ++wakes; });
  for (int i = 0; i < 6; ++i) inbox.Push(i);
  EXPECT_EQ(wakes, 6);
  EXPECT_EQ(inbox.TakeIf([](int v) { return v % 2 == 0; }), (std::deque<int>{0, 2, 4}));
  inbox.Push(6);
  EXPECT_EQ(inbox.Take(), (std::deque<int>{1, 3, 5, 6}));
  EXPECT_TRUE(inbox.Take().empty());
}

TEST(Inbox, LosesNothingPushedFromAnotherThread) {
  Inbox<int> inbox;
  std::thread writer([&] {
    for (int i = 0; i < 10000; ++i) inbox.Push(i);
  });
  std::deque<int> got;
  while (got.size() < 10000) {
    for (int v : inbox.Take()) got.push_back(v);
  }
  writer.join();
  for (int i = 0; i < 10000; ++i) ASSERT_EQ(got[static_cast<size_t>(i)], i);
}

}  // namespace
}  // namespace rendezvous
