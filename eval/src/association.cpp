#include <algorithm>
#include <cmath>
#include <numeric>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::eval {

bool AssociationParams::IsValid(std::string* why) const {
  if (!std::isfinite(max_dt) || max_dt < 0.0) {
    if (why) *why = "max_dt must be finite and >= 0 (s)";
    return false;
  }
  if (!std::isfinite(offset)) {
    if (why) *why = "offset must be finite (s)";
    return false;
  }
  return true;
}

std::vector<IndexPair> Associate(const Trajectory& reference, const Trajectory& estimate,
                                 const AssociationParams& params) {
  if (std::string why; !params.IsValid(&why)) throw ConfigError("association", why);

  // Reference indices sorted by stamp, so each estimate pose finds its window by bisection
  // instead of scanning every reference pose.
  std::vector<std::size_t> order(reference.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return reference[a].stamp < reference[b].stamp;
  });
  std::vector<double> sorted_stamps(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) sorted_stamps[k] = reference[order[k]].stamp;

  struct Candidate {
    double dt;
    std::size_t ref, est;
  };
  std::vector<Candidate> candidates;
  for (std::size_t j = 0; j < estimate.size(); ++j) {
    const double t = estimate[j].stamp + params.offset;
    auto it = std::lower_bound(sorted_stamps.begin(), sorted_stamps.end(), t - params.max_dt);
    for (; it != sorted_stamps.end() && *it <= t + params.max_dt; ++it) {
      const std::size_t i = order[it - sorted_stamps.begin()];
      // Recomputed as associate.py does, so the window edges cannot disagree with it.
      const double dt = std::abs(reference[i].stamp - t);
      if (dt <= params.max_dt) candidates.push_back({dt, i, j});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    if (a.dt != b.dt) return a.dt < b.dt;
    if (a.ref != b.ref) return a.ref < b.ref;
    return a.est < b.est;
  });

  std::vector<bool> ref_used(reference.size(), false), est_used(estimate.size(), false);
  std::vector<IndexPair> pairs;
  for (const Candidate& c : candidates) {
    if (ref_used[c.ref] || est_used[c.est]) continue;
    ref_used[c.ref] = est_used[c.est] = true;
    pairs.emplace_back(c.ref, c.est);
  }
  std::sort(pairs.begin(), pairs.end(), [&](const IndexPair& a, const IndexPair& b) {
    const double ta = reference[a.first].stamp, tb = reference[b.first].stamp;
    return ta != tb ? ta < tb : a.first < b.first;
  });
  return pairs;
}

}  // namespace rendezvous::eval
