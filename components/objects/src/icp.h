// Trimmed point-to-point ICP, alignment scores and the information of an alignment.
#pragma once

#include <vector>

#include "cloud_ops.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::objects {

struct IcpStages {
  double max_distance_m = 0.2;   ///< correspondence distance of the first stage
  double min_distance_m = 0.02;  ///< of the last stage (three stages, geometric spacing)
  int iterations = 40;           ///< per stage
  double convergence_m = 1e-5;   ///< a step that moves every point less ends the stage
};

/// Refines T_target_source so that source points land on the target (every source point is
/// assumed to have a counterpart: source = partial scene, target = full model), over the
/// correspondences within each stage's distance: the first stage point-to-point (Umeyama,
/// rigid), the later ones point-to-plane (Chen and Medioni 1992), which does not suffer from
/// the target's sampling spacing.
Pose3 RefineIcp(const Points& source, const Points& target, const Points& target_normals,
                const PointIndex& target_index, const Pose3& T_target_source,
                const IcpStages& stages);

/// RefineIcp for upright objects (4 degrees of freedom): every step is a rotation about the
/// target's z axis and a translation, so the target's z stays where T_target_source put it. The
/// first stage is point-to-point (closed form: centroids and the yaw of the 2-D cross-covariance,
/// Umeyama 1991 restricted to a rotation about z), the later ones point-to-plane (Chen and
/// Medioni 1992) with J = [n^T, n_y q_x - n_x q_y] for the yaw.
/// With `support`, the target rests on a plane of the source frame: support->plane
/// (n . p + d = 0, n unit, along the target's z) holds the target's bottom (z = support->z),
/// so the translation along z is fixed by it and only x, y and yaw are estimated.
struct UprightSupport {
  Eigen::Vector4d plane_source = Eigen::Vector4d::Zero();
  double target_bottom_z = 0.0;
};
Pose3 RefineIcpUpright(const Points& source, const Points& target, const Points& target_normals,
                       const PointIndex& target_index, const Pose3& T_target_source,
                       const IcpStages& stages, const UprightSupport* support = nullptr);
/// Moves T_target_source along the target's z so that the support plane is at the target's
/// bottom.
Pose3 PlaceOnSupport(const Pose3& T_target_source, const UprightSupport& support);

struct Score {
  int inliers = 0;
  double inlier_ratio = 0.0;  ///< of the source points
  double rmse_m = 0.0;        ///< over the inliers (0 without inliers)
};

/// Distance of each transformed source point to the target surface: to the tangent plane of
/// its nearest target point when that is within neighbour_radius_m (the target's sampling
/// spacing), an outlier otherwise. Inliers are within inlier_distance_m.
Score ScoreAlignment(const Points& source, const PointIndex& target_index, const Points& target,
                     const Points& target_normals, const Pose3& T_target_source,
                     double inlier_distance_m, double neighbour_radius_m);

/// Point-to-plane information of T_source_target (the model's pose in the scene) under the
/// right perturbation T_source_target * Exp(xi), xi = (dt, dtheta) in the target frame: the sum
/// over source inliers of J^T J / sigma^2 with J = [n^T, (q x n)^T] (q the source point and n
/// the normal of its nearest target point, both in the target frame), plus
/// diag(1/prior_t^2, 1/prior_r^2). Symmetric positive definite and finite.
Matrix6 AlignmentInformation(const Points& source, const PointIndex& target_index,
                             const Points& target, const Points& target_normals,
                             const Pose3& T_target_source, double inlier_distance_m,
                             double neighbour_radius_m, double sigma_m, double prior_sigma_m,
                             double prior_sigma_rad);

}  // namespace rendezvous::objects
