// Test support: simulator worlds as input to segmentation and alignment, symmetry-aware errors.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "rendezvous/objects/model_alignment.h"
#include "rendezvous/objects/segmentation.h"
#include "rendezvous/simulator/object_world.h"

namespace rendezvous::objects::testing {

/// Yaws (about the object's z) that map the class's parts onto themselves; `continuous` when
/// every yaw does (a single upright cylinder centred on the axis).
struct YawSymmetry {
  std::vector<double> yaws;
  bool continuous = false;
};

inline YawSymmetry SymmetryOf(const simulator::ObjectClass& cls) {
  YawSymmetry s;
  s.continuous = std::all_of(cls.parts.begin(), cls.parts.end(), [](const simulator::Primitive& p) {
    return p.shape == simulator::Shape::kCylinder && p.center.head<2>().norm() < 1e-6;
  });
  for (int k = 0; k < 4; ++k) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(k * M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    bool all = true;
    for (const simulator::Primitive& p : cls.parts) {
      const Eigen::Vector3d c = R * p.center;
      const Eigen::Vector3d size =
          (k % 2 == 0) ? p.size : Eigen::Vector3d(p.size.y(), p.size.x(), p.size.z());
      bool found = false;
      for (const simulator::Primitive& q : cls.parts) {
        found |=
            q.shape == p.shape && (q.center - c).norm() < 1e-6 && (q.size - size).norm() < 1e-6;
      }
      all &= found;
    }
    if (all) s.yaws.push_back(k * M_PI / 2);
  }
  return s;
}

/// Rotation error (radians) of an estimate, up to the class's yaw symmetries.
inline double RotationError(const Eigen::Matrix3d& R_est, const Eigen::Matrix3d& R_true,
                            const YawSymmetry& sym) {
  if (sym.continuous) {
    return std::acos(std::clamp(R_est.col(2).dot(R_true.col(2)), -1.0, 1.0));
  }
  double best = M_PI;
  for (double yaw : sym.yaws) {
    const Eigen::Matrix3d R =
        R_true * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    best = std::min(best, Eigen::AngleAxisd(R.transpose() * R_est).angle());
  }
  return best;
}

/// The pipeline's guess for an upright object seen by a robot on the floor: the model's z
/// along the camera's up, at the segment centroid.
inline InitialGuess UprightGuess(const Pose3& T_robot_camera, const Eigen::Vector3d& centroid) {
  InitialGuess g;
  g.T_scene_model = Pose3(T_robot_camera.R.transpose(), centroid);
  return g;
}

/// UprightGuess for ModelAlignmentMethod::kUpright: also the
/// floor (z = 0 of the robot frame) as the support plane, as the object mapper passes them.
inline InitialGuess UprightFloorGuess(const CameraInfo& camera, const Eigen::Vector3d& centroid) {
  InitialGuess g = UprightGuess(camera.T_robot_camera, centroid);
  const Pose3 T_camera_robot = camera.T_robot_camera.Inverse();
  const Eigen::Vector3d up = T_camera_robot.R.col(2);
  g.support_plane_scene = Eigen::Vector4d(up.x(), up.y(), up.z(), -up.dot(T_camera_robot.t));
  return g;
}

inline SegmentParams SimSegmentParams(const Pose3& T_robot_camera) {
  SegmentParams p;
  p.up_camera = T_robot_camera.R.transpose() * Eigen::Vector3d::UnitZ();
  return p;
}

inline std::vector<Eigen::Vector3f> Select(const std::vector<Eigen::Vector3f>& points,
                                           const std::vector<int>& indices) {
  std::vector<Eigen::Vector3f> out;
  for (int i : indices) out.push_back(points[i]);
  return out;
}

}  // namespace rendezvous::objects::testing
