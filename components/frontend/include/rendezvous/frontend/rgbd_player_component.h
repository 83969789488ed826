// The RGB-D player as a component (`rgbd_player`): plays one robot's share of a recorded RGB-D
// sequence (RgbdPlayer) on the lockstep clock (rt/rendezvous/clock, sense phase) and publishes,
// on the robot's domain, what sim_frontend publishes for the simulator: the camera at the first
// tick and at every tick with keyframes; per keyframe its organised depth cloud, its detections
// (when the dataset has a box file for the frame), then the keyframe with the visual
// odometry's pose and motion. Ground truth is never published.
#pragma once

#include "rendezvous/dds/topics.h"
#include "rendezvous/frontend/rgbd_player.h"
#include "rendezvous/interfaces/component.h"

namespace rendezvous::frontend {

// Topics written, all keyed by the robot id (rendezvous/dds/topics.h): dds::kCameraInfoTopic
// (CameraInfo_), dds::kPointCloudTopic (PointCloud_: the stride grid, row-major, NaN where
// there is no depth), dds::kDetectionsTopic (ObjectDetection_: box, score, class, centroid of
// the box's depth points), dds::kKeyframesTopic (Keyframe_). Params: RgbdPlayerParams (the
// `rgbd_player` section). A missing or corrupt image stops the component with an error naming
// the file (the container exits 1).

}  // namespace rendezvous::frontend
