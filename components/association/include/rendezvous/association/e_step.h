// The E step of semantic SLAM for one keyframe: the likelihood of every detection-landmark pair
// (class, score, geometry), and the association weights w_kj as ratios of permanents.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"

namespace rendezvous::association {

/// The object detector's model, learned offline (Bowman et al. Sec. III-C): the confusion
/// matrix p(detected class | true class) and a score distribution p(score | true, detected).
struct DetectorModel {
  /// confusion(d, c) = p(class d detected | true class c): C x C, columns sum to 1.
  Eigen::MatrixXd confusion;
  /// Score model (true: used; false: the score is ignored). The score density on [0, 1] is
  /// 0.5 + s when the detected class is the true one and 1.5 - s otherwise and for clutter:
  /// high scores favour the right class, and no score rules anything out.
  bool use_score = true;

  /// C classes, each detected as itself with probability `correct` and as each other class
  /// with (1 - correct) / (C - 1).
  static DetectorModel Uniform(int num_classes, double correct);
  /// From params: `num_classes` (required), then either `confusion`, the C x C matrix row by
  /// row (row d, column c: p(d | c)), or `class_correct` (default 0.9) for Uniform; and
  /// `use_score` (default true). Throws ConfigError naming the field.
  static DetectorModel FromParams(const ParamNode& node);
  int num_classes() const { return static_cast<int>(confusion.rows()); }
  /// False with `why` when confusion is empty, not square, has an entry outside [0, 1] or a
  /// column that does not sum to 1 (1e-6).
  bool IsValid(std::string* why) const;
  /// p(class, score | landmark) with the landmark's class latent: sum_c posterior(c)
  /// p(detected | c) p(score | c, detected) (the class sum of Bowman et al. Eq. 6).
  double ClassLikelihood(int detected, double score, const Eigen::VectorXd& class_posterior) const;
  /// p(class, score | clutter or a new object): a uniform class and the wrong-class score.
  double ClutterLikelihood(double score) const;
  /// log p(detected | c) for every class c: what one detection adds to a class posterior.
  Eigen::VectorXd ClassLogLikelihoods(int detected) const;
};

struct EStepParams {
  /// Squared Mahalanobis distance of a detection from a landmark's predicted measurement above
  /// which the pair is impossible (likelihood 0). Default: 99 % of chi-square with 2 dof.
  double gate_chi2 = 9.21;
  /// The new-landmark/clutter likelihood of a detection is the Gaussian density at this squared
  /// Mahalanobis distance times DetectorModel::ClutterLikelihood. Default: the gate.
  double new_landmark_chi2 = 9.21;
  /// Blocks (independent groups of detections and landmarks after gating) with more landmarks
  /// than this use the K-best approximation instead of the exact O(2^L) permanents.
  int max_exact_size = 12;
  /// K of the approximation (KBestAssociationMarginals).
  int approximate_assignments = 200;

  bool IsValid(std::string* why) const;
  /// Fields above by name; throws ConfigError naming the field.
  static EStepParams FromParams(const ParamNode& node);
};

/// Weights of one keyframe's detections.
struct KeyframeWeights {
  /// n x (L + 1): w(k, j) the probability that detection k is visible landmark j, last column
  /// the probability that it is new or clutter. Rows sum to 1 (Bowman et al. Prop. 2, Eq. 6).
  Eigen::MatrixXd w;
  int blocks = 0;              ///< independent blocks after gating
  int approximate_blocks = 0;  ///< of which used the K-best approximation
  int largest_block = 0;       ///< most landmarks in one block
};

/// The weights from the pair likelihoods `a` (n detections x L visible landmarks, 0 where the
/// gate excludes a pair) and the new/clutter likelihoods `c` (n, all > 0). The bipartite graph
/// of non-zero pairs splits into connected blocks whose associations are independent, so each
/// block's marginals come from its own permanents (AssociationMarginals), or from
/// KBestAssociationMarginals when it has more than max_exact_size landmarks. Throws ValueError
/// for mismatched sizes, non-finite or negative entries, or c(k) <= 0.
KeyframeWeights ComputeKeyframeWeights(const Eigen::MatrixXd& a, const Eigen::VectorXd& c,
                                       const EStepParams& params = {});

/// Gaussian density of a 2D residual with covariance `cov`, and its squared Mahalanobis norm.
double GaussianDensity2(const Eigen::Vector2d& residual, const Eigen::Matrix2d& cov,
                        double* chi2 = nullptr);

}  // namespace rendezvous::association
