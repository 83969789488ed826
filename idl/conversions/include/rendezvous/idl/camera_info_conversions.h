// CameraInfo <-> CameraInfo_ (rt/rendezvous/camera_info). Include only from DDS .cpp files.
#pragma once

#include <rendezvous/msg/camera_info.h>

#include <cstdint>
#include <string>

#include "rendezvous/interfaces/camera_info.h"

namespace rendezvous::idl {

/// Longest distortion_model or frame_id accepted from another process.
inline constexpr size_t kMaxCameraInfoString = 256;

/// The sample `robot_id` publishes for `camera` (which should be valid).
msg::dds_::CameraInfo_ ToIdl(uint32_t robot_id, const CameraInfo& camera);

/// The camera of a sample from another process. Throws rendezvous::Error naming `where` and the
/// field for everything CameraInfo::IsValid rejects (sizes 0 or above 100000, non-finite
/// numbers, fx or fy <= 0, a non-rotation r, d not fitting the model), for strings longer than
/// kMaxCameraInfoString and for a non-unit quaternion of T_robot_camera.
CameraInfo CheckedCameraInfo(const msg::dds_::CameraInfo_& m, const std::string& where);

}  // namespace rendezvous::idl
