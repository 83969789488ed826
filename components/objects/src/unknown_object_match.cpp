// Object-object match without known models (see unknown_object_match.h).
#include "rendezvous/objects/unknown_object_match.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <unordered_map>

#include "rendezvous/frontend/backprojection.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::objects {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

namespace {

// Gravity-aligned frame of a model: z = up, origin at the centroid; T_model_upright.
Pose3 UprightFrame(const Points& model, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = up.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z * z.x();
  if (x.norm() < 0.1) x = Eigen::Vector3d::UnitY() - z * z.y();
  x.normalize();
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : model) c += p.cast<double>();
  if (!model.empty()) c /= static_cast<double>(model.size());
  return Pose3(R, c);
}

double Tilt(const Pose3& T_a_b, const Eigen::Vector3d& up_a, const Eigen::Vector3d& up_b) {
  return std::acos(std::clamp(up_a.normalized().dot(T_a_b.R * up_b.normalized()), -1.0, 1.0));
}

Points Transform(const Pose3& T, const Points& points) {
  Points out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back((T * p.cast<double>()).cast<float>());
  return out;
}

}  // namespace

UprightMatch MatchUpright(const Points& model_a, const Eigen::Vector3d& up_a, const Points& model_b,
                          const Eigen::Vector3d& up_b, const UprightMatchParams& params) {
  const auto t0 = Clock::now();
  UprightMatch out;
  out.global = ObjectObjectMatch(model_a, model_b, params.align);
  out.global_tilt_rad = Tilt(out.global.T_a_b, up_a, up_b);
  if (out.global.matched() && out.global_tilt_rad <= params.max_tilt_rad) {
    out.match = out.global;
    out.tilt_rad = out.global_tilt_rad;
    out.overlap_a = out.overlap_b = out.global.overlap;
    out.method = "global";
    out.time_ms = MsSince(t0);
    return out;
  }
  out.method = "upright";
  const Pose3 T_a_ua = UprightFrame(model_a, up_a), T_b_ub = UprightFrame(model_b, up_b);
  const Points ua = Transform(T_a_ua.Inverse(), model_a), ub = Transform(T_b_ub.Inverse(), model_b);
  ModelAlignmentParams search = params.align;
  search.use_global = false;
  search.yaw_hypotheses = params.yaw_hypotheses;
  search.max_tilt_from_guess_rad = params.max_tilt_rad;
  search.min_model_coverage = 0.0;  // two partial models: the overlap test below decides
  search.min_inlier_ratio = params.align.min_match_overlap;
  ModelAlignmentParams rescore = search;
  rescore.yaw_hypotheses = 0;
  // Voxel, inlier distance from the larger model, as ObjectObjectMatch does (a, b alike).
  int best_dir = -1;
  double best_overlap = -1;
  ModelAlignmentSummary best_fwd, best_back;
  Pose3 best_T_ua_ub;
  for (int dir = 0; dir < 2; ++dir) {
    const Points& scene = dir == 0 ? ua : ub;
    const Points& model = dir == 0 ? ub : ua;
    // Origins at the centroids: the guess is identity up to the yaw.
    const ModelAlignmentSummary fwd =
        AlignModel(model, scene, search, InitialGuess{Pose3(), {0, 0, 0}, std::nullopt});
    const ModelAlignmentSummary back = AlignModel(
        scene, model, rescore, InitialGuess{fwd.T_scene_model.Inverse(), {0, 0, 0}, std::nullopt});
    const double overlap = std::min(fwd.inlier_ratio, back.inlier_ratio);
    if (overlap > best_overlap) {
      best_overlap = overlap;
      best_fwd = fwd;
      best_back = back;
      // dir 0: T_ua_ub = fwd.T (scene a, model b); dir 1: T_ub_ua = fwd.T.
      best_T_ua_ub = dir == 0 ? fwd.T_scene_model : fwd.T_scene_model.Inverse();
      out.overlap_a = dir == 0 ? fwd.inlier_ratio : back.inlier_ratio;
      out.overlap_b = dir == 0 ? back.inlier_ratio : fwd.inlier_ratio;
      best_dir = dir;
    }
  }
  ObjectMatchSummary& m = out.match;
  m.T_a_b = T_a_ua * best_T_ua_ub * T_b_ub.Inverse();
  m.fitness_rmse_m = std::max(best_fwd.fitness_rmse_m, best_back.fitness_rmse_m);
  m.overlap = std::min(out.overlap_a, out.overlap_b);
  // Information of T_a_b (right perturbation in frame b) from the forward alignment's
  // (right perturbation in its model frame): T_a_b Exp(eta) with eta = Ad(T_b_ub) xi.
  const Matrix6 Ad_ub_b = se3::Adjoint(T_b_ub.Inverse());
  Matrix6 info_ub = best_fwd.information;  // of T_ua_ub, frame ub
  if (best_dir == 1) {
    // fwd measured T_ub_ua (frame ua); its inverse T_ua_ub is perturbed by -Ad(T_ub_ua) xi.
    const Matrix6 Ad_inv = se3::Adjoint(best_fwd.T_scene_model).inverse();
    info_ub = Ad_inv.transpose() * best_fwd.information * Ad_inv;
  }
  m.information = Ad_ub_b.transpose() * info_ub * Ad_ub_b;
  m.information = (0.5 * (m.information + m.information.transpose())).eval();
  out.tilt_rad = Tilt(m.T_a_b, up_a, up_b);
  if (best_dir < 0) {
    m.termination = ObjectMatchTermination::kNoUprightCandidate;
    m.message = "no upright candidate";
  } else if (best_fwd.termination != ModelAlignmentTermination::kAligned ||
             best_back.termination != ModelAlignmentTermination::kAligned) {
    m.termination = ObjectMatchTermination::kUprightRejected;
    m.message = "upright alignment rejected (" +
                (best_fwd.termination != ModelAlignmentTermination::kAligned ? best_fwd.message
                                                                             : best_back.message) +
                ")";
  } else if (out.tilt_rad > params.max_tilt_rad) {
    m.termination = ObjectMatchTermination::kTilted;
    m.message = "tilt above max_tilt_rad";
  } else {
    m.termination = ObjectMatchTermination::kMatched;
  }
  out.time_ms = MsSince(t0);
  return out;
}

namespace {

// Uniform-grid point index: neighbours within r <= cell are among the 27 cells around a query.
class GridIndex {
 public:
  GridIndex(const Points& points, double cell) : points_(points), cell_(cell) {
    cells_.reserve(points.size());
    for (uint32_t i = 0; i < points_.size(); ++i) cells_[KeyOf(Cell(points_[i]))].push_back(i);
  }
  /// Nearest point within r (r <= cell); -1 when none.
  int Nearest(const Eigen::Vector3f& q, double r) const {
    const Eigen::Vector3i c = Cell(q);
    float best = static_cast<float>(r * r);
    int out = -1;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(KeyOf(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (uint32_t i : it->second) {
            const float d = (points_[i] - q).squaredNorm();
            if (d <= best) {
              best = d;
              out = static_cast<int>(i);
            }
          }
        }
    return out;
  }
  const Points& points() const { return points_; }

 private:
  Eigen::Vector3i Cell(const Eigen::Vector3f& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_)),
            static_cast<int>(std::floor(p.y() / cell_)),
            static_cast<int>(std::floor(p.z() / cell_))};
  }
  static int64_t KeyOf(const Eigen::Vector3i& c) {
    const int64_t o = 1 << 20;
    return ((c.x() + o) << 42) | ((c.y() + o) << 21) | (c.z() + o);
  }
  Points points_;
  double cell_;
  std::unordered_map<int64_t, std::vector<uint32_t>> cells_;
};

// At most n points, evenly thinned.
Points Thin(const Points& points, size_t n) {
  if (points.size() <= n || n == 0) return points;
  Points out;
  out.reserve(n);
  const double step = static_cast<double>(points.size()) / n;
  for (size_t k = 0; k < n; ++k) out.push_back(points[static_cast<size_t>(k * step)]);
  return out;
}

// Share of T * source within r of the index's points.
double OverlapShare(const Points& source, const Pose3& T, const GridIndex& target, double r) {
  if (source.empty()) return 0.0;
  size_t in = 0;
  for (const auto& p : source) in += target.Nearest((T * p.cast<double>()).cast<float>(), r) >= 0;
  return static_cast<double>(in) / source.size();
}

// Free-space consistency of T * points (scene b's object frame -> a's) against a's depth views:
// consistent / (consistent + in front of the measured surface by more than tol).
double FreeSpaceShare(const Points& points, const Pose3& T, const Scene& views, double tol) {
  size_t consistent = 0, violations = 0;
  std::vector<Pose3> T_c_o;
  for (const auto& T_oc : views.T_object_camera) T_c_o.push_back(T_oc.Inverse());
  const double s = views.view_stride;
  for (const auto& pf : points) {
    const Eigen::Vector3d p = T * pf.cast<double>();
    for (size_t v = 0; v < views.views.size(); ++v) {
      const Eigen::Vector3d c = T_c_o[v] * p;
      if (c.z() < 0.3) continue;
      const Eigen::Vector2d uv = views.K.Project(c);
      const int u = static_cast<int>(std::lround(uv.x() / s)),
                w = static_cast<int>(std::lround(uv.y() / s));
      const auto& img = views.views[v];
      if (u < 0 || w < 0 || u >= img.width || w >= img.height) continue;
      const float z = img.at(u, w);
      if (!(z > 0)) continue;
      if (c.z() < z - tol) {
        ++violations;
      } else if (c.z() <= z + tol) {
        ++consistent;
      }
    }
  }
  return consistent + violations > 0 ? static_cast<double>(consistent) / (consistent + violations)
                                     : 0.0;
}

// Best view pairs: frame j of `frames` (its points moved by T into the views' object frame)
// against depth view i of `views`: share of j's points within tol of i's measured depth.
struct PairScore {
  double share = 0.0;
  int frame = -1, view = -1;
};
std::vector<PairScore> ViewPairs(const Scene& frames, const Pose3& T, const Scene& views,
                                 double tol) {
  std::vector<PairScore> out;
  std::vector<Pose3> T_c_o;
  for (const auto& T_oc : views.T_object_camera) T_c_o.push_back(T_oc.Inverse());
  const double s = views.view_stride;
  for (size_t j = 0; j < frames.frame_points.size(); ++j) {
    const Points& pts = frames.frame_points[j];
    if (pts.empty()) continue;
    std::vector<Eigen::Vector3d> moved;
    moved.reserve(pts.size());
    for (const auto& p : pts) moved.push_back(T * p.cast<double>());
    for (size_t i = 0; i < views.views.size(); ++i) {
      const auto& img = views.views[i];
      size_t in = 0;
      for (const auto& p : moved) {
        const Eigen::Vector3d c = T_c_o[i] * p;
        if (c.z() < 0.3) continue;
        const Eigen::Vector2d uv = views.K.Project(c);
        const int u = static_cast<int>(std::lround(uv.x() / s)),
                  w = static_cast<int>(std::lround(uv.y() / s));
        if (u < 0 || w < 0 || u >= img.width || w >= img.height) continue;
        const float z = img.at(u, w);
        in += z > 0 && std::abs(c.z() - z) <= tol;
      }
      out.push_back({static_cast<double>(in) / std::max<size_t>(pts.size(), 300),
                     static_cast<int>(j), static_cast<int>(i)});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const PairScore& a, const PairScore& b) { return a.share > b.share; });
  return out;
}

// Mean of the top k pair shares over both directions; *best the best pair (a frame, b frame).
double ViewScore(const Scene& scene_a, const Scene& scene_b, const Pose3& T_a_b, double tol, int k,
                 PairScore* best_ab) {
  std::vector<PairScore> ab = ViewPairs(scene_b, T_a_b, scene_a, tol);  // b frames in a views
  std::vector<PairScore> ba =
      ViewPairs(scene_a, T_a_b.Inverse(), scene_b, tol);  // a frames in b views
  for (auto& p : ba) {
    std::swap(p.frame, p.view);  // (view = a frame, frame = b frame) like ab
  }
  std::vector<PairScore> all = ab;
  all.insert(all.end(), ba.begin(), ba.end());
  std::sort(all.begin(), all.end(),
            [](const PairScore& a, const PairScore& b) { return a.share > b.share; });
  if (all.empty()) return 0.0;
  if (best_ab) *best_ab = all.front();
  double sum = 0;
  const int n = std::min<int>(k, static_cast<int>(all.size()));
  for (int i = 0; i < n; ++i) sum += all[static_cast<size_t>(i)].share;
  return sum / n;
}

// A model's points (2 cm voxels) with unit normals: PCA of the neighbours within radius,
// oriented towards the cameras of its own scene that measured the point (their depth within
// tol of it, majority vote), else away from the model's centroid.
struct OrientedPoints {
  Points points;
  std::vector<Eigen::Vector3d> normals;
};
OrientedPoints OrientedModel(const Points& model, const Scene& own, double radius, double tol) {
  OrientedPoints out;
  out.points = discovery::VoxelGridFilter(model, 0.02);
  const Points& P = out.points;
  std::unordered_map<int64_t, std::vector<uint32_t>> cells;
  auto cell = [&](const Eigen::Vector3f& p) {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / radius)),
                           static_cast<int>(std::floor(p.y() / radius)),
                           static_cast<int>(std::floor(p.z() / radius)));
  };
  auto key = [](const Eigen::Vector3i& c) {
    const int64_t o = 1 << 20;
    return ((c.x() + o) << 42) | ((c.y() + o) << 21) | (c.z() + o);
  };
  for (uint32_t i = 0; i < P.size(); ++i) cells[key(cell(P[i]))].push_back(i);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : P) centroid += p.cast<double>();
  if (!P.empty()) centroid /= static_cast<double>(P.size());
  std::vector<Pose3> T_c_o;
  for (const auto& T : own.T_object_camera) T_c_o.push_back(T.Inverse());
  const double s = own.view_stride;
  out.normals.resize(P.size(), Eigen::Vector3d::UnitZ());
  for (size_t i = 0; i < P.size(); ++i) {
    const Eigen::Vector3i c = cell(P[i]);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int n = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells.end()) continue;
          for (uint32_t j : it->second) {
            if ((P[j] - P[i]).squaredNorm() > radius * radius) continue;
            const Eigen::Vector3d q = P[j].cast<double>();
            sum += q;
            outer += q * q.transpose();
            ++n;
          }
        }
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    if (n >= 3) {
      const Eigen::Vector3d mean = sum / n;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(outer / n - mean * mean.transpose());
      normal = es.eigenvectors().col(0).normalized();
    }
    const Eigen::Vector3d p = P[i].cast<double>();
    int vote = 0;
    for (size_t v = 0; v < own.views.size(); ++v) {
      const Eigen::Vector3d q = T_c_o[v] * p;
      if (q.z() < 0.3) continue;
      const Eigen::Vector2d uv = own.K.Project(q);
      const int u = static_cast<int>(std::lround(uv.x() / s)),
                w = static_cast<int>(std::lround(uv.y() / s));
      const auto& img = own.views[v];
      if (u < 0 || w < 0 || u >= img.width || w >= img.height) continue;
      const float z = img.at(u, w);
      if (!(z > 0) || std::abs(z - q.z()) > tol) continue;
      vote += normal.dot(own.T_object_camera[v].t - p) > 0 ? 1 : -1;
    }
    if (vote < 0 || (vote == 0 && normal.dot(p - centroid) < 0)) normal = -normal;
    out.normals[i] = normal;
  }
  return out;
}

// Visibility consistency of `src` (its object frame; T_dst_src into dst's object frame) in
// dst's depth views [f0, f1): the points expected visible (in front, in the image, facing the
// camera, not behind src itself by the z-buffer) against the measured depth.
struct ObjectViewCounts {
  long consistent = 0, violations = 0, occluded = 0;
};
ObjectViewCounts ObjectView(const OrientedPoints& src, const Pose3& T_dst_src, const Scene& dst,
                            size_t f0, size_t f1, const VerifiedMatchParams& params) {
  ObjectViewCounts out;
  const double s = dst.view_stride;
  std::vector<Eigen::Vector3d> c(src.points.size());
  std::vector<int> pu(src.points.size()), pv(src.points.size());
  for (size_t v = f0; v < f1 && v < dst.views.size(); ++v) {
    const Pose3 T = dst.T_object_camera[v].Inverse() * T_dst_src;
    const auto& img = dst.views[v];
    std::vector<float> zbuf(static_cast<size_t>(img.width) * img.height,
                            std::numeric_limits<float>::infinity());
    for (size_t i = 0; i < src.points.size(); ++i) {
      c[i] = T * src.points[i].cast<double>();
      pu[i] = -1;
      if (c[i].z() < 0.3) continue;
      const Eigen::Vector2d uv = dst.K.Project(c[i]);
      const int u = static_cast<int>(std::lround(uv.x() / s)),
                w = static_cast<int>(std::lround(uv.y() / s));
      if (u < 0 || w < 0 || u >= img.width || w >= img.height) continue;
      pu[i] = u;
      pv[i] = w;
      // Splat the 2 cm voxel over its footprint at this depth.
      const int r =
          std::clamp(static_cast<int>(std::lround(0.6 * 0.02 * dst.K.fx() / (s * c[i].z()))), 0, 3);
      for (int dv = -r; dv <= r; ++dv)
        for (int du = -r; du <= r; ++du) {
          const int uu = u + du, vv = w + dv;
          if (uu < 0 || vv < 0 || uu >= img.width || vv >= img.height) continue;
          float& zb = zbuf[static_cast<size_t>(vv) * img.width + uu];
          zb = std::min(zb, static_cast<float>(c[i].z()));
        }
    }
    for (size_t i = 0; i < src.points.size(); ++i) {
      if (pu[i] < 0) continue;
      const Eigen::Vector3d n = T.R * src.normals[i];
      if (n.dot(-c[i].normalized()) < params.object_view_min_facing) continue;
      if (c[i].z() >
          zbuf[static_cast<size_t>(pv[i]) * img.width + pu[i]] + params.object_view_occlusion_m)
        continue;
      const float d = img.at(pu[i], pv[i]);
      if (!(d > 0)) continue;
      if (std::abs(d - c[i].z()) <= params.object_view_tol_m) {
        ++out.consistent;
      } else if (d > c[i].z()) {
        ++out.violations;
      } else {
        ++out.occluded;
      }
    }
  }
  return out;
}

// Frame-to-frame object consistency: segments of frames [j0, j1) of `frames` (moved by T into
// views' object frame) in depth views [i0, i1): per pair, share of the segment within tol of
// the measured depth; all pairs.
std::vector<double> FrameObjectPairs(const Scene& frames, size_t j0, size_t j1, const Pose3& T,
                                     const Scene& views, size_t i0, size_t i1, double tol,
                                     double violation_weight) {
  std::vector<double> out;
  const double s = views.view_stride;
  for (size_t j = j0; j < j1 && j < frames.frame_object.size(); ++j) {
    const Points& pts = frames.frame_object[j];
    if (pts.size() < 100) continue;
    for (size_t i = i0; i < i1 && i < views.views.size(); ++i) {
      const Pose3 Tc = views.T_object_camera[i].Inverse() * T;
      const auto& img = views.views[i];
      size_t in = 0, through = 0;
      for (const auto& pf : pts) {
        const Eigen::Vector3d c = Tc * pf.cast<double>();
        if (c.z() < 0.3) continue;
        const Eigen::Vector2d uv = views.K.Project(c);
        const int u = static_cast<int>(std::lround(uv.x() / s)),
                  w = static_cast<int>(std::lround(uv.y() / s));
        if (u < 0 || w < 0 || u >= img.width || w >= img.height) continue;
        const float z = img.at(u, w);
        in += z > 0 && std::abs(c.z() - z) <= tol;
        through += z > 0 && z > c.z() + tol;  // the view saw through the point
      }
      out.push_back((static_cast<double>(in) - violation_weight * static_cast<double>(through)) /
                    pts.size());
    }
  }
  return out;
}

// Trimmed point-to-point ICP (Umeyama/Kabsch), three stages from max_d to min_d: refines
// T_target_source.
Pose3 PointIcp(const Points& source, const Points& target, Pose3 T, double max_d, double min_d,
               int iterations) {
  for (int stage = 0; stage < 3; ++stage) {
    const double d = max_d * std::pow(min_d / max_d, stage / 2.0);
    const GridIndex index(target, d);
    for (int it = 0; it < iterations; ++it) {
      std::vector<Eigen::Vector3d> moved, matched;
      for (const auto& pf : source) {
        const Eigen::Vector3d p = T * pf.cast<double>();
        const int j = index.Nearest(p.cast<float>(), d);
        if (j < 0) continue;
        moved.push_back(p);
        matched.push_back(target[static_cast<size_t>(j)].cast<double>());
      }
      if (moved.size() < 10) break;
      const Pose3 step = se3::FitRigid(moved, matched).T_q_p;
      T = step * T;
      if (Eigen::AngleAxisd(step.R).angle() < 1e-5 && step.t.norm() < 1e-5) break;
    }
  }
  return T;
}

Eigen::Matrix3d RotZ(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

bool Near(const Pose3& A, const Pose3& B, double deg, double m) {
  const Pose3 e = A.Inverse() * B;
  return Eigen::AngleAxisd(e.R).angle() * 180.0 / M_PI < deg && e.t.norm() < m;
}

}  // namespace

Scene BuildScene(const discovery::ObjectModel& model, const Eigen::Vector4d& floor_odom,
                 const CameraInfo& K, const std::vector<SceneFrame>& frames,
                 const SceneParams& params) {
  return BuildScene(model.Points(), model.T_world_object(), model.CentroidWorld(), floor_odom, K,
                    frames, params);
}

Scene BuildScene(const Points& object_points, const Pose3& T_odom_object,
                 const Eigen::Vector3d& centre, const Eigen::Vector4d& floor_odom,
                 const CameraInfo& K, const std::vector<SceneFrame>& frames,
                 const SceneParams& params) {
  Scene scene;
  scene.K = K;
  scene.view_stride = params.view_stride;
  const Pose3 T_object_odom = T_odom_object.Inverse();
  const Eigen::Vector3d n = floor_odom.head<3>();
  std::optional<GridIndex> object_index;
  if (params.exclude_object_m > 0) {
    Points world;
    for (const auto& p : object_points)
      world.push_back((T_odom_object * p.cast<double>()).cast<float>());
    object_index.emplace(world, params.exclude_object_m);
  }
  frontend::CloudParams cp;
  cp.stride = params.stride;
  cp.max_depth_m = params.cloud_max_depth_m;
  Points all;
  for (std::size_t k = 0; k < frames.size(); k += static_cast<std::size_t>(params.frame_step)) {
    if (!frames[k].depth)
      throw ProblemError("BuildScene: frame " + std::to_string(k) + " has no depth");
    const frontend::DepthImage& depth = *frames[k].depth;
    const Pose3& T_oc = frames[k].T_odom_camera;
    Points frame;
    for (const auto& pc : frontend::DepthToCloud(depth, scene.K, cp)) {
      const Eigen::Vector3d q = T_oc * pc.cast<double>();
      const double h = n.dot(q) + floor_odom[3];
      if (params.remove_floor && h < params.floor_band_m) continue;
      const Eigen::Vector3d d = (q - centre) - n * n.dot(q - centre);
      if (d.norm() > params.radius_m) continue;
      if (object_index && object_index->Nearest(q.cast<float>(), params.exclude_object_m) >= 0)
        continue;
      frame.push_back((T_object_odom * q).cast<float>());
    }
    frame = discovery::VoxelGridFilter(frame, params.voxel_m);
    all.insert(all.end(), frame.begin(), frame.end());
    {
      frontend::CloudParams fp = cp;
      fp.stride = params.frame_points_stride;
      fp.max_depth_m = params.frame_max_depth_m;
      Points fpts;
      for (const auto& pc : frontend::DepthToCloud(depth, scene.K, fp)) {
        const Eigen::Vector3d q = T_oc * pc.cast<double>();
        if (n.dot(q) + floor_odom[3] < params.floor_band_m) continue;
        if (object_index && object_index->Nearest(q.cast<float>(), params.exclude_object_m) >= 0)
          continue;
        fpts.push_back((T_object_odom * q).cast<float>());
      }
      scene.frame_points.push_back(std::move(fpts));
    }
    frontend::DepthImage view(depth.width / params.view_stride, depth.height / params.view_stride);
    for (int v = 0; v < view.height; ++v)
      for (int u = 0; u < view.width; ++u) {
        const float z = depth.at(u * params.view_stride, v * params.view_stride);
        view.at(u, v) = (std::isfinite(z) && z > 0.2f && z < params.frame_max_depth_m) ? z : 0.0f;
      }
    scene.views.push_back(std::move(view));
    {
      Points seg;
      for (const auto& pc : Thin(frames[k].segment, 2000))
        seg.push_back((T_object_odom * (T_oc * pc.cast<double>())).cast<float>());
      scene.frame_object.push_back(std::move(seg));
    }
    scene.T_object_camera.push_back(T_object_odom * T_oc);
  }
  scene.points = discovery::VoxelGridFilter(all, params.voxel_m);
  return scene;
}

Scene SceneFromViews(const discovery::ModelDescriptor& object, const Eigen::Vector4d& floor_odom,
                     const std::vector<discovery::KeyframeView>& views, const SceneParams& params) {
  if (views.empty()) throw ProblemError("SceneFromViews: no views");
  const discovery::KeyframeView& first = views.front();
  const int s = static_cast<int>(first.stride);
  for (const auto& v : views) {
    if (v.stride != first.stride || v.width != first.width || v.height != first.height ||
        v.fx != first.fx || v.fy != first.fy || v.cx != first.cx || v.cy != first.cy)
      throw ProblemError("SceneFromViews: keyframe " + std::to_string(v.keyframe) +
                         "'s view differs in size or camera from keyframe " +
                         std::to_string(first.keyframe) + "'s");
  }
  for (const auto& [name, stride] : {std::pair<const char*, int>{"stride", params.stride},
                                     {"view_stride", params.view_stride},
                                     {"frame_points_stride", params.frame_points_stride}}) {
    if (stride % s != 0)
      throw ProblemError(std::string("SceneFromViews: scene ") + name + " " +
                         std::to_string(stride) + " is not a multiple of the views' stride " +
                         std::to_string(s));
  }
  // The same pixels BuildScene reads from the full images: every stride-th camera pixel is
  // every (stride / s)-th view pixel, through the view's pinhole (the camera's divided by s).
  SceneParams p = params;
  p.stride /= s;
  p.view_stride /= s;
  p.frame_points_stride /= s;
  std::vector<frontend::DepthImage> depths(views.size());
  std::vector<SceneFrame> frames(views.size());
  for (std::size_t k = 0; k < views.size(); ++k) {
    depths[k].width = static_cast<int>(views[k].width);
    depths[k].height = static_cast<int>(views[k].height);
    depths[k].depth_m = discovery::DepthMetres(views[k]);
    frames[k].T_odom_camera = views[k].T_odom_camera;
    frames[k].depth = &depths[k];
    frames[k].segment = discovery::SegmentPoints(views[k]);
  }
  const Points points = discovery::DescriptorPoints(object);
  Eigen::Vector3d centre_object = Eigen::Vector3d::Zero();
  for (const auto& q : points) centre_object += q.cast<double>();
  if (!points.empty()) centre_object /= static_cast<double>(points.size());
  Scene scene = BuildScene(points, object.T_odom_object, object.T_odom_object * centre_object,
                           floor_odom, discovery::ViewCamera(first), frames, p);
  // The views' pixels are the scene's: stride 1 on the view camera.
  return scene;
}

RelativePoseFactor ObservationFactor(const Points& model, const Pose3& T_odom_object,
                                     const Pose3& T_odom_camera, const Points& segment,
                                     const Key& pose, const Key& object,
                                     const ObservationParams& params, bool* aligned) {
  ModelAlignmentParams ap;
  ap.use_global = false;
  ap.yaw_hypotheses = 0;  // the model's axes are the odometry's, not upright
  ap.max_tilt_from_guess_rad = M_PI;
  ap.min_model_coverage = 0.0;  // a full model seen from one side
  RelativePoseFactor f;
  f.from = pose;
  f.to = object;
  const Pose3 guess = T_odom_camera.Inverse() * T_odom_object;
  f.T_from_to = guess;
  f.information = Matrix6::Zero();
  f.information.diagonal() << Eigen::Vector3d::Constant(std::pow(params.sigma_t_m, -2)),
      Eigen::Vector3d::Constant(std::pow(params.sigma_r_rad, -2));
  bool ok = false;
  if (params.align && !segment.empty()) {
    const ModelAlignmentSummary a =
        AlignModel(model, segment, ap, InitialGuess{guess, {0, 0, 0}, std::nullopt});
    if (a.termination == ModelAlignmentTermination::kAligned) {
      f.T_from_to = a.T_scene_model;
      f.information = a.information;
      ok = true;
    }
  }
  if (aligned) *aligned = ok;
  f.ComputeIsotropicWeights();
  return f;
}

double ScoreAt(const Points& model_a, const Scene& scene_a, const Points& model_b,
               const Scene& scene_b, const Pose3& T_a_b, const VerifiedMatchParams& params,
               Hypothesis* h) {
  Points comb_a = scene_a.points, comb_b = scene_b.points;
  comb_a.insert(comb_a.end(), model_a.begin(), model_a.end());
  comb_b.insert(comb_b.end(), model_b.begin(), model_b.end());
  comb_a =
      Thin(discovery::VoxelGridFilter(comb_a, 0.02), static_cast<size_t>(params.max_score_points));
  comb_b =
      Thin(discovery::VoxelGridFilter(comb_b, 0.02), static_cast<size_t>(params.max_score_points));
  const GridIndex ia(scene_a.points, params.scene_inlier_m),
      ib(scene_b.points, params.scene_inlier_m);
  const size_t n = static_cast<size_t>(params.max_score_points);
  h->scene_overlap_ab = OverlapShare(Thin(scene_b.points, n), T_a_b, ia, params.scene_inlier_m);
  h->scene_overlap_ba =
      OverlapShare(Thin(scene_a.points, n), T_a_b.Inverse(), ib, params.scene_inlier_m);
  h->free_space_ab = FreeSpaceShare(comb_b, T_a_b, scene_a, params.free_space_tolerance_m);
  h->free_space_ba =
      FreeSpaceShare(comb_a, T_a_b.Inverse(), scene_b, params.free_space_tolerance_m);
  h->score = std::min(h->scene_overlap_ab, h->scene_overlap_ba) *
             std::min(h->free_space_ab, h->free_space_ba);
  PairScore best;
  h->view_score =
      ViewScore(scene_a, scene_b, T_a_b, params.free_space_tolerance_m, params.view_pairs, &best);
  h->best_pair_a = best.view;
  h->best_pair_b = best.frame;
  h->best_pair_share = best.share;
  if (params.use_view_score) h->score = h->view_score;
  {
    const OrientedPoints oa = OrientedModel(model_a, scene_a, params.object_view_normal_radius_m,
                                            params.object_view_tol_m);
    const OrientedPoints ob = OrientedModel(model_b, scene_b, params.object_view_normal_radius_m,
                                            params.object_view_tol_m);
    const size_t N = params.object_view_frames > 0 ? static_cast<size_t>(params.object_view_frames)
                                                   : std::numeric_limits<size_t>::max();
    const size_t na = scene_a.views.size(), nb = scene_b.views.size();
    // a's model in b's first N frames; b's model in a's last N frames.
    const ObjectViewCounts ab =
        ObjectView(oa, T_a_b.Inverse(), scene_b, 0, std::min(N, nb), params);
    const ObjectViewCounts ba = ObjectView(ob, T_a_b, scene_a, na - std::min(N, na), na, params);
    auto frac = [](const ObjectViewCounts& k) {
      const long all = k.consistent + k.violations + k.occluded;
      return all > 0 ? static_cast<double>(k.consistent) / all : 0.0;
    };
    auto free = [](const ObjectViewCounts& k) {
      const long all = k.consistent + k.violations;
      return all > 0 ? static_cast<double>(k.consistent) / all : 0.0;
    };
    h->object_view_ab = frac(ab);
    h->object_view_ba = frac(ba);
    h->object_free_ab = free(ab);
    h->object_free_ba = free(ba);
    h->object_consistent_ab = ab.consistent;
    h->object_violations_ab = ab.violations;
    h->object_occluded_ab = ab.occluded;
    h->object_consistent_ba = ba.consistent;
    h->object_violations_ba = ba.violations;
    h->object_occluded_ba = ba.occluded;
    if (params.use_object_view_score) h->score = std::min(h->object_view_ab, h->object_view_ba);
    // Frame-to-frame: b's first N frames against a's last N.
    const size_t jb = std::min(N, nb), ia0 = na - std::min(N, na);
    auto frame_score = [&](const Pose3& T, double vw) {
      std::vector<double> all =
          FrameObjectPairs(scene_b, 0, jb, T, scene_a, ia0, na, params.object_view_tol_m, vw);
      const std::vector<double> ba2 = FrameObjectPairs(scene_a, ia0, na, T.Inverse(), scene_b, 0,
                                                       jb, params.object_view_tol_m, vw);
      all.insert(all.end(), ba2.begin(), ba2.end());
      std::sort(all.begin(), all.end(), std::greater<double>());
      double sum = 0;
      const size_t k = std::min<size_t>(static_cast<size_t>(params.view_pairs), all.size());
      for (size_t q = 0; q < k; ++q) sum += all[q];
      return k > 0 ? sum / k : 0.0;
    };
    h->frame_object_score = frame_score(T_a_b, 0.0);
    h->frame_object_free = frame_score(T_a_b, 1.0);
    Points src, dst;
    for (size_t j = 0; j < jb; ++j)
      src.insert(src.end(), scene_b.frame_object[j].begin(), scene_b.frame_object[j].end());
    for (size_t i = ia0; i < na; ++i)
      dst.insert(dst.end(), scene_a.frame_object[i].begin(), scene_a.frame_object[i].end());
    src = Thin(discovery::VoxelGridFilter(src, 0.01), 6000);
    dst = discovery::VoxelGridFilter(dst, 0.01);
    h->T_a_b_junction_icp = T_a_b;
    if (params.junction_icp_diagnostic && !src.empty() && !dst.empty())
      h->T_a_b_junction_icp = PointIcp(src, dst, T_a_b, 0.10, 0.03, 15);
    h->frame_object_score_icp = frame_score(h->T_a_b_junction_icp, 0.0);
    h->frame_object_free_icp = frame_score(h->T_a_b_junction_icp, 1.0);
    if (params.use_frame_object_score) h->score = h->frame_object_free;
  }
  return h->score;
}

VerifiedMatch MatchVerified(const Points& model_a, const Eigen::Vector3d& up_a,
                            const Scene& scene_a, const Points& model_b,
                            const Eigen::Vector3d& up_b, const Scene& scene_b,
                            const VerifiedMatchParams& params) {
  auto t0 = Clock::now();
  VerifiedMatch out;
  ObjectMatchSummary& m = out.match;
  // 1. Candidates from the yaws about the floor normal, objects only.
  const Pose3 T_a_ua = UprightFrame(model_a, up_a), T_b_ub = UprightFrame(model_b, up_b);
  const Points ua = Transform(T_a_ua.Inverse(), model_a), ub = Transform(T_b_ub.Inverse(), model_b);
  ModelAlignmentParams search = params.align;
  search.use_global = false;
  search.yaw_hypotheses = 1;
  search.max_tilt_from_guess_rad = params.max_tilt_rad;
  search.min_model_coverage = 0.0;
  search.min_inlier_ratio = 0.0;  // the gate below decides
  const Points thin_a = Thin(model_a, static_cast<size_t>(params.max_score_points));
  const Points thin_b = Thin(model_b, static_cast<size_t>(params.max_score_points));
  const GridIndex index_a(model_a, params.object_inlier_m),
      index_b(model_b, params.object_inlier_m);
  std::vector<Hypothesis> all;
  for (int k = 0; k < params.yaw_hypotheses; ++k) {
    const double yaw = 2.0 * M_PI * k / params.yaw_hypotheses;
    const ModelAlignmentSummary fwd = AlignModel(
        ub, ua, search,
        InitialGuess{Pose3(RotZ(yaw), Eigen::Vector3d::Zero()), {0, 0, 0}, std::nullopt});
    if (!fwd.T_scene_model.R.allFinite() || !fwd.T_scene_model.t.allFinite()) continue;
    Hypothesis h;
    h.yaw_deg = yaw * 180.0 / M_PI;
    h.T_a_b_object = T_a_ua * fwd.T_scene_model * T_b_ub.Inverse();
    h.T_a_b = h.T_a_b_object;
    h.fitness_rmse_m = fwd.fitness_rmse_m;
    h.overlap_b = OverlapShare(thin_b, h.T_a_b_object, index_a, params.object_inlier_m);
    h.overlap_a = OverlapShare(thin_a, h.T_a_b_object.Inverse(), index_b, params.object_inlier_m);
    h.tilt_rad = Tilt(h.T_a_b_object, up_a, up_b);
    const Matrix6 Ad_ub_b = se3::Adjoint(T_b_ub.Inverse());
    h.information = Ad_ub_b.transpose() * fwd.information * Ad_ub_b;
    h.information = (0.5 * (h.information + h.information.transpose())).eval();
    all.push_back(h);
  }
  auto object_rank = [](const Hypothesis& h) { return std::min(h.overlap_a, h.overlap_b); };
  std::sort(all.begin(), all.end(), [&](const Hypothesis& x, const Hypothesis& y) {
    return object_rank(x) > object_rank(y);
  });
  for (const auto& h : all) {
    bool dup = false;
    for (const auto& k : out.hypotheses)
      dup |= Near(h.T_a_b_object, k.T_a_b_object, params.dedupe_deg, params.dedupe_m);
    if (!dup && static_cast<int>(out.hypotheses.size()) < params.max_hypotheses)
      out.hypotheses.push_back(h);
  }
  out.candidates_ms = MsSince(t0);
  if (out.hypotheses.empty()) {
    m.termination = ObjectMatchTermination::kNoUprightCandidate;
    m.message = "no object candidate";
    return out;
  }
  // 2. Object gate.
  bool any_gated = false;
  for (auto& h : out.hypotheses) {
    h.gated = object_rank(h) >= params.min_object_overlap && h.tilt_rad <= params.max_tilt_rad;
    any_gated |= h.gated;
  }
  if (!any_gated) {
    const auto& h = out.hypotheses.front();
    m.T_a_b = h.T_a_b_object;
    m.overlap = object_rank(h);
    m.fitness_rmse_m = h.fitness_rmse_m;
    m.information = h.information;
    char buf[160];
    std::snprintf(buf, sizeof buf, "object gate: best object overlap %.3f below %.3f", m.overlap,
                  params.min_object_overlap);
    m.termination = ObjectMatchTermination::kLowOverlap;
    m.message = buf;
    return out;
  }
  if (scene_a.points.empty() || scene_b.points.empty()) {
    m.termination = ObjectMatchTermination::kNoScene;
    m.message = "no scene to verify the object candidates";
    const auto& h = out.hypotheses.front();
    m.T_a_b = h.T_a_b_object;
    m.overlap = object_rank(h);
    return out;
  }
  // 3. Verification with the scenes.
  t0 = Clock::now();
  Points comb_a = scene_a.points, comb_b = scene_b.points;
  comb_a.insert(comb_a.end(), model_a.begin(), model_a.end());
  comb_b.insert(comb_b.end(), model_b.begin(), model_b.end());
  comb_a = discovery::VoxelGridFilter(comb_a, 0.02);
  comb_b = discovery::VoxelGridFilter(comb_b, 0.02);
  const Points icp_b = Thin(comb_b, static_cast<size_t>(params.max_score_points));
  for (auto& h : out.hypotheses) {
    h.score_before_icp = ScoreAt(model_a, scene_a, model_b, scene_b, h.T_a_b_object, params, &h);
    h.view_score_before_icp = h.view_score;
    h.T_a_b = h.T_a_b_object;
    if (params.scene_icp) {
      h.T_a_b = PointIcp(icp_b, comb_a, h.T_a_b_object, params.icp_max_m, params.icp_min_m,
                         params.icp_iterations);
      ScoreAt(model_a, scene_a, model_b, scene_b, h.T_a_b, params, &h);
    }
  }
  // 4. Best gated candidate against the best other one.
  for (int i = 0; i < static_cast<int>(out.hypotheses.size()); ++i) {
    const auto& h = out.hypotheses[static_cast<size_t>(i)];
    if (h.gated &&
        (out.chosen < 0 || h.score > out.hypotheses[static_cast<size_t>(out.chosen)].score))
      out.chosen = i;
  }
  const Hypothesis& best = out.hypotheses[static_cast<size_t>(out.chosen)];
  for (int i = 0; i < static_cast<int>(out.hypotheses.size()); ++i) {
    const auto& h = out.hypotheses[static_cast<size_t>(i)];
    if (i == out.chosen || Near(h.T_a_b, best.T_a_b, params.dedupe_deg, params.dedupe_m)) continue;
    if (out.runner_up < 0 || h.score > out.hypotheses[static_cast<size_t>(out.runner_up)].score)
      out.runner_up = i;
  }
  const double second =
      out.runner_up < 0 ? 0.0 : out.hypotheses[static_cast<size_t>(out.runner_up)].score;
  out.ratio = second > 0 ? best.score / second : std::numeric_limits<double>::infinity();
  m.T_a_b = best.T_a_b;
  m.overlap = object_rank(best);
  m.fitness_rmse_m = best.fitness_rmse_m;
  m.information = best.information;
  out.verify_ms = MsSince(t0);
  char buf[200];
  if (best.score < params.min_score) {
    std::snprintf(buf, sizeof buf, "verification: best score %.3f below %.3f", best.score,
                  params.min_score);
    m.termination = ObjectMatchTermination::kLowScore;
    m.message = buf;
  } else if (out.ratio < params.min_ratio) {
    std::snprintf(buf, sizeof buf, "verification: best score %.3f not %.2fx the runner-up's %.3f",
                  best.score, params.min_ratio, second);
    m.termination = ObjectMatchTermination::kAmbiguous;
    m.message = buf;
  } else if (Tilt(m.T_a_b, up_a, up_b) > params.max_tilt_rad) {
    m.termination = ObjectMatchTermination::kTilted;
    m.message = "tilt above max_tilt_rad after the scene ICP";
  } else {
    m.termination = ObjectMatchTermination::kMatched;
  }
  return out;
}

Points BoxSurface(const Eigen::Vector3d& sides_m, double spacing_m) {
  Points out;
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int sign : {-1, 1})
      for (double u = -0.5 * sides_m[a1]; u <= 0.5 * sides_m[a1] + 1e-9; u += spacing_m)
        for (double v = -0.5 * sides_m[a2]; v <= 0.5 * sides_m[a2] + 1e-9; v += spacing_m) {
          Eigen::Vector3d p;
          p[axis] = 0.5 * sign * sides_m[axis];
          p[a1] = u;
          p[a2] = v;
          out.push_back(p.cast<float>());
        }
  }
  return out;
}

}  // namespace rendezvous::objects
