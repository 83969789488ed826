// Point-to-plane ICP between two depth images with projective data association: the geometric
// refinement of the visual odometry, which keeps tracking where ORB finds too few corners
// (textureless structure such as fr3/cabinet).
#pragma once

#include <string>

#include "rendezvous/frontend/image.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::frontend {

struct IcpParams {
  int levels = 3;         ///< coarse-to-fine levels, >= 1
  int finest_stride = 3;  ///< source pixel stride at the finest level (doubles per coarser level)
  int iterations = 10;    ///< Gauss-Newton iterations per level, >= 1
  /// Correspondence gate |T p - q| at the finest level (doubles per coarser level), m.
  double max_correspondence_m = 0.04;
  double huber_m = 0.01;     ///< Huber threshold of the point-to-plane residual, m
  double min_depth_m = 0.2;  ///< m
  double max_depth_m = 5.0;  ///< m
  int normal_step_px = 2;    ///< target normals from neighbours this many pixels away, >= 1
  /// Weights correspondences by the inverse population of their normal direction so a
  /// dominant plane (the floor) does not hide the few surfaces that fix its sliding directions.
  bool balance_normals = true;
  int min_correspondences = 500;  ///< fewer at the final pose: not converged
  double max_rms_m = 0.03;        ///< larger point-to-plane RMS at the final pose: not converged
  /// Smallest / largest eigenvalue of the (unit-normalised) Hessian below which the geometry
  /// constrains some direction too weakly (a single plane leaves 3 directions free).
  double min_eigenvalue_ratio = 1e-4;
  /// Floor of the point-to-plane noise used for the information (the measured RMS when
  /// larger), m.
  double point_sigma_m = 0.01;
  /// Neighbouring depth residuals are correlated (sensor noise patterns, quantisation), so the
  /// information counts at most this many independent correspondences: J^T J is scaled by
  /// min(1, max_independent / n).
  int max_independent_correspondences = 300;

  bool IsValid(std::string* why) const;
};

struct IcpResult {
  bool converged = false;
  std::string reason;  ///< why not converged
  Pose3 T_target_source;
  /// Information of T_target_source, right perturbation T * Exp(xi), tangent order
  /// x y z rx ry rz; SPD when converged.
  Matrix6 information = Matrix6::Zero();
  int num_correspondences = 0;  ///< at the final pose, finest level
  double rms_m = 0.0;           ///< point-to-plane RMS over them
};

/// Aligns `source` onto `target` (both depth images of the same camera): minimises
/// sum rho(n_q . (T p - q)) over source points p and target points q found by projecting T p
/// into the target image (projective association, Newcombe et al., "KinectFusion", ISMAR 2011;
/// point-to-plane error, Chen & Medioni, IVC 1992), by Gauss-Newton with Huber weights, starting
/// from `T_target_source_guess`. Never throws for bad images (not converged, with a reason).
IcpResult AlignDepth(const DepthImage& source, const DepthImage& target, const CameraInfo& K,
                     const Pose3& T_target_source_guess, const IcpParams& params = {});

}  // namespace rendezvous::frontend
