// AlignModel and ObjectObjectMatch: candidates from FPFH + RANSAC and from yaw hypotheses
// around a guess, each refined by ICP; the best is scored and accepted or rejected.
#include "rendezvous/objects/model_alignment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cloud_ops.h"
#include "global_registration.h"
#include "icp.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A cloud ready for alignment: voxelised, with normals, a kd-tree and its sampling spacing.
struct Prepared {
  Points points;
  Points normals;
  std::unique_ptr<PointIndex> index;
  double spacing = 0.0;  ///< median nearest-neighbour distance
};

// The params with their automatic values resolved for one model.
struct Resolved {
  double voxel = 0, inlier = 0, max_rmse = 0, icp_max = 0, icp_min = 0;
};

std::string Format(const char* fmt, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), fmt, a, b);
  return buf;
}

void CheckParams(const ModelAlignmentParams& params) {
  std::string why;
  if (params.IsValid(&why)) return;
  const size_t colon = why.find(": ");
  throw ConfigError("align." + why.substr(0, colon), why.substr(colon + 2));
}

Resolved Resolve(const ModelAlignmentParams& p, double model_diagonal) {
  Resolved r;
  r.voxel = p.voxel_m > 0 ? p.voxel_m : std::clamp(model_diagonal / 40.0, 0.005, 0.05);
  r.inlier = p.inlier_distance_m > 0 ? p.inlier_distance_m : std::max(0.015, 1.5 * r.voxel);
  r.max_rmse = p.max_fitness_rmse_m > 0 ? p.max_fitness_rmse_m : 0.6 * r.inlier;
  r.icp_max = p.icp_max_distance_m > 0 ? p.icp_max_distance_m : 0.25 * model_diagonal;
  r.icp_min = p.icp_min_distance_m > 0 ? p.icp_min_distance_m : 2.0 * r.voxel;
  return r;
}

// Voxelises (to at most max_points), estimates normals oriented outward (models) or towards
// the viewpoint (a sensor's view).
Prepared Prepare(const Points& finite, double voxel, size_t max_points, double normal_radius,
                 const Eigen::Vector3f* viewpoint) {
  Prepared c;
  double leaf = voxel;
  c.points = DownsampleTo(finite, voxel, max_points, &leaf);
  c.index = std::make_unique<PointIndex>(c.points);
  c.spacing = MedianSpacing(c.points, *c.index);
  c.normals = EstimateNormals(c.points, *c.index, std::max(normal_radius, 2.0 * c.spacing));
  if (viewpoint) {
    OrientTowards(c.points, *viewpoint, &c.normals);
  } else {
    OrientByRayEscape(c.points, *c.index, std::max(1.5 * c.spacing, 1e-3),
                      BoundingDiagonal(c.points), &c.normals);
  }
  return c;
}

// Radius within which a scene point looks for its model point: the model's sampling spacing.
IcpStages StagesOf(const Resolved& r, const ModelAlignmentParams& p) {
  IcpStages stages;
  stages.max_distance_m = r.icp_max;
  stages.min_distance_m = r.icp_min;
  stages.iterations = p.icp_iterations;
  stages.convergence_m = p.icp_convergence_m;
  return stages;
}

double NeighbourRadius(const Resolved& r, const Prepared& model) {
  return std::max(r.inlier, 1.5 * model.spacing);
}

double Rank(const Score& s, double inlier) {
  return s.inlier_ratio * (1.0 - 0.5 * s.rmse_m / inlier);
}

// Centroid of the model points that face the viewpoint once placed by T_scene_model.
Eigen::Vector3d VisibleCentroid(const Prepared& model, const Pose3& T_scene_model,
                                const Eigen::Vector3d& viewpoint) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t i = 0; i < model.points.size(); ++i) {
    const Eigen::Vector3d p = T_scene_model * model.points[i].cast<double>();
    if ((T_scene_model.R * model.normals[i].cast<double>()).dot(viewpoint - p) <= 0) continue;
    sum += model.points[i].cast<double>();
    ++n;
  }
  return n > 0 ? Eigen::Vector3d(sum / n) : Centroid(model.points).cast<double>();
}

// A model point counts as seen when a scene point is this close.
double CoverageRadius(const Resolved& r, const Prepared& scene) {
  return std::max(1.5 * r.inlier, 1.2 * scene.spacing);
}

// Fraction of the model points the sensor should see (facing the viewpoint, not at grazing
// angles, not hidden by other model parts) that have a scene point nearby.
double ModelCoverage(const Prepared& model, const Prepared& scene, const Pose3& T_scene_model,
                     const Eigen::Vector3d& viewpoint, double radius) {
  int facing = 0, covered = 0;
  const Eigen::Vector3f viewpoint_model = (T_scene_model.Inverse() * viewpoint).cast<float>();
  const double diagonal = BoundingDiagonal(model.points);
  for (size_t i = 0; i < model.points.size(); ++i) {
    const Eigen::Vector3d p = T_scene_model * model.points[i].cast<double>();
    const Eigen::Vector3d view = (viewpoint - p).normalized();
    if ((T_scene_model.R * model.normals[i].cast<double>()).dot(view) < 0.3) continue;
    if (Occluded(model.points[i], viewpoint_model, *model.index, 0.75 * model.spacing, diagonal))
      continue;
    ++facing;
    float sq = 0;
    if (scene.index->Nearest(p.cast<float>(), &sq) >= 0 && sq <= radius * radius) ++covered;
  }
  return facing > 0 ? static_cast<double>(covered) / facing : 0.0;
}

// Angle between the model's z axis placed by T_scene_model and by the guess.
double Tilt(const Pose3& T_scene_model, const InitialGuess& guess) {
  const double c = T_scene_model.R.col(2).dot(guess.T_scene_model.R.col(2));
  return std::acos(std::clamp(c, -1.0, 1.0));
}

Eigen::Matrix3d Rz(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// Everything after preprocessing: candidates, ICP, the best candidate's scores.
struct Best {
  Pose3 T_model_scene;
  Score score;
  bool found = false;
  double coverage = 1.0;
};

Best AlignPrepared(const Prepared& model, const Prepared& scene, const ModelAlignmentParams& p,
                   const Resolved& r, const std::optional<InitialGuess>& guess) {
  std::vector<Pose3> candidates;  // T_model_scene
  if (guess) {
    const int n = std::max(1, p.yaw_hypotheses);
    const Eigen::Vector3d c_scene = Centroid(scene.points).cast<double>();
    for (int k = 0; k < n; ++k) {
      Pose3 T(guess->T_scene_model.R * Rz(2.0 * kPi * k / n), guess->T_scene_model.t);
      // Put the model's visible side (not its centre) on the segment's centroid.
      for (int it = 0; it < 2; ++it)
        T.t = c_scene - T.R * VisibleCentroid(model, T, guess->viewpoint_scene);
      candidates.push_back(T.Inverse());
    }
  }
  if (!guess || p.use_global) {
    GlobalRegistrationParams g;
    g.feature_radius_m = std::max(p.feature_radius_factor * r.voxel, 3.0 * scene.spacing);
    g.max_correspondence_m = std::max(r.inlier, 1.5 * model.spacing);
    g.iterations = p.ransac_iterations;
    g.correspondence_randomness = p.ransac_correspondences;
    g.similarity = p.ransac_similarity;
    g.inlier_fraction = std::min(0.5, p.min_inlier_ratio);
    g.restarts = p.global_restarts;
    g.seed = p.seed;
    for (const Pose3& T :
         GlobalRegistrationCandidates(scene.points, scene.normals, model.points, model.normals, g))
      candidates.push_back(T);
  }
  const IcpStages stages = StagesOf(r, p);
  const double radius = NeighbourRadius(r, model);
  Best best;
  double best_rank = -1;
  for (const Pose3& T0 : candidates) {
    const Pose3 T = RefineIcp(scene.points, model.points, model.normals, *model.index, T0, stages);
    if (!T.R.allFinite() || !T.t.allFinite()) continue;
    const Score s = ScoreAlignment(scene.points, *model.index, model.points, model.normals, T,
                                   r.inlier, radius);
    double rank = Rank(s, r.inlier);
    if (guess && Tilt(T.Inverse(), *guess) > p.max_tilt_from_guess_rad) rank *= 0.01;
    double coverage = 1.0;
    // With a viewpoint, a partial view fits several poses (a box face, a chair from behind):
    // the one that also explains what the sensor should have seen wins.
    if (p.min_model_coverage > 0) {
      coverage = ModelCoverage(model, scene, T.Inverse(),
                               guess ? guess->viewpoint_scene : Eigen::Vector3d::Zero(),
                               CoverageRadius(r, scene));
      rank *= 0.5 + 0.5 * coverage;
    }
    if (rank > best_rank) {
      best_rank = rank;
      best = {T, s, true, coverage};
    }
  }
  return best;
}

// ---- kUpright -------------------------------------------------------------------------

// Fraction of the model's points that land near another model point once rotated by `yaw`
// about z (within two sampling spacings: the samples of a random surface sampling do not
// coincide after a rotation, but stay on the surface).
double SelfOverlap(const Prepared& model, const Resolved& r, double yaw) {
  const double radius = std::max(r.inlier, 2.0 * model.spacing);
  const Eigen::Matrix3f R = Rz(yaw).cast<float>();
  int near = 0;
  for (const Eigen::Vector3f& p : model.points) {
    float sq = 0;
    near += model.index->Nearest(R * p, &sq) >= 0 && sq <= radius * radius;
  }
  return model.points.empty() ? 0.0 : static_cast<double>(near) / model.points.size();
}

int DetectSymmetryPrepared(const Prepared& model, const Resolved& r) {
  constexpr double kSymmetric = 0.95;  // rotated points near the model
  bool continuous = true;
  for (double yaw : {0.41, 1.17, 2.03, 2.89})
    continuous &= SelfOverlap(model, r, yaw) >= kSymmetric;
  if (continuous) return 0;
  for (int k = 6; k >= 2; --k)
    if (SelfOverlap(model, r, 2.0 * kPi / k) >= kSymmetric) return k;
  return 1;
}

// Dominant direction of the horizontal normals (upright frame), modulo 90 degrees: the peak of
// a weighted 5-degree histogram, smoothed over its neighbours. -1 when no normal is horizontal.
double DominantFaceYaw(const Points& normals, const Eigen::Matrix3d& R_upright_frame) {
  constexpr int kBins = 18;
  double hist[kBins] = {};
  bool any = false;
  for (const Eigen::Vector3f& nf : normals) {
    const Eigen::Vector3d n = R_upright_frame * nf.cast<double>();
    const double h = std::hypot(n.x(), n.y());
    if (h < 0.7) continue;
    double a = std::fmod(std::atan2(n.y(), n.x()) + 4 * kPi, kPi / 2);
    hist[std::min(kBins - 1, static_cast<int>(a / (kPi / 2) * kBins))] += h;
    any = true;
  }
  if (!any) return -1;
  int best = 0;
  double best_v = -1;
  for (int i = 0; i < kBins; ++i) {
    const double v = hist[i] + 0.5 * (hist[(i + 1) % kBins] + hist[(i + kBins - 1) % kBins]);
    if (v > best_v) best_v = v, best = i;
  }
  return (best + 0.5) * (kPi / 2) / kBins;
}

// Yaw of a model pose about the guess's z (the guess's axes as zero).
double YawFromGuess(const Pose3& T_scene_model, const InitialGuess& guess) {
  const Eigen::Matrix3d R = guess.T_scene_model.R.transpose() * T_scene_model.R;
  return std::atan2(R(1, 0), R(0, 0));
}

// Smallest angle between two yaws modulo the symmetry (period 2 pi / order).
double YawDistance(double a, double b, int order) {
  const double period = 2.0 * kPi / std::max(1, order);
  double d = std::fmod(std::abs(a - b), period);
  return std::min(d, period - d);
}

// Free-space test of a placed model (the visibility cue of hypothesis verification, Aldoma et
// al. ECCV 2012 Sec. 3): the fraction of the model points the sensor should see (facing it,
// not hidden by the model) with a scene point behind them on nearly the same ray (within the
// scene's angular spacing, more than `depth_margin` farther): the sensor saw through them.
double FreeSpaceViolation(const Prepared& model, const Prepared& scene, const Pose3& T_scene_model,
                          const Eigen::Vector3d& viewpoint, double depth_margin) {
  std::vector<Eigen::Vector3d> dirs;
  std::vector<double> depth;
  for (const Eigen::Vector3f& s : scene.points) {
    const Eigen::Vector3d d = s.cast<double>() - viewpoint;
    depth.push_back(d.norm());
    dirs.push_back(d / std::max(1e-9, depth.back()));
  }
  double mean_depth = 0;
  for (double d : depth) mean_depth += d / depth.size();
  const double cos_max = std::cos(std::max(1e-3, 0.75 * scene.spacing / std::max(0.1, mean_depth)));
  const Eigen::Vector3f viewpoint_model = (T_scene_model.Inverse() * viewpoint).cast<float>();
  const double diagonal = BoundingDiagonal(model.points);
  int facing = 0, violated = 0;
  for (size_t i = 0; i < model.points.size(); ++i) {
    const Eigen::Vector3d p = T_scene_model * model.points[i].cast<double>();
    const Eigen::Vector3d d = p - viewpoint;
    const double r = d.norm();
    const Eigen::Vector3d u = d / std::max(1e-9, r);
    if ((T_scene_model.R * model.normals[i].cast<double>()).dot(-u) < 0.3) continue;
    if (Occluded(model.points[i], viewpoint_model, *model.index, 0.75 * model.spacing, diagonal))
      continue;
    ++facing;
    for (size_t j = 0; j < dirs.size(); ++j) {
      if (depth[j] > r + depth_margin && dirs[j].dot(u) > cos_max) {
        ++violated;
        break;
      }
    }
  }
  return facing > 0 ? static_cast<double>(violated) / facing : 0.0;
}

struct UprightCandidate {
  Pose3 T_model_scene;
  Score score;
  double coverage = 0, rank = -1, yaw = 0, free_space = 0;
};

// Score of an upright candidate: both directions of fit. Scene -> model: inlier ratio, RMSE
// (as Rank); model -> scene: coverage of the side the sensor should see.
double UprightRank(const Score& s, double coverage, double inlier) {
  return Rank(s, inlier) * coverage;
}

struct UprightBest {
  Best best;
  double ambiguity = 0.0;  // runner-up rank / best rank at a symmetry-distinct yaw
  int order = 1;
};

UprightBest AlignUpright(const Prepared& model, const Prepared& scene,
                         const ModelAlignmentParams& p, const Resolved& r,
                         const InitialGuess& guess, int order) {
  UprightBest out;
  out.order = order;
  // Yaws: evenly spaced over one symmetry period (continuous: 4), plus the dominant-face
  // alignment and its 90-degree turns.
  std::vector<double> yaws;
  const int n = std::max(1, p.yaw_hypotheses);
  const double period = order == 0 ? 2.0 * kPi : 2.0 * kPi / order;
  const int n_even = order == 0 ? 4 : std::max(4, n / std::max(1, order));
  for (int k = 0; k < n_even; ++k) yaws.push_back(period * k / n_even);
  if (order != 0) {
    const Eigen::Matrix3d R_g = guess.T_scene_model.R;
    const double a_scene = DominantFaceYaw(scene.normals, R_g.transpose());
    const double a_model = DominantFaceYaw(model.normals, Eigen::Matrix3d::Identity());
    if (a_scene >= 0 && a_model >= 0)
      for (int k = 0; k < 4; ++k) yaws.push_back(a_scene - a_model + k * kPi / 2);
  }
  const IcpStages stages = StagesOf(r, p);
  const double radius = NeighbourRadius(r, model);
  const Eigen::Vector3d c_scene = Centroid(scene.points).cast<double>();
  UprightSupport support;
  if (guess.support_plane_scene) {
    support.plane_source = *guess.support_plane_scene;
    support.plane_source /= std::max(1e-12, support.plane_source.head<3>().norm());
    support.target_bottom_z = model.points.empty() ? 0.0 : model.points[0].z();
    for (const Eigen::Vector3f& q : model.points)
      support.target_bottom_z = std::min<double>(support.target_bottom_z, q.z());
  }
  const UprightSupport* support_ptr = guess.support_plane_scene ? &support : nullptr;
  std::vector<UprightCandidate> cands;
  for (double yaw : yaws) {
    Pose3 T(guess.T_scene_model.R * Rz(yaw), guess.T_scene_model.t);
    for (int it = 0; it < 2; ++it)
      T.t = c_scene - T.R * VisibleCentroid(model, T, guess.viewpoint_scene);
    const Pose3 Tr = RefineIcpUpright(scene.points, model.points, model.normals, *model.index,
                                      T.Inverse(), stages, support_ptr);
    if (!Tr.R.allFinite() || !Tr.t.allFinite()) continue;
    UprightCandidate c;
    c.T_model_scene = Tr;
    c.score = ScoreAlignment(scene.points, *model.index, model.points, model.normals, Tr, r.inlier,
                             radius);
    c.coverage =
        ModelCoverage(model, scene, Tr.Inverse(), guess.viewpoint_scene, CoverageRadius(r, scene));
    c.free_space =
        FreeSpaceViolation(model, scene, Tr.Inverse(), guess.viewpoint_scene, 2.0 * r.inlier);
    c.rank = UprightRank(c.score, c.coverage, r.inlier) * (1.0 - c.free_space);
    c.yaw = YawFromGuess(Tr.Inverse(), guess);
    cands.push_back(c);
  }
  const UprightCandidate* best = nullptr;
  for (const UprightCandidate& c : cands)
    if (!best || c.rank > best->rank) best = &c;
  if (!best) return out;
  out.best = {best->T_model_scene, best->score, true, best->coverage};
  if (order == 0 || best->rank <= 0) return out;
  double runner_up = 0;
  for (const UprightCandidate& c : cands)
    if (YawDistance(c.yaw, best->yaw, order) > p.ambiguity_min_yaw_rad)
      runner_up = std::max(runner_up, c.rank);
  out.ambiguity = runner_up / best->rank;
  return out;
}

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

Matrix6 PriorInformation(const ModelAlignmentParams& p) {
  Matrix6 prior = Matrix6::Zero();
  prior.diagonal() << Eigen::Vector3d::Constant(
      1.0 / (p.information_prior_sigma_m * p.information_prior_sigma_m)),
      Eigen::Vector3d::Constant(1.0 /
                                (p.information_prior_sigma_rad * p.information_prior_sigma_rad));
  return prior;
}

Matrix6 Information(const Prepared& model, const Prepared& scene, const ModelAlignmentParams& p,
                    const Resolved& r, const Best& best) {
  return AlignmentInformation(scene.points, *model.index, model.points, model.normals,
                              best.T_model_scene, r.inlier, NeighbourRadius(r, model),
                              std::max(best.score.rmse_m, p.information_sigma_m),
                              p.information_prior_sigma_m, p.information_prior_sigma_rad);
}

}  // namespace

std::string ToString(ModelAlignmentTermination termination) {
  using T = ModelAlignmentTermination;
  switch (termination) {
    case T::kAligned:
      return "aligned";
    case T::kInvalidGuess:
      return "invalid_guess";
    case T::kTooFewPoints:
      return "too_few_points";
    case T::kNoExtent:
      return "no_extent";
    case T::kNoHypothesis:
      return "no_hypothesis";
    case T::kTooFewInliers:
      return "too_few_inliers";
    case T::kLowInlierRatio:
      return "low_inlier_ratio";
    case T::kHighFitnessRmse:
      return "high_fitness_rmse";
    case T::kTiltedFromGuess:
      return "tilted_from_guess";
    case T::kLowModelCoverage:
      return "low_model_coverage";
    case T::kAmbiguous:
      return "ambiguous";
  }
  return "unknown";
}

ModelAlignmentSummary AlignModel(const std::vector<Eigen::Vector3f>& model_points,
                                 const std::vector<Eigen::Vector3f>& scene_points,
                                 const ModelAlignmentParams& params,
                                 const std::optional<InitialGuess>& guess) {
  using T = ModelAlignmentTermination;
  CheckParams(params);
  const Clock::time_point t0 = Clock::now();
  ModelAlignmentSummary out;
  out.information = PriorInformation(params);
  if (guess) out.T_scene_model = guess->T_scene_model;
  auto reject = [&](T termination, const std::string& message) {
    out.termination = termination;
    out.message = message;
    out.time_ms = MsSince(t0);
    return out;
  };
  if (guess && (!guess->T_scene_model.R.allFinite() || !guess->T_scene_model.t.allFinite() ||
                !guess->viewpoint_scene.allFinite()))
    return reject(T::kInvalidGuess, "initial guess is not finite");
  const Points model_finite = FinitePoints(model_points);
  const Points scene_finite = FinitePoints(scene_points);
  if (static_cast<int>(model_finite.size()) < params.min_scene_points)
    return reject(T::kTooFewPoints, "too few finite model points (" +
                                        std::to_string(model_finite.size()) + " < " +
                                        std::to_string(params.min_scene_points) + ")");
  if (static_cast<int>(scene_finite.size()) < params.min_scene_points)
    return reject(T::kTooFewPoints, "too few finite scene points (" +
                                        std::to_string(scene_finite.size()) + " < " +
                                        std::to_string(params.min_scene_points) + ")");
  const double diagonal = BoundingDiagonal(model_finite);
  if (!(diagonal > 1e-6)) return reject(T::kNoExtent, "model has no extent");
  const Resolved r = Resolve(params, diagonal);
  const Eigen::Vector3f viewpoint =
      guess ? Eigen::Vector3f(guess->viewpoint_scene.cast<float>()) : Eigen::Vector3f::Zero();
  const double normal_radius = params.normal_radius_factor * r.voxel;
  const Prepared model = Prepare(model_finite, r.voxel, 20000, normal_radius, nullptr);
  const Prepared scene =
      Prepare(scene_finite, r.voxel, static_cast<size_t>(params.max_scene_points), normal_radius,
              &viewpoint);
  out.scene_points = static_cast<int>(scene.points.size());
  if (out.scene_points < params.min_scene_points)
    return reject(T::kTooFewPoints, "too few scene points after voxelisation (" +
                                        std::to_string(out.scene_points) + ")");
  if (BoundingDiagonal(scene.points) < 1e-6) return reject(T::kNoExtent, "scene has no extent");

  const bool upright = guess && params.method == ModelAlignmentMethod::kUpright;
  Best best;
  if (upright) {
    const int order = params.yaw_symmetry_order >= 0 ? params.yaw_symmetry_order
                                                     : DetectSymmetryPrepared(model, r);
    const UprightBest u = AlignUpright(model, scene, params, r, *guess, order);
    best = u.best;
    out.yaw_symmetry_order = u.order;
    out.ambiguity_ratio = u.ambiguity;
  } else {
    best = AlignPrepared(model, scene, params, r, guess);
  }
  if (!best.found)
    return reject(T::kNoHypothesis, "no alignment hypothesis (RANSAC found no consensus)");
  out.T_scene_model = best.T_model_scene.Inverse();
  out.fitness_rmse_m = best.score.rmse_m;
  out.inlier_ratio = best.score.inlier_ratio;
  out.information = Information(model, scene, params, r, best);
  out.model_coverage = best.coverage;
  if (best.score.inliers < params.min_scene_points)
    return reject(T::kTooFewInliers,
                  "too few inliers (" + std::to_string(best.score.inliers) + ")");
  if (out.inlier_ratio < params.min_inlier_ratio)
    return reject(T::kLowInlierRatio, Format("inlier ratio %.3f below %.3f", out.inlier_ratio,
                                             params.min_inlier_ratio));
  if (out.fitness_rmse_m > r.max_rmse)
    return reject(T::kHighFitnessRmse,
                  Format("fitness RMSE %.4f m above %.4f m", out.fitness_rmse_m, r.max_rmse));
  if (guess && Tilt(out.T_scene_model, *guess) > params.max_tilt_from_guess_rad)
    return reject(T::kTiltedFromGuess,
                  Format("model tilted %.3f rad from the guess's up axis (limit %.3f)",
                         Tilt(out.T_scene_model, *guess), params.max_tilt_from_guess_rad));
  if (params.min_model_coverage > 0 && out.model_coverage < params.min_model_coverage)
    return reject(T::kLowModelCoverage,
                  Format("model coverage %.3f below %.3f (the model is larger than the segment)",
                         out.model_coverage, params.min_model_coverage));
  if (upright && out.ambiguity_ratio > params.max_ambiguity_ratio)
    return reject(T::kAmbiguous,
                  Format("a symmetry-distinct yaw scores %.3f of the best (limit %.3f)",
                         out.ambiguity_ratio, params.max_ambiguity_ratio));
  out.termination = T::kAligned;
  out.time_ms = MsSince(t0);
  return out;
}

int DetectYawSymmetry(const std::vector<Eigen::Vector3f>& model_points,
                      const ModelAlignmentParams& params) {
  CheckParams(params);
  const Points finite = FinitePoints(model_points);
  const double diagonal = BoundingDiagonal(finite);
  if (static_cast<int>(finite.size()) < params.min_scene_points || !(diagonal > 1e-6)) return 1;
  const Resolved r = Resolve(params, diagonal);
  const Prepared model =
      Prepare(finite, r.voxel, 20000, params.normal_radius_factor * r.voxel, nullptr);
  return DetectSymmetryPrepared(model, r);
}

std::string ToString(ObjectMatchTermination termination) {
  using T = ObjectMatchTermination;
  switch (termination) {
    case T::kMatched:
      return "matched";
    case T::kTooFewPoints:
      return "too_few_points";
    case T::kNoExtent:
      return "no_extent";
    case T::kNoHypothesis:
      return "no_hypothesis";
    case T::kLowOverlap:
      return "low_overlap";
    case T::kHighFitnessRmse:
      return "high_fitness_rmse";
    case T::kNoUprightCandidate:
      return "no_upright_candidate";
    case T::kUprightRejected:
      return "upright_rejected";
    case T::kTilted:
      return "tilted";
    case T::kNoScene:
      return "no_scene";
    case T::kLowScore:
      return "low_score";
    case T::kAmbiguous:
      return "ambiguous";
  }
  return "unknown";
}

ObjectMatchSummary ObjectObjectMatch(const std::vector<Eigen::Vector3f>& model_a,
                                     const std::vector<Eigen::Vector3f>& model_b,
                                     const ModelAlignmentParams& params) {
  using T = ObjectMatchTermination;
  CheckParams(params);
  ObjectMatchSummary out;
  auto reject = [&](T termination, std::string message) {
    out.termination = termination;
    out.message = std::move(message);
    return out;
  };
  out.information = PriorInformation(params);
  const Points a = FinitePoints(model_a), b = FinitePoints(model_b);
  if (static_cast<int>(std::min(a.size(), b.size())) < params.min_scene_points)
    return reject(T::kTooFewPoints, "too few finite points (" + std::to_string(a.size()) + ", " +
                                        std::to_string(b.size()) + ")");
  const double diagonal = std::max(BoundingDiagonal(a), BoundingDiagonal(b));
  if (!(diagonal > 1e-6)) return reject(T::kNoExtent, "models have no extent");
  const Resolved r = Resolve(params, diagonal);
  const double normal_radius = params.normal_radius_factor * r.voxel;
  const size_t cap = static_cast<size_t>(std::max(params.max_scene_points, 16));
  const Prepared pa = Prepare(a, r.voxel, cap, normal_radius, nullptr);
  const Prepared pb = Prepare(b, r.voxel, cap, normal_radius, nullptr);
  // a as the scene (T_b_a found), then b as the scene (T_a_b found); score both ways.
  const Best ab = AlignPrepared(pb, pa, params, r, std::nullopt);
  const Best ba = AlignPrepared(pa, pb, params, r, std::nullopt);
  struct Both {
    Pose3 T_a_b;
    Score a_on_b, b_on_a;
    bool found = false;
  };
  auto both = [&](const Pose3& T_a_b) {
    Both x{T_a_b,
           ScoreAlignment(pa.points, *pb.index, pb.points, pb.normals, T_a_b.Inverse(), r.inlier,
                          NeighbourRadius(r, pb)),
           ScoreAlignment(pb.points, *pa.index, pa.points, pa.normals, T_a_b, r.inlier,
                          NeighbourRadius(r, pa)),
           true};
    return x;
  };
  Both chosen;
  for (const Both& x : {ab.found ? both(ab.T_model_scene.Inverse()) : Both{},
                        ba.found ? both(ba.T_model_scene) : Both{}}) {
    if (!x.found) continue;
    const double o = std::min(x.a_on_b.inlier_ratio, x.b_on_a.inlier_ratio);
    if (!chosen.found || o > std::min(chosen.a_on_b.inlier_ratio, chosen.b_on_a.inlier_ratio))
      chosen = x;
  }
  if (!chosen.found)
    return reject(T::kNoHypothesis, "no alignment hypothesis (RANSAC found no consensus)");
  out.T_a_b = chosen.T_a_b;
  out.fitness_rmse_m = std::max(chosen.a_on_b.rmse_m, chosen.b_on_a.rmse_m);
  out.overlap = std::min(chosen.a_on_b.inlier_ratio, chosen.b_on_a.inlier_ratio);
  // Information of T_a_b (xi in b's frame): a's points as the source against b.
  out.information = AlignmentInformation(
      pa.points, *pb.index, pb.points, pb.normals, chosen.T_a_b.Inverse(), r.inlier,
      NeighbourRadius(r, pb), std::max(out.fitness_rmse_m, params.information_sigma_m),
      params.information_prior_sigma_m, params.information_prior_sigma_rad);
  if (out.overlap < params.min_match_overlap)
    return reject(T::kLowOverlap,
                  Format("overlap %.3f below %.3f", out.overlap, params.min_match_overlap));
  if (out.fitness_rmse_m > r.max_rmse)
    return reject(T::kHighFitnessRmse,
                  Format("fitness RMSE %.4f m above %.4f m", out.fitness_rmse_m, r.max_rmse));
  out.termination = T::kMatched;
  return out;
}

}  // namespace rendezvous::objects
