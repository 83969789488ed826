#include "rendezvous/association/e_step.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "rendezvous/association/permanent.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/union_find.h"

namespace rendezvous::association {
namespace {

double ScoreDensity(double score, bool correct) { return correct ? 0.5 + score : 1.5 - score; }

void CheckClass(const DetectorModel& model, int detected) {
  if (detected < 0 || detected >= model.num_classes()) {
    throw ValueError("detection class " + std::to_string(detected) + " unknown (classes 0.." +
                     std::to_string(model.num_classes() - 1) + ")");
  }
}

}  // namespace

DetectorModel DetectorModel::Uniform(int num_classes, double correct) {
  if (num_classes < 1) throw ConfigError("num_classes", "must be >= 1");
  if (!(correct > 0 && correct <= 1)) throw ConfigError("correct", "must be in (0, 1]");
  DetectorModel m;
  const double wrong = num_classes > 1 ? (1 - correct) / (num_classes - 1) : 0.0;
  m.confusion = Eigen::MatrixXd::Constant(num_classes, num_classes, wrong);
  m.confusion.diagonal().setConstant(num_classes > 1 ? correct : 1.0);
  return m;
}

DetectorModel DetectorModel::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"num_classes", "confusion", "class_correct", "use_score"});
  const long classes = n.RequireInt("num_classes");
  if (classes < 1 || classes > 10000) throw ConfigError(n.Where("num_classes"), "must be >= 1");
  const int c = static_cast<int>(classes);
  DetectorModel m;
  if (n.Has("confusion")) {
    if (n.Has("class_correct")) {
      throw ConfigError(n.Where("class_correct"), "give either confusion or class_correct");
    }
    const std::vector<double> v = n.GetDoubleList("confusion", {});
    if (v.size() != static_cast<size_t>(c) * c) {
      throw ConfigError(n.Where("confusion"), "needs num_classes^2 = " + std::to_string(c * c) +
                                                  " numbers, got " + std::to_string(v.size()));
    }
    m.confusion =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            v.data(), c, c);
  } else {
    const double correct = n.GetDouble("class_correct", 0.9);
    if (!(correct > 0 && correct <= 1)) {
      throw ConfigError(n.Where("class_correct"), "must be in (0, 1]");
    }
    m = Uniform(c, correct);
  }
  m.use_score = n.GetBool("use_score", m.use_score);
  std::string why;
  if (!m.IsValid(&why)) throw ConfigError(n.Where("confusion"), why);
  return m;
}

bool DetectorModel::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (confusion.size() == 0) return fail("confusion: empty");
  if (confusion.rows() != confusion.cols()) return fail("confusion: must be square");
  if (!confusion.allFinite() || (confusion.array() < 0).any() || (confusion.array() > 1).any()) {
    return fail("confusion: entries must be in [0, 1]");
  }
  for (int c = 0; c < confusion.cols(); ++c) {
    if (std::abs(confusion.col(c).sum() - 1) > 1e-6) {
      return fail("confusion: column " + std::to_string(c) + " sums to " +
                  std::to_string(confusion.col(c).sum()) + ", must be 1");
    }
  }
  return true;
}

double DetectorModel::ClassLikelihood(int detected, double score,
                                      const Eigen::VectorXd& class_posterior) const {
  CheckClass(*this, detected);
  if (class_posterior.size() != num_classes()) {
    throw ValueError("class posterior: " + std::to_string(class_posterior.size()) +
                     " entries for " + std::to_string(num_classes()) + " classes");
  }
  double sum = 0.0;
  for (int c = 0; c < num_classes(); ++c) {
    const double s = use_score ? ScoreDensity(score, c == detected) : 1.0;
    sum += class_posterior[c] * confusion(detected, c) * s;
  }
  return sum;
}

double DetectorModel::ClutterLikelihood(double score) const {
  return (use_score ? ScoreDensity(score, false) : 1.0) / num_classes();
}

Eigen::VectorXd DetectorModel::ClassLogLikelihoods(int detected) const {
  CheckClass(*this, detected);
  // A floor keeps a zero confusion entry from fixing a class posterior for ever.
  return confusion.row(detected).transpose().array().max(1e-12).log();
}

bool EStepParams::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (!(gate_chi2 > 0) || !std::isfinite(gate_chi2)) return fail("gate_chi2: must be > 0");
  if (!(new_landmark_chi2 > 0) || !std::isfinite(new_landmark_chi2)) {
    return fail("new_landmark_chi2: must be > 0");
  }
  if (max_exact_size < 1 || max_exact_size > kMaxPermanentColumns) {
    return fail("max_exact_size: must be in [1, " + std::to_string(kMaxPermanentColumns) + "]");
  }
  if (approximate_assignments < 1) return fail("approximate_assignments: must be >= 1");
  return true;
}

EStepParams EStepParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys(
      {"gate_chi2", "new_landmark_chi2", "max_exact_size", "approximate_assignments"});
  EStepParams p;
  p.gate_chi2 = n.GetDouble("gate_chi2", p.gate_chi2);
  p.new_landmark_chi2 = n.GetDouble("new_landmark_chi2", p.new_landmark_chi2);
  p.max_exact_size = static_cast<int>(n.GetInt("max_exact_size", p.max_exact_size));
  p.approximate_assignments =
      static_cast<int>(n.GetInt("approximate_assignments", p.approximate_assignments));
  std::string why;
  if (!p.IsValid(&why)) {
    const std::string field = why.substr(0, why.find(':'));
    throw ConfigError(n.Where(field), why.substr(why.find(':') + 2));
  }
  return p;
}

KeyframeWeights ComputeKeyframeWeights(const Eigen::MatrixXd& a, const Eigen::VectorXd& c,
                                       const EStepParams& params) {
  std::string why;
  if (!params.IsValid(&why)) {
    throw ConfigError("e_step." + why.substr(0, why.find(':')), why.substr(why.find(':') + 2));
  }
  const int n = static_cast<int>(a.rows());
  const int l = static_cast<int>(a.cols());
  if (c.size() != n) {
    throw ValueError("keyframe weights: " + std::to_string(c.size()) +
                     " new-landmark likelihoods for " + std::to_string(n) + " detections");
  }
  if (!a.allFinite() || (a.array() < 0).any()) {
    throw ValueError("keyframe weights: pair likelihoods must be finite and >= 0");
  }
  if (!c.allFinite() || (c.array() <= 0).any()) {
    throw ValueError("keyframe weights: new-landmark likelihoods must be finite and > 0");
  }
  KeyframeWeights out;
  out.w = Eigen::MatrixXd::Zero(n, l + 1);
  // Blocks: connected components over detections 0..n-1 and landmarks n..n+l-1.
  UnionFind sets(static_cast<size_t>(n + l));
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < l; ++j) {
      if (a(k, j) > 0) sets.Union(k, n + j);
    }
  }
  std::vector<std::vector<int>> rows_of(n + l), cols_of(n + l);
  for (int k = 0; k < n; ++k) rows_of[sets.Find(k)].push_back(k);
  for (int j = 0; j < l; ++j) cols_of[sets.Find(n + j)].push_back(j);
  for (int root = 0; root < n + l; ++root) {
    const auto& rows = rows_of[root];
    const auto& cols = cols_of[root];
    if (rows.empty()) continue;  // landmarks no detection can be
    ++out.blocks;
    const int bl = static_cast<int>(cols.size());
    out.largest_block = std::max(out.largest_block, bl);
    Eigen::MatrixXd ab(rows.size(), bl);
    Eigen::VectorXd cb(rows.size());
    for (size_t r = 0; r < rows.size(); ++r) {
      cb[r] = c[rows[r]];
      for (int q = 0; q < bl; ++q) ab(r, q) = a(rows[r], cols[q]);
    }
    Eigen::MatrixXd wb;
    if (bl > params.max_exact_size) {
      ++out.approximate_blocks;
      wb = KBestAssociationMarginals(ab, cb, params.approximate_assignments);
    } else {
      wb = AssociationMarginals(ab, cb);
    }
    for (size_t r = 0; r < rows.size(); ++r) {
      for (int q = 0; q < bl; ++q) out.w(rows[r], cols[q]) = wb(r, q);
      out.w(rows[r], l) = wb(r, bl);
    }
  }
  return out;
}

double GaussianDensity2(const Eigen::Vector2d& residual, const Eigen::Matrix2d& cov, double* chi2) {
  const double det = cov.determinant();
  if (!(det > 0)) throw ValueError("measurement covariance is not positive definite");
  const double d2 = residual.dot(cov.inverse() * residual);
  if (chi2 != nullptr) *chi2 = d2;
  return std::exp(-0.5 * d2) / (2 * M_PI * std::sqrt(det));
}

}  // namespace rendezvous::association
