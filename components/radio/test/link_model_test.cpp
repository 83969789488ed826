#include "rendezvous/radio/link_model.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::radio {
namespace {

RadioParams Team() {
  RadioParams p;
  p.team = {0, 1};
  return p;
}

TEST(RadioParams, DefaultsAreValidWithATeam) {
  std::string why;
  EXPECT_TRUE(Team().IsValid(&why)) << why;
  EXPECT_FALSE(RadioParams().IsValid(&why));
  EXPECT_NE(why.find("team"), std::string::npos);
}

TEST(RadioParams, BadFieldIsNamed) {
  const ParamNode n = ParamNode::Parse("radio:\n  team: [0, 1]\n  loss: 1.5\n", "exp.yaml");
  try {
    RadioParams::FromParams(n.Section("radio"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("loss"), std::string::npos) << e.what();
  }
}

TEST(RadioParams, BridgesAreOnByDefaultAndCanBeTurnedOff) {
  const ParamNode on = ParamNode::Parse("radio:\n  team: [0, 1]\n", "exp.yaml");
  const RadioParams d = RadioParams::FromParams(on.Section("radio"));
  EXPECT_TRUE(d.object_bridges);
  EXPECT_TRUE(d.condensed_bridges);
  const ParamNode off = ParamNode::Parse(
      "radio:\n  team: [0, 1]\n  object_bridges: false\n  condensed_bridges: false\n", "exp.yaml");
  const RadioParams p = RadioParams::FromParams(off.Section("radio"));
  EXPECT_FALSE(p.object_bridges);
  EXPECT_FALSE(p.condensed_bridges);
}

TEST(RadioParams, MalformedBridgeFlagIsNamed) {
  const ParamNode n =
      ParamNode::Parse("radio:\n  team: [0, 1]\n  object_bridges: maybe\n", "exp.yaml");
  try {
    RadioParams::FromParams(n.Section("radio"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("object_bridges"), std::string::npos) << e.what();
  }
}

TEST(LinkModel, WindowsGateTheLink) {
  RadioParams p = Team();
  p.windows = {{1.0, 2.0}, {5.0, 6.0}};
  LinkModel m(0, p);
  EXPECT_FALSE(m.LinkUp(0.5));
  EXPECT_TRUE(m.LinkUp(1.5));
  EXPECT_FALSE(m.LinkUp(3.0));
  EXPECT_TRUE(m.LinkUp(5.0));
  EXPECT_FALSE(m.Admit(1, 100, 3.0));
  EXPECT_TRUE(m.Admit(1, 100, 5.5));
  EXPECT_EQ(m.links().at(1).bytes, 100u);
  EXPECT_EQ(m.links().at(1).dropped, 1u);
}

TEST(LinkModel, LossDropsAboutItsShare) {
  RadioParams p = Team();
  p.loss = 0.3;
  LinkModel m(0, p);
  int sent = 0;
  for (int i = 0; i < 10000; ++i) sent += m.Admit(1, 10, i * 0.001);
  EXPECT_NEAR(sent / 10000.0, 0.7, 0.02);
}

TEST(LinkModel, LinksJsonHasTheReportFields) {
  LinkModel m(3, Team());
  m.Admit(1, 40, 0.0);
  m.Admit(1, 60, 2.0);
  m.Admit(-1, 10, 1.0);
  const Json j = m.LinksJson();
  ASSERT_EQ(j.size(), 2u);
  const Json& link = j[1];
  for (const char* k : {"from", "to", "bytes", "messages", "seconds", "limit_bytes_per_s"}) {
    EXPECT_TRUE(link.contains(k)) << k;
  }
  EXPECT_TRUE(link["bytes"].is_number_integer());
  EXPECT_EQ(link["bytes"], 100);
  EXPECT_EQ(link["to"], 1);
  EXPECT_EQ(link["seconds"], 2.0);
  EXPECT_EQ(j[0]["to"], "team");
}

}  // namespace
}  // namespace rendezvous::radio

namespace rendezvous::radio {
namespace {
TEST(LinkModel, RefusedSamplesLeaveTheCounts) {
  RadioParams p;
  LinkModel m(0, p);
  ASSERT_TRUE(m.Admit(1, 100, 0.5));
  ASSERT_TRUE(m.Admit(1, 50, 0.7));
  m.Refused(1, 50, 0.7);
  const LinkStats& l = m.links().at(1);
  EXPECT_EQ(l.bytes, 100u);
  EXPECT_EQ(l.messages, 1u);
  EXPECT_EQ(l.refused, 1u);
  EXPECT_EQ(l.bytes_per_second.at(0), 100u);
}
}  // namespace
}  // namespace rendezvous::radio
