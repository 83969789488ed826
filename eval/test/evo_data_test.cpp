// Metrics on the evo test data (shared/data/trajectories), against independent references.
//
// Reference values come from eval/test/evo_reference.py (pure Python, run as
// `python3 eval/test/evo_reference.py ../shared/data`): its own file parsing, associate.py's
// matching, and Horn's quaternion method (JOSA A 1987, Jacobi eigen-solver) instead of
// Umeyama's SVD, so agreement to 1e-9 checks the alignment, not just the arithmetic.
// For fr2_desk SE(3) there is also evo's own output: the evo_ape example printout its author
// posted in MichaelGrupp/evo issue #8 (files not named there; -a, evo's default max_diff
// 0.01 s) equals our statistics in all five values to the 6 printed decimals.
#include <gtest/gtest.h>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/interfaces/trajectory_io.h"
#include "rendezvous/test_support/data.h"

namespace rendezvous::eval {
namespace {

constexpr double kTol = 1e-9;  // m or degrees; the two implementations differ by ~1e-15
const std::string kEvo = "trajectories/evo_test_data/";

Trajectory Tum(const std::string& name) { return ReadTum(DataPath(kEvo + name)); }

AteParams EvoAteParams(TrajectoryAlignment alignment) {
  AteParams params;
  params.alignment = alignment;
  return params;
}

TEST(EvoData, ReadsEveryFormatWithTheExpectedPoseCounts) {
  RENDEZVOUS_REQUIRE_DATA(kEvo);
  RENDEZVOUS_REQUIRE_DATA("trajectories/kitti_odometry/poses/00.txt");
  EXPECT_EQ(Tum("fr2_desk_groundtruth.txt").size(), 20957u);
  EXPECT_EQ(Tum("fr2_desk_ORB.txt").size(), 2893u);
  EXPECT_EQ(Tum("freiburg1_xyz-rgbdslam.txt").size(), 788u);
  EXPECT_EQ(ReadEurocCsv(DataPath(kEvo + "V102_groundtruth.csv")).size(), 16702u);
  const Trajectory kitti =
      ReadKitti(DataPath(kEvo + "KITTI_00_ORB.txt"), DataPath(kEvo + "KITTI_00_gt_times.txt"));
  ASSERT_EQ(kitti.size(), 4541u);
  EXPECT_DOUBLE_EQ(kitti.back().stamp, 470.5816);
}

TEST(EvoData, ReadsG2oVerticesWithGtsamSymbolIdsInIdOrder) {
  RENDEZVOUS_REQUIRE_DATA("multi_robot/kimera_rpgo/robot_a.g2o");
  const Trajectory t = ReadG2oVertices(DataPath("multi_robot/kimera_rpgo/robot_a.g2o"));
  ASSERT_EQ(t.size(), 50u);
  EXPECT_EQ(t[1].stamp, 1.0);
  EXPECT_EQ(t[1].pose.t, Eigen::Vector3d(0.92635, 0.0182106, 0.397159));  // id 'a' << 56 | 1
}

TEST(EvoData, Fr2DeskOrbSe3AteMatchesEvoAndPython) {
  RENDEZVOUS_REQUIRE_DATA(kEvo);
  const AteResult ate = ComputeAte(Tum("fr2_desk_groundtruth.txt"), Tum("fr2_desk_ORB.txt"));
  EXPECT_EQ(ate.pairs.size(), 2174u);
  EXPECT_NEAR(ate.translation.rmse, 0.008118977562045795, kTol);
  EXPECT_NEAR(ate.translation.mean, 0.007491776870216995, kTol);
  EXPECT_NEAR(ate.translation.median, 0.007414629829318179, kTol);
  EXPECT_NEAR(ate.translation.std, 0.0031290695070395175, kTol);
  EXPECT_NEAR(ate.translation.max, 0.024299593694385745, kTol);
  // evo's printout: rmse 0.008119, mean 0.007492, median 0.007415, std 0.003129, max 0.024300.
  EXPECT_NEAR(ate.translation.rmse, 0.008119, 5e-7);
  EXPECT_NEAR(ate.translation.max, 0.024300, 5e-7);
}

TEST(EvoData, Fr2DeskOrbSim3AteMatchesPython) {
  RENDEZVOUS_REQUIRE_DATA(kEvo);
  const AteResult ate = ComputeAte(Tum("fr2_desk_groundtruth.txt"), Tum("fr2_desk_ORB.txt"),
                                   EvoAteParams(TrajectoryAlignment::kSim3));
  EXPECT_NEAR(ate.translation.rmse, 0.006123163030157362, kTol);
  EXPECT_NEAR(ate.S_ref_est.s, 0.9969698308032575, kTol);
}

TEST(EvoData, Fr1XyzRgbdslamSe3AteMatchesPython) {
  RENDEZVOUS_REQUIRE_DATA(kEvo);
  const AteResult ate =
      ComputeAte(Tum("freiburg1_xyz-groundtruth.txt"), Tum("freiburg1_xyz-rgbdslam.txt"));
  EXPECT_EQ(ate.pairs.size(), 785u);
  EXPECT_NEAR(ate.translation.rmse, 0.01347008884973367, kTol);
  EXPECT_NEAR(ate.translation.median, 0.011183186775060796, kTol);
}

TEST(EvoData, Fr1XyzMonocularSim3AteMatchesPython) {
  RENDEZVOUS_REQUIRE_DATA(kEvo);
  const AteResult ate =
      ComputeAte(Tum("freiburg1_xyz-groundtruth.txt"), Tum("freiburg1_xyz-ORB_kf_mono.txt"),
                 EvoAteParams(TrajectoryAlignment::kSim3));
  EXPECT_EQ(ate.pairs.size(), 32u);
  EXPECT_NEAR(ate.translation.rmse, 0.009754581898685114, kTol);
  EXPECT_NEAR(ate.S_ref_est.s, 1.105622363737034, kTol);
}

TEST(EvoData, EurocV102Se3AteMatchesPython) {
  RENDEZVOUS_REQUIRE_DATA(kEvo);
  const AteResult ate =
      ComputeAte(ReadEurocCsv(DataPath(kEvo + "V102_groundtruth.csv")), Tum("V102.txt"));
  EXPECT_EQ(ate.pairs.size(), 798u);
  EXPECT_NEAR(ate.translation.rmse, 0.09173094036265877, kTol);
  EXPECT_NEAR(ate.translation.max, 0.2558202070931965, kTol);
}

TEST(EvoData, Kitti00OrbSe3AteMatchesPython) {
  RENDEZVOUS_REQUIRE_DATA(kEvo);
  RENDEZVOUS_REQUIRE_DATA("trajectories/kitti_odometry/poses/00.txt");
  const std::string times = DataPath(kEvo + "KITTI_00_gt_times.txt");
  const AteResult ate =
      ComputeAte(ReadKitti(DataPath("trajectories/kitti_odometry/poses/00.txt"), times),
                 ReadKitti(DataPath(kEvo + "KITTI_00_ORB.txt"), times));
  EXPECT_EQ(ate.pairs.size(), 4541u);
  EXPECT_NEAR(ate.translation.rmse, 1.303449714564965, kTol);
  EXPECT_NEAR(ate.translation.max, 3.587949120678871, kTol);
}

TEST(EvoData, Fr1XyzRgbdslamRpeMatchesPython) {
  RENDEZVOUS_REQUIRE_DATA(kEvo);
  const RpeResult rpe =
      ComputeRpe(Tum("freiburg1_xyz-groundtruth.txt"), Tum("freiburg1_xyz-rgbdslam.txt"));
  EXPECT_EQ(rpe.translation.count, 784u);
  EXPECT_NEAR(rpe.translation.rmse, 0.0057643708489283066, kTol);
  EXPECT_NEAR(rpe.rotation_deg.rmse, 0.3536131610447982, kTol);
  EXPECT_NEAR(rpe.rotation_deg.max, 1.6332960623334625, kTol);
}

TEST(EvoData, Fr2DeskOrbRpeOverTenFramesMatchesPython) {
  RENDEZVOUS_REQUIRE_DATA(kEvo);
  RpeParams params;
  params.delta = 10;
  const RpeResult rpe =
      ComputeRpe(Tum("fr2_desk_groundtruth.txt"), Tum("fr2_desk_ORB.txt"), params);
  EXPECT_EQ(rpe.translation.count, 2164u);
  EXPECT_NEAR(rpe.translation.rmse, 0.005841796673881319, kTol);
  EXPECT_NEAR(rpe.rotation_deg.rmse, 0.3959017702274061, kTol);
}

}  // namespace
}  // namespace rendezvous::eval
