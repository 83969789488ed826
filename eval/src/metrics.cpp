#include "rendezvous/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/so3.h"

namespace rendezvous::eval {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Angle of a rotation in [0, pi]; atan2 stays accurate near 0 and pi where acos does not.
double RotationAngle(const Eigen::Matrix3d& R) {
  return std::atan2(so3::Vee(R).norm(), 0.5 * (R.trace() - 1.0));
}

// Says how many poses associated and with what settings, for "too few poses" errors.
std::string TooFew(const std::string& metric, std::size_t got, std::size_t need,
                   const Trajectory& reference, const Trajectory& estimate,
                   const AssociationParams& params) {
  std::ostringstream out;
  out << metric << ": " << got << " poses associated, need at least " << need << " (reference "
      << reference.size() << " poses, estimate " << estimate.size() << ", max_dt " << params.max_dt
      << " s, offset " << params.offset << " s)";
  return out.str();
}

// Positions of the associated poses as columns.
void AssociatedPositions(const Trajectory& reference, const Trajectory& estimate,
                         const std::vector<IndexPair>& pairs, Eigen::Matrix3Xd* p_ref,
                         Eigen::Matrix3Xd* p_est) {
  p_ref->resize(3, pairs.size());
  p_est->resize(3, pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    p_ref->col(k) = reference[pairs[k].first].pose.t;
    p_est->col(k) = estimate[pairs[k].second].pose.t;
  }
}

}  // namespace

ErrorStats ComputeStats(const std::vector<double>& errors) {
  ErrorStats stats;
  stats.count = errors.size();
  if (errors.empty()) return stats;
  const double n = static_cast<double>(errors.size());
  double sum = 0.0, sum_sq = 0.0;
  for (double e : errors) {
    sum += e;
    sum_sq += e * e;
  }
  stats.mean = sum / n;
  stats.rmse = std::sqrt(sum_sq / n);
  double var = 0.0;  // two passes: sum_sq / n - mean^2 cancels badly
  for (double e : errors) var += (e - stats.mean) * (e - stats.mean);
  stats.std = std::sqrt(var / n);

  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t mid = sorted.size() / 2;
  stats.median = sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  stats.min = sorted.front();
  stats.max = sorted.back();
  return stats;
}

bool AteParams::IsValid(std::string* why) const {
  if (association.IsValid(why)) return true;
  if (why) *why = "association." + *why;
  return false;
}

bool RpeParams::IsValid(std::string* why) const {
  if (delta < 1) {
    if (why) *why = "delta must be >= 1 (frames)";
    return false;
  }
  if (association.IsValid(why)) return true;
  if (why) *why = "association." + *why;
  return false;
}

AteResult ComputeAte(const Trajectory& reference, const Trajectory& estimate,
                     const AteParams& params) {
  if (std::string why; !params.IsValid(&why)) throw ConfigError("ate", why);
  AteResult result;
  result.pairs = Associate(reference, estimate, params.association);
  const std::size_t need = params.alignment == TrajectoryAlignment::kNone ? 1 : 3;
  if (result.pairs.size() < need) {
    throw Error(TooFew("ATE", result.pairs.size(), need, reference, estimate, params.association));
  }

  Eigen::Matrix3Xd p_ref, p_est;
  AssociatedPositions(reference, estimate, result.pairs, &p_ref, &p_est);
  if (params.alignment != TrajectoryAlignment::kNone) {
    result.S_ref_est = AlignPositions(p_est, p_ref, params.alignment == TrajectoryAlignment::kSim3);
  }
  result.errors.resize(result.pairs.size());
  for (std::size_t k = 0; k < result.pairs.size(); ++k) {
    result.errors[k] = (p_ref.col(k) - result.S_ref_est * Eigen::Vector3d(p_est.col(k))).norm();
  }
  result.translation = ComputeStats(result.errors);
  return result;
}

RpeResult ComputeRpe(const Trajectory& reference, const Trajectory& estimate,
                     const RpeParams& params) {
  if (std::string why; !params.IsValid(&why)) throw ConfigError("rpe", why);
  const std::vector<IndexPair> pairs = Associate(reference, estimate, params.association);
  RpeResult result;
  result.num_associated = pairs.size();
  if (pairs.size() <= params.delta) {
    throw Error(
        TooFew("RPE", pairs.size(), params.delta + 1, reference, estimate, params.association));
  }
  if (params.correct_scale) {
    Eigen::Matrix3Xd p_ref, p_est;
    AssociatedPositions(reference, estimate, pairs, &p_ref, &p_est);
    result.scale = AlignPositions(p_est, p_ref, /*with_scale=*/true).s;
  }
  // Relative motions do not depend on the estimate's frame, only on its scale.
  auto scaled = [&](const Pose3& T) { return Pose3(T.R, result.scale * T.t); };

  std::vector<double> trans, rot;
  trans.reserve(pairs.size() - params.delta);
  rot.reserve(pairs.size() - params.delta);
  for (std::size_t i = 0; i + params.delta < pairs.size(); ++i) {
    const std::size_t j = i + params.delta;
    const Pose3& Q_i = reference[pairs[i].first].pose;
    const Pose3& Q_j = reference[pairs[j].first].pose;
    const Pose3 P_i = scaled(estimate[pairs[i].second].pose);
    const Pose3 P_j = scaled(estimate[pairs[j].second].pose);
    const Pose3 E = (Q_i.Inverse() * Q_j).Inverse() * (P_i.Inverse() * P_j);  // Eq. 1
    trans.push_back(E.t.norm());
    rot.push_back(RotationAngle(E.R) * kRadToDeg);
  }
  result.translation = ComputeStats(trans);
  result.rotation_deg = ComputeStats(rot);
  return result;
}

}  // namespace rendezvous::eval
