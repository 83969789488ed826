// Team trajectories as files: per-robot TUM read back by eval's reader, team g2o by interfaces'.
#include "rendezvous/map_export/trajectory_export.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/trajectory_io.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous::map_export {
namespace {

namespace fs = std::filesystem;

class TrajectoryExportTest : public TempDirTest {};

Pose3 PoseOf(uint32_t robot, uint64_t index) {
  return se3::Exp(
      (Vector6() << robot + 0.1 * index, -0.5 * index, 1.0 / 3, 0.2 * index, -0.1, 0.3 * robot)
          .finished());
}

// Two robots, poses added out of order, an object landmark with a pose-object factor, and one
// pose without an estimate.
PoseGraph TeamEstimateGraph() {
  PoseGraph g;
  for (uint64_t i : {2, 0, 1}) g.AddVariable(Key::Pose(0, i), PoseOf(0, i));
  for (uint64_t i : {0, 1}) g.AddVariable(Key::Pose(3, i), PoseOf(3, i));
  g.AddVariable(Key::Pose(3, 2));  // not estimated yet
  g.AddVariable(Key::Object(0, 0), PoseOf(9, 9));
  auto factor = [&](const Key& a, const Key& b) {
    RelativePoseFactor f;
    f.from = a;
    f.to = b;
    f.T_from_to = PoseOf(0, 1);
    f.ComputeIsotropicWeights();
    g.AddFactor(f);
  };
  factor(Key::Pose(0, 0), Key::Pose(0, 1));
  factor(Key::Pose(0, 1), Key::Pose(3, 0));
  factor(Key::Pose(3, 0), Key::Object(0, 0));
  return g;
}

TEST_F(TrajectoryExportTest, TeamTumFilesReadBackWithEvalsReader) {
  const PoseGraph g = TeamEstimateGraph();
  const auto paths = WriteTeamTum(g, dir_.string(), [](const Key& k) { return 10.0 + k.index; });
  ASSERT_EQ(paths, (std::vector<std::string>{Path("robot0.tum"), Path("robot3.tum")}));

  const Trajectory robot0 = ReadTum(paths[0]);
  ASSERT_EQ(robot0.size(), 3u);
  for (uint64_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(robot0[i].stamp, 10.0 + i);
    EXPECT_LT((robot0[i].pose.t - PoseOf(0, i).t).norm(), 1e-15);
    EXPECT_LT((robot0[i].pose.R - PoseOf(0, i).R).cwiseAbs().maxCoeff(), 1e-14);
  }
  EXPECT_EQ(ReadTum(paths[1]).size(), 2u);  // the pose without an estimate is left out
}

TEST_F(TrajectoryExportTest, TumStampsDefaultToThePoseIndex) {
  EXPECT_EQ(WriteRobotTum(TeamEstimateGraph(), 0, Path("r0.tum")), 3u);
  const Trajectory t = ReadTum(Path("r0.tum"));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[2].stamp, 2.0);
}

TEST_F(TrajectoryExportTest, TeamG2oKeepsPosesAndPoseFactorsOnly) {
  WriteTeamG2o(TeamEstimateGraph(), Path("team.g2o"));
  const PoseGraph back = ReadG2o(Path("team.g2o"));
  EXPECT_EQ(back.NumVariables(), 6u);
  EXPECT_EQ(back.NumFactors(), 2u);
  EXPECT_EQ(back.NumInterRobotFactors(), 1u);
  ASSERT_TRUE(back.HasVariable(Key::Pose(3, 1)));
  const Pose3& p = back.Estimate(back.IndexOf(Key::Pose(3, 1)));
  EXPECT_LT((p.t - PoseOf(3, 1).t).norm(), 1e-12);
  EXPECT_EQ(back.RobotIds(), (std::vector<uint32_t>{0, 3}));
}

TEST_F(TrajectoryExportTest, UnwritablePathsThrowIoErrorNamingThem) {
  const std::string tum = Path("no/dir/robot0.tum");
  try {
    WriteRobotTum(TeamEstimateGraph(), 0, tum);
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(tum), std::string::npos) << e.what();
  }
  const std::string g2o = Path("no/dir/team.g2o");
  try {
    WriteTeamG2o(TeamEstimateGraph(), g2o);
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(g2o), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rendezvous::map_export
