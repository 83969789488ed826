#include <cmath>

#include "rendezvous/frontend/visual_odometry.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::frontend {

std::string ToString(FallbackMotion motion) {
  return motion == FallbackMotion::kIdentity ? "identity" : "constant_velocity";
}

FallbackMotion FallbackMotionFromString(const std::string& text, const std::string& field) {
  if (text == "constant_velocity") return FallbackMotion::kConstantVelocity;
  if (text == "identity") return FallbackMotion::kIdentity;
  throw ConfigError(field, "unknown fallback motion '" + text + "' (constant_velocity, identity)");
}

std::string ToString(TrackingStatus status) {
  switch (status) {
    case TrackingStatus::kFirstFrame:
      return "first_frame";
    case TrackingStatus::kTracked:
      return "tracked";
    case TrackingStatus::kLost:
      return "lost";
  }
  return "lost";
}

bool VoParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  auto positive = [](double x) { return x > 0 && std::isfinite(x); };
  if (num_features < 10) return fail("num_features must be >= 10");
  if (!(scale_factor > 1 && std::isfinite(scale_factor))) return fail("scale_factor must be > 1");
  if (num_levels < 1) return fail("num_levels must be >= 1");
  if (fast_threshold <= 0 || fast_threshold >= 255)
    return fail("fast_threshold must be in (0, 255)");
  if (!(ratio_test > 0 && ratio_test <= 1)) return fail("ratio_test must be in (0, 1]");
  if (max_descriptor_distance <= 0 || max_descriptor_distance > 256) {
    return fail("max_descriptor_distance must be in (0, 256]");
  }
  if (!positive(min_depth_m)) return fail("min_depth_m must be > 0");
  if (!(positive(max_depth_m) && max_depth_m > min_depth_m)) {
    return fail("max_depth_m must be > min_depth_m");
  }
  if (!positive(max_depth_step_ratio)) return fail("max_depth_step_ratio must be > 0");
  if (min_matches < 6) return fail("min_matches must be >= 6");
  if (min_inliers < 6 || min_inliers > min_matches) {
    return fail("min_inliers must be in [6, min_matches]");
  }
  if (!positive(ransac_reprojection_px)) return fail("ransac_reprojection_px must be > 0");
  if (ransac_iterations < 1) return fail("ransac_iterations must be >= 1");
  if (!(ransac_confidence > 0 && ransac_confidence < 1)) {
    return fail("ransac_confidence must be in (0, 1)");
  }
  if (!positive(pixel_sigma_px)) return fail("pixel_sigma_px must be > 0");
  std::string icp_why;
  if (!icp.IsValid(&icp_why)) return fail("icp." + icp_why);
  if (!positive(max_translation_m)) return fail("max_translation_m must be > 0");
  if (!(positive(max_rotation_deg) && max_rotation_deg <= 180)) {
    return fail("max_rotation_deg must be in (0, 180]");
  }
  if (!positive(keyframe_translation_m)) return fail("keyframe_translation_m must be > 0");
  if (!positive(keyframe_rotation_deg)) return fail("keyframe_rotation_deg must be > 0");
  if (keyframe_min_inliers < min_inliers) {
    return fail("keyframe_min_inliers must be >= min_inliers");
  }
  if (!positive(fallback_information)) return fail("fallback_information must be > 0");
  if (min_keyframe_points < min_matches) {
    return fail("min_keyframe_points must be >= min_matches");
  }
  return true;
}

}  // namespace rendezvous::frontend
