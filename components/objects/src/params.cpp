// Validation of the objects component's Params.
#include <cmath>
#include <string>

#include "rendezvous/objects/model_alignment.h"
#include "rendezvous/objects/segmentation.h"

namespace rendezvous::objects {
namespace {

// Sets *why to "field: reason" and returns false when the condition fails.
bool Check(bool ok, const char* field, const char* reason, std::string* why) {
  if (!ok && why) *why = std::string(field) + ": " + reason;
  return ok;
}

bool NonNegative(double v) { return std::isfinite(v) && v >= 0.0; }
bool Positive(double v) { return std::isfinite(v) && v > 0.0; }
bool Fraction(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }

}  // namespace

bool SegmentParams::IsValid(std::string* why) const {
  return Check(NonNegative(box_margin_px), "box_margin_px", "must be >= 0", why) &&
         Check(min_points >= 1, "min_points", "must be >= 1", why) &&
         Check(Positive(plane_distance_m), "plane_distance_m", "must be > 0", why) &&
         Check(plane_iterations >= 0, "plane_iterations", "must be >= 0", why) &&
         Check(Fraction(plane_min_fraction), "plane_min_fraction", "must be in [0, 1]", why) &&
         Check(NonNegative(plane_max_tilt_rad), "plane_max_tilt_rad", "must be >= 0", why) &&
         Check(up_camera.allFinite(), "up_camera", "must be finite", why) &&
         Check(NonNegative(cluster_tolerance_m), "cluster_tolerance_m", "must be >= 0", why) &&
         Check(NonNegative(max_depth_m), "max_depth_m", "must be >= 0", why);
}

bool ModelAlignmentParams::IsValid(std::string* why) const {
  return Check(NonNegative(voxel_m), "voxel_m", "must be >= 0", why) &&
         Check(max_scene_points >= 16, "max_scene_points", "must be >= 16", why) &&
         Check(Positive(normal_radius_factor), "normal_radius_factor", "must be > 0", why) &&
         Check(Positive(feature_radius_factor) && feature_radius_factor > normal_radius_factor,
               "feature_radius_factor", "must be > normal_radius_factor", why) &&
         Check(ransac_iterations >= 1, "ransac_iterations", "must be >= 1", why) &&
         Check(ransac_correspondences >= 1, "ransac_correspondences", "must be >= 1", why) &&
         Check(std::isfinite(ransac_similarity) && ransac_similarity > 0 && ransac_similarity < 1,
               "ransac_similarity", "must be in (0, 1)", why) &&
         Check(global_restarts >= 1, "global_restarts", "must be >= 1", why) &&
         Check(yaw_hypotheses >= 0, "yaw_hypotheses", "must be >= 0", why) &&
         Check(NonNegative(max_tilt_from_guess_rad), "max_tilt_from_guess_rad", "must be >= 0",
               why) &&
         Check(yaw_symmetry_order >= -1, "yaw_symmetry_order", "must be >= -1", why) &&
         Check(Fraction(max_ambiguity_ratio), "max_ambiguity_ratio", "must be in [0, 1]", why) &&
         Check(NonNegative(ambiguity_min_yaw_rad), "ambiguity_min_yaw_rad", "must be >= 0", why) &&
         Check(icp_iterations >= 1, "icp_iterations", "must be >= 1", why) &&
         Check(NonNegative(icp_max_distance_m), "icp_max_distance_m", "must be >= 0", why) &&
         Check(NonNegative(icp_min_distance_m), "icp_min_distance_m", "must be >= 0", why) &&
         Check(Positive(icp_convergence_m), "icp_convergence_m", "must be > 0", why) &&
         Check(NonNegative(inlier_distance_m), "inlier_distance_m", "must be >= 0", why) &&
         Check(NonNegative(max_fitness_rmse_m), "max_fitness_rmse_m", "must be >= 0", why) &&
         Check(Fraction(min_inlier_ratio), "min_inlier_ratio", "must be in [0, 1]", why) &&
         Check(Fraction(min_model_coverage), "min_model_coverage", "must be in [0, 1]", why) &&
         Check(Fraction(min_match_overlap), "min_match_overlap", "must be in [0, 1]", why) &&
         Check(min_scene_points >= 3, "min_scene_points", "must be >= 3", why) &&
         Check(Positive(information_sigma_m), "information_sigma_m", "must be > 0", why) &&
         Check(Positive(information_prior_sigma_m), "information_prior_sigma_m", "must be > 0",
               why) &&
         Check(Positive(information_prior_sigma_rad), "information_prior_sigma_rad", "must be > 0",
               why);
}

}  // namespace rendezvous::objects
