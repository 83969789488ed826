// Team beacons and run calls through their IDL types, and what hostile samples are told.
#include "team_conversions.h"

#include <gtest/gtest.h>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {
namespace {

TeamRunCall Call() {
  TeamRunCall c;
  c.coordinator = 1;
  c.run = 100003;
  c.t_s = 12.25;
  c.team = {1, 2, 5};
  c.order = {1, 5, 2};
  c.pairs = {{1, 2, 3, 0xdeadbeef}, {2, 5, 4, 7}};
  c.warm = true;
  return c;
}

std::string ErrorOf(const msg::dds_::TeamRun_& m) {
  try {
    FromIdl(m);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(TeamConversions, BeaconAndCallRoundTrip) {
  TeamBeacon b;
  b.robot = 2;
  b.t_s = 3.5;
  b.links_up = {0, 4};
  b.constraints = {{2, 0, 3, 99}};
  b.graph_version = 7;
  b.in_run = true;
  b.run = 4;
  b.has_estimate = true;
  b.declined = 300002;
  const TeamBeacon back = FromIdl(ToIdl(b));
  EXPECT_EQ(back.robot, 2u);
  EXPECT_DOUBLE_EQ(back.t_s, 3.5);
  EXPECT_EQ(back.links_up, b.links_up);
  ASSERT_EQ(back.constraints.size(), 1u);
  EXPECT_TRUE(back.constraints[0] == b.constraints[0]);
  EXPECT_EQ(back.graph_version, 7u);
  EXPECT_TRUE(back.in_run);
  EXPECT_EQ(back.run, 4u);
  EXPECT_TRUE(back.has_estimate);
  EXPECT_EQ(back.declined, 300002u);
  const TeamRunCall c = FromIdl(ToIdl(Call()));
  EXPECT_EQ(c.run, 100003u);
  EXPECT_EQ(c.team, Call().team);
  EXPECT_EQ(c.order, Call().order);
  ASSERT_EQ(c.pairs.size(), 2u);
  EXPECT_TRUE(c.pairs[0] == Call().pairs[0]);
  EXPECT_TRUE(c.warm);
}

TEST(TeamConversions, HostileCallsAreRefusedNamingTheField) {
  auto m = ToIdl(Call());
  m.team({2, 1, 5});  // not ascending from the coordinator
  EXPECT_NE(ErrorOf(m).find("team"), std::string::npos) << ErrorOf(m);
  m = ToIdl(Call());
  m.team({1});
  EXPECT_NE(ErrorOf(m).find("fewer than 2"), std::string::npos) << ErrorOf(m);
  m = ToIdl(Call());
  m.order({1, 2, 2});
  EXPECT_NE(ErrorOf(m).find("order"), std::string::npos) << ErrorOf(m);
  m = ToIdl(Call());
  m.order({1, 2, 9});
  EXPECT_NE(ErrorOf(m).find("order: not the team's robots"), std::string::npos) << ErrorOf(m);
  m = ToIdl(Call());
  m.pairs()[1].b(2);
  EXPECT_NE(ErrorOf(m).find("pairs"), std::string::npos) << ErrorOf(m);
  m = ToIdl(Call());
  m.team(std::vector<uint32_t>(5000, 1));
  EXPECT_NE(ErrorOf(m).find("more than"), std::string::npos) << ErrorOf(m);
}

TEST(TeamConversions, HostileBeaconsAreRefused) {
  TeamBeacon b;
  b.robot = 2;
  b.links_up = {0, 0};
  EXPECT_THROW(FromIdl(ToIdl(b)), Error);
  b.links_up = {0};
  b.constraints = {{3, 0, 1, 1}};  // claims to be another robot's set
  try {
    FromIdl(ToIdl(b));
    FAIL() << "accepted a beacon with another robot's constraints";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("constraints"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rendezvous::optimizer
