// Frame-to-keyframe RGB-D odometry with OpenCV (features2d, calib3d). Pipeline as the tracking
// thread of ORB-SLAM2's RGB-D mode (Mur-Artal & Tardos, T-RO 2017) without a local map, plus a
// point-to-plane ICP refinement on depth (depth_icp.h) for textureless structure:
// ORB features (Rublee et al., ICCV 2011), brute-force Hamming matching with Lowe's ratio test
// (IJCV 2004), PnP inside RANSAC (Fischler & Bolles, CACM 1981) with the EPnP minimal solver
// (Lepetit et al., IJCV 2009), Levenberg-Marquardt refinement on the inliers, and the
// information J^T J / sigma^2 of the reprojection error at the optimum (Gauss-Newton
// covariance, Hartley & Zisserman, Multiple View Geometry, 2nd ed., ch. 5, backward
// propagation of covariance).
#include "rendezvous/frontend/visual_odometry.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <optional>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/so3.h"

namespace rendezvous::frontend {

// Named (not anonymous): Impl, a class with external linkage, holds these types.
namespace vo_detail {

constexpr double kDegPerRad = 180.0 / M_PI;

double RotationAngleDeg(const Eigen::Matrix3d& R) {
  const double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * kDegPerRad;
}

/// Features of one image that have valid depth: descriptors (rows) and camera-frame points.
struct Features {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;     // all keypoints
  cv::Mat descriptors_3d;  // rows of keypoints with depth
  std::vector<cv::Point3f> points_3d;
};

struct Keyframe {
  std::size_t frame_index = 0;
  Pose3 T_world_keyframe;
  cv::Mat descriptors;  // features with depth only
  std::vector<cv::Point3f> points;
  DepthImage depth;  // ICP target
};

/// Result of matching against the keyframe and PnP.
struct PnpOutcome {
  bool ok = false;
  std::string reason;
  Pose3 T_keyframe_this;
  Matrix6 information = Matrix6::Identity();
  int matches = 0;
  int inliers = 0;
  double rms_px = 0.0;
};

/// Depth of pixel (u, v) if it and its 3x3 neighbourhood are valid and smooth.
std::optional<double> SmoothDepth(const DepthImage& depth, double u, double v, const VoParams& p) {
  const int iu = static_cast<int>(std::lround(u));
  const int iv = static_cast<int>(std::lround(v));
  if (iu < 1 || iv < 1 || iu >= depth.width - 1 || iv >= depth.height - 1) return std::nullopt;
  const double z = depth.at(iu, iv);
  if (!(std::isfinite(z) && z >= p.min_depth_m && z <= p.max_depth_m)) return std::nullopt;
  double lo = z, hi = z;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const double zn = depth.at(iu + du, iv + dv);
      if (!(std::isfinite(zn) && zn > 0)) return std::nullopt;
      lo = std::min(lo, zn);
      hi = std::max(hi, zn);
    }
  }
  if (hi - lo > p.max_depth_step_ratio * z) return std::nullopt;
  return z;
}

}  // namespace vo_detail

using namespace vo_detail;

struct VisualOdometry::Impl {
  VoParams params;
  CameraInfo camera;
  Pose3 T_world_first;
  cv::Ptr<cv::ORB> orb;
  cv::BFMatcher matcher{cv::NORM_HAMMING, false};
  cv::Mat K;

  std::size_t frame_count = 0;
  std::optional<Keyframe> keyframe;
  Pose3 T_world_last;             // pose of the previous frame
  std::optional<Pose3> velocity;  // T_previous_this of the last tracked frame pair
  std::vector<KeyframeLink> links;

  Features Extract(const GrayImage& gray, const DepthImage& depth) const;
  void MakeKeyframe(const Features& features, const DepthImage& depth, FrameResult* result,
                    bool flagged);
  PnpOutcome Pnp(const Features& features) const;
  /// PnP, then ICP, against the keyframe; fills the result or returns why it failed.
  std::string Measure(const Features& features, const DepthImage& depth, FrameResult* result) const;
};

Features VisualOdometry::Impl::Extract(const GrayImage& gray, const DepthImage& depth) const {
  Features f;
  const cv::Mat image(gray.height, gray.width, CV_8UC1, const_cast<uint8_t*>(gray.pixels.data()));
  orb->detectAndCompute(image, cv::noArray(), f.keypoints, f.descriptors);
  for (std::size_t i = 0; i < f.keypoints.size(); ++i) {
    const cv::Point2f& px = f.keypoints[i].pt;
    const auto z = SmoothDepth(depth, px.x, px.y, params);
    if (!z) continue;
    const Eigen::Vector3d p = camera.Backproject(px.x, px.y, *z);
    f.points_3d.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                             static_cast<float>(p.z()));
    f.descriptors_3d.push_back(f.descriptors.row(static_cast<int>(i)));
  }
  return f;
}

void VisualOdometry::Impl::MakeKeyframe(const Features& features, const DepthImage& depth,
                                        FrameResult* result, bool flagged) {
  if (keyframe) {
    KeyframeLink link;
    link.frame_index = result->frame_index;
    link.previous_frame = keyframe->frame_index;
    link.T_previous_this = keyframe->T_world_keyframe.Inverse() * result->T_world_this;
    link.information = result->information;
    link.flagged = flagged;
    links.push_back(link);
  }
  Keyframe kf;
  kf.frame_index = result->frame_index;
  kf.T_world_keyframe = result->T_world_this;
  kf.descriptors = features.descriptors_3d.clone();
  kf.points = features.points_3d;
  kf.depth = depth;
  keyframe = std::move(kf);
  result->is_keyframe = true;
}

PnpOutcome VisualOdometry::Impl::Pnp(const Features& features) const {
  PnpOutcome out;
  if (features.descriptors.empty() || keyframe->descriptors.empty()) {
    out.reason = "no features";
    return out;
  }
  // Ratio test, then one current feature per keyframe feature (the closest).
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(features.descriptors, keyframe->descriptors, knn, 2);
  std::vector<int> best_query(keyframe->points.size(), -1);
  std::vector<float> best_distance(keyframe->points.size(), 1e9f);
  for (const auto& m : knn) {
    if (m.empty() || m[0].distance > params.max_descriptor_distance) continue;
    if (m.size() > 1 && m[0].distance > params.ratio_test * m[1].distance) continue;
    if (m[0].distance < best_distance[m[0].trainIdx]) {
      best_distance[m[0].trainIdx] = m[0].distance;
      best_query[m[0].trainIdx] = m[0].queryIdx;
    }
  }
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  for (std::size_t k = 0; k < best_query.size(); ++k) {
    if (best_query[k] < 0) continue;
    object.push_back(keyframe->points[k]);
    image.push_back(features.keypoints[best_query[k]].pt);
  }
  out.matches = static_cast<int>(object.size());
  if (out.matches < params.min_matches) {
    out.reason = "too few matches (" + std::to_string(out.matches) + " < " +
                 std::to_string(params.min_matches) + ")";
    return out;
  }

  // T_this_keyframe as (rvec, tvec): p_this = R p_keyframe + t.
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  const bool ok = cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false,
                                     params.ransac_iterations,
                                     static_cast<float>(params.ransac_reprojection_px),
                                     params.ransac_confidence, inliers, cv::SOLVEPNP_ITERATIVE);
  if (!ok || static_cast<int>(inliers.size()) < params.min_inliers) {
    out.reason = "too few PnP inliers (" + std::to_string(inliers.size()) + " < " +
                 std::to_string(params.min_inliers) + ")";
    return out;
  }
  auto to_pose = [](const cv::Mat& r, const cv::Mat& t) {
    cv::Mat R_cv;
    cv::Rodrigues(r, R_cv);
    Eigen::Matrix3d R;
    Eigen::Vector3d tv;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) R(i, j) = R_cv.at<double>(i, j);
      tv(i) = t.at<double>(i);
    }
    return Pose3(R, tv);
  };
  auto select_inliers = [&](const Pose3& T, std::vector<int>* selected) {
    selected->clear();
    const double th2 = params.ransac_reprojection_px * params.ransac_reprojection_px;
    for (std::size_t i = 0; i < object.size(); ++i) {
      const Eigen::Vector3d p = T * Eigen::Vector3d(object[i].x, object[i].y, object[i].z);
      if (p.z() <= 1e-6) continue;
      const Eigen::Vector2d r = camera.Project(p) - Eigen::Vector2d(image[i].x, image[i].y);
      if (r.squaredNorm() <= th2) selected->push_back(static_cast<int>(i));
    }
  };
  if (params.refine) {
    // Refine on the inliers, re-select them at the refined pose; twice. A refinement that
    // loses inliers (LM walking off a near-degenerate minimal fit) is undone.
    for (int round = 0; round < 2; ++round) {
      std::vector<cv::Point3f> o;
      std::vector<cv::Point2f> u;
      for (int i : inliers) {
        o.push_back(object[i]);
        u.push_back(image[i]);
      }
      cv::Mat r = rvec.clone(), t = tvec.clone();
      cv::solvePnPRefineLM(o, u, K, cv::noArray(), r, t);
      std::vector<int> refined;
      select_inliers(to_pose(r, t), &refined);
      if (refined.size() < inliers.size()) break;
      rvec = r;
      tvec = t;
      inliers = refined;
    }
  }
  const Pose3 T_this_keyframe = to_pose(rvec, tvec);
  if (!T_this_keyframe.R.allFinite() || !T_this_keyframe.t.allFinite()) {
    out.reason = "PnP diverged";
    return out;
  }

  // Information of the reprojection error at the optimum. Left perturbation of T_this_keyframe:
  // p = Exp(eps) T p_k ~ p + rho + phi x p, so d(u)/d(eps) = d(pi)/d(p) [I, -[p]x]. Since
  // T_keyframe_this = T^-1 Exp(-eps), the same matrix is the information of T_keyframe_this
  // under right perturbation (FrameResult's convention).
  Matrix6 H = Matrix6::Zero();
  double sum_r2 = 0.0;
  for (int i : inliers) {
    const Eigen::Vector3d p =
        T_this_keyframe * Eigen::Vector3d(object[i].x, object[i].y, object[i].z);
    const double iz = 1.0 / p.z();
    Eigen::Matrix<double, 2, 3> J_u_p;
    const double fx = camera.fx(), skew = camera.k[1], fy = camera.fy();
    J_u_p << fx * iz, skew * iz, -(fx * p.x() + skew * p.y()) * iz * iz,  //
        0, fy * iz, -fy * p.y() * iz * iz;
    Eigen::Matrix<double, 3, 6> J_p_eps;
    J_p_eps.leftCols<3>().setIdentity();
    J_p_eps.rightCols<3>() = -so3::Hat(p);
    const Eigen::Matrix<double, 2, 6> J = J_u_p * J_p_eps;
    H += J.transpose() * J;
    sum_r2 += (camera.Project(p) - Eigen::Vector2d(image[i].x, image[i].y)).squaredNorm();
  }
  const int n = static_cast<int>(inliers.size());
  const double sigma2 =
      std::max(params.pixel_sigma_px * params.pixel_sigma_px, sum_r2 / std::max(1, 2 * n - 6));
  Matrix6 information = H / sigma2;
  information = 0.5 * (information + information.transpose()).eval();
  if (!information.allFinite() || information.llt().info() != Eigen::Success) {
    out.reason = "degenerate PnP geometry (information not positive definite)";
    return out;
  }
  out.ok = true;
  out.inliers = n;
  out.rms_px = std::sqrt(sum_r2 / n);
  out.T_keyframe_this = T_this_keyframe.Inverse();
  out.information = information;
  return out;
}

std::string VisualOdometry::Impl::Measure(const Features& features, const DepthImage& depth,
                                          FrameResult* result) const {
  const PnpOutcome pnp = Pnp(features);
  result->num_matches = pnp.matches;
  result->num_inliers = pnp.ok ? pnp.inliers : 0;
  result->rms_reprojection_px = pnp.ok ? pnp.rms_px : 0.0;
  std::string reason = pnp.ok ? "" : "PnP: " + pnp.reason;
  bool have_pose = pnp.ok;
  if (pnp.ok) {
    result->T_reference_this = pnp.T_keyframe_this;
    result->information = pnp.information;
  }
  const bool pnp_strong = pnp.ok && pnp.inliers >= params.icp_max_pnp_inliers;
  if (params.icp_refine && !pnp_strong && !depth.empty()) {
    // Starts: the PnP pose, the constant-velocity prediction and the last pose (PnP on a few
    // corners of a textureless scene can be wrong, and so can the velocity); the converged
    // result with the lowest point-to-plane RMS wins.
    std::vector<Pose3> starts;
    if (pnp.ok) starts.push_back(pnp.T_keyframe_this);
    const Pose3 T_keyframe_last = keyframe->T_world_keyframe.Inverse() * T_world_last;
    if (velocity) starts.push_back(T_keyframe_last * *velocity);
    starts.push_back(T_keyframe_last);
    std::optional<IcpResult> best;
    std::string icp_reason;
    for (const Pose3& start : starts) {
      IcpResult icp = AlignDepth(depth, keyframe->depth, camera, start, params.icp);
      if (!icp.converged) {
        icp_reason = icp.reason;
        continue;
      }
      // Wrong minima (a face slid along the floor) leave larger residuals on the faces.
      if (!best || icp.rms_m < best->rms_m) best = std::move(icp);
    }
    if (best) {
      result->T_reference_this = best->T_target_source;
      result->information = best->information;
      result->used_icp = true;
      result->num_icp_correspondences = best->num_correspondences;
      result->icp_rms_m = best->rms_m;
      have_pose = true;
    } else {
      reason += (reason.empty() ? "" : "; ") + std::string("ICP: ") + icp_reason;
    }
  }
  if (!have_pose) return reason;
  const Pose3& T = result->T_reference_this;
  if (!T.R.allFinite() || !T.t.allFinite() || !result->information.allFinite()) {
    return "non-finite pose";
  }
  if (T.t.norm() > params.max_translation_m || RotationAngleDeg(T.R) > params.max_rotation_deg) {
    return "implausible motion (" + std::to_string(T.t.norm()) + " m, " +
           std::to_string(RotationAngleDeg(T.R)) + " deg)";
  }
  return "";
}

VisualOdometry::VisualOdometry(const VoParams& params, const CameraInfo& camera,
                               const Pose3& T_world_first)
    : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("vo", why);
  if (!camera.IsValid(&why)) throw ConfigError("camera", why);
  if (camera.HasDistortion()) {
    throw ConfigError("camera.d", "distortion is not supported (rectified images only)");
  }
  impl_->params = params;
  impl_->camera = camera;
  impl_->T_world_first = T_world_first;
  impl_->T_world_last = T_world_first;
  impl_->orb = cv::ORB::create(params.num_features, static_cast<float>(params.scale_factor),
                               params.num_levels, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                               params.fast_threshold);
  impl_->K = cv::Mat(3, 3, CV_64F, const_cast<double*>(camera.k.data())).clone();
}

VisualOdometry::~VisualOdometry() = default;
VisualOdometry::VisualOdometry(VisualOdometry&&) noexcept = default;
VisualOdometry& VisualOdometry::operator=(VisualOdometry&&) noexcept = default;

const std::vector<KeyframeLink>& VisualOdometry::links() const { return impl_->links; }
const VoParams& VisualOdometry::params() const { return impl_->params; }

FrameResult VisualOdometry::Track(const GrayImage& gray, const DepthImage& depth, double stamp) {
  const auto start = std::chrono::steady_clock::now();
  Impl& s = *impl_;
  const VoParams& p = s.params;
  FrameResult result;
  result.frame_index = s.frame_count++;
  result.stamp = stamp;
  const bool first = result.frame_index == 0;

  std::string lost_reason;
  Features features;
  if (gray.empty() || gray.pixels.size() != static_cast<std::size_t>(gray.width) * gray.height) {
    lost_reason = "empty or malformed image";
  } else if (depth.empty() ||
             depth.depth_m.size() != static_cast<std::size_t>(depth.width) * depth.height) {
    lost_reason = "empty or malformed depth image";
  } else if (depth.width != gray.width || depth.height != gray.height) {
    lost_reason = "image and depth sizes differ";
  } else {
    try {
      features = s.Extract(gray, depth);
      result.num_features = static_cast<int>(features.keypoints.size());
      if (first) {
        // The origin; lost only when it cannot serve as a keyframe.
      } else if (!s.keyframe) {
        lost_reason = "no keyframe to track against";
      } else {
        result.reference_frame = s.keyframe->frame_index;
        lost_reason = s.Measure(features, depth, &result);
      }
    } catch (const cv::Exception& e) {
      lost_reason = std::string("OpenCV error: ") + e.what();
    }
  }
  // A keyframe needs features with depth for PnP, or (with ICP) enough depth for ICP.
  bool enough_points = static_cast<int>(features.points_3d.size()) >= p.min_keyframe_points;
  if (!enough_points && p.icp_refine && !depth.empty() && depth.width == gray.width &&
      depth.height == gray.height) {
    const int stride = p.icp.finest_stride;
    int valid = 0;
    for (int v = 0; v < depth.height; v += stride) {
      for (int u = 0; u < depth.width; u += stride) {
        const float z = depth.at(u, v);
        valid += (std::isfinite(z) && z >= p.icp.min_depth_m && z <= p.icp.max_depth_m) ? 1 : 0;
      }
    }
    enough_points = valid >= 2 * p.icp.min_correspondences;
  }

  if (first && lost_reason.empty() && enough_points) {
    result.status = TrackingStatus::kFirstFrame;
    result.T_world_this = s.T_world_first;
    result.information = Matrix6::Identity() * p.fallback_information;
    s.MakeKeyframe(features, depth, &result, false);
  } else if (lost_reason.empty() && !first) {
    result.status = TrackingStatus::kTracked;
    // Kept a rigid motion: chained keyframe * relative products (and inverses taken as
    // transposes) let a rotation's deviation from orthonormal grow several-fold per frame
    // (measured on fr3 cabinet: 1e-16 at frame 2, 8e-4 at frame 52).
    result.T_reference_this.R = so3::Project(result.T_reference_this.R);
    result.T_world_this = s.keyframe->T_world_keyframe * result.T_reference_this;
    result.T_world_this.R = so3::Project(result.T_world_this.R);
    s.velocity = s.T_world_last.Inverse() * result.T_world_this;
    const bool far = result.T_reference_this.t.norm() > p.keyframe_translation_m ||
                     RotationAngleDeg(result.T_reference_this.R) > p.keyframe_rotation_deg ||
                     (!result.used_icp && result.num_inliers < p.keyframe_min_inliers);
    if (far && enough_points) s.MakeKeyframe(features, depth, &result, false);
  } else {
    if (lost_reason.empty()) {
      lost_reason = "too few features with depth for a keyframe (" +
                    std::to_string(features.points_3d.size()) + " < " +
                    std::to_string(p.min_keyframe_points) + ")";
    }
    result.status = TrackingStatus::kLost;
    result.reason = lost_reason;
    const Pose3 motion =
        p.fallback == FallbackMotion::kConstantVelocity && s.velocity ? *s.velocity : Pose3();
    result.T_world_this = first ? s.T_world_first : s.T_world_last * motion;
    result.T_world_this.R = so3::Project(result.T_world_this.R);
    if (s.keyframe) {
      result.reference_frame = s.keyframe->frame_index;
      result.T_reference_this = s.keyframe->T_world_keyframe.Inverse() * result.T_world_this;
    } else {
      result.reference_frame = result.frame_index;
    }
    result.information = Matrix6::Identity() * p.fallback_information;
    result.num_inliers = 0;
    result.rms_reprojection_px = 0.0;
    if (enough_points) s.MakeKeyframe(features, depth, &result, true);
  }
  s.T_world_last = result.T_world_this;
  result.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace rendezvous::frontend
