#include "frontend_messages.h"

#include <Eigen/Geometry>
#include <cmath>

#include "rendezvous/idl/common_conversions.h"

namespace rendezvous::simulator {
using idl::PutPose;

uint64_t StampNs(double stamp_s) {
  return static_cast<uint64_t>(std::llround(std::max(0.0, stamp_s) * 1e9));
}

msg::dds_::PointCloud_ ToPointCloudIdl(uint32_t robot, uint64_t keyframe, const Keyframe& kf) {
  msg::dds_::PointCloud_ out;
  out.robot_id(robot);
  out.keyframe(keyframe);
  out.stamp_ns(StampNs(kf.stamp_s));
  std::vector<float>& xyz = out.xyz();
  xyz.resize(kf.points.size() * 3);
  for (size_t i = 0; i < kf.points.size(); ++i) {
    xyz[3 * i] = kf.points[i].x();
    xyz[3 * i + 1] = kf.points[i].y();
    xyz[3 * i + 2] = kf.points[i].z();
  }
  return out;
}

Eigen::Matrix3d DetectionCovariance(const Detection& d, const CameraParams& camera) {
  // Floor: a noise-free camera still quantises the centroid to the detection's pixels.
  constexpr double kMinVariance = 1e-6;
  double variance = 0.0;
  if (d.num_points > 0) {
    variance = camera.range_sigma_m * camera.range_sigma_m / d.num_points;
  } else {
    const double half_range = 0.5 * (camera.max_range_m - camera.min_range_m);
    variance = half_range * half_range;
  }
  return Eigen::Matrix3d::Identity() * std::max(variance, kMinVariance);
}

msg::dds_::ObjectDetection_ ToDetectionIdl(uint32_t robot, uint64_t keyframe, const Detection& d,
                                           const std::string& class_name,
                                           const CameraParams& camera) {
  msg::dds_::ObjectDetection_ out;
  out.robot_id(robot);
  out.keyframe(keyframe);
  out.class_id(d.class_id);
  out.class_name(class_name);
  out.score(static_cast<float>(d.score));
  out.box({d.box.u_min, d.box.v_min, d.box.u_max, d.box.v_max});
  out.position({d.centroid_camera.x(), d.centroid_camera.y(), d.centroid_camera.z()});
  const Eigen::Matrix3d c = DetectionCovariance(d, camera);
  out.covariance({c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)});
  return out;
}

msg::dds_::Keyframe_ ToKeyframeIdl(uint32_t robot, uint64_t index, const Keyframe& kf,
                                   const Pose3& T_odom_keyframe) {
  msg::dds_::Keyframe_ out;
  out.robot_id(robot);
  out.index(index);
  out.stamp_ns(StampNs(kf.stamp_s));
  PutPose(T_odom_keyframe, &out.pose());
  PutPose(kf.T_prev_this, &out.odometry());
  idl::PutUpperTriangle(kf.information, &out.information());
  out.num_detections(static_cast<uint32_t>(kf.detections.size()));
  return out;
}

}  // namespace rendezvous::simulator
