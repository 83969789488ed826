// A robot's link events: who is in range, who has been told since it came into range, the log.
#include "rendezvous/radio/link_events.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace rendezvous::radio {
namespace {

TEST(LinkEvents, TracksPeersInRangeAndWhoWasTold) {
  LinkEvents links(2);
  EXPECT_FALSE(links.AnyInRange());
  EXPECT_FALSE(links.Apply(3, 1, true, 0));  // another robot's radio
  EXPECT_FALSE(links.Apply(2, 2, true, 0));  // about itself
  EXPECT_TRUE(links.Apply(2, 1, true, 1500000000));
  EXPECT_TRUE(links.AnyInRange());
  EXPECT_TRUE(links.SomeoneNew());
  links.ToldAll();
  EXPECT_FALSE(links.SomeoneNew());
  EXPECT_TRUE(links.Apply(2, 4, true, 2000000000));
  EXPECT_TRUE(links.SomeoneNew());  // robot 4 came into range
  links.ToldAll();
  EXPECT_TRUE(links.Apply(2, 1, false, 3000000000));
  EXPECT_EQ(links.in_range(), (std::set<uint32_t>{4}));
  EXPECT_TRUE(links.Apply(2, 1, true, 4000000000));
  EXPECT_TRUE(links.SomeoneNew());  // a new meeting: told again
  ASSERT_EQ(links.log().size(), 4u);
  EXPECT_DOUBLE_EQ(links.log()[0]["t_s"].get<double>(), 1.5);
  EXPECT_EQ(links.log()[2]["up"].get<bool>(), false);
  EXPECT_EQ(links.log()[3]["peer"].get<int>(), 1);
}

}  // namespace
}  // namespace rendezvous::radio
