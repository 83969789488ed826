// The front-end over a whole dataset: odometry for every frame, then object landmarks from the
// frames' detections at given camera poses (the odometry's or the ground truth's).
#pragma once

#include <cstddef>
#include <vector>

#include "rendezvous/frontend/backprojection.h"
#include "rendezvous/frontend/centroid_landmarks.h"
#include "rendezvous/frontend/dataset_player.h"
#include "rendezvous/frontend/visual_odometry.h"

namespace rendezvous::frontend {

struct OdometryRun {
  std::vector<FrameResult> frames;  ///< one per dataset frame, in order
  std::vector<KeyframeLink> links;  ///< between consecutive keyframes
  std::size_t num_keyframes = 0;
  std::size_t num_lost = 0;
  double track_ms_mean = 0.0;  ///< VisualOdometry::Track only
  double total_ms_mean = 0.0;  ///< with image loading

  /// T_world_this of every frame.
  std::vector<Pose3> Poses() const;
};

/// Tracks every frame of the dataset. T_world_first is the pose of frame 0 (identity, or the
/// ground truth of frame 0 to express the estimate in the ground truth's world frame). Throws
/// IoError naming an image that cannot be read, ConfigError for invalid params.
OdometryRun RunOdometry(const DatasetPlayer& player, const VoParams& params,
                        const Pose3& T_world_first = Pose3());

/// Object landmarks from every frame's detections, with T_world_cameras[i] the pose of frame i
/// (size must equal the dataset's, else ValueError). Detections without enough depth points are
/// skipped.
CentroidLandmarkMap MapObjects(const DatasetPlayer& player,
                               const std::vector<Pose3>& T_world_cameras,
                               const BoxPointsParams& box_params = {},
                               const CentroidLandmarkParams& landmark_params = {});

}  // namespace rendezvous::frontend
