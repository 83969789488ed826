// IDL samples the map export reads <-> RobotMap's plain structs (only for the component's .cpp
// files and their tests). Every reader throws rendezvous::Error naming the sample and the field.
#pragma once

#include <rendezvous/msg/export.h>
#include <rendezvous/msg/object_map.h>
#include <rendezvous/msg/point_cloud.h>
#include <rendezvous/msg/team.h>

#include <string>
#include <vector>

#include "rendezvous/map_export/robot_map.h"

namespace rendezvous::map_export {

/// Points of a cloud (camera frame); xyz must hold 3 floats per point. Finiteness is RobotMap's
/// check.
std::vector<Eigen::Vector3f> CloudFromIdl(const msg::dds_::PointCloud_& m);
/// Objects of a list (theirs through the radio, or the mapper's own), in the owner's odometry
/// frame. Poses must be unit quaternions, covariances positive definite; ids and classes are
/// RobotMap's checks.
std::vector<ObjectEstimate> ObjectsFromIdl(const msg::dds_::ObjectMapUpdate_& m,
                                           const std::string& what);
TeamEstimate TeamEstimateFromIdl(const msg::dds_::TeamEstimate_& m);
msg::dds_::ExportReply_ ToIdl(uint32_t robot, uint32_t request, uint64_t stamp_ns,
                              const ExportResult* result, const std::string& message);

}  // namespace rendezvous::map_export
