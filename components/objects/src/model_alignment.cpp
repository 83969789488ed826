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
  IcpStages stages;
  stages.max_distance_m = r.icp_max;
  stages.min_distance_m = r.icp_min;
  stages.iterations = p.icp_iterations;
  stages.convergence_m = p.icp_convergence_m;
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

  const Best best = AlignPrepared(model, scene, params, r, guess);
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
  out.termination = T::kAligned;
  out.time_ms = MsSince(t0);
  return out;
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
