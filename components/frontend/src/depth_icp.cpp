#include "rendezvous/frontend/depth_icp.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace rendezvous::frontend {

bool IcpParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  auto positive = [](double x) { return x > 0 && std::isfinite(x); };
  if (levels < 1 || levels > 6) return fail("levels must be in [1, 6]");
  if (finest_stride < 1) return fail("finest_stride must be >= 1");
  if (iterations < 1) return fail("iterations must be >= 1");
  if (!positive(max_correspondence_m)) return fail("max_correspondence_m must be > 0");
  if (!positive(huber_m)) return fail("huber_m must be > 0");
  if (!(min_depth_m >= 0 && std::isfinite(min_depth_m))) return fail("min_depth_m must be >= 0");
  if (!(max_depth_m > min_depth_m && std::isfinite(max_depth_m))) {
    return fail("max_depth_m must be > min_depth_m");
  }
  if (normal_step_px < 1) return fail("normal_step_px must be >= 1");
  if (min_correspondences < 6) return fail("min_correspondences must be >= 6");
  if (!positive(max_rms_m)) return fail("max_rms_m must be > 0");
  if (!(min_eigenvalue_ratio >= 0 && min_eigenvalue_ratio < 1)) {
    return fail("min_eigenvalue_ratio must be in [0, 1)");
  }
  if (!positive(point_sigma_m)) return fail("point_sigma_m must be > 0");
  if (max_independent_correspondences < 1) {
    return fail("max_independent_correspondences must be >= 1");
  }
  return true;
}

namespace {

struct Normal {
  Eigen::Vector3d q;
  Eigen::Vector3d n;
};

bool ValidDepth(double z, const IcpParams& p) {
  return std::isfinite(z) && z >= p.min_depth_m && z <= p.max_depth_m;
}

/// Target point and normal at pixel (u, v) from central differences; false near holes and
/// depth discontinuities.
bool TargetNormal(const DepthImage& d, const CameraInfo& K, int u, int v, const IcpParams& p,
                  Normal* out) {
  const int s = p.normal_step_px;
  if (u < s || v < s || u >= d.width - s || v >= d.height - s) return false;
  const double z = d.at(u, v), zl = d.at(u - s, v), zr = d.at(u + s, v), zu = d.at(u, v - s),
               zd = d.at(u, v + s);
  for (double zz : {z, zl, zr, zu, zd}) {
    if (!ValidDepth(zz, p) || std::abs(zz - z) > 0.05 * z + 0.01) return false;
  }
  const Eigen::Vector3d du = K.Backproject(u + s, v, zr) - K.Backproject(u - s, v, zl);
  const Eigen::Vector3d dv = K.Backproject(u, v + s, zd) - K.Backproject(u, v - s, zu);
  Eigen::Vector3d n = du.cross(dv);
  const double norm = n.norm();
  if (!(norm > 1e-12)) return false;
  n /= norm;
  out->q = K.Backproject(u, v, z);
  if (n.dot(out->q) > 0) n = -n;  // towards the camera
  out->n = n;
  return true;
}

struct Accumulated {
  Matrix6 H = Matrix6::Zero();
  Vector6 g = Vector6::Zero();
  int count = 0;
  double sum_r2 = 0.0;
};

/// Normal equations of the Huber-weighted point-to-plane error at T (right perturbation:
/// T Exp(xi) p ~ T p + R rho - R [p]x phi, so J = n^T [R, -R [p]x]). Correspondences are
/// weighted by the inverse population of their normal's bin (6 bins, the dominant axis and its
/// sign), so a large floor does not drown the few points that fix the sliding directions
/// (normal-space balancing, after Rusinkiewicz & Levoy's normal-space sampling, 3DIM 2001).
Accumulated Linearise(const std::vector<Eigen::Vector3d>& source, const DepthImage& target,
                      const CameraInfo& K, const Pose3& T, double gate, const IcpParams& p) {
  struct Row {
    Eigen::Matrix<double, 1, 6> J;
    double r;
    int bin;
  };
  std::vector<Row> rows;
  rows.reserve(source.size());
  int population[6] = {0, 0, 0, 0, 0, 0};
  Normal nq;
  for (const Eigen::Vector3d& ps : source) {
    const Eigen::Vector3d pt = T * ps;
    if (pt.z() <= p.min_depth_m) continue;
    const Eigen::Vector2d uv = K.Project(pt);
    const int u = static_cast<int>(std::lround(uv.x()));
    const int v = static_cast<int>(std::lround(uv.y()));
    if (!TargetNormal(target, K, u, v, p, &nq)) continue;
    if ((pt - nq.q).squaredNorm() > gate * gate) continue;
    Row row;
    row.r = nq.n.dot(pt - nq.q);
    const Eigen::RowVector3d nR = nq.n.transpose() * T.R;
    row.J.leftCols<3>() = nR;
    row.J.rightCols<3>() = -nR * so3::Hat(ps);
    int axis = 0;
    nq.n.cwiseAbs().maxCoeff(&axis);
    row.bin = 2 * axis + (nq.n[axis] > 0 ? 1 : 0);
    ++population[row.bin];
    rows.push_back(row);
  }
  Accumulated a;
  int bins_used = 0;
  for (int c : population) bins_used += c > 0 ? 1 : 0;
  for (const Row& row : rows) {
    const double balance =
        p.balance_normals ? static_cast<double>(rows.size()) / (bins_used * population[row.bin])
                          : 1.0;
    const double w = balance * (std::abs(row.r) <= p.huber_m ? 1.0 : p.huber_m / std::abs(row.r));
    a.H += w * row.J.transpose() * row.J;
    a.g += w * row.J.transpose() * row.r;
    a.sum_r2 += row.r * row.r;
    ++a.count;
  }
  return a;
}

}  // namespace

IcpResult AlignDepth(const DepthImage& source, const DepthImage& target, const CameraInfo& K,
                     const Pose3& T_target_source_guess, const IcpParams& params) {
  IcpResult result;
  result.T_target_source = T_target_source_guess;
  std::string why;
  if (!params.IsValid(&why)) {
    result.reason = "invalid ICP params: " + why;
    return result;
  }
  if (source.empty() || target.empty() || source.width != target.width ||
      source.height != target.height) {
    result.reason = "empty or mismatched depth images";
    return result;
  }
  Pose3 T = T_target_source_guess;
  for (int level = params.levels - 1; level >= 0; --level) {
    const int stride = params.finest_stride << level;
    const double gate = params.max_correspondence_m * static_cast<double>(1 << level);
    std::vector<Eigen::Vector3d> points;
    for (int v = 0; v < source.height; v += stride) {
      for (int u = 0; u < source.width; u += stride) {
        const double z = source.at(u, v);
        if (ValidDepth(z, params)) points.push_back(K.Backproject(u, v, z));
      }
    }
    for (int it = 0; it < params.iterations; ++it) {
      const Accumulated a = Linearise(points, target, K, T, gate, params);
      if (a.count < 6) break;
      // A little Levenberg damping keeps weakly constrained directions from jumping.
      Matrix6 H = a.H;
      H.diagonal().array() += 1e-6 * (a.H.trace() / 6.0 + 1e-12);
      const Vector6 dx = -H.ldlt().solve(a.g);
      if (!dx.allFinite()) break;
      T = T * se3::Exp(dx);
      if (dx.head<3>().norm() < 1e-5 && dx.tail<3>().norm() < 1e-5) break;
    }
  }
  // Statistics and information at the final pose, finest level.
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < source.height; v += params.finest_stride) {
    for (int u = 0; u < source.width; u += params.finest_stride) {
      const double z = source.at(u, v);
      if (ValidDepth(z, params)) points.push_back(K.Backproject(u, v, z));
    }
  }
  const Accumulated a = Linearise(points, target, K, T, params.max_correspondence_m, params);
  result.T_target_source = T;
  result.num_correspondences = a.count;
  result.rms_m = a.count > 0 ? std::sqrt(a.sum_r2 / a.count) : 0.0;
  if (a.count < params.min_correspondences) {
    result.reason = "too few ICP correspondences (" + std::to_string(a.count) + ")";
    return result;
  }
  if (result.rms_m > params.max_rms_m) {
    result.reason = "ICP residual too large (" + std::to_string(result.rms_m) + " m)";
    return result;
  }
  // Conditioning in units where translation and rotation (at 1 m) weigh alike.
  Eigen::SelfAdjointEigenSolver<Matrix6> eig(a.H / a.count);
  const auto ev = eig.eigenvalues();
  if (!(ev.minCoeff() > params.min_eigenvalue_ratio * ev.maxCoeff())) {
    result.reason = "ICP geometry degenerate (eigenvalue ratio " +
                    std::to_string(ev.minCoeff() / ev.maxCoeff()) + ")";
    return result;
  }
  const double sigma = std::max(params.point_sigma_m, result.rms_m);
  const double scale =
      std::min(1.0, static_cast<double>(params.max_independent_correspondences) / a.count);
  Matrix6 info = a.H * (scale / (sigma * sigma));
  info = 0.5 * (info + info.transpose()).eval();
  if (!info.allFinite() || info.llt().info() != Eigen::Success) {
    result.reason = "ICP information not positive definite";
    return result;
  }
  result.information = info;
  result.converged = true;
  return result;
}

}  // namespace rendezvous::frontend
