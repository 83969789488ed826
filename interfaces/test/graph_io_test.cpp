// Tests of the g2o, per-robot folder and Kimera-Multi readers and writers.
#include "rendezvous/interfaces/graph_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/test_support/data.h"

namespace rendezvous {
namespace {

// The stream readers (what the fuzz harnesses call) read like the files and name their source.
TEST(GraphIoStreams, G2oAndKimeraStreamsReadAndNameTheSource) {
  std::istringstream g2o(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n");
  const PoseGraph graph = ReadG2o(g2o, "stream.g2o");
  EXPECT_EQ(graph.NumVariables(), 2u);
  EXPECT_EQ(graph.NumFactors(), 1u);
  std::istringstream bad("EDGE_SE2 0 1 1 0\n");
  try {
    ReadG2o(bad, "stream.g2o");
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), "stream.g2o");
    EXPECT_EQ(e.line(), 1);
  }
  std::istringstream csv(
      "robot_src,pose_src,robot_dst,pose_dst,qx,qy,qz,qw,tx,ty,tz,kappa,tau,is_known_inlier,"
      "weight\n0,0,1,0,0,0,0,1,1,0,0,100,10,1,1\n0,0,0,1,0,0,0,1,1,0,0,-1,10,1,1\n");
  try {
    ReadKimeraMeasurements(csv, "robot0/measurements.csv");
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), "robot0/measurements.csv");
    EXPECT_EQ(e.line(), 3);
  }
}

namespace fs = std::filesystem;

// Identity-information 3D edge between plain ids.
std::string Edge3(int i, int j, const std::string& pose = "1 0 0 0 0 0 1") {
  return "EDGE_SE3:QUAT " + std::to_string(i) + " " + std::to_string(j) + " " + pose +
         " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n";
}
std::string Vertex3(int i) { return "VERTEX_SE3:QUAT " + std::to_string(i) + " 0 0 0 0 0 0 1\n"; }

const char kKimeraHeader[] =
    "robot_src,pose_src,robot_dst,pose_dst,qx,qy,qz,qw,tx,ty,tz,kappa,tau,is_known_inlier,"
    "weight\n";

// Each test writes its fixtures into its own temporary folder.
class GraphIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("rendezvous_graph_io_" + std::to_string(getpid()) + "_" +
                                        info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // Reading `text` fails on `line` with a reason containing `reason`.
  void ExpectParseError(const std::string& text, int line, const std::string& reason) {
    const std::string path = Write("bad.g2o", text);
    try {
      ReadG2o(path);
      FAIL() << "no ParseError for:\n" << text;
    } catch (const ParseError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), line) << what;
      EXPECT_NE(what.find(path + ":" + std::to_string(line) + ":"), std::string::npos) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
  }

  fs::path dir_;
};

TEST_F(GraphIoTest, ShortLineIsRejected) {
  ExpectParseError(Vertex3(0) + "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0\n", 2, "short line");
}

TEST_F(GraphIoTest, ExtraValuesAreRejected) {
  ExpectParseError("VERTEX_SE2 0 1 2 3 4\n", 1, "too many values");
}

TEST_F(GraphIoTest, BadNumberIsRejected) {
  ExpectParseError("VERTEX_SE2 0 1 abc 3\n", 1, "bad number 'abc'");
}

TEST_F(GraphIoTest, BadVertexIdIsRejected) {
  ExpectParseError("VERTEX_SE2 -3 1 2 3\n", 1, "bad vertex id '-3'");
}

TEST_F(GraphIoTest, UnknownTagIsNamed) {
  ExpectParseError(Vertex3(0) + "VERTEX_XY 7 1 2\n", 2, "unknown tag 'VERTEX_XY'");
}

TEST_F(GraphIoTest, NanIsRejected) {
  ExpectParseError("VERTEX_SE2 0 nan 0 0\n", 1, "non-finite value 'nan'");
}

TEST_F(GraphIoTest, InfIsRejected) {
  ExpectParseError(Edge3(0, 1, "1 0 inf 0 0 0 1"), 1, "non-finite value 'inf'");
}

TEST_F(GraphIoTest, NonUnitQuaternionIsRejected) {
  ExpectParseError(Edge3(0, 1, "1 0 0 0 0 0 1.01"), 1, "quaternion norm");
}

TEST_F(GraphIoTest, NearUnitQuaternionIsNormalized) {
  const auto g = ReadG2o(Write("q.g2o", Edge3(0, 1, "0 0 0 0 0 0.7072 0.7072")));
  EXPECT_LT(so3::OrthonormalityError(g.factors()[0].T_from_to.R), 1e-12);
}

TEST_F(GraphIoTest, IndefiniteTranslationInformationIsRejected) {
  ExpectParseError("EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1  1 2 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n",
                   1, "translation block of the information matrix is not positive definite");
}

TEST_F(GraphIoTest, IndefiniteRotationInformationIsRejected) {
  ExpectParseError("EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1  1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 -1\n",
                   1, "rotation block of the information matrix is not positive definite");
}

TEST_F(GraphIoTest, SingularPlanarInformationIsRejected) {
  ExpectParseError("EDGE_SE2 0 1 1 0 0  1 0 0 0 0 1\n", 1,
                   "translation block of the information matrix is not positive definite");
}

TEST_F(GraphIoTest, IndefiniteCouplingIsDropped) {
  // Like cubicle.g2o: PD blocks, but a z-roll coupling of 100 against diagonals of 10.
  const auto g =
      ReadG2o(Write("g.g2o",
                    "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1  10 0 0 0 0 0 10 0 0 0 0 10 100 0 0 "
                    "10 0 0 10 0 20\n"));
  const Matrix6& info = g.factors()[0].information;
  EXPECT_TRUE((info.topRightCorner<3, 3>().isZero()));
  EXPECT_TRUE((info.bottomLeftCorner<3, 3>().isZero()));
  EXPECT_EQ(info(2, 2), 10);
  EXPECT_EQ(info(5, 5), 20);
}

TEST_F(GraphIoTest, DefiniteCouplingIsKept) {
  const auto g = ReadG2o(Write("g.g2o",
                               "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1  10 0 0 0 0 0 10 0 0 0 0 10 1 0 0 "
                               "10 0 0 10 0 20\n"));
  EXPECT_EQ(g.factors()[0].information(2, 3), 1);
  EXPECT_EQ(g.factors()[0].information(3, 2), 1);
}

TEST_F(GraphIoTest, DuplicateVertexIdIsRejected) {
  ExpectParseError(Vertex3(0) + Vertex3(1) + Vertex3(0), 3,
                   "duplicate vertex id 0 (first defined on line 1)");
}

TEST_F(GraphIoTest, SelfLoopIsRejected) {
  ExpectParseError(Edge3(4, 4), 1, "edge connects vertex 4 to itself");
}

TEST_F(GraphIoTest, EdgeToMissingVertexNamesTheEdgeLine) {
  ExpectParseError(Vertex3(0) + Vertex3(1) + Edge3(0, 1) + Edge3(1, 2) + Vertex3(3), 4,
                   "edge references missing vertex 2");
}

TEST_F(GraphIoTest, EdgeBeforeItsVerticesIsAccepted) {
  const auto g = ReadG2o(Write("g.g2o", Edge3(0, 1) + Vertex3(0) + Vertex3(1)));
  EXPECT_EQ(g.NumVariables(), 2u);
  EXPECT_TRUE(g.AllHaveEstimates());
}

TEST_F(GraphIoTest, NonLetterSymbolIsRejected) {
  // Top byte 1 is neither a plain id nor a robot letter.
  ExpectParseError("VERTEX_SE2 72057594037927936 0 0 0\n", 1, "not a GTSAM symbol");
}

TEST_F(GraphIoTest, ErrorLineCountsBlankAndCommentLines) {
  ExpectParseError("\n# comment\n\n" + Vertex3(0) + "BOGUS 1\n", 5, "unknown tag 'BOGUS'");
}

TEST_F(GraphIoTest, MissingFileThrowsIoError) {
  EXPECT_THROW(ReadG2o(Path("absent.g2o")), IoError);
}

TEST_F(GraphIoTest, FolderAsFileThrowsIoError) { EXPECT_THROW(ReadG2o(dir_.string()), IoError); }

TEST_F(GraphIoTest, BlankLinesAndCommentsAreSkipped) {
  const auto g = ReadG2o(Write("g.g2o", "\n  \n# a comment\n" + Vertex3(0) + "\r\n" + Vertex3(1) +
                                            "\t\n" + Edge3(0, 1) + "\n"));
  EXPECT_EQ(g.NumVariables(), 2u);
  EXPECT_EQ(g.NumFactors(), 1u);
}

TEST_F(GraphIoTest, FixLinesAreIgnored) {
  const auto g = ReadG2o(Write("g.g2o", Vertex3(0) + Vertex3(1) + "FIX 0\n" + Edge3(0, 1)));
  EXPECT_EQ(g.NumVariables(), 2u);
  EXPECT_EQ(g.NumFactors(), 1u);
}

TEST_F(GraphIoTest, FileWithoutVerticesCreatesVariablesWithoutEstimates) {
  const auto g = ReadG2o(Write("g.g2o", Edge3(0, 1) + Edge3(1, 2) + Edge3(2, 0)));
  ASSERT_EQ(g.NumVariables(), 3u);
  EXPECT_EQ(g.NumFactors(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_FALSE(g.HasEstimate(i));
  EXPECT_EQ(g.KeyAt(2), Key::Pose(0, 2));
}

TEST_F(GraphIoTest, RepeatedEdgesAreKept) {
  const auto g = ReadG2o(Write("g.g2o", Edge3(0, 1) + Edge3(0, 1) + Edge3(0, 1)));
  EXPECT_EQ(g.NumFactors(), 3u);
}

TEST_F(GraphIoTest, MeasurementFollowsG2oConvention) {
  const auto g =
      ReadG2o(Write("g.g2o", Edge3(3, 5, "1 2 3 0 0 0.7071067811865476 0.7071067811865476")));
  const auto& f = g.factors()[0];
  EXPECT_EQ(f.from, Key::Pose(0, 3));
  EXPECT_EQ(f.to, Key::Pose(0, 5));
  EXPECT_TRUE(f.T_from_to.t.isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_NEAR(f.T_from_to.Yaw(), M_PI / 2, 1e-12);
  EXPECT_FALSE(f.planar);
}

TEST_F(GraphIoTest, GtsamSymbolKeysCarryTheRobot) {
  // 'a' << 56 = 6989586621679009792, 'b' << 56 = 7061644215716937728.
  const auto g = ReadG2o(Write("g.g2o",
                               "VERTEX_SE2 6989586621679009792 0 0 0\n"
                               "VERTEX_SE2 7061644215716937735 0 0 0\n"
                               "EDGE_SE2 6989586621679009792 7061644215716937735 1 0 0 "
                               "1 0 0 1 0 1\n"));
  EXPECT_EQ(g.KeyAt(0), Key::Pose(0, 0));
  EXPECT_EQ(g.KeyAt(1), Key::Pose(1, 7));
  EXPECT_TRUE(g.factors()[0].IsInterRobot());
}

TEST_F(GraphIoTest, PlainIdsUseTheDefaultRobot) {
  const auto g = ReadG2o(Write("g.g2o", Edge3(0, 1)), {G2oKeyFormat::kAuto, 3});
  EXPECT_EQ(g.KeyAt(0), Key::Pose(3, 0));
}

TEST_F(GraphIoTest, PlainFormatKeepsLargeIdsAsIndices) {
  const auto g =
      ReadG2o(Write("g.g2o", "VERTEX_SE2 6989586621679009792 0 0 0\n"), {G2oKeyFormat::kPlain, 0});
  EXPECT_EQ(g.KeyAt(0), Key::Pose(0, 6989586621679009792ull));
}

TEST_F(GraphIoTest, EdgesToPosesOfRobotsWithoutVerticesAreAccepted) {
  // distributed-mapper layout: robot a's file points at robot b's pose 2, defined elsewhere.
  const auto g = ReadG2o(Write("g.g2o",
                               "VERTEX_SE2 6989586621679009792 0 0 0\n"
                               "EDGE_SE2 6989586621679009792 7061644215716937730 1 0 0 "
                               "1 0 0 1 0 1\n"));
  EXPECT_EQ(g.NumVariables(), 2u);
  EXPECT_FALSE(g.HasEstimate(g.IndexOf(Key::Pose(1, 2))));
}

TEST_F(GraphIoTest, PlanarEdgeIsLiftedTo3D) {
  const auto g = ReadG2o(Write("g.g2o", "EDGE_SE2 0 1 1 2 0.5  4 1 0.5 9 0.25 16\n"));
  const auto& f = g.factors()[0];
  EXPECT_TRUE(f.planar);
  EXPECT_TRUE(g.IsPlanar());
  EXPECT_TRUE(f.T_from_to.t.isApprox(Eigen::Vector3d(1, 2, 0)));
  EXPECT_NEAR(f.T_from_to.Yaw(), 0.5, 1e-15);
  const Matrix6& I = f.information;
  EXPECT_EQ(I(0, 0), 4);
  EXPECT_EQ(I(0, 1), 1);
  EXPECT_EQ(I(1, 0), 1);
  EXPECT_EQ(I(0, 5), 0.5);
  EXPECT_EQ(I(5, 1), 0.25);
  EXPECT_EQ(I(1, 1), 9);
  EXPECT_EQ(I(5, 5), 16);
  // Unobserved directions: mean x/y information for z, the yaw information for roll and pitch.
  EXPECT_EQ(I(2, 2), 6.5);
  EXPECT_EQ(I(3, 3), 16);
  EXPECT_EQ(I(4, 4), 16);
  EXPECT_TRUE(I.isApprox(I.transpose()));
}

TEST_F(GraphIoTest, PlanarWeightsFollowTheReadmeFormulas) {
  const auto g = ReadG2o(Write("g.g2o", "EDGE_SE2 0 1 1 2 0.5  4 1 0.5 9 0.25 16\n"));
  const auto& f = g.factors()[0];
  Eigen::Matrix2d omega_t;
  omega_t << 4, 1, 1, 9;
  EXPECT_NEAR(f.tau, 2.0 / omega_t.inverse().trace(), 1e-12);
  EXPECT_EQ(f.kappa, 16.0);
}

TEST_F(GraphIoTest, SpatialWeightsFollowTheReadmeFormulas) {
  // Information 10 I_t (with an xy coupling) and diag(400, 400, 100) for rotation.
  const auto g = ReadG2o(Write("g.g2o",
                               "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1  10 2 0 0 0 0 10 0 0 0 0 10 0 0 0 "
                               "400 0 0 400 0 100\n"));
  const auto& f = g.factors()[0];
  Eigen::Matrix3d omega_t;
  omega_t << 10, 2, 0, 2, 10, 0, 0, 0, 10;
  EXPECT_NEAR(f.tau, 3.0 / omega_t.inverse().trace(), 1e-12);
  EXPECT_NEAR(f.kappa, 3.0 / (2.0 * (1 / 400.0 + 1 / 400.0 + 1 / 100.0)), 1e-12);
}

TEST_F(GraphIoTest, RoundTrip3D) {
  PoseGraph g;
  g.AddVariable(Key::Pose(0, 0), Pose3());
  g.AddVariable(Key::Pose(0, 1), se3::Exp((Vector6() << 1, -2, 0.3, 0.1, -0.7, 2.9).finished()));
  RelativePoseFactor f;
  f.from = Key::Pose(0, 0);
  f.to = Key::Pose(0, 1);
  f.T_from_to = se3::Exp((Vector6() << 0.1, 0.2, 0.3, 1.0 / 3, 0.5, -0.25).finished());
  const Matrix6 a = Matrix6::Random();
  f.information = a * a.transpose() + Matrix6::Identity();
  f.ComputeIsotropicWeights();
  g.AddFactor(f);
  g.AddFactor(f);

  const std::string path = Path("round.g2o");
  WriteG2o(g, path);
  const auto r = ReadG2o(path);
  ASSERT_EQ(r.NumVariables(), 2u);
  ASSERT_EQ(r.NumFactors(), 2u);
  EXPECT_FALSE(r.IsPlanar());
  EXPECT_TRUE(r.Estimate(1).R.isApprox(g.Estimate(1).R, 1e-14));
  EXPECT_EQ(r.Estimate(1).t, g.Estimate(1).t);
  const auto& rf = r.factors()[1];
  EXPECT_EQ(rf.to, f.to);
  EXPECT_TRUE(rf.T_from_to.R.isApprox(f.T_from_to.R, 1e-14));
  EXPECT_EQ(rf.T_from_to.t, f.T_from_to.t);
  EXPECT_EQ(rf.information, f.information);  // exact: shortest round-trip formatting
  EXPECT_DOUBLE_EQ(rf.tau, f.tau);
  EXPECT_DOUBLE_EQ(rf.kappa, f.kappa);
}

TEST_F(GraphIoTest, RoundTrip2D) {
  const std::string text =
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0.1 0.2 -3.1\n"
      "EDGE_SE2 0 1 0.123456789012345 -2 3.0999  4 1 0.5 9 0.25 16\n";
  const auto g = ReadG2o(Write("in.g2o", text));
  const std::string path = Path("out.g2o");
  WriteG2o(g, path);
  const auto r = ReadG2o(path);
  ASSERT_EQ(r.NumFactors(), 1u);
  EXPECT_TRUE(r.IsPlanar());
  EXPECT_NEAR(r.Estimate(1).Yaw(), -3.1, 1e-15);
  EXPECT_EQ(r.factors()[0].T_from_to.t, g.factors()[0].T_from_to.t);
  EXPECT_NEAR(r.factors()[0].T_from_to.Yaw(), 3.0999, 1e-15);
  EXPECT_EQ(r.factors()[0].information, g.factors()[0].information);
  std::ifstream in(path);
  std::string tag;
  in >> tag;
  EXPECT_EQ(tag, "VERTEX_SE2");
}

TEST_F(GraphIoTest, WriteUsesIdentityForVariablesWithoutEstimate) {
  const auto g = ReadG2o(Write("in.g2o", Edge3(0, 1)));
  const std::string path = Path("out.g2o");
  WriteG2o(g, path);
  const auto r = ReadG2o(path);
  ASSERT_TRUE(r.AllHaveEstimates());
  EXPECT_TRUE(r.Estimate(1).Matrix().isIdentity());
}

TEST_F(GraphIoTest, WriteGtsamSymbolsKeepsRobots) {
  PoseGraph g;
  RelativePoseFactor f;
  f.from = Key::Pose(0, 4);
  f.to = Key::Pose(2, 4);
  g.AddFactor(f);
  const std::string path = Path("out.g2o");
  WriteG2o(g, path, G2oKeyFormat::kGtsamSymbol);
  const auto r = ReadG2o(path);
  EXPECT_EQ(r.KeyAt(0), Key::Pose(0, 4));
  EXPECT_EQ(r.KeyAt(1), Key::Pose(2, 4));
}

TEST_F(GraphIoTest, WritePlainIdsRejectsCollidingRobots) {
  PoseGraph g;
  g.AddVariable(Key::Pose(0, 4));
  g.AddVariable(Key::Pose(1, 4));
  EXPECT_THROW(WriteG2o(g, Path("out.g2o"), G2oKeyFormat::kPlain), ValueError);
}

TEST_F(GraphIoTest, WriteToMissingFolderThrowsIoError) {
  EXPECT_THROW(WriteG2o(PoseGraph(), Path("no/such/dir/out.g2o")), IoError);
}

// Two per-robot files sharing one inter-robot edge (b0 -> a1 written by both).
class G2oFolderTest : public GraphIoTest {
 protected:
  void WriteTwoRobots() {
    const std::string a0 = "6989586621679009792", a1 = "6989586621679009793";
    const std::string b0 = "7061644215716937728", b1 = "7061644215716937729";
    const std::string info = " 1 0 0 1 0 1\n";
    const std::string inter = "EDGE_SE2 " + b0 + " " + a1 + " 1 0 0" + info;
    Write("0.g2o", "VERTEX_SE2 " + a0 + " 0 0 0\nVERTEX_SE2 " + a1 + " 1 0 0\n" + "EDGE_SE2 " + a0 +
                       " " + a1 + " 1 0 0" + info + "EDGE_SE2 " + a0 + " " + a1 + " 1 0 0" + info +
                       inter);
    Write("1.g2o", "VERTEX_SE2 " + b0 + " 5 0 0\nVERTEX_SE2 " + b1 + " 6 0 0\n" + "VERTEX_SE2 " +
                       a1 + " 99 0 0\n" + "EDGE_SE2 " + b0 + " " + b1 + " 1 0 0" + info + inter);
    Write("fullGraph.g2o", "not read");
    Write("notes.txt", "not read");
  }
};

TEST_F(G2oFolderTest, InterRobotEdgesAreKeptOnce) {
  WriteTwoRobots();
  const auto g = ReadG2oFolder(dir_.string());
  EXPECT_EQ(g.NumFactors(), 4u);  // a0-a1 twice (a genuine repeat), b0-b1, b0-a1 once
  EXPECT_EQ(g.NumInterRobotFactors(), 1u);
  EXPECT_EQ(g.RobotIds(), (std::vector<uint32_t>{0, 1}));
}

TEST_F(G2oFolderTest, FirstEstimateOfASharedVertexWins) {
  WriteTwoRobots();
  const auto g = ReadG2oFolder(dir_.string());
  ASSERT_EQ(g.NumVariables(), 4u);
  EXPECT_TRUE(g.AllHaveEstimates());
  EXPECT_EQ(g.Estimate(g.IndexOf(Key::Pose(0, 1))).t.x(), 1.0);
}

TEST_F(G2oFolderTest, EmptyFolderThrowsIoError) {
  Write("fullGraph.g2o", Edge3(0, 1));
  EXPECT_THROW(ReadG2oFolder(dir_.string()), IoError);
  EXPECT_THROW(ReadG2oFolder(Path("absent")), IoError);
}

TEST_F(G2oFolderTest, PlainIdsBelongToTheFilesRobot) {
  Write("0.g2o", Edge3(0, 1));
  Write("1.g2o", Edge3(0, 1));
  const auto g = ReadG2oFolder(dir_.string());
  EXPECT_EQ(g.RobotIds(), (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(g.NumFactors(), 2u);
}

class KimeraTest : public GraphIoTest {
 protected:
  void WriteTwoRobots() {
    const std::string inter = "0,1,1,0,0,0,0,1,2,0,0,500,20,0,0.5\n";
    Write("robot0/measurements.csv", std::string(kKimeraHeader) +
                                         "0,0,0,1,0,0,0.7071067811865476,0.7071067811865476,1,2,"
                                         "3,10000,100,1,1\n" +
                                         "0,0,0,1,0,0,0,1,1,0,0,10000,100,1,1\n" + inter);
    Write("robot1/measurements.csv",
          std::string(kKimeraHeader) + "1,0,1,1,0,0,0,1,1,0,0,10000,100,1,1\n" + inter);
  }
};

TEST_F(KimeraTest, InterRobotRowsAreKeptOnceAndRepeatsKept) {
  WriteTwoRobots();
  const auto g = ReadKimeraMultiFolder(dir_.string());
  EXPECT_EQ(g.NumFactors(), 4u);
  EXPECT_EQ(g.NumInterRobotFactors(), 1u);
  EXPECT_EQ(g.NumVariables(), 4u);
  EXPECT_EQ(g.KeyAt(2), Key::Pose(1, 0));  // sorted by key: robots in contiguous blocks
}

TEST_F(KimeraTest, WeightsAreExactlyKappaAndTau) {
  WriteTwoRobots();
  const auto g = ReadKimeraMultiFolder(dir_.string());
  const auto& f = g.factors()[0];
  EXPECT_EQ(f.kappa, 10000.0);
  EXPECT_EQ(f.tau, 100.0);
  const Vector6 diag = (Vector6() << 100, 100, 100, 20000, 20000, 20000).finished();
  EXPECT_EQ(f.information, Matrix6(diag.asDiagonal()));
  RelativePoseFactor recomputed = f;
  recomputed.ComputeIsotropicWeights();
  EXPECT_NEAR(recomputed.kappa, 10000.0, 1e-9);
  EXPECT_NEAR(recomputed.tau, 100.0, 1e-11);
  EXPECT_EQ(g.factors()[2].kappa, 500.0);
  EXPECT_EQ(g.factors()[2].tau, 20.0);
}

TEST_F(KimeraTest, MeasurementUsesCsvColumnOrder) {
  WriteTwoRobots();
  const auto g = ReadKimeraMultiFolder(dir_.string());
  const auto& f = g.factors()[0];
  EXPECT_EQ(f.T_from_to.t, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(f.T_from_to.Yaw(), M_PI / 2, 1e-12);
  EXPECT_FALSE(g.HasEstimate(0));
}

TEST_F(KimeraTest, MissingHeaderIsRejected) {
  const std::string path = Write("robot0/measurements.csv", "0,0,0,1,0,0,0,1,1,0,0,1,1,1,1\n");
  try {
    ReadKimeraMultiFolder(dir_.string());
    FAIL() << "no ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("expected the header line"), std::string::npos);
  }
}

TEST_F(KimeraTest, ShortRowIsRejected) {
  const std::string path =
      Write("robot0/measurements.csv", std::string(kKimeraHeader) + "0,0,0,1,0,0,0,1\n");
  try {
    ReadKimeraMultiFolder(dir_.string());
    FAIL() << "no ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":2: expected 15 columns, got 8");
  }
}

TEST_F(KimeraTest, NonPositiveKappaIsRejected) {
  const std::string path = Write("robot0/measurements.csv",
                                 std::string(kKimeraHeader) + "0,0,0,1,0,0,0,1,1,0,0,0,1,1,1\n");
  try {
    ReadKimeraMultiFolder(dir_.string());
    FAIL() << "no ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":2: kappa and tau must be positive");
  }
}

TEST_F(KimeraTest, BadValueNamesTheColumn) {
  const std::string path = Write("robot0/measurements.csv",
                                 std::string(kKimeraHeader) + "0,0,0,1,0,0,0,1,x,0,0,1,1,1,1\n");
  try {
    ReadKimeraMultiFolder(dir_.string());
    FAIL() << "no ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":2: bad value 'x' in column tx");
  }
}

TEST_F(KimeraTest, FolderWithoutRobotsThrowsIoError) {
  EXPECT_THROW(ReadKimeraMultiFolder(dir_.string()), IoError);
}

TEST_F(GraphIoTest, LoadGraphDispatchesOnLayout) {
  const std::string file = Write("single/g.g2o", Edge3(0, 1));
  Write("folder/0.g2o", Edge3(0, 1));
  Write("folder/1.g2o", Edge3(0, 1) + Edge3(1, 2));
  Write("kimera/robot0/measurements.csv",
        std::string(kKimeraHeader) + "0,0,0,1,0,0,0,1,1,0,0,1,1,1,1\n");
  EXPECT_EQ(LoadGraph(file).NumFactors(), 1u);
  EXPECT_EQ(LoadGraph(Path("folder")).NumFactors(), 3u);
  EXPECT_EQ(LoadGraph(Path("kimera")).NumFactors(), 1u);
}

TEST_F(GraphIoTest, LoadGraphRejectsAnEmptyGraph) {
  for (const std::string& text : {std::string(""), std::string("# a comment only\n")}) {
    const std::string file = Write("empty.g2o", text);
    try {
      LoadGraph(file);
      ADD_FAILURE() << "an empty graph was accepted";
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("empty graph"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("empty.g2o"), std::string::npos) << e.what();
    }
  }
}

TEST_F(GraphIoTest, LoadGraphRejectsUnknownLayouts) {
  Write("other/readme.txt", "");
  EXPECT_THROW(LoadGraph(Path("other")), IoError);
  EXPECT_THROW(LoadGraph(Path("absent")), IoError);
}

TEST_F(GraphIoTest, SplitIntoRobotsMakesContiguousBlocks) {
  PoseGraph g;
  for (int i = 9; i >= 0; --i) g.AddVariable(Key::Pose(0, i), Pose3::FromPlanar(i, 0, 0));
  for (int i = 0; i < 9; ++i) {
    RelativePoseFactor f;
    f.from = Key::Pose(0, i);
    f.to = Key::Pose(0, i + 1);
    g.AddFactor(f);
  }
  const auto s = SplitIntoRobots(g, 3);
  ASSERT_EQ(s.NumVariables(), 10u);
  const uint32_t robot_of[10] = {0, 0, 0, 0, 1, 1, 1, 2, 2, 2};  // sizes 4, 3, 3
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(s.KeyAt(i), Key::Pose(robot_of[i], i));
    EXPECT_EQ(s.Estimate(i).t.x(), static_cast<double>(i));
  }
  ASSERT_EQ(s.NumFactors(), 9u);
  EXPECT_EQ(s.factors()[3].from, Key::Pose(0, 3));
  EXPECT_EQ(s.factors()[3].to, Key::Pose(1, 4));
  EXPECT_EQ(s.NumInterRobotFactors(), 2u);
}

TEST_F(GraphIoTest, SplitIntoRobotsRejectsBadCounts) {
  PoseGraph g;
  g.AddVariable(Key::Pose(0, 0));
  EXPECT_THROW(SplitIntoRobots(g, 0), ValueError);
  EXPECT_THROW(SplitIntoRobots(g, 2), ValueError);
}

// Loads a dataset and reports how long it took.
PoseGraph TimedLoad(const std::string& relative) {
  const auto start = std::chrono::steady_clock::now();
  PoseGraph g = LoadGraph(DataPath(relative));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::cout << relative << ": " << ms << " ms\n";
  return g;
}

TEST(GraphIoDataTest, Sphere2500) {
  RENDEZVOUS_REQUIRE_DATA("pose_graphs/sphere2500.g2o");
  const auto g = TimedLoad("pose_graphs/sphere2500.g2o");
  EXPECT_EQ(g.NumVariables(), 2500u);
  EXPECT_EQ(g.NumFactors(), 4949u);
  EXPECT_TRUE(g.AllHaveEstimates());
  EXPECT_FALSE(g.IsPlanar());
}

TEST(GraphIoDataTest, Cubicle) {
  RENDEZVOUS_REQUIRE_DATA("pose_graphs/cubicle.g2o");
  const auto g = TimedLoad("pose_graphs/cubicle.g2o");
  EXPECT_EQ(g.NumVariables(), 5750u);
  EXPECT_EQ(g.NumFactors(), 16869u);
}

TEST(GraphIoDataTest, CsailHasNoVertices) {
  RENDEZVOUS_REQUIRE_DATA("pose_graphs/CSAIL.g2o");
  const auto g = TimedLoad("pose_graphs/CSAIL.g2o");
  EXPECT_EQ(g.NumVariables(), 1045u);
  EXPECT_EQ(g.NumFactors(), 1172u);
  EXPECT_TRUE(g.IsPlanar());
  EXPECT_FALSE(g.HasEstimate(0));
}

TEST(GraphIoDataTest, AllBenchmarksMatchTheReadmeCounts) {
  const struct {
    const char* name;
    size_t poses, edges;
  } kFiles[] = {
      {"tinyGrid3D", 9, 11},     {"smallGrid3D", 125, 297},      {"sphere2500", 2500, 4949},
      {"torus3D", 5000, 9048},   {"parking-garage", 1661, 6275}, {"cubicle", 5750, 16869},
      {"CSAIL", 1045, 1172},     {"intel", 1728, 2512},          {"MIT", 808, 827},
      {"manhattan", 3500, 5453}, {"kitti_00", 4541, 4677},       {"city10000", 10000, 20687}};
  RENDEZVOUS_REQUIRE_DATA("pose_graphs");
  for (const auto& file : kFiles) {
    const auto g = ReadG2o(DataPath(std::string("pose_graphs/") + file.name + ".g2o"));
    EXPECT_EQ(g.NumVariables(), file.poses) << file.name;
    EXPECT_EQ(g.NumFactors(), file.edges) << file.name;
  }
}

TEST(GraphIoDataTest, DistributedMapperTwoRobotsCountsInterRobotEdgesOnce) {
  RENDEZVOUS_REQUIRE_DATA("multi_robot/distributed_mapper/example_2robots");
  const auto g = TimedLoad("multi_robot/distributed_mapper/example_2robots");
  EXPECT_EQ(g.NumVariables(), 16u);
  EXPECT_TRUE(g.AllHaveEstimates());
  EXPECT_EQ(g.NumFactors(), 28u);  // 16 + 16 lines, 4 inter-robot edges in both files
  EXPECT_EQ(g.NumInterRobotFactors(), 4u);
  EXPECT_EQ(g.RobotIds(), (std::vector<uint32_t>{0, 1}));
}

TEST(GraphIoDataTest, BlocksWorldFolderMatchesFullGraph) {
  RENDEZVOUS_REQUIRE_DATA("multi_robot/distributed_mapper/blocks_world/2robots");
  const std::string dir = DataPath("multi_robot/distributed_mapper/blocks_world/2robots");
  const auto team = ReadG2oFolder(dir);
  const auto full = ReadG2o(dir + "/fullGraph.g2o");
  EXPECT_EQ(team.NumVariables(), full.NumVariables());
  EXPECT_EQ(team.NumFactors(), full.NumFactors());
}

TEST(GraphIoDataTest, KimeraMultiOutdoor) {
  RENDEZVOUS_REQUIRE_DATA("multi_robot/kimera_multi/outdoor");
  const auto g = TimedLoad("multi_robot/kimera_multi/outdoor");
  EXPECT_EQ(g.RobotIds(), (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  // 1301 rows; 109 inter-robot rows are the second copy of one in another robot's file (one
  // pair differs only in the unused robust weight column, 3.35234e-05 vs 3.35235e-05).
  EXPECT_EQ(g.NumFactors(), 1192u);
  EXPECT_EQ(g.NumInterRobotFactors(), 109u);
  EXPECT_EQ(g.NumVariables(), 1076u);
}

}  // namespace
}  // namespace rendezvous
