// RGB-D visual odometry: ORB features tracked against the last keyframe, PnP with RANSAC on the
// keyframe's depth-backprojected points, optional point-to-plane ICP refinement, keyframe
// selection, information from the Gauss-Newton Hessian. OpenCV stays behind the .cpp.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "rendezvous/frontend/depth_icp.h"
#include "rendezvous/frontend/image.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::frontend {

/// What a frame whose motion cannot be measured is given instead.
enum class FallbackMotion {
  kConstantVelocity,  ///< the last measured frame-to-frame motion, repeated
  kIdentity,          ///< no motion
};
std::string ToString(FallbackMotion motion);
/// "constant_velocity" or "identity"; anything else throws ConfigError naming `field`.
FallbackMotion FallbackMotionFromString(const std::string& text, const std::string& field);

struct VoParams {
  // Features (ORB, Rublee et al., ICCV 2011; OpenCV's cv::ORB).
  int num_features = 3000;    ///< ORB keypoints per image
  double scale_factor = 1.2;  ///< pyramid decimation ratio, > 1
  int num_levels = 8;         ///< pyramid levels, >= 1
  /// FAST corner threshold, grey levels (0, 255); low because textureless scenes (fr3/cabinet)
  /// have only faint corners.
  int fast_threshold = 5;
  double ratio_test = 0.9;  ///< Lowe's ratio (IJCV 2004): best / second best distance, (0, 1]
  int max_descriptor_distance = 64;  ///< Hamming distance above which a match is dropped, bits
  // Depth of keyframe features.
  double min_depth_m = 0.2;  ///< nearer depth is ignored, m
  double max_depth_m = 6.0;  ///< farther depth is ignored (Kinect noise grows as z^2), m
  /// A feature is dropped when its 3x3 depth neighbourhood spans more than this fraction of its
  /// depth (an occlusion edge: the pixel may belong to either surface).
  double max_depth_step_ratio = 0.05;
  // Pose (PnP inside RANSAC: Fischler & Bolles, CACM 1981; EPnP minimal solver, Lepetit et al.,
  // IJCV 2009; cv::solvePnPRansac).
  int min_matches = 12;                 ///< fewer 2D-3D matches: no PnP pose
  int min_inliers = 10;                 ///< fewer RANSAC inliers: no PnP pose
  double ransac_reprojection_px = 3.0;  ///< inlier threshold of RANSAC, pixels
  int ransac_iterations = 300;          ///< max RANSAC iterations
  double ransac_confidence = 0.999;     ///< RANSAC stops early at this confidence, (0, 1)
  bool refine = true;  ///< Levenberg-Marquardt on the inliers after RANSAC (cv::solvePnPRefineLM)
  /// Floor of the reprojection noise used for the information matrix (the measured inlier RMS
  /// is used when larger), pixels. The PnP Jacobian ignores depth noise, so this floor keeps
  /// the information from being over-confident.
  double pixel_sigma_px = 1.0;
  /// Geometric refinement: point-to-plane ICP of this frame's depth onto the keyframe's,
  /// started from the PnP pose and from the constant-velocity prediction; the converged
  /// result with the most correspondences wins and gives the information. Keeps tracking on
  /// textureless structure; off: PnP only.
  bool icp_refine = true;
  /// ICP runs only when PnP has fewer inliers than this: a well-textured frame keeps its PnP
  /// pose (more accurate than ICP on few planes), ICP is for the textureless ones.
  int icp_max_pnp_inliers = 150;
  IcpParams icp;
  /// Largest accepted frame-to-frame motion; larger PnP results are treated as failures, m / deg.
  double max_translation_m = 1.0;
  double max_rotation_deg = 45.0;
  // Keyframes: a tracked frame becomes the new keyframe when it moved this far from the
  // current keyframe, or when its inliers drop below keyframe_min_inliers.
  double keyframe_translation_m = 0.10;  ///< m
  double keyframe_rotation_deg = 8.0;    ///< degrees
  int keyframe_min_inliers = 150;        ///< inliers
  // Lost frames.
  FallbackMotion fallback = FallbackMotion::kConstantVelocity;
  /// Diagonal of the information given to a lost frame's motion (1e-2: sigma 10 m / 10 rad),
  /// 1 / (unit^2). A flagged factor with this weight barely constrains a pose graph.
  double fallback_information = 1e-2;
  /// A lost frame with at least this many features with depth becomes the new keyframe (the
  /// old one is no longer matchable); otherwise the old keyframe is kept (a blank image).
  int min_keyframe_points = 50;

  bool IsValid(std::string* why) const;
};

enum class TrackingStatus {
  kFirstFrame,  ///< the first frame: the origin, a keyframe
  kTracked,     ///< PnP succeeded against the reference keyframe
  kLost,        ///< motion from the fallback, low information; see FrameResult::reason
};
std::string ToString(TrackingStatus status);

/// The result of one frame. Frame convention: T_a_b maps points in frame b to frame a; every
/// camera frame is optical (z forward, x right, y down).
struct FrameResult {
  std::size_t frame_index = 0;  ///< 0-based count of frames given to Track
  double stamp = 0.0;
  TrackingStatus status = TrackingStatus::kFirstFrame;
  std::string reason;               ///< why the frame is lost (empty otherwise)
  bool is_keyframe = false;         ///< this frame became the reference for the following ones
  std::size_t reference_frame = 0;  ///< frame index of the keyframe it was measured against
  Pose3 T_reference_this;           ///< motion from the reference keyframe to this frame
  /// Information of T_reference_this (6x6 inverse covariance, tangent order x y z rx ry rz,
  /// right perturbation T_reference_this * Exp(xi) as in g2o's EDGE_SE3:QUAT); SPD and finite.
  Matrix6 information = Matrix6::Identity();
  Pose3 T_world_this;    ///< world = the first frame's pose given to the constructor
  int num_features = 0;  ///< ORB keypoints of this frame
  int num_matches = 0;   ///< 2D-3D matches with the reference keyframe after the ratio test
  int num_inliers = 0;   ///< PnP inliers
  double rms_reprojection_px = 0.0;  ///< over the PnP inliers at the PnP pose
  bool used_icp = false;             ///< the pose (and information) come from ICP
  int num_icp_correspondences = 0;
  double icp_rms_m = 0.0;
  double time_ms = 0.0;  ///< wall time of Track (features, matching, PnP)
};

/// One keyframe of the odometry chain: the factor between consecutive keyframes.
struct KeyframeLink {
  std::size_t frame_index = 0;     ///< this keyframe
  std::size_t previous_frame = 0;  ///< the keyframe before it
  Pose3 T_previous_this;           ///< convention as FrameResult::T_reference_this
  Matrix6 information = Matrix6::Identity();
  bool flagged = false;  ///< the motion came from the fallback (tracking was lost)
};

/// Frame-to-keyframe RGB-D odometry. Not thread-safe.
class VisualOdometry {
 public:
  /// Throws ConfigError naming the field when params or the camera are invalid, or the camera
  /// has distortion.
  VisualOdometry(const VoParams& params, const CameraInfo& camera,
                 const Pose3& T_world_first = Pose3());
  ~VisualOdometry();
  VisualOdometry(VisualOdometry&&) noexcept;
  VisualOdometry& operator=(VisualOdometry&&) noexcept;

  /// Tracks one frame. Never throws for bad images: an empty, blank or mismatched image or
  /// depth gives a kLost result with the reason.
  FrameResult Track(const GrayImage& gray, const DepthImage& depth, double stamp);

  /// Links between consecutive keyframes so far (the first keyframe has none).
  const std::vector<KeyframeLink>& links() const;
  const VoParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::frontend
