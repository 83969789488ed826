// The simulator's front-end as a component: plays one robot of the object world on the clock
// shared with the radios and publishes, on the robot's domain, what a real front-end would:
// per keyframe its depth cloud, its object detections, then the keyframe (odometry and the
// dead-reckoned pose). Never ground truth.
#pragma once

#include <memory>
#include <string>

#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/simulator/object_world.h"

namespace rendezvous::simulator {

// Topics written, all keyed by the robot id (rendezvous/dds/topics.h).
inline constexpr const char* kSimFrontendPointCloudTopic = dds::kPointCloudTopic;  // PointCloud_
inline constexpr const char* kSimFrontendDetectionsTopic = dds::kDetectionsTopic;  // ObjectDetection_
inline constexpr const char* kSimFrontendKeyframesTopic = dds::kKeyframesTopic;    // Keyframe_

/// The `sim_frontend` YAML section.
struct SimFrontendParams {
  ObjectWorldParams world;   ///< `simulator` section, with `seed` and `robots` applied
  double speedup = 20.0;     ///< simulated seconds per wall-clock second
  double epoch_unix_s = 0.0; ///< Unix time of simulated t = 0, shared with the radios; 0: start
  double linger_s = 1.0;     ///< wall seconds to stay after the last keyframe

  bool IsValid(std::string* why) const;
  /// Reads simulator, seed, robots (overrides of the world's), speedup, epoch_unix_s,
  /// linger_s. Throws ConfigError naming the field.
  static SimFrontendParams FromParams(const ParamNode& node);
};

class SimFrontendComponent : public Component {
 public:
  explicit SimFrontendComponent(const ComponentOptions& options);
  ~SimFrontendComponent() override;
  void Spin() override;
  bool Done() const override;
  std::string Status() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::simulator
