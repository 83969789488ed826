// The simulator's front-end as a component: plays one robot of the object world on the lockstep
// clock (rt/rendezvous/clock, sense phase) and publishes, on the robot's domain, what a real
// front-end would: its camera (intrinsics and T_robot_camera) at the first tick and again at
// every tick with keyframes; per keyframe its depth cloud, its object detections, then the
// keyframe (odometry and the dead-reckoned pose), each keyframe at the first tick at or after
// its time. Never ground truth.
#pragma once

#include <memory>
#include <string>

#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/simulator/object_world.h"

namespace rendezvous::simulator {

// Topics written, all keyed by the robot id (rendezvous/dds/topics.h): dds::kCameraInfoTopic
// (CameraInfo_), dds::kPointCloudTopic (PointCloud_), dds::kDetectionsTopic (ObjectDetection_),
// dds::kKeyframesTopic (Keyframe_).

/// The `sim_frontend` YAML section.
struct SimFrontendParams {
  ObjectWorldParams world;  ///< `simulator` section, with `seed` and `robots` applied
  int expect_readers = 1;   ///< readers of each stream (the mapper) to match before starting

  bool IsValid(std::string* why) const;
  /// Reads simulator, seed, robots (overrides of the world's) and expect_readers. Throws
  /// ConfigError naming the field.
  static SimFrontendParams FromParams(const ParamNode& node);
};

}  // namespace rendezvous::simulator
