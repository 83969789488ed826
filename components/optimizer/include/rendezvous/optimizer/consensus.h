// Hypothesise-and-verify consensus: every candidate proposes hypotheses, each hypothesis is
// scored by the candidates consistent with it, the largest consistent set wins.
#pragma once

#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

namespace rendezvous::optimizer {

/// The candidates consistent with one hypothesis.
struct ConsensusSet {
  std::vector<size_t> inliers;  ///< indices of the consistent candidates
  double cost = 0.0;            ///< their summed residual, breaks ties between equal counts
};

/// True when x beats y: more inliers, or as many at a strictly lower cost.
inline bool MoreConsistent(const ConsensusSet& x, const ConsensusSet& y) {
  if (x.inliers.size() != y.inliers.size()) return x.inliers.size() > y.inliers.size();
  return x.cost < y.cost;
}

/// The RANSAC of Lazaro et al. (IROS 2013, Sec. IV-C) without the sampling: every candidate
/// (here, whatever the caller feeds to Consider) is made exact in turn, and the hypothesis it
/// defines is kept when its consistent set beats the best so far. The first of equally good
/// hypotheses stays. Hypotheses are enumerated, not sampled, so the result is deterministic.
template <typename Hypothesis>
class ConsensusSearch {
 public:
  using Score = std::function<ConsensusSet(const Hypothesis&)>;
  explicit ConsensusSearch(Score score) : score_(std::move(score)) {}

  /// Scores `hypothesis` and keeps it if it beats the best so far.
  void Consider(const Hypothesis& hypothesis) {
    ++considered_;
    ConsensusSet set = score_(hypothesis);
    if (!found_ || MoreConsistent(set, best_set_)) {
      found_ = true;
      best_ = hypothesis;
      best_set_ = std::move(set);
    }
  }

  bool found() const { return found_; }
  /// The best hypothesis (default-constructed until one was considered).
  const Hypothesis& best() const { return best_; }
  const ConsensusSet& best_set() const { return best_set_; }
  int considered() const { return considered_; }

 private:
  Score score_;
  bool found_ = false;
  Hypothesis best_{};
  ConsensusSet best_set_;
  int considered_ = 0;
};

}  // namespace rendezvous::optimizer
