// Tests of the PyFG playback on a small self-made log.
#include "rendezvous/pyfg_player/playback.h"

#include <gtest/gtest.h>

#include <fstream>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous::pyfg_player {
namespace {

class PlaybackTest : public TempDirTest {
 protected:
  PyfgDataset Log() {
    const std::string p = Path("log.pyfg");
    std::ofstream(p) << "VERTEX_SE2 100.0 A0 1 2 0.1\n"
                        "VERTEX_SE2 100.5 A1 1.5 2 0.1\n"
                        "VERTEX_SE2 99.5 B0 3 3 0\n"
                        "EDGE_SE2 100.5 A0 A1 0.5 0 0.2 0.0004 0 0 0.0004 0 0.0001\n"
                        "EDGE_SE2_XY 100.5 A1 L6 1 -0.5 0.25 0 0.25\n"
                        "VERTEX_XY L6 2.5 1.5\n";
    return ReadPyfg(p);
  }
};

TEST(PlayerParams, DefaultsAreValidOnceTheDatasetIsNamed) {
  PlayerParams p;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  p.dataset = "x.pyfg";
  EXPECT_TRUE(p.IsValid(&why)) << why;
}

TEST(PlayerParams, FromParamsNamesTheField) {
  try {
    PlayerParams::FromParams(ParamNode::Parse("dataset: x.pyfg\nstrip_id: true\n"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("strip_id"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(
      PlayerParams::FromParams(ParamNode::Parse("dataset: x.pyfg\nstrip_ids: true\n")).strip_ids);
}

TEST_F(PlaybackTest, KeyframesCarryOdometryAndObservationsOnTheLogClock) {
  const auto kfs = MakePlayback(Log(), 0, false);
  ASSERT_EQ(kfs.size(), 2u);
  EXPECT_DOUBLE_EQ(kfs[0].t_s, 0.5);  // the log starts with B0 at 99.5
  EXPECT_DOUBLE_EQ(kfs[1].t_s, 1.0);
  EXPECT_TRUE(kfs[0].information.isZero());
  EXPECT_NEAR(kfs[1].T_prev_this.t.x(), 0.5, 1e-12);
  EXPECT_NEAR(kfs[1].information(0, 0), 2500.0, 1e-6);
  EXPECT_NEAR(kfs[1].information(5, 5), 10000.0, 1e-6);
  ASSERT_EQ(kfs[1].observations.size(), 1u);
  EXPECT_EQ(kfs[1].observations[0].label, "6");
  EXPECT_DOUBLE_EQ(kfs[1].observations[0].t_robot_landmark.y(), -0.5);
}

TEST_F(PlaybackTest, StrippedIdsLeaveTheLabelEmpty) {
  const auto kfs = MakePlayback(Log(), 0, true);
  ASSERT_EQ(kfs[1].observations.size(), 1u);
  EXPECT_TRUE(kfs[1].observations[0].label.empty());
}

TEST_F(PlaybackTest, UnknownRobotIsAConfigError) {
  EXPECT_THROW(MakePlayback(Log(), 2, false), ConfigError);
}

}  // namespace
}  // namespace rendezvous::pyfg_player
