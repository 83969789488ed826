// ICP (Besl and McKay 1992; point-to-plane: Chen and Medioni 1992), scores and information.
#include "icp.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "rendezvous/interfaces/se3.h"
#include "rendezvous/interfaces/so3.h"

namespace rendezvous::objects {
namespace {

// Point-to-plane residual of a transformed source point q (target frame): nearest target
// point within radius, residual n . (q - p). False for an outlier.
bool PlaneResidual(const Eigen::Vector3d& q, const PointIndex& index, const Points& target,
                   const Points& normals, double radius, double* r, int* j) {
  float sq = 0;
  *j = index.Nearest(q.cast<float>(), &sq);
  if (*j < 0 || sq > radius * radius) return false;
  *r = normals[*j].cast<double>().dot(q - target[*j].cast<double>());
  return true;
}

// Distance to the sampled surface: the normal part, plus the tangential offset beyond
// `half_spacing` (a point past the model's edge is not on the model).
bool SurfaceResidual(const Eigen::Vector3d& q, const PointIndex& index, const Points& target,
                     const Points& normals, double radius, double half_spacing, double* r) {
  int j = -1;
  double plane = 0;
  if (!PlaneResidual(q, index, target, normals, radius, &plane, &j)) return false;
  const double e2 = (q - target[j].cast<double>()).squaredNorm();
  const double tangential = std::sqrt(std::max(0.0, e2 - plane * plane));
  const double excess = std::max(0.0, tangential - half_spacing);
  *r = std::sqrt(plane * plane + excess * excess);
  return true;
}

// True when the step dT (applied on the left, giving T) moved every source point less than
// `limit`: the stage has converged.
bool StepMovedLessThan(const Points& source, const Pose3& T, const Pose3& dT, double limit) {
  const Pose3 undo = dT.Inverse();
  for (const Eigen::Vector3f& qs : source) {
    const Eigen::Vector3d q = T * qs.cast<double>();
    if ((q - undo * q).norm() >= limit) return false;
  }
  return true;
}

}  // namespace

Pose3 RefineIcp(const Points& source, const Points& target, const Points& target_normals,
                const PointIndex& target_index, const Pose3& T_target_source,
                const IcpStages& stages) {
  Pose3 T = T_target_source;
  if (source.size() < 3 || target_index.size() < 3) return T;
  const double d_max = std::max(stages.max_distance_m, stages.min_distance_m);
  const double d_min = std::min(stages.max_distance_m, stages.min_distance_m);
  const double distances[3] = {d_max, std::sqrt(d_max * d_min), d_min};
  Eigen::Matrix3Xd src(3, source.size()), dst(3, source.size());
  for (int stage = 0; stage < 3; ++stage) {
    const double d = distances[stage];
    for (int it = 0; it < stages.iterations; ++it) {
      Pose3 dT;
      if (stage == 0) {
        int n = 0;
        for (const Eigen::Vector3f& qs : source) {
          const Eigen::Vector3d q = T * qs.cast<double>();
          float sq = 0;
          const int j = target_index.Nearest(q.cast<float>(), &sq);
          if (j < 0 || sq > d * d) continue;
          src.col(n) = q;
          dst.col(n) = target[j].cast<double>();
          ++n;
        }
        if (n < 3) break;
        dT = se3::FitRigid(src.leftCols(n), dst.leftCols(n)).T_q_p;
        if (!dT.R.allFinite() || !dT.t.allFinite()) break;
      } else {
        Matrix6 A = Matrix6::Zero();
        Vector6 b = Vector6::Zero();
        int n = 0;
        for (const Eigen::Vector3f& qs : source) {
          const Eigen::Vector3d q = T * qs.cast<double>();
          double r = 0;
          int j = -1;
          if (!PlaneResidual(q, target_index, target, target_normals, d, &r, &j)) continue;
          const Eigen::Vector3d nj = target_normals[j].cast<double>();
          Vector6 J;
          J << nj, q.cross(nj);
          A += J * J.transpose();
          b += J * r;
          ++n;
        }
        if (n < 6) break;
        // Damping keeps unobservable directions (a cylinder's yaw, a plane's slide) still.
        A.diagonal().array() += 1e-6 * A.trace() / 6 + 1e-12;
        const Vector6 x = -A.ldlt().solve(b);
        if (!x.allFinite()) break;
        dT = Pose3(so3::Exp(x.tail<3>()), x.head<3>());
      }
      T = dT * T;
      if (StepMovedLessThan(source, T, dT, stages.convergence_m)) break;
    }
  }
  return T;
}

Pose3 PlaceOnSupport(const Pose3& T_target_source, const UprightSupport& support) {
  const Eigen::Vector3d n = support.plane_source.head<3>();
  const Eigen::Vector3d p0 = -support.plane_source[3] * n;  // on the plane (n unit)
  Pose3 T = T_target_source;
  T.t.z() += support.target_bottom_z - (T * p0).z();
  return T;
}

Pose3 RefineIcpUpright(const Points& source, const Points& target, const Points& target_normals,
                       const PointIndex& target_index, const Pose3& T_target_source,
                       const IcpStages& stages, const UprightSupport* support) {
  Pose3 T = support ? PlaceOnSupport(T_target_source, *support) : T_target_source;
  if (source.size() < 3 || target_index.size() < 3) return T;
  const double d_max = std::max(stages.max_distance_m, stages.min_distance_m);
  const double d_min = std::min(stages.max_distance_m, stages.min_distance_m);
  const double distances[3] = {d_max, std::sqrt(d_max * d_min), d_min};
  for (int stage = 0; stage < 3; ++stage) {
    const double d = distances[stage];
    for (int it = 0; it < stages.iterations; ++it) {
      double yaw = 0;
      Eigen::Vector3d t = Eigen::Vector3d::Zero();
      if (stage == 0) {
        // Closed-form 4-DoF point-to-point step over the pairs within d.
        std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;
        Eigen::Vector3d cq = Eigen::Vector3d::Zero(), cm = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3f& qs : source) {
          const Eigen::Vector3d q = T * qs.cast<double>();
          float sq = 0;
          const int j = target_index.Nearest(q.cast<float>(), &sq);
          if (j < 0 || sq > d * d) continue;
          pairs.emplace_back(q, target[j].cast<double>());
          cq += q;
          cm += pairs.back().second;
        }
        if (pairs.size() < 3) break;
        cq /= pairs.size();
        cm /= pairs.size();
        double s_cross = 0, s_dot = 0;
        for (const auto& [q, m] : pairs) {
          const Eigen::Vector3d a = q - cq, b = m - cm;
          s_cross += a.x() * b.y() - a.y() * b.x();
          s_dot += a.x() * b.x() + a.y() * b.y();
        }
        yaw = std::atan2(s_cross, s_dot);
        t = cm - Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * cq;
      } else {
        Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
        Eigen::Vector4d b = Eigen::Vector4d::Zero();
        int n = 0;
        for (const Eigen::Vector3f& qs : source) {
          const Eigen::Vector3d q = T * qs.cast<double>();
          double r = 0;
          int j = -1;
          if (!PlaneResidual(q, target_index, target, target_normals, d, &r, &j)) continue;
          const Eigen::Vector3d nj = target_normals[j].cast<double>();
          const Eigen::Vector4d J(nj.x(), nj.y(), nj.z(), nj.y() * q.x() - nj.x() * q.y());
          A += J * J.transpose();
          b += J * r;
          ++n;
        }
        if (n < 4) break;
        A.diagonal().array() += 1e-6 * A.trace() / 4 + 1e-12;
        if (support) {  // z fixed by the support plane: x, y and yaw only
          A.row(2).setZero();
          A.col(2).setZero();
          A(2, 2) = 1.0;
          b[2] = 0.0;
        }
        const Eigen::Vector4d x = -A.ldlt().solve(b);
        if (!x.allFinite()) break;
        yaw = x[3];
        t = x.head<3>();
      }
      const Pose3 dT(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), t);
      T = dT * T;
      if (support) T = PlaceOnSupport(T, *support);
      if (StepMovedLessThan(source, T, dT, stages.convergence_m)) break;
    }
  }
  return T;
}

Score ScoreAlignment(const Points& source, const PointIndex& target_index, const Points& target,
                     const Points& target_normals, const Pose3& T_target_source,
                     double inlier_distance_m, double neighbour_radius_m) {
  Score s;
  if (source.empty() || target_index.size() == 0) return s;
  double sum = 0;
  // The neighbour radius is 1.5 sampling spacings (NeighbourRadius in model_alignment.cpp);
  // on a square grid of samples a surface point is up to 0.71 spacings from the nearest.
  const double half_spacing = neighbour_radius_m / 2.0;
  for (const Eigen::Vector3f& qs : source) {
    double r = 0;
    if (!SurfaceResidual(T_target_source * qs.cast<double>(), target_index, target, target_normals,
                         neighbour_radius_m, half_spacing, &r) ||
        r > inlier_distance_m)
      continue;
    sum += r * r;
    ++s.inliers;
  }
  s.inlier_ratio = static_cast<double>(s.inliers) / source.size();
  s.rmse_m = s.inliers > 0 ? std::sqrt(sum / s.inliers) : 0.0;
  return s;
}

Matrix6 AlignmentInformation(const Points& source, const PointIndex& target_index,
                             const Points& target, const Points& target_normals,
                             const Pose3& T_target_source, double inlier_distance_m,
                             double neighbour_radius_m, double sigma_m, double prior_sigma_m,
                             double prior_sigma_rad) {
  Matrix6 prior = Matrix6::Zero();
  prior.diagonal() << Eigen::Vector3d::Constant(1.0 / (prior_sigma_m * prior_sigma_m)),
      Eigen::Vector3d::Constant(1.0 / (prior_sigma_rad * prior_sigma_rad));
  Matrix6 info = Matrix6::Zero();
  for (const Eigen::Vector3f& qs : source) {
    const Eigen::Vector3d q = T_target_source * qs.cast<double>();
    double r = 0;
    int j = -1;
    if (!PlaneResidual(q, target_index, target, target_normals, neighbour_radius_m, &r, &j) ||
        std::abs(r) > inlier_distance_m)
      continue;
    const Eigen::Vector3d n = target_normals[j].cast<double>();
    Vector6 J;
    J << n, q.cross(n);
    info += J * J.transpose();
  }
  info /= sigma_m * sigma_m;
  info = 0.5 * (info + info.transpose()) + prior;
  if (!info.allFinite()) return prior;
  return info;
}

}  // namespace rendezvous::objects
