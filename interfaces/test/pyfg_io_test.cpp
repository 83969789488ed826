// Tests of the PyFG reader on small self-made fixtures (and on MR.CLAM when the data is there).
#include "rendezvous/interfaces/pyfg_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/test_support/data.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous {
namespace {

// Two robots, two landmarks: every record type once or more.
const char kGood[] =
    "# a comment\n"
    "VERTEX_SE2 10.0 A0 1 2 0.1\n"
    "VERTEX_SE2 10.5 A1 1.5 2 0.1\n"
    "VERTEX_SE2 10.2 B0 3 3 0\n"
    "\n"
    "EDGE_SE2 10.5 A0 A1 0.5 0 0 0.0004 0 0 0.0004 0 0.0001\n"
    "EDGE_SE2_XY 10.5 A1 L6 1 -0.5 0.25 0 0.25\n"
    "EDGE_SE2_XY 10.2 B0 L7 0.5 0.5 0.25 0.01 0.25\n"
    "EDGE_RANGE 10.5 A1 B0 1.8 0.007\n"
    "VERTEX_XY L6 2.5 1.5\n"
    "VERTEX_XY L7 3.5 3.5\n";

class PyfgIoTest : public TempDirTest {
 protected:
  std::string WriteFixture(const std::string& text, const std::string& name = "f.pyfg") {
    const std::string p = Path(name);
    std::ofstream(p) << text;
    return p;
  }

  void ExpectParseError(const std::string& text, int line, const std::string& reason) {
    const std::string path = WriteFixture(text, "bad.pyfg");
    try {
      ReadPyfg(path);
      FAIL() << "no ParseError for:\n" << text;
    } catch (const ParseError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), line) << what;
      EXPECT_NE(what.find(path + ":" + std::to_string(line) + ":"), std::string::npos) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
  }
};

TEST_F(PyfgIoTest, ReadsEveryRecordType) {
  const PyfgDataset d = ReadPyfg(WriteFixture(kGood));
  ASSERT_EQ(d.robots.size(), 2u);
  EXPECT_EQ(d.robots[0].letter, 'A');
  EXPECT_EQ(d.robots[1].letter, 'B');
  ASSERT_EQ(d.robots[0].poses.size(), 2u);
  EXPECT_DOUBLE_EQ(d.robots[0].poses[1].x, 1.5);
  ASSERT_EQ(d.robots[0].odometry.size(), 1u);
  EXPECT_EQ(d.robots[0].odometry[0].to, 1u);
  EXPECT_DOUBLE_EQ(d.robots[0].odometry[0].covariance(2, 2), 0.0001);
  ASSERT_EQ(d.robots[1].observations.size(), 1u);
  EXPECT_EQ(d.robots[1].observations[0].landmark, 7u);
  EXPECT_DOUBLE_EQ(d.robots[1].observations[0].covariance(0, 1), 0.01);
  ASSERT_EQ(d.ranges.size(), 1u);
  EXPECT_EQ(d.ranges[0].robot_a, 0u);
  EXPECT_EQ(d.ranges[0].robot_b, 1u);
  EXPECT_EQ(d.landmarks.size(), 2u);
  EXPECT_DOUBLE_EQ(d.start_s, 10.0);
  EXPECT_DOUBLE_EQ(d.end_s, 10.5);
}

TEST_F(PyfgIoTest, TruncatedLineIsRejected) {
  ExpectParseError("VERTEX_SE2 10.0 A0 1 2 0.1\nVERTEX_SE2 10.5 A1 1.5 2\n", 2, "short line");
  ExpectParseError("VERTEX_SE2 10.0 A0 1 2 0.1\nVERTEX_SE2 10.5 A1 1.5 2 0 0\n", 2,
                   "too many values");
  ExpectParseError("VERTEX_SE2 1 A0 1 2 0.1\nVERTEX_SE2 2 A1 1 2 0\nEDGE_SE2 2 A0 A1 1 0 0 1 0\n",
                   3, "short line: EDGE_SE2 needs 12 values, got 8");
}

TEST_F(PyfgIoTest, UnknownRobotLetterIsRejected) {
  ExpectParseError("VERTEX_SE2 1 A0 1 2 0.1\nVERTEX_XY L1 0 0\nEDGE_SE2_XY 1 C0 L1 1 1 1 0 1\n", 3,
                   "unknown robot 'C'");
}

TEST_F(PyfgIoTest, BadKeysAreRejected) {
  ExpectParseError("VERTEX_SE2 1 a0 1 2 0.1\n", 1, "bad key 'a0'");
  ExpectParseError("VERTEX_SE2 1 A 1 2 0.1\n", 1, "bad key 'A'");
  ExpectParseError("VERTEX_SE2 1 A1x 1 2 0.1\n", 1, "bad key 'A1x'");
  ExpectParseError("VERTEX_SE2 1 L0 1 2 0.1\n", 1, "is a landmark, not a robot pose");
  ExpectParseError("VERTEX_SE2 1 A0 1 2 0.1\nEDGE_SE2_XY 1 A0 B1 1 1 1 0 1\n", 2,
                   "'B1' is not a landmark key");
}

TEST_F(PyfgIoTest, NonFiniteValuesAreRejected) {
  ExpectParseError("VERTEX_SE2 1 A0 nan 2 0.1\n", 1, "non-finite value 'nan'");
  ExpectParseError("VERTEX_SE2 1 A0 1 2 0.1\nVERTEX_XY L3 inf 0\n", 2, "non-finite value 'inf'");
  ExpectParseError("VERTEX_SE2 1 A0 1 two 0.1\n", 1, "bad number 'two'");
}

TEST_F(PyfgIoTest, NonPositiveDefiniteCovarianceIsRejected) {
  ExpectParseError(
      "VERTEX_SE2 1 A0 0 0 0\nVERTEX_SE2 2 A1 0 0 0\nEDGE_SE2 2 A0 A1 1 0 0 1 0 0 1 0 -1\n", 3,
      "covariance is not positive definite");
  ExpectParseError("VERTEX_SE2 1 A0 0 0 0\nEDGE_SE2_XY 1 A0 L2 1 1 1 2 1\n", 2,
                   "covariance is not positive definite");
}

TEST_F(PyfgIoTest, UnknownRecordTypeIsRejected) {
  ExpectParseError("VERTEX_SE2 1 A0 0 0 0\nEDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1\n", 2,
                   "unknown record type 'EDGE_SE3:QUAT'");
}

TEST_F(PyfgIoTest, BrokenOdometryChainIsRejected) {
  ExpectParseError("VERTEX_SE2 1 A0 0 0 0\nVERTEX_SE2 2 A1 0 0 0\n", 2, "has no odometry");
  ExpectParseError("VERTEX_SE2 1 A0 0 0 0\nVERTEX_SE2 2 A2 0 0 0\n", 2, "numbered 0..n-1");
  ExpectParseError(
      "VERTEX_SE2 1 A0 0 0 0\nVERTEX_SE2 2 A1 0 0 0\nEDGE_SE2 2 A1 A0 1 0 0 1 0 0 1 0 1\n", 3,
      "must join pose k-1 to pose k");
  ExpectParseError(
      "VERTEX_SE2 2 A0 0 0 0\nVERTEX_SE2 1 A1 0 0 0\nEDGE_SE2 2 A0 A1 1 0 0 1 0 0 1 0 1\n", 2,
      "time goes backwards");
}

TEST_F(PyfgIoTest, MissingPoseAndBadRangeAreRejected) {
  ExpectParseError("VERTEX_SE2 1 A0 0 0 0\nEDGE_SE2_XY 1 A4 L2 1 1 1 0 1\n", 2,
                   "observation from missing pose A4");
  ExpectParseError("VERTEX_SE2 1 A0 0 0 0\nVERTEX_SE2 1 B0 0 0 0\nEDGE_RANGE 1 A0 B0 1 0\n", 3,
                   "sigma must be > 0");
  ExpectParseError("VERTEX_SE2 1 A0 0 0 0\nVERTEX_SE2 1 B0 0 0 0\nEDGE_RANGE 1 A0 B7 1 0.1\n", 3,
                   "range to a missing pose");
}

TEST_F(PyfgIoTest, DuplicatesAreRejected) {
  ExpectParseError("VERTEX_SE2 1 A0 0 0 0\nVERTEX_SE2 1 A0 0 0 0\n", 2, "duplicate pose A0");
  ExpectParseError("VERTEX_XY L1 0 0\nVERTEX_XY L1 0 0\n", 2, "duplicate landmark L1");
}

TEST_F(PyfgIoTest, EmptyFileIsRejected) { ExpectParseError("# nothing\n", 1, "no robot poses"); }

TEST_F(PyfgIoTest, MissingFileIsAnIoError) {
  EXPECT_THROW(ReadPyfg(Path("missing.pyfg")), IoError);
}

TEST_F(PyfgIoTest, FindsTheFileInAFolder) {
  const std::string p = WriteFixture(kGood, "mine.pyfg");
  EXPECT_EQ(FindPyfgFile(p), p);
  EXPECT_EQ(FindPyfgFile(Path("")), p);
  WriteFixture(kGood, "other.pyfg");
  EXPECT_THROW(FindPyfgFile(Path("")), IoError);
}

TEST(PyfgIoData, ReadsMrclam) {
  RENDEZVOUS_REQUIRE_DATA("multi_robot/mrclam/mrclam5a.pyfg");
  const PyfgDataset d = ReadPyfg(DataPath("multi_robot/mrclam/mrclam5a.pyfg"));
  ASSERT_EQ(d.robots.size(), 5u);
  size_t poses = 0, odometry = 0, observations = 0;
  for (const auto& r : d.robots) {
    poses += r.poses.size();
    odometry += r.odometry.size();
    observations += r.observations.size();
  }
  EXPECT_EQ(poses, 1080u);
  EXPECT_EQ(odometry, 1075u);
  EXPECT_EQ(observations, 1127u);
  EXPECT_EQ(d.ranges.size(), 316u);
  EXPECT_EQ(d.landmarks.size(), 15u);
}

}  // namespace
}  // namespace rendezvous
