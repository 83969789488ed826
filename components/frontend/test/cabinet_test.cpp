// The front-end on TUM fr3/cabinet (58 keyframes): VO accuracy against the ground truth and the
// cabinet as one object landmark.
#include <gtest/gtest.h>

#include <iostream>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/frontend/pipeline.h"
#include "rendezvous/test_support/data.h"

namespace rendezvous::frontend {
namespace {

// Thresholds from the measured values with the default params (ATE RMSE 0.13 m, cabinet
// landmark 0.24 m from the one mapped with ground-truth poses), with margin: fr3/cabinet
// is textureless, and the ICP fallback drifts on the fast last keyframes.
constexpr double kMaxAteRmseM = 0.25;
constexpr double kMaxCabinetErrorM = 0.35;

Trajectory ToTrajectory(const DatasetPlayer& player, const std::vector<Pose3>& poses) {
  Trajectory t;
  for (std::size_t i = 0; i < poses.size(); ++i) t.push_back({player.frame(i).stamp, poses[i]});
  return t;
}

TEST(Fr3Cabinet, OdometryAteIsBelowThreshold) {
  RENDEZVOUS_REQUIRE_DATA("rgbd/tum_fr3_cabinet");
  const auto player = DatasetPlayer::Open(DataPath("rgbd/tum_fr3_cabinet"));
  ASSERT_TRUE(player.HasGroundTruth());
  const OdometryRun run = RunOdometry(player, VoParams(), *player.frame(0).T_world_camera);
  std::vector<Pose3> truth;
  for (const Frame& f : player.frames()) truth.push_back(*f.T_world_camera);
  const auto ate = eval::ComputeAte(ToTrajectory(player, truth), ToTrajectory(player, run.Poses()));
  const auto rpe = eval::ComputeRpe(ToTrajectory(player, truth), ToTrajectory(player, run.Poses()));
  std::cout << "fr3/cabinet VO: ATE RMSE " << ate.translation.rmse << " m (max "
            << ate.translation.max << "), RPE " << rpe.translation.rmse << " m / "
            << rpe.rotation_deg.rmse << " deg per keyframe, " << run.num_keyframes << " keyframes, "
            << run.num_lost << " lost, " << run.track_ms_mean << " ms per frame" << std::endl;
  EXPECT_LT(ate.translation.rmse, kMaxAteRmseM);
  EXPECT_EQ(run.num_lost, 0u);
  for (const FrameResult& f : run.frames) {
    EXPECT_TRUE(f.information.allFinite()) << f.frame_index;
  }

  // The cabinet: one landmark, near the one mapped with the ground-truth poses.
  const auto vo_map = MapObjects(player, run.Poses());
  const auto gt_map = MapObjects(player, truth);
  const auto vo_confirmed = vo_map.Confirmed();
  const auto gt_confirmed = gt_map.Confirmed();
  ASSERT_EQ(vo_confirmed.size(), 1u);
  ASSERT_EQ(gt_confirmed.size(), 1u);
  const CentroidLandmark& vo_cabinet = vo_confirmed[0];
  const CentroidLandmark& gt_cabinet = gt_confirmed[0];
  const double error = (vo_cabinet.position_world - gt_cabinet.position_world).norm();
  std::cout << "cabinet: " << vo_cabinet.frames.size() << " observations, VO "
            << vo_cabinet.position_world.transpose() << ", ground-truth poses "
            << gt_cabinet.position_world.transpose() << ", error " << error << " m, extent "
            << gt_cabinet.extent_world_m.transpose() << " m\n";
  EXPECT_EQ(vo_cabinet.class_name, "cabinet");
  EXPECT_GE(vo_cabinet.frames.size(), 45u);
  EXPECT_LT(error, kMaxCabinetErrorM);
}

}  // namespace
}  // namespace rendezvous::frontend
