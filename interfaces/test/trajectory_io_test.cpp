// Trajectory readers and writers: parsing, round trips, and the messages of malformed input.
#include "rendezvous/interfaces/trajectory_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous {
namespace {

// A trajectory with rotations about all axes, so that a transposed matrix would show.
Trajectory Sample() {
  Trajectory trajectory;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3 * k, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.2 + 0.1 * k, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(-0.4 * k, Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
    trajectory.push_back({100.0 + 0.1 * k, Pose3(R, Eigen::Vector3d(k, -0.5 * k, 1.0 / 3.0))});
  }
  return trajectory;
}

void ExpectSamePoses(const Trajectory& a, const Trajectory& b, bool same_stamps = true) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (same_stamps) {
      EXPECT_DOUBLE_EQ(a[k].stamp, b[k].stamp) << k;
    }
    EXPECT_LT((a[k].pose.R - b[k].pose.R).cwiseAbs().maxCoeff(), 1e-14) << k;
    EXPECT_LT((a[k].pose.t - b[k].pose.t).cwiseAbs().maxCoeff(), 1e-15) << k;
  }
}

// The ParseError thrown by `fn`, to check its file, line and reason.
template <typename Fn>
ParseError CatchParseError(Fn fn) {
  try {
    fn();
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no ParseError thrown";
  return ParseError("", 0, "");
}

ParseError TumError(const std::string& text) {
  return CatchParseError([&] {
    std::istringstream in(text);
    ReadTum(in, "bad.txt");
  });
}

std::string TempFile(const std::string& name, const std::string& content) {
  const std::string path = ::testing::TempDir() + "/rendezvous_eval_" + name;
  std::ofstream(path) << content;
  return path;
}

// ---- TUM ----

TEST(TumFormat, ReadsPoseAndSkipsCommentsAndBlankLines) {
  std::istringstream in(
      "# timestamp tx ty tz qx qy qz qw\n\n1.5 1 2 3 0 0 0.7071067811865476 "
      "0.7071067811865476\n");
  const Trajectory trajectory = ReadTum(in, "t.txt");
  ASSERT_EQ(trajectory.size(), 1u);
  EXPECT_DOUBLE_EQ(trajectory[0].stamp, 1.5);
  EXPECT_EQ(trajectory[0].pose.t, Eigen::Vector3d(1, 2, 3));
  // 90 degrees about z, from qz = qw = sqrt(1/2): the quaternion order is x y z w.
  EXPECT_NEAR(trajectory[0].pose.R(1, 0), 1.0, 1e-15);
  EXPECT_NEAR(trajectory[0].pose.R(0, 1), -1.0, 1e-15);
}

TEST(TumFormat, WriteThenReadGivesTheSameTrajectory) {
  std::stringstream buffer;
  WriteTum(buffer, Sample());
  ExpectSamePoses(ReadTum(buffer, "round_trip"), Sample());
}

TEST(TumFormat, NormalisesANearlyUnitQuaternion) {
  std::istringstream in("0 0 0 0 0 0 0 1.0005\n");
  const Trajectory trajectory = ReadTum(in, "t.txt");
  EXPECT_LT((trajectory[0].pose.R - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(TumFormat, WrongColumnCountNamesFileLineAndReason) {
  const ParseError e = TumError("# header\n0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n");
  EXPECT_EQ(e.file(), "bad.txt");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.reason(), "expected 8 columns (t tx ty tz qx qy qz qw), got 7");
  EXPECT_STREQ(e.what(), "bad.txt:3: expected 8 columns (t tx ty tz qx qy qz qw), got 7");
}

TEST(TumFormat, TextInANumberColumnIsRejected) {
  const ParseError e = TumError("0 0 abc 0 0 0 0 1\n");
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.reason(), "column 3 is not a number: 'abc'");
}

TEST(TumFormat, NanIsRejected) {
  EXPECT_EQ(TumError("0 0 0 nan 0 0 0 1\n").reason(), "column 4 is not finite: 'nan'");
}

TEST(TumFormat, InfinityIsRejected) {
  EXPECT_EQ(TumError("inf 0 0 0 0 0 0 1\n").reason(), "column 1 is not finite: 'inf'");
}

TEST(TumFormat, NonUnitQuaternionIsRejected) {
  const ParseError e = TumError("0 0 0 0 0 0 0 1\n0 0 0 0 0 0 0 0.5\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.reason(), "quaternion norm 0.5 is not 1 (tolerance 0.001)");
}

TEST(TumFormat, MissingFileThrowsIoError) {
  EXPECT_THROW(ReadTum("/nonexistent/trajectory.txt"), IoError);
}

TEST(TumFormat, FolderThrowsIoError) { EXPECT_THROW(ReadTum(::testing::TempDir()), IoError); }

// ---- KITTI ----

TEST(KittiFormat, ReadsRowMajorMatrixWithIndexStamps) {
  std::istringstream in("1 0 0 1  0 1 0 2  0 0 1 3\n0 -1 0 4  1 0 0 5  0 0 1 6\n");
  const Trajectory trajectory = ReadKitti(in, "k.txt");
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_EQ(trajectory[0].stamp, 0.0);
  EXPECT_EQ(trajectory[1].stamp, 1.0);
  EXPECT_EQ(trajectory[1].pose.t, Eigen::Vector3d(4, 5, 6));
  EXPECT_NEAR(trajectory[1].pose.R(0, 1), -1.0, 1e-15);
  EXPECT_NEAR(trajectory[1].pose.R(1, 0), 1.0, 1e-15);
}

TEST(KittiFormat, WriteThenReadGivesTheSamePoses) {
  std::stringstream buffer;
  WriteKitti(buffer, Sample());
  ExpectSamePoses(ReadKitti(buffer, "round_trip"), Sample(), /*same_stamps=*/false);
}

TEST(KittiFormat, WrongColumnCountNamesFileLineAndReason) {
  const ParseError e = CatchParseError([] {
    std::istringstream in("1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n");
    ReadKitti(in, "k.txt");
  });
  EXPECT_EQ(e.file(), "k.txt");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.reason(), "expected 12 columns (3x4 matrix [R t], row-major), got 11");
}

TEST(KittiFormat, NonOrthonormalRotationIsRejected) {
  const ParseError e = CatchParseError([] {
    std::istringstream in("1.01 0 0 0 0 1 0 0 0 0 1 0\n");
    ReadKitti(in, "k.txt");
  });
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.reason(), "rotation is not orthonormal (error 0.0201, tolerance 0.001)");
}

TEST(KittiFormat, TimesFileGivesTheStamps) {
  const std::string poses = TempFile("poses.txt",
                                     "1 0 0 0 0 1 0 0 0 0 1 0\n"
                                     "1 0 0 1 0 1 0 0 0 0 1 0\n");
  const std::string times = TempFile("times.txt", "0.000000e+00\n1.037359e-01\n");
  const Trajectory trajectory = ReadKitti(poses, times);
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_DOUBLE_EQ(trajectory[1].stamp, 0.1037359);
}

TEST(KittiFormat, TimesFileOfOtherLengthNamesTheTimesFile) {
  const std::string poses = TempFile("poses3.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n");
  const std::string times = TempFile("times3.txt", "0\n0.1\n");
  const ParseError e = CatchParseError([&] { ReadKitti(poses, times); });
  EXPECT_EQ(e.file(), times);
  EXPECT_EQ(e.reason(), "has 2 stamps but " + poses + " has 1 poses");
}

// ---- g2o vertices ----

TEST(G2oVertices, ReadsSe3AndSe2VerticesSortedById) {
  std::istringstream in(
      "VERTEX_SE3:QUAT 7 1 2 3 0 0 0 1\n"
      "EDGE_SE3:QUAT 7 2 0 0 0 0 0 0 1\n"
      "VERTEX_SE2 2 4 5 1.5707963267948966\n"
      "VERTEX_XY 9 1 1\n");
  const Trajectory trajectory = ReadG2oVertices(in, "g.g2o");
  ASSERT_EQ(trajectory.size(), 2u);
  // Id 2 comes first; stamps are ranks, not ids.
  EXPECT_EQ(trajectory[0].stamp, 0.0);
  EXPECT_EQ(trajectory[0].pose.t, Eigen::Vector3d(4, 5, 0));
  EXPECT_NEAR(trajectory[0].pose.R(1, 0), 1.0, 1e-15);
  EXPECT_EQ(trajectory[1].stamp, 1.0);
  EXPECT_EQ(trajectory[1].pose.t, Eigen::Vector3d(1, 2, 3));
}

TEST(G2oVertices, WriteThenReadGivesTheSamePoses) {
  std::stringstream buffer;
  WriteG2oVertices(buffer, Sample());
  ExpectSamePoses(ReadG2oVertices(buffer, "round_trip"), Sample(), /*same_stamps=*/false);
}

TEST(G2oVertices, ShortVertexLineNamesFileLineAndReason) {
  const ParseError e = CatchParseError([] {
    std::istringstream in("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0\n");
    ReadG2oVertices(in, "g.g2o");
  });
  EXPECT_EQ(e.file(), "g.g2o");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.reason(), "expected 5 columns (VERTEX_SE2 id x y theta), got 4");
}

TEST(G2oVertices, DuplicateIdIsRejected) {
  const ParseError e = CatchParseError([] {
    std::istringstream in("VERTEX_SE2 4 0 0 0\nVERTEX_SE2 4 1 0 0\n");
    ReadG2oVertices(in, "g.g2o");
  });
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.reason(), "duplicate vertex id 4");
}

TEST(G2oVertices, NegativeIdIsRejected) {
  const ParseError e = CatchParseError([] {
    std::istringstream in("VERTEX_SE3:QUAT -1 0 0 0 0 0 0 1\n");
    ReadG2oVertices(in, "g.g2o");
  });
  EXPECT_EQ(e.reason(), "vertex id is not a non-negative integer: '-1'");
}

TEST(G2oVertices, NonUnitQuaternionIsRejected) {
  const ParseError e = CatchParseError([] {
    std::istringstream in("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 2\n");
    ReadG2oVertices(in, "g.g2o");
  });
  EXPECT_EQ(e.reason(), "quaternion norm 2 is not 1 (tolerance 0.001)");
}

// ---- EuRoC ----

TEST(EurocCsv, ReadsNanosecondStampsAndWxyzQuaternion) {
  std::istringstream in(
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], "
      "q_RS_x [], q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1]\n"
      "1403715524907143168,0.5,2.0,0.9,0.7071067811865476,0,0,"
      "0.7071067811865476,0.1\n");
  const Trajectory trajectory = ReadEurocCsv(in, "gt.csv");
  ASSERT_EQ(trajectory.size(), 1u);
  EXPECT_NEAR(trajectory[0].stamp, 1403715524.907143168, 3e-7);  // double spacing: 2.4e-7
  EXPECT_EQ(trajectory[0].pose.t, Eigen::Vector3d(0.5, 2.0, 0.9));
  EXPECT_NEAR(trajectory[0].pose.R(1, 0), 1.0, 1e-15);  // w first: 90 degrees about z
}

TEST(EurocCsv, TooFewColumnsNamesFileLineAndReason) {
  const ParseError e = CatchParseError([] {
    std::istringstream in("#timestamp,...\n1403715524907143168,0.5,2.0,0.9,1,0,0\n");
    ReadEurocCsv(in, "gt.csv");
  });
  EXPECT_EQ(e.file(), "gt.csv");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.reason(),
            "expected at least 8 columns (timestamp[ns], px, py, pz, qw, qx, qy, qz), got 7");
}

TEST(EurocCsv, FractionalTimestampIsRejected) {
  const ParseError e = CatchParseError([] {
    std::istringstream in("1403715524.9,0.5,2.0,0.9,1,0,0,0\n");
    ReadEurocCsv(in, "gt.csv");
  });
  EXPECT_EQ(e.reason(), "column 1 is not a timestamp in nanoseconds: '1403715524.9'");
}

}  // namespace
}  // namespace rendezvous
