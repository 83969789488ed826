#include "rendezvous/association/measurement.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/so3.h"

namespace rendezvous::association {
namespace {

// p_robot = T_world_robot^-1 p_world and its Jacobians: with T * Exp(xi), p_robot moves by
// -rho + [p_robot]x phi to first order; with the landmark, by R^T.
void RobotPoint(const Pose3& T_world_robot, const Eigen::Vector3d& p_world, Eigen::Vector3d* p,
                Eigen::Matrix<double, 3, 6>* J_p_pose, Eigen::Matrix3d* J_p_landmark) {
  *p = T_world_robot.R.transpose() * (p_world - T_world_robot.t);
  J_p_pose->leftCols<3>() = -Eigen::Matrix3d::Identity();
  J_p_pose->rightCols<3>() = so3::Hat(*p);
  *J_p_landmark = T_world_robot.R.transpose();
}

double WrapAngle(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

}  // namespace

Prediction PredictBox(const CameraInfo& camera, const Pose3& T_world_robot,
                      const Eigen::Vector3d& p_world) {
  Prediction out;
  Eigen::Vector3d p_robot;
  Eigen::Matrix<double, 3, 6> J_r_pose;
  Eigen::Matrix3d J_r_landmark;
  RobotPoint(T_world_robot, p_world, &p_robot, &J_r_pose, &J_r_landmark);
  const Pose3& T_rc = camera.T_robot_camera;
  const Eigen::Vector3d p_c = T_rc.R.transpose() * (p_robot - T_rc.t);
  if (!(p_c.z() > kMinDepthM)) return out;
  const double x = p_c.x(), y = p_c.y(), z = p_c.z();
  const double fx = camera.k[0], s = camera.k[1], fy = camera.k[4];
  Eigen::Matrix<double, 2, 3> J_h_c;
  J_h_c << fx / z, s / z, -(fx * x + s * y) / (z * z), 0.0, fy / z, -fy * y / (z * z);
  const Eigen::Matrix<double, 2, 3> J_h_r = J_h_c * T_rc.R.transpose();
  out.valid = true;
  out.h = camera.Project(p_c);
  out.J_h_pose = J_h_r * J_r_pose;
  out.J_h_landmark = J_h_r * J_r_landmark;
  return out;
}

DepthPrediction PredictDepth(const CameraInfo& camera, const Pose3& T_world_robot,
                             const Eigen::Vector3d& p_world) {
  DepthPrediction out;
  Eigen::Vector3d p_robot;
  Eigen::Matrix<double, 3, 6> J_r_pose;
  Eigen::Matrix3d J_r_landmark;
  RobotPoint(T_world_robot, p_world, &p_robot, &J_r_pose, &J_r_landmark);
  const Pose3& T_rc = camera.T_robot_camera;
  // z_c = e_z^T R_rc^T (p_robot - t_rc).
  const Eigen::RowVector3d J_z_r = T_rc.R.col(2).transpose();
  const double z = J_z_r.dot(p_robot - T_rc.t);
  if (!(z > kMinDepthM)) return out;
  out.valid = true;
  out.h = z;
  out.J_h_pose = J_z_r * J_r_pose;
  out.J_h_landmark = J_z_r * J_r_landmark;
  return out;
}

bool HasDepthFactor(const Detection& d) {
  return d.kind == MeasurementKind::kBox && std::isfinite(d.depth_m) &&
         std::isfinite(d.depth_sigma_m);
}

double ObjectCentreDepth(const CameraInfo& camera, const Eigen::Vector2d& box_centre_px,
                         double surface_depth_m, const Eigen::Vector3d& class_extent_m,
                         double depth_sigma_fraction, double* sigma_m) {
  const double mean_half = 0.25 * (class_extent_m.x() + class_extent_m.y());
  const double spread = 0.25 * std::abs(class_extent_m.x() - class_extent_m.y()) + 0.25 * mean_half;
  // The offset lies along the ray; its share along the optical axis is the ray's z.
  const double cos_axis = camera.Ray(box_centre_px.x(), box_centre_px.y()).z();
  if (sigma_m != nullptr) {
    const double s = depth_sigma_fraction * surface_depth_m;
    *sigma_m = std::sqrt(s * s + spread * spread * cos_axis * cos_axis);
  }
  return surface_depth_m + mean_half * cos_axis;
}

Prediction PredictRangeBearing(const Pose3& T_world_robot, const Eigen::Vector3d& p_world) {
  Prediction out;
  Eigen::Vector3d p;
  Eigen::Matrix<double, 3, 6> J_r_pose;
  Eigen::Matrix3d J_r_landmark;
  RobotPoint(T_world_robot, p_world, &p, &J_r_pose, &J_r_landmark);
  const double r2 = p.x() * p.x() + p.y() * p.y();
  const double r = std::sqrt(r2);
  if (!(r > 1e-6)) return out;
  Eigen::Matrix<double, 2, 3> J_h_p;
  J_h_p << p.x() / r, p.y() / r, 0.0, -p.y() / r2, p.x() / r2, 0.0;
  out.valid = true;
  out.h = Eigen::Vector2d(r, std::atan2(p.y(), p.x()));
  out.J_h_pose = J_h_p * J_r_pose;
  out.J_h_landmark = J_h_p * J_r_landmark;
  return out;
}

Prediction Predict(const Detection& detection, const CameraInfo& camera, const Pose3& T_world_robot,
                   const Eigen::Vector3d& p_world) {
  return detection.kind == MeasurementKind::kBox ? PredictBox(camera, T_world_robot, p_world)
                                                 : PredictRangeBearing(T_world_robot, p_world);
}

Eigen::Vector2d Residual(const Detection& detection, const Eigen::Vector2d& h) {
  Eigen::Vector2d r = detection.z - h;
  if (detection.kind == MeasurementKind::kRangeBearing) r[1] = WrapAngle(r[1]);
  return r;
}

Eigen::Matrix2d MeasurementCovariance(const Detection& detection, double box_sigma_fraction,
                                      double min_sigma_px) {
  if (detection.kind == MeasurementKind::kRangeBearing) return detection.covariance;
  const double su = std::max(min_sigma_px, box_sigma_fraction * detection.box_size_px.x());
  const double sv = std::max(min_sigma_px, box_sigma_fraction * detection.box_size_px.y());
  return Eigen::Vector2d(su * su, sv * sv).asDiagonal();
}

Eigen::Vector3d InitialLandmark(const Detection& detection, const CameraInfo& camera,
                                const Pose3& T_world_robot, double default_depth_m) {
  if (detection.kind == MeasurementKind::kRangeBearing) {
    const double r = detection.z[0], b = detection.z[1];
    return T_world_robot * Eigen::Vector3d(r * std::cos(b), r * std::sin(b), 0.0);
  }
  const double depth = std::isfinite(detection.depth_m) ? detection.depth_m : default_depth_m;
  const Eigen::Vector3d p_c = camera.Backproject(detection.z.x(), detection.z.y(), depth);
  return T_world_robot * (camera.T_robot_camera * p_c);
}

void CheckDetection(const Detection& d, int num_classes) {
  if (d.class_id < 0 || d.class_id >= num_classes) {
    throw ValueError("detection class " + std::to_string(d.class_id) + " unknown (classes 0.." +
                     std::to_string(num_classes - 1) + ")");
  }
  if (!(d.score >= 0 && d.score <= 1)) {
    throw ValueError("detection score " + std::to_string(d.score) + " outside [0, 1]");
  }
  if (!d.z.allFinite()) throw ValueError("detection z: must be finite");
  if (d.kind == MeasurementKind::kBox) {
    if (!(d.box_size_px.array() > 0).all() || !d.box_size_px.allFinite()) {
      throw ValueError("detection box_size_px: must be finite and > 0");
    }
    if (!std::isnan(d.depth_m) && !(d.depth_m > 0 && std::isfinite(d.depth_m))) {
      throw ValueError("detection depth_m: must be > 0 (or NaN: unknown)");
    }
    if (!std::isnan(d.depth_sigma_m) &&
        !(d.depth_sigma_m > 0 && std::isfinite(d.depth_sigma_m) && std::isfinite(d.depth_m))) {
      throw ValueError("detection depth_sigma_m: must be > 0 with a known depth_m (or NaN)");
    }
  } else {
    if (!(d.z[0] >= 0)) throw ValueError("detection range: must be >= 0");
    const Eigen::LLT<Eigen::Matrix2d> llt(d.covariance);
    if (!d.covariance.allFinite() || llt.info() != Eigen::Success ||
        !d.covariance.isApprox(d.covariance.transpose())) {
      throw ValueError("detection covariance: must be symmetric positive definite");
    }
  }
}

}  // namespace rendezvous::association
