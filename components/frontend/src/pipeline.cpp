#include "rendezvous/frontend/pipeline.h"

#include <chrono>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::frontend {

std::vector<Pose3> OdometryRun::Poses() const {
  std::vector<Pose3> poses;
  for (const FrameResult& f : frames) poses.push_back(f.T_world_this);
  return poses;
}

OdometryRun RunOdometry(const DatasetPlayer& player, const VoParams& params,
                        const Pose3& T_world_first) {
  VisualOdometry vo(params, player.params().camera, T_world_first);
  OdometryRun run;
  double track_ms = 0.0, total_ms = 0.0;
  for (std::size_t i = 0; i < player.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    const GrayImage gray = player.LoadGray(i);
    const DepthImage depth = player.LoadDepth(i);
    FrameResult r = vo.Track(gray, depth, player.frame(i).stamp);
    total_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    track_ms += r.time_ms;
    run.num_keyframes += r.is_keyframe ? 1 : 0;
    run.num_lost += r.status == TrackingStatus::kLost ? 1 : 0;
    run.frames.push_back(std::move(r));
  }
  run.links = vo.links();
  if (!run.frames.empty()) {
    run.track_ms_mean = track_ms / static_cast<double>(run.frames.size());
    run.total_ms_mean = total_ms / static_cast<double>(run.frames.size());
  }
  return run;
}

CentroidLandmarkMap MapObjects(const DatasetPlayer& player,
                               const std::vector<Pose3>& T_world_cameras,
                               const BoxPointsParams& box_params,
                               const CentroidLandmarkParams& landmark_params) {
  if (T_world_cameras.size() != player.size()) {
    throw ValueError("MapObjects: T_world_cameras has " + std::to_string(T_world_cameras.size()) +
                     " poses for " + std::to_string(player.size()) + " frames");
  }
  CentroidLandmarkMap map(landmark_params);
  for (std::size_t i = 0; i < player.size(); ++i) {
    const Frame& f = player.frame(i);
    if (f.detections.empty()) continue;
    const DepthImage depth = player.LoadDepth(i);
    for (const Detection& d : f.detections) {
      const auto obs = ObserveObject(depth, player.params().camera, d, box_params);
      if (obs) map.Add(i, T_world_cameras[i], *obs);
    }
  }
  return map;
}

}  // namespace rendezvous::frontend
