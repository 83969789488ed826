// Trajectory metrics: timestamp association, Umeyama alignment, ATE and RPE (Sturm et al.,
// "A Benchmark for the Evaluation of RGB-D SLAM Systems", IROS 2012).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "rendezvous/interfaces/trajectory_io.h"

namespace rendezvous::eval {

// ---- Association ----

struct AssociationParams {
  double max_dt = 0.01;  ///< s, max |t_ref - (t_est + offset)| of a pair (evo's default)
  double offset = 0.0;   ///< s, added to estimate stamps before matching

  bool IsValid(std::string* why) const;
};

/// (index into reference, index into estimate).
using IndexPair = std::pair<std::size_t, std::size_t>;

/// One-to-one nearest-stamp matching as TUM's associate.py: every (reference, estimate) pair
/// with |t_ref - (t_est + offset)| <= max_dt is a candidate; candidates are taken greedily by
/// increasing |dt| (ties: lower reference, then estimate index), skipping poses already used.
/// The pairs come back sorted by reference stamp. Inputs need not be sorted. (associate.py
/// tests |dt| < max_dt with a default of 0.02 s; evo tests <= with 0.01 s, as here.)
std::vector<IndexPair> Associate(const Trajectory& reference, const Trajectory& estimate,
                                 const AssociationParams& params = {});

// ---- Alignment ----

/// A similarity transform p -> s R p + t (s = 1 for a rigid one).
struct Sim3 {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return s * (R * p) + t; }
};

enum class TrajectoryAlignment {
  kNone,  ///< compare positions as they are
  kSe3,   ///< rotation and translation
  kSim3,  ///< rotation, translation and scale (monocular estimates)
};
std::string ToString(TrajectoryAlignment alignment);
/// "none", "se3" or "sim3"; anything else throws ConfigError naming `field`.
TrajectoryAlignment TrajectoryAlignmentFromString(const std::string& text,
                                                  const std::string& field);

/// The similarity (rigid transform when !with_scale) taking the columns of `from` onto those
/// of `to` in the least-squares sense (se3::FitRigid, Umeyama PAMI 1991). Throws ProblemError
/// with fewer than 3 positions, unpaired positions, or collinear positions (rotation not
/// unique).
Sim3 AlignPositions(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to, bool with_scale);

// ---- Error statistics ----

struct ErrorStats {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;  ///< mean of the two middle values for an even count
  double std = 0.0;     ///< population standard deviation (as evo / numpy)
  double min = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};
/// Statistics of non-negative errors; all zero when empty.
ErrorStats ComputeStats(const std::vector<double>& errors);

// ---- Absolute trajectory error ----

struct AteParams {
  TrajectoryAlignment alignment =
      TrajectoryAlignment::kSe3;  ///< how the estimate is aligned before comparing
  AssociationParams association;

  bool IsValid(std::string* why) const;
};

struct AteResult {
  ErrorStats translation;  ///< m, |p_ref_i - S_ref_est p_est_i| over associated pairs
  Sim3 S_ref_est;          ///< the alignment applied to the estimate (identity for kNone)
  std::vector<IndexPair> pairs;
  std::vector<double> errors;  ///< per pair, in the order of `pairs`
};

/// ATE of Sturm et al. (IROS 2012, Eqs. 4-5): associate, align the estimate's positions onto
/// the reference's (Umeyama), then statistics of the translational differences. Throws Error
/// when fewer poses associate than the alignment needs (3; 1 without alignment), and
/// ConfigError for invalid params.
AteResult ComputeAte(const Trajectory& reference, const Trajectory& estimate,
                     const AteParams& params = {});

// ---- Relative pose error ----

struct RpeParams {
  std::size_t delta = 1;       ///< frames of the associated sequence between the two poses, >= 1
  bool correct_scale = false;  ///< scale the estimate by the Sim(3) Umeyama scale first
  AssociationParams association;

  bool IsValid(std::string* why) const;
};

struct RpeResult {
  ErrorStats translation;   ///< m, |trans(E_i)|
  ErrorStats rotation_deg;  ///< degrees, angle(rot(E_i))
  double scale = 1.0;       ///< applied to the estimate (1 unless correct_scale)
  std::size_t num_associated = 0;
};

/// RPE of Sturm et al. (IROS 2012, Eqs. 1-2) over a fixed delta: with Q the reference and P the
/// estimate after association, E_i = (Q_i^-1 Q_{i+delta})^-1 (P_i^-1 P_{i+delta}) for every
/// i = 0 .. n-delta-1 (all overlapping pairs; evo uses every delta-th i unless --all_pairs).
/// Throws Error when at most `delta` poses associate, ConfigError for invalid params.
RpeResult ComputeRpe(const Trajectory& reference, const Trajectory& estimate,
                     const RpeParams& params = {});

}  // namespace rendezvous::eval
