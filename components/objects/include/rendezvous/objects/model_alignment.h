// Pose of a known object model in a depth cloud: local descriptors (FPFH) + RANSAC for a
// global guess, ICP to refine, fitness and overlap to accept or reject.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::objects {

/// How AlignModel searches around an initial guess (without a guess both use FPFH + RANSAC).
enum class ModelAlignmentMethod {
  /// Yaw hypotheses about the guess's z, each refined by 6-DoF ICP; the best-ranked candidate
  /// is accepted or rejected (the method before upright; kept for comparison).
  kYawSweep,
  /// For objects standing upright (the guess's z is the gravity direction): yaw hypotheses
  /// (evenly spaced over the model's symmetry-distinct yaws, plus the yaws that line up the
  /// dominant vertical faces of scene and model), each refined by 4-DoF ICP (yaw about z and a
  /// translation), scored by both directions of fit (scene -> model inliers and RMSE, model ->
  /// scene coverage of the side the sensor sees); rejected as kAmbiguous when a candidate at a
  /// yaw that the model's symmetry does not make equivalent scores nearly as well.
  kUpright,
};

struct ModelAlignmentParams {
  /// Search around a guess; kUpright needs a guess whose z is up (else kYawSweep is used).
  ModelAlignmentMethod method = ModelAlignmentMethod::kYawSweep;
  // Preprocessing (both clouds).
  double voxel_m = 0.0;         ///< voxel-grid leaf; 0: from the model's size (diagonal / 40,
                                ///< clamped to [0.005, 0.05] m)
  int max_scene_points = 2000;  ///< scene segments are voxelised further above this

  // Global alignment: FPFH + RANSAC over correspondences (Rusu et al. ICRA 2009; Buch et al.
  // ICRA 2013 pre-rejective RANSAC).
  bool use_global = true;              ///< run FPFH + RANSAC (always when there is no guess)
  double normal_radius_factor = 2.5;   ///< normal radius = factor * voxel
  double feature_radius_factor = 5.0;  ///< FPFH radius = factor * voxel
  int ransac_iterations = 20000;       ///< RANSAC hypotheses
  int ransac_correspondences = 3;      ///< nearest features drawn per sample point
  double ransac_similarity = 0.85;     ///< edge-length similarity of the pre-rejection
  int global_restarts = 2;             ///< independent RANSAC runs, the best one is refined

  // Guided hypotheses around an initial guess (upright objects: yaw about the model's z).
  int yaw_hypotheses = 12;  ///< evenly spaced yaws tried around the guess; 0: guess only
  /// With a guess: largest angle between the aligned model's z and the guess's z (upright
  /// objects stay upright); pi disables.
  double max_tilt_from_guess_rad = 0.2;

  // kUpright only.
  /// Yaw symmetry order of the model about its z axis: 0 continuous (an upright cylinder), 1
  /// none, k: it repeats every 2 pi / k; -1: detected from the model points (a yaw is a
  /// symmetry when the rotated model lies on itself, see DetectYawSymmetry).
  int yaw_symmetry_order = -1;
  /// Ambiguous when the best candidate at a yaw at least ambiguity_min_yaw_rad away from the
  /// best (modulo the symmetry) scores more than this fraction of the best score.
  double max_ambiguity_ratio = 0.9;
  double ambiguity_min_yaw_rad = 0.35;  ///< yaws closer than this count as the same pose

  // ICP refinement (scene -> model, point-to-point, trimmed).
  int icp_iterations = 40;          ///< per stage
  double icp_max_distance_m = 0.0;  ///< first stage; 0: 0.25 * model diagonal
  double icp_min_distance_m = 0.0;  ///< last stage; 0: 2 * voxel
  double icp_convergence_m = 1e-5;  ///< stop a stage when the step moves points less

  // Acceptance.
  double inlier_distance_m = 0.0;   ///< scene point explained by the model; 0: 1.5 * voxel,
                                    ///< at least 0.015 m
  double max_fitness_rmse_m = 0.0;  ///< RMSE of the inliers; 0: 0.6 * inlier_distance
  double min_inlier_ratio = 0.8;    ///< fraction of scene points within inlier_distance
  /// Fraction of the model points the sensor should see (facing the viewpoint, not hidden by
  /// the model itself) that must have a scene point within max(1.5 inlier_distance, 1.2 scene
  /// spacing): rejects a model larger than the segment. The viewpoint is the guess's, else the
  /// scene frame's origin (a sensor frame); 0 disables. Candidates are also ranked by it.
  double min_model_coverage = 0.5;
  int min_scene_points = 8;  ///< fewer usable scene (or model) points: rejected
  /// ObjectObjectMatch: the smaller of the two clouds' inlier ratios needed to accept.
  double min_match_overlap = 0.75;
  double information_sigma_m = 0.01;  ///< floor of the per-point noise in `information`
  /// Weak prior added to `information` so it stays positive definite along unobservable
  /// directions (a cylinder's yaw): 1 / prior_sigma^2 on each axis.
  double information_prior_sigma_m = 1.0;
  double information_prior_sigma_rad = 1.0;
  uint64_t seed = 1;  ///< RANSAC seed: results are deterministic

  bool IsValid(std::string* why) const;
};

/// What the pipeline knows before aligning: a rough pose and where the sensor is.
struct InitialGuess {
  /// Rough T_scene_model, e.g. an upright object at the segment centroid with any yaw.
  /// Hypotheses are T_scene_model * Rz(yaw_k) (yaw about the model's z axis).
  Pose3 T_scene_model;
  /// Sensor origin in the scene frame (camera frame: zero); for visibility checks.
  Eigen::Vector3d viewpoint_scene = Eigen::Vector3d::Zero();
  /// kUpright: the plane the object stands on, scene frame (n . p + d = 0, n unit and up,
  /// e.g. the floor under a robot on the floor): the model's lowest point rests on it, which
  /// fixes the height that a partial view (the top of a box) leaves free. Empty: not used.
  std::optional<Eigen::Vector4d> support_plane_scene;
};

/// How AlignModel ended: aligned, or the first test the best candidate failed.
enum class ModelAlignmentTermination {
  kAligned,           ///< every acceptance test passed
  kInvalidGuess,      ///< the initial guess is not finite
  kTooFewPoints,      ///< fewer than min_scene_points finite model or scene points (also
                      ///< after voxelisation)
  kNoExtent,          ///< the model or the scene is a single point
  kNoHypothesis,      ///< no candidate pose survived (RANSAC found no consensus)
  kTooFewInliers,     ///< fewer than min_scene_points scene points explained by the model
  kLowInlierRatio,    ///< inlier ratio below min_inlier_ratio
  kHighFitnessRmse,   ///< inlier RMSE above max_fitness_rmse_m
  kTiltedFromGuess,   ///< the model's z leaves the guess's by more than max_tilt_from_guess_rad
  kLowModelCoverage,  ///< model coverage below min_model_coverage
  kAmbiguous,         ///< kUpright: a symmetry-distinct yaw fits nearly as well as the best
};
/// "aligned", "invalid_guess", ... (for logs).
std::string ToString(ModelAlignmentTermination termination);

struct ModelAlignmentSummary {
  ModelAlignmentTermination termination = ModelAlignmentTermination::kNoHypothesis;
  std::string message;  ///< the numbers behind the termination (empty when aligned)
  /// Maps model points into the scene: p_scene = T_scene_model * p_model.
  Pose3 T_scene_model;
  double fitness_rmse_m = 0.0;  ///< RMSE of scene inliers to the aligned model, metres
  double inlier_ratio = 0.0;    ///< fraction of scene points within inlier_distance
  double model_coverage = 1.0;  ///< see ModelAlignmentParams::min_model_coverage (1 when unchecked)
  /// Information of T_scene_model in tangent order (x y z rx ry rz), perturbation on the right
  /// (T_scene_model * Exp(xi), xi in the model frame), as the pose graph's factors: point-to-
  /// plane ICP Jacobians J^T J / sigma^2 (sigma = max(rmse, information_sigma_m)) plus the weak
  /// prior. Symmetric positive definite and finite, also when rejected.
  Matrix6 information = Matrix6::Identity();
  int scene_points = 0;  ///< after preprocessing
  double time_ms = 0.0;
  /// kUpright: the symmetry order used (see yaw_symmetry_order) and the best score of a
  /// symmetry-distinct yaw over the best candidate's score (0 when there is none).
  int yaw_symmetry_order = 1;
  double ambiguity_ratio = 0.0;
};

/// Yaw symmetry order of a model about its z axis through its origin: 0 continuous, else the
/// largest k in 2..6 such that rotating the model by 2 pi / k puts at least 95% of its points
/// within inlier_distance_m of its own surface, else 1.
int DetectYawSymmetry(const std::vector<Eigen::Vector3f>& model_points,
                      const ModelAlignmentParams& params = {});

/// Aligns a known model (object frame) to scene points (e.g. a Segment, camera frame).
/// Without a guess: FPFH + RANSAC, then ICP. With a guess: yaw hypotheses around it + ICP, and
/// the global result too when params.use_global; the best-fitting candidate is kept. Never
/// throws on bad data (empty, NaN, too few points): returns a summary whose termination says
/// why it was rejected. Throws ConfigError for invalid params.
ModelAlignmentSummary AlignModel(const std::vector<Eigen::Vector3f>& model_points,
                                 const std::vector<Eigen::Vector3f>& scene_points,
                                 const ModelAlignmentParams& params = {},
                                 const std::optional<InitialGuess>& guess = std::nullopt);

/// Object-object matching for loop closures between modelled objects (thesis defence,
/// "object-object loop closure thread ... matches the modeled objects"): aligns model_b onto
/// model_a in both directions with the same machinery (no guess: FPFH + RANSAC + ICP) and
/// keeps the better one. Accepted when the RMSE of both directions passes max_fitness_rmse_m
/// and both clouds overlap the other by min_match_overlap (a small object is not matched to a
/// part of a large one).
/// How an object-object match ended: matched, or the first test it failed. The first six are
/// ObjectObjectMatch's; the others belong to the matchers built on it (upright candidates about
/// the floor normal, verification in the scenes).
enum class ObjectMatchTermination {
  kMatched,             ///< every acceptance test passed
  kTooFewPoints,        ///< fewer than min_scene_points finite points in a model
  kNoExtent,            ///< a model is a single point
  kNoHypothesis,        ///< no candidate pose survived (RANSAC found no consensus)
  kLowOverlap,          ///< overlap below min_match_overlap
  kHighFitnessRmse,     ///< symmetric RMSE above max_fitness_rmse_m
  kNoUprightCandidate,  ///< no candidate rotation about the floor normal
  kUprightRejected,     ///< a direction's upright alignment failed
  kTilted,              ///< the match tilts one floor normal away from the other
  kNoScene,             ///< nothing to verify the candidates against
  kLowScore,            ///< the best verification score is below the minimum
  kAmbiguous,           ///< the best score does not stand out from the runner-up's
};
/// "matched", "too_few_points", ... (for logs and reports).
std::string ToString(ObjectMatchTermination termination);

struct ObjectMatchSummary {
  ObjectMatchTermination termination = ObjectMatchTermination::kNoHypothesis;
  std::string message;  ///< the numbers behind the termination (empty when matched)
  bool matched() const { return termination == ObjectMatchTermination::kMatched; }
  Pose3 T_a_b;                                ///< p_a = T_a_b * p_b
  double fitness_rmse_m = 0.0;                ///< symmetric: worse of the two directions' RMSE
  double overlap = 0.0;                       ///< smaller of the two inlier ratios
  Matrix6 information = Matrix6::Identity();  ///< of T_a_b, as ModelAlignmentSummary::information
};

ObjectMatchSummary ObjectObjectMatch(const std::vector<Eigen::Vector3f>& model_a,
                                     const std::vector<Eigen::Vector3f>& model_b,
                                     const ModelAlignmentParams& params = {});

}  // namespace rendezvous::objects
