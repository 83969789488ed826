// Test fixture made in the test: a handful of upright objects and a robot that drives past them
// with exact odometry, so mapping and alignment are checked against poses the test knows.
#pragma once

#include <vector>

#include "rendezvous/object_slam/landmark_mapper.h"
#include "rendezvous/object_slam/map_alignment.h"

namespace rendezvous::object_slam::testing {

/// Classes 0 none, 1 order 2, 2 continuous.
inline std::vector<ObjectClassInfo> SyntheticClasses() {
  return {{"chair", Eigen::Vector3d(0.5, 0.5, 0.9), {1}},
          {"table", Eigen::Vector3d(1.2, 0.8, 0.75), {2}},
          {"bin", Eigen::Vector3d(0.4, 0.4, 0.6), {0}}};
}

struct SyntheticObject {
  uint32_t class_id;
  Pose3 T_world_object;
};

/// Seven objects on the floor, 2 m or more apart, with distinct yaws.
inline std::vector<SyntheticObject> SyntheticObjects() {
  const double xy[7][2] = {{1, 3}, {4, 3.5}, {7, 2.5}, {10, 3}, {3, -2}, {6.5, -3}, {9, -2.5}};
  std::vector<SyntheticObject> out;
  for (int i = 0; i < 7; ++i) {
    out.push_back({static_cast<uint32_t>(i % 3),
                   Pose3(Rz(0.4 * i - 1.0), Eigen::Vector3d(xy[i][0], xy[i][1], 0.4))});
  }
  return out;
}

/// The objects as an object list in a frame placed at T_world_frame, in list order `order`.
inline std::vector<SharedObject> ListIn(const Pose3& T_world_frame, const std::vector<int>& order) {
  const auto objects = SyntheticObjects();
  const auto classes = SyntheticClasses();
  std::vector<SharedObject> out;
  for (int i : order) {
    SharedObject o;
    o.index = static_cast<uint64_t>(100 + i);  // object i is landmark 100 + i
    o.class_id = objects[i].class_id;
    o.T_odom_object = T_world_frame.Inverse() * objects[i].T_world_object;
    o.covariance = Matrix6::Identity() * 1e-3;
    o.extent = classes[o.class_id].extent;
    out.push_back(o);
  }
  return out;
}

}  // namespace rendezvous::object_slam::testing
