// Object-object match of two robots' models without known object models: candidates about the
// floor normal, an overlap gate, and verification in the robots' scenes (thesis defence part 3,
// "Distributed Object-based SLAM with Joint Object Modeling and Mapping"; Lazaro et al. IROS 2013
// Sec. IV-C for the hypothesis verification beyond the object).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rendezvous/discovery/keyframe_view.h"
#include "rendezvous/discovery/model_descriptor.h"
#include "rendezvous/discovery/object_modeler.h"
#include "rendezvous/frontend/image.h"
#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/interfaces/se3.h"
#include "rendezvous/objects/model_alignment.h"

namespace rendezvous::objects {

using Points = std::vector<Eigen::Vector3f>;

/// Object-object match of two robots' models when both know gravity (each robot's floor normal
/// in its own odometry frame, which is also its model's axes). The thesis defence's
/// object-object loop closure (part 3) matches models without a guess; a box-like object
/// (cabinet: its top and its long face are both about 0.9 x 0.5 m) lets that global match lay a
/// face on the top, so:
/// 1. ObjectObjectMatch (FPFH + RANSAC + ICP both ways) on the models; kept when its
///    tilt (angle between up_a and R_a_b up_b) is at most max_tilt_rad;
/// 2. otherwise upright hypotheses: both models in gravity-aligned frames (z up, origin at the
///    centroid), AlignModel with yaw hypotheses about z (tilt bounded by max_tilt_rad)
///    in both directions; each candidate is re-scored the other way round by ICP from it, and
///    the candidate with the larger smaller-inlier-ratio wins.
/// Accepted when both directions pass AlignModel's fitness RMSE and their inlier ratios (the
/// overlap) reach min_match_overlap, and the tilt is within max_tilt_rad.
struct UprightMatchParams {
  ModelAlignmentParams align;  ///< min_match_overlap, fitness, RANSAC settings
  double max_tilt_rad = 0.2;   ///< largest disagreement of the two robots' up directions
  int yaw_hypotheses = 24;     ///< evenly spaced yaws of the upright search
};
struct UprightMatch {
  ObjectMatchSummary match;                 ///< the result (T_a_b between the model frames)
  ObjectMatchSummary global;                ///< step 1's ObjectObjectMatch, as it came
  double global_tilt_rad = 0.0;             ///< of step 1's T_a_b
  double tilt_rad = 0.0;                    ///< of the result
  double overlap_a = 0.0, overlap_b = 0.0;  ///< inlier ratios of a on b and b on a
  std::string method;                       ///< "global" or "upright"
  double time_ms = 0.0;
};
UprightMatch MatchUpright(const Points& model_a, const Eigen::Vector3d& up_a, const Points& model_b,
                          const Eigen::Vector3d& up_b, const UprightMatchParams& params = {});

/// Scene context of a robot around its object (hypothesis verification beyond the object,
/// Lazaro et al. IROS 2013 Sec. IV-C; thesis defence part 3): its frames' back-projected depth
/// within radius_m (along the floor) of the object's centroid, voxelised, in the object frame
/// of its model; and its depth views (poses in the object frame, subsampled depth images) for
/// the free-space test.
struct SceneParams {
  int stride = 4;            ///< every stride-th depth pixel in u and v
  int frame_step = 1;        ///< every frame_step-th frame of the run
  double radius_m = 3.0;     ///< horizontal distance from the object's centroid, m
  double voxel_m = 0.03;     ///< voxel grid of the scene cloud, m
  bool remove_floor = true;  ///< drop points within floor_band_m of the robot's floor
  double floor_band_m = 0.05;
  /// Drop scene points within this distance of the robot's own object model (0: keep): the
  /// scene is then the context beyond the object, m.
  double exclude_object_m = 0.05;
  int view_stride = 4;             ///< depth views kept at every view_stride-th pixel
  int frame_points_stride = 8;     ///< per-frame clouds (above the floor, off the object), pixels
  double frame_max_depth_m = 6.0;  ///< per-frame clouds and depth views: farther dropped, m
  double cloud_max_depth_m = 4.0;  ///< the scene cloud: farther depth dropped, m
};
struct Scene {
  Points points;  ///< object frame of the robot's model
  std::vector<Pose3> T_object_camera;
  std::vector<frontend::DepthImage> views;  ///< subsampled, pixel (u, v) = full (s u, s v)
  int view_stride = 1;
  CameraInfo K;
  /// Per frame (same order as the views): its above-floor depth points, object frame.
  std::vector<Points> frame_points;
  /// Per frame: the object's segment of that frame (at most 2000 points), object frame.
  std::vector<Points> frame_object;
};
/// One frame of a robot's run for its scene: camera pose in the odometry frame, its depth image
/// and its object segment (camera frame; empty when the frame has none).
struct SceneFrame {
  Pose3 T_odom_camera;
  const frontend::DepthImage* depth = nullptr;
  Points segment;
};
/// The scene of a robot around its object model (`model`, in the odometry frame whose floor is
/// `floor_odom`: n, d with n . p + d = 0 and n up), from its frames (every
/// params.frame_step-th is used). Depth beyond params.cloud_max_depth_m is dropped from the
/// scene cloud.
Scene BuildScene(const discovery::ObjectModel& model, const Eigen::Vector4d& floor_odom,
                 const CameraInfo& K, const std::vector<SceneFrame>& frames,
                 const SceneParams& params = {});
/// The same from the object's points (object frame), its frame in the odometry frame and the
/// centre the scene's radius is measured from (odometry frame).
Scene BuildScene(const Points& object_points, const Pose3& T_odom_object,
                 const Eigen::Vector3d& centre_odom, const Eigen::Vector4d& floor_odom,
                 const CameraInfo& K, const std::vector<SceneFrame>& frames,
                 const SceneParams& params = {});
/// The scene of a robot from its keyframe views (as another robot receives them over the
/// radio) about its model descriptor (centre: the mean of its points): BuildScene on the views'
/// pixels, params' strides (camera pixels) divided by the views' stride, which must divide
/// them, so that the same camera pixels are read as from the full images. Throws ProblemError
/// when there are no views, they differ in size or camera, or a stride does not divide.
Scene SceneFromViews(const discovery::ModelDescriptor& object, const Eigen::Vector4d& floor_odom,
                     const std::vector<discovery::KeyframeView>& views,
                     const SceneParams& params = {});

/// Object-object match with hypothesis verification:
/// 1. candidates: both models in gravity-aligned frames, AlignModel from each of
///    yaw_hypotheses yaws about the floor normal (b onto a), each ICP-refined on the objects;
///    their object overlaps (share of each model's points within object_inlier_m of the other)
///    and fitness; near-duplicates (within dedupe_deg / dedupe_m) merged, the best
///    max_hypotheses by object overlap kept (the symmetric flips of a box-like object among
///    them);
/// 2. object gate: a candidate needs min(overlap_a, overlap_b) >= min_object_overlap and an
///    upright tilt <= max_tilt_rad; a wrong object is rejected here whatever its scene;
/// 3. verification with the scenes, per kept candidate (gated or not): scene overlap (share of
///    each scene's points within scene_inlier_m of the other's, both ways, the smaller),
///    free-space consistency (b's object + scene points projected into a's depth views and a's
///    into b's: consistent when within free_space_tolerance_m of the measured depth, a violation
///    when in front of it by more, i.e. where the other robot saw through; consistent /
///    (consistent + violations)), and the view-pair score (per frame of one robot and depth
///    view of the other, the share of the frame's above-floor, off-object points consistent
///    with the view's depth, normalised by max(points, 300); mean of the best view_pairs pairs,
///    both directions). score = view score (use_view_score) else scene overlap * free space.
///    scene_icp: the candidate is first refined by point-to-point ICP on object + scene (off by
///    default, see README.md);
///    With use_frame_object_score (default) the score is the junction frame-to-frame object
///    consistency (see VerifiedMatchParams), which replaces the context scores on fr3/cabinet.
/// 4. accepted when the best gated score >= min_score and >= min_ratio * the best score of the
///    kept candidates whose transform differs from it by more than dedupe_deg / dedupe_m.
/// eval/object_matching/README.md gives the scores measured on fr3/cabinet and why the
/// frame-to-frame object score is the default.
struct VerifiedMatchParams {
  ModelAlignmentParams align;  ///< RANSAC/ICP settings of the candidate search
  double max_tilt_rad = 0.2;
  int yaw_hypotheses = 24;
  double object_inlier_m = 0.03;
  double dedupe_deg = 15.0, dedupe_m = 0.15;
  int max_hypotheses = 6;
  double min_object_overlap = 0.45;
  double scene_inlier_m = 0.05;
  double free_space_tolerance_m = 0.08;
  int max_score_points = 6000;  ///< points per cloud used by the scores (evenly thinned)
  double icp_max_m = 0.20, icp_min_m = 0.05;  ///< combined ICP, three stages
  int icp_iterations = 15;                    ///< per stage
  double min_score = 0.3;
  double min_ratio = 1.5;
  int view_pairs = 3;          ///< top view pairs averaged into view_score
  bool use_view_score = true;  ///< rank by view_score (else by the scene score)
  bool scene_icp = false;      ///< refine by ICP on object + scene before scoring
  /// View-aware verification on the object: the object-object closure verified by what each
  /// robot's cameras should have seen of the other's model. Per
  /// hypothesis, a's model (2 cm voxels, PCA normals oriented towards the a-cameras that
  /// measured it) is moved into b's camera frames and z-buffered at the depth views'
  /// resolution; a point is expected visible when in front (z > 0.3 m), inside the image,
  /// facing the camera (cos >= object_view_min_facing) and within object_view_occlusion_m of
  /// the z-buffer. Against b's measured depth d at its pixel (d = 0: unknown, skipped):
  /// |z - d| <= object_view_tol_m consistent, d > z + tol a violation (b saw through it),
  /// d < z - tol occluded. object_view_ab = consistent / (consistent + violations + occluded)
  /// over the frames used, and the same for b's model in a's cameras (object_view_ba).
  /// Frames used: b's first object_view_frames and a's last object_view_frames (0: all), the
  /// frames near the robots' junction where the odometry has drifted least from the other
  /// half (robot 1's own start).
  bool use_object_view_score = false;  ///< rank by min(object_view_ab, object_view_ba)
  /// Rank by frame_object_free (default): the per-frame object segments of b's first
  /// object_view_frames frames against a's last object_view_frames depth views and vice versa,
  /// (consistent - seen-through) / points per pair, mean of the best view_pairs pairs.
  /// It compares the frames around the robots' junction (a's end, b's start), where the two
  /// trajectories have drifted least from each other.
  bool use_frame_object_score = true;
  bool junction_icp_diagnostic = true;  ///< also fill frame_object_*_icp (not used to rank)
  int object_view_frames = 10;
  double object_view_tol_m = 0.04;
  double object_view_occlusion_m = 0.03;
  double object_view_min_facing = 0.1;
  double object_view_normal_radius_m = 0.05;
};
struct Hypothesis {
  double yaw_deg = 0.0;  ///< seed yaw of the candidate search
  Pose3 T_a_b_object;    ///< after the object ICP
  Pose3 T_a_b;           ///< after the combined ICP (= object one when not verified)
  double overlap_a = 0.0, overlap_b = 0.0;  ///< object overlaps at T_a_b_object
  double fitness_rmse_m = 0.0;              ///< of the object alignment
  double tilt_rad = 0.0;
  bool gated = false;                                     ///< passed the object gate
  double scene_overlap_ab = 0.0, scene_overlap_ba = 0.0;  ///< after the combined ICP
  double free_space_ab = 0.0, free_space_ba = 0.0;        ///< b in a's views, a in b's views
  double score = 0.0;
  double score_before_icp = 0.0;  ///< the same score at T_a_b_object
  /// View-pair consistency: for a frame j of one robot and a depth view i of the other, the
  /// share of j's above-floor points within free_space_tolerance_m of i's measured depth;
  /// the best pairs (both directions) and their mean over the top view_pairs.
  double view_score = 0.0, view_score_before_icp = 0.0;
  /// Object visibility consistency (see VerifiedMatchParams::use_object_view_score): a's
  /// model in b's cameras (ab) and b's in a's (ba); counts of expected-visible points.
  double object_view_ab = 0.0, object_view_ba = 0.0;
  double object_free_ab = 0.0, object_free_ba = 0.0;  ///< consistent / (consistent + violations)
  /// Frame-to-frame object consistency: b's junction frames' object segments in a's junction
  /// depth views and a's in b's; per pair the share of the segment consistent with the view's
  /// depth; mean of the best view_pairs pairs of both directions. _icp: after a point-to-point
  /// ICP of b's junction segments onto a's from T_a_b (0.10 -> 0.03 m).
  double frame_object_score = 0.0, frame_object_score_icp = 0.0;
  /// The same with the points the view saw through subtracted: (consistent - violations) / n.
  double frame_object_free = 0.0, frame_object_free_icp = 0.0;
  Pose3 T_a_b_junction_icp;
  long object_consistent_ab = 0, object_violations_ab = 0, object_occluded_ab = 0;
  long object_consistent_ba = 0, object_violations_ba = 0, object_occluded_ba = 0;
  int best_pair_a = -1, best_pair_b = -1;  ///< frames (run indices) of the best pair
  double best_pair_share = 0.0;
  Matrix6 information = Matrix6::Identity();  ///< of T_a_b (object alignment), frame b
};
struct VerifiedMatch {
  ObjectMatchSummary match;
  std::vector<Hypothesis> hypotheses;  ///< kept candidates, best object overlap first
  int chosen = -1, runner_up = -1;     ///< into hypotheses
  double ratio = 0.0;                  ///< best score / runner-up score
  double candidates_ms = 0.0, verify_ms = 0.0;
};
VerifiedMatch MatchVerified(const Points& model_a, const Eigen::Vector3d& up_a,
                            const Scene& scene_a, const Points& model_b,
                            const Eigen::Vector3d& up_b, const Scene& scene_b,
                            const VerifiedMatchParams& params = {});

/// The verification scores of one transform (fills h's scene and free-space fields and score).
double ScoreAt(const Points& model_a, const Scene& scene_a, const Points& model_b,
               const Scene& scene_b, const Pose3& T_a_b, const VerifiedMatchParams& params,
               Hypothesis* h);

/// The pose-object factor of a keyframe that saw a robot's own object (Choudhary et al. IROS
/// 2014 Sec. IV: the object's pose in the camera frame as a relative-pose measurement): the
/// keyframe's segment aligned onto the model (guided ICP from the odometry's guess
/// T_odom_camera^-1 T_odom_object, AlignModel without global search; its information), or,
/// when that fails or align is false, the guess with the fallback sigmas.
struct ObservationParams {
  bool align = true;          ///< align the segment onto the model
  double sigma_t_m = 0.05;    ///< fallback sigma, m
  double sigma_r_rad = 0.05;  ///< fallback sigma, rad
};
RelativePoseFactor ObservationFactor(const Points& model, const Pose3& T_odom_object,
                                     const Pose3& T_odom_camera, const Points& segment,
                                     const Key& pose, const Key& object,
                                     const ObservationParams& params, bool* aligned = nullptr);

/// Synthetic wrong objects for the negative check: a closed box surface of the given sides.
Points BoxSurface(const Eigen::Vector3d& sides_m, double spacing_m);

}  // namespace rendezvous::objects
