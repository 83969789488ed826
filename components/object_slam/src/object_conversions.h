// Object lists and loop closures <-> their IDL types (only for the DDS component's .cpp files).
// Samples from other robots are checked: non-finite numbers, non-unit quaternions, unknown
// classes and indefinite covariances throw rendezvous::Error naming the field.
#pragma once

#include <rendezvous/msg/local_map.h>
#include <rendezvous/msg/loop_closure.h>
#include <rendezvous/msg/object_map.h>

#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/object_slam/local_map_messages.h"
#include "rendezvous/object_slam/map_alignment.h"

namespace rendezvous::object_slam {

msg::dds_::ObjectMapUpdate_ ToIdl(uint32_t robot, const std::vector<SharedObject>& objects);
std::vector<SharedObject> FromIdl(const msg::dds_::ObjectMapUpdate_& m, size_t num_classes);

msg::dds_::LoopClosures_ ToIdl(uint32_t robot, uint32_t to_robot,
                               const std::vector<RelativePoseFactor>& factors);
/// Factors from `m`, which must connect variables (poses or objects) of m.robot_id() (from)
/// and m.to_robot() (to).
std::vector<RelativePoseFactor> FromIdl(const msg::dds_::LoopClosures_& m);

msg::dds_::LocalMap_ ToIdl(const LocalMapPart& part);
/// Checks every field: finite unit-quaternion poses, symmetric positive semi-definite node
/// covariances, positive definite measurement information, known classes.
LocalMapPart FromIdl(const msg::dds_::LocalMap_& m, size_t num_classes);

}  // namespace rendezvous::object_slam
