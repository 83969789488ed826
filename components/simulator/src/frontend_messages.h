// Simulator keyframes -> the front-end's IDL types (PointCloud_, ObjectDetection_, Keyframe_).
// Only for the DDS component's .cpp files and their tests.
#pragma once

#include <rendezvous/msg/detections.h>
#include <rendezvous/msg/keyframes.h>
#include <rendezvous/msg/point_cloud.h>

#include <string>

#include "rendezvous/simulator/object_world.h"

namespace rendezvous::simulator {

/// Simulated seconds -> Keyframe_::stamp_ns (simulated time since t = 0).
uint64_t StampNs(double stamp_s);

msg::dds_::PointCloud_ ToPointCloudIdl(uint32_t robot, uint64_t keyframe, const Keyframe& kf);

/// Covariance of a detection's centroid (camera frame, m^2) from the detector's noise: the
/// range noise averaged over the detection's points, isotropic; with no point behind it (a
/// false positive on empty space) the whole depth range.
Eigen::Matrix3d DetectionCovariance(const Detection& d, const CameraParams& camera);

msg::dds_::ObjectDetection_ ToDetectionIdl(uint32_t robot, uint64_t keyframe, const Detection& d,
                                           const std::string& class_name,
                                           const CameraParams& camera);

/// T_odom_keyframe: the dead-reckoned pose (the composed odometry, identity at keyframe 0).
msg::dds_::Keyframe_ ToKeyframeIdl(uint32_t robot, uint64_t index, const Keyframe& kf,
                                   const Pose3& T_odom_keyframe);

}  // namespace rendezvous::simulator
