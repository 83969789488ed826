#include "rendezvous/object_slam/map_alignment.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/so3.h"
#include "rendezvous/optimizer/consensus.h"

namespace rendezvous::object_slam {
namespace {

double AngleBetween(const Matrix3& A, const Matrix3& B) {
  return so3::Log(A.transpose() * B).norm();
}

// The pairs of objects that could be one object: same class.
using ObjectCandidates = std::vector<std::pair<size_t, size_t>>;

// Object b's frame in object a's frame under T_a_b; the same object means a symmetry element S
// of its class: the measurement is the element nearest R_ab.
Matrix3 SymmetryElement(const Pose3& T_a_b, const SharedObject& oa, const SharedObject& ob,
                        const YawSymmetry& sym, double* angle) {
  const Matrix3 R_ab = oa.T_odom_object.R.transpose() * (T_a_b.R * ob.T_odom_object.R);
  const Matrix3 S = NearestEquivalent(Matrix3::Identity(), R_ab, sym);
  if (angle) *angle = AngleBetween(S, R_ab);
  return S;
}

// Candidates consistent with T_a_b, greedily one-to-one (closest first). The set holds indices
// into `candidates` in that order; its cost stays 0, so of equally large sets the first
// hypothesis wins.
optimizer::ConsensusSet ObjectConsensus(const Pose3& T_a_b, const std::vector<SharedObject>& a,
                                        const std::vector<SharedObject>& b,
                                        const ObjectCandidates& candidates,
                                        const std::vector<YawSymmetry>& sym,
                                        const MapAlignmentParams& params) {
  struct C {
    double d;
    size_t k;
  };
  std::vector<C> cs;
  for (size_t k = 0; k < candidates.size(); ++k) {
    const auto [i, j] = candidates[k];
    const double d = (T_a_b * b[j].T_odom_object.t - a[i].T_odom_object.t).norm();
    if (d > params.inlier_distance_m) continue;
    double angle = 0.0;
    SymmetryElement(T_a_b, a[i], b[j], sym[a[i].class_id], &angle);
    if (angle > params.inlier_angle_rad) continue;
    cs.push_back({d, k});
  }
  std::stable_sort(cs.begin(), cs.end(), [](const C& x, const C& y) { return x.d < y.d; });
  std::vector<bool> used_a(a.size()), used_b(b.size());
  optimizer::ConsensusSet s;
  for (const auto& c : cs) {
    const auto [i, j] = candidates[c.k];
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = true;
    s.inliers.push_back(c.k);
  }
  return s;
}

std::vector<ObjectPair> PairsOf(const optimizer::ConsensusSet& set, const Pose3& T_a_b,
                                const std::vector<SharedObject>& a,
                                const std::vector<SharedObject>& b,
                                const ObjectCandidates& candidates,
                                const std::vector<YawSymmetry>& sym) {
  std::vector<ObjectPair> pairs;
  for (size_t k : set.inliers) {
    const auto [i, j] = candidates[k];
    pairs.push_back(
        {a[i].index, b[j].index, SymmetryElement(T_a_b, a[i], b[j], sym[a[i].class_id], nullptr)});
  }
  return pairs;
}

}  // namespace

std::string ToString(MapAlignmentTermination termination) {
  switch (termination) {
    case MapAlignmentTermination::kAligned:
      return "aligned";
    case MapAlignmentTermination::kNoCandidates:
      return "no_candidates";
    case MapAlignmentTermination::kTooFewInliers:
      return "too_few_inliers";
  }
  return "unknown";
}

bool MapAlignmentParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(inlier_distance_m > 0)) return fail("inlier_distance_m must be > 0");
  if (!(inlier_angle_rad > 0)) return fail("inlier_angle_rad must be > 0");
  if (min_inliers < 1) return fail("min_inliers must be >= 1");
  if (!(max_tilt_rad > 0)) return fail("max_tilt_rad must be > 0");
  if (!(constraint_sigma_t_m > 0) || !(constraint_sigma_r_rad > 0))
    return fail("constraint sigmas must be > 0");
  return true;
}

MapAlignmentParams MapAlignmentParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"inlier_distance_m", "inlier_angle_rad", "min_inliers", "max_tilt_rad",
                     "constraint_sigma_t_m", "constraint_sigma_r_rad"});
  MapAlignmentParams p;
  p.inlier_distance_m = n.GetDouble("inlier_distance_m", p.inlier_distance_m);
  p.inlier_angle_rad = n.GetDouble("inlier_angle_rad", p.inlier_angle_rad);
  p.min_inliers = static_cast<int>(n.GetInt("min_inliers", p.min_inliers));
  p.max_tilt_rad = n.GetDouble("max_tilt_rad", p.max_tilt_rad);
  p.constraint_sigma_t_m = n.GetDouble("constraint_sigma_t_m", p.constraint_sigma_t_m);
  p.constraint_sigma_r_rad = n.GetDouble("constraint_sigma_r_rad", p.constraint_sigma_r_rad);
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where(), why);
  return p;
}

MapAlignmentSummary AlignObjectMaps(const std::vector<SharedObject>& a,
                                    const std::vector<SharedObject>& b,
                                    const std::vector<YawSymmetry>& sym,
                                    const MapAlignmentParams& params) {
  MapAlignmentSummary out;
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("alignment", why);
  for (const auto* list : {&a, &b}) {
    for (const auto& o : *list) {
      if (o.class_id >= sym.size())
        throw ProblemError("object of unknown class " + std::to_string(o.class_id));
    }
  }
  ObjectCandidates candidates;
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) {
      if (a[i].class_id == b[j].class_id) candidates.push_back({i, j});
    }
  }
  out.candidates = static_cast<int>(candidates.size());
  if (candidates.empty()) {
    out.message = "no object class mapped by both robots";
    return out;
  }
  auto consensus = [&](const Pose3& T) {
    return ObjectConsensus(T, a, b, candidates, sym, params);
  };
  // Lazaro et al. Sec. IV-C: each candidate edge, made exact, is a hypothesis; its score is the
  // number of other candidates it makes consistent. A symmetric object gives one hypothesis per
  // element of its group (a continuous one: yaw from the other candidates is unknown, so it
  // only votes through pairs of candidates below).
  optimizer::ConsensusSearch<Pose3> search(consensus);
  auto consider = [&](const Pose3& T) {
    // Robots drive on a floor: a hypothesis must keep gravity (z) nearly vertical.
    if (std::acos(std::clamp(T.R(2, 2), -1.0, 1.0)) > params.max_tilt_rad) return;
    search.Consider(T);
  };
  for (const auto& [i, j] : candidates) {
    const YawSymmetry& s = sym[a[i].class_id];
    if (s.continuous()) continue;
    for (int k = 0; k < s.order; ++k) {
      const Pose3 S(Rz(2.0 * M_PI * k / s.order), Eigen::Vector3d::Zero());
      consider(a[i].T_odom_object * S * b[j].T_odom_object.Inverse());
    }
  }
  // Two-candidate hypotheses from positions alone (yaw from the pair's bearing; z up), which
  // also covers teams that share only rotationally symmetric objects.
  for (size_t x = 0; x < candidates.size(); ++x) {
    for (size_t y = x + 1; y < candidates.size(); ++y) {
      const auto [i1, j1] = candidates[x];
      const auto [i2, j2] = candidates[y];
      if (i1 == i2 || j1 == j2) continue;
      const Eigen::Vector3d da = a[i2].T_odom_object.t - a[i1].T_odom_object.t;
      const Eigen::Vector3d db = b[j2].T_odom_object.t - b[j1].T_odom_object.t;
      if (std::abs(da.head<2>().norm() - db.head<2>().norm()) > params.inlier_distance_m) continue;
      if (da.head<2>().norm() < params.inlier_distance_m) continue;
      const double yaw = std::atan2(da.y(), da.x()) - std::atan2(db.y(), db.x());
      const Matrix3 R = Rz(yaw);
      const Eigen::Vector3d mid_a = 0.5 * (a[i1].T_odom_object.t + a[i2].T_odom_object.t);
      const Eigen::Vector3d mid_b = 0.5 * (b[j1].T_odom_object.t + b[j2].T_odom_object.t);
      consider(Pose3(R, mid_a - R * mid_b));
    }
  }
  const optimizer::ConsensusSet& best = search.best_set();
  if (static_cast<int>(best.inliers.size()) < params.min_inliers) {
    out.termination = MapAlignmentTermination::kTooFewInliers;
    out.message = "best hypothesis explains " + std::to_string(best.inliers.size()) + " objects, " +
                  std::to_string(params.min_inliers) + " needed";
    out.inliers = PairsOf(best, search.best(), a, b, candidates, sym);
    return out;
  }
  // Refine on the inliers' positions, then recollect the consensus once.
  auto refine = [&](const optimizer::ConsensusSet& s, const Pose3& T) {
    std::vector<Eigen::Vector3d> p, q;
    for (size_t k : s.inliers) {
      p.push_back(b[candidates[k].second].T_odom_object.t);
      q.push_back(a[candidates[k].first].T_odom_object.t);
    }
    return p.size() >= 3 ? se3::FitRigid(p, q).T_q_p : T;
  };
  Pose3 T = refine(best, search.best());
  optimizer::ConsensusSet final_set = consensus(T);
  if (final_set.inliers.size() < best.inliers.size()) {
    final_set = best;
    T = search.best();
  }
  out.termination = MapAlignmentTermination::kAligned;
  out.T_a_b = refine(final_set, T);
  out.inliers = PairsOf(final_set, T, a, b, candidates, sym);
  return out;
}

std::vector<RelativePoseFactor> ObjectConstraints(
    uint32_t robot_a, const std::vector<SharedObject>& a, uint32_t robot_b,
    const std::vector<SharedObject>& b, const MapAlignmentSummary& alignment,
    const std::vector<YawSymmetry>& sym, const MapAlignmentParams& params) {
  std::vector<RelativePoseFactor> out;
  if (alignment.termination != MapAlignmentTermination::kAligned) return out;
  auto find = [](const std::vector<SharedObject>& list, uint64_t index) -> const SharedObject& {
    for (const auto& o : list) {
      if (o.index == index) return o;
    }
    throw ProblemError("alignment refers to unknown object " + std::to_string(index));
  };
  for (const auto& pr : alignment.inliers) {
    const SharedObject& oa = find(a, pr.a);
    const SharedObject& ob = find(b, pr.b);
    // The same physical object: T_a_b = identity up to the class's symmetry. Its uncertainty is
    // that of both landmark estimates (each in its own robot's frame).
    RelativePoseFactor f;
    f.from = Key::Object(robot_a, pr.a);
    f.to = Key::Object(robot_b, pr.b);
    f.T_from_to = Pose3(pr.R_a_b, Eigen::Vector3d::Zero());
    Matrix6 cov = oa.covariance + ob.covariance;
    const double st = params.constraint_sigma_t_m, sr = params.constraint_sigma_r_rad;
    cov.topLeftCorner<3, 3>() += st * st * Matrix3::Identity();
    cov.bottomRightCorner<3, 3>() += sr * sr * Matrix3::Identity();
    f.information = cov.inverse();
    f.information = 0.5 * (f.information + f.information.transpose());
    if (sym[oa.class_id].continuous()) {
      // Yaw of a cylinder is unobservable: keep a weak rotation term only.
      f.information.bottomRightCorner<3, 3>() = 1e-3 * Matrix3::Identity();
      f.information.topRightCorner<3, 3>().setZero();
      f.information.bottomLeftCorner<3, 3>().setZero();
    }
    f.ComputeIsotropicWeights();
    out.push_back(f);
  }
  return out;
}

}  // namespace rendezvous::object_slam
