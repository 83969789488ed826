// Ground truth of outlier loop closures (dpgo_ros gt_info.xml) and precision/recall of a
// rejection against it.
#pragma once

#include <cstddef>
#include <set>
#include <string>
#include <vector>

namespace rendezvous::eval {

/// 1-based edge numbers (the order of the g2o file's EDGE lines) of the inlier and outlier loop
/// closures.
struct LoopClosureTruth {
  std::set<size_t> inliers;
  std::set<size_t> outliers;
};

/// Reads gt_info.xml: one `<inlier_lc_indices>N</inlier_lc_indices>` or
/// `<outlier_lc_indices>N</outlier_lc_indices>` element per line inside `<struct>`. Throws
/// IoError when unreadable, ParseError (file:line) for any other line, a bad number, or an edge
/// listed twice.
LoopClosureTruth ReadLoopClosureTruth(const std::string& path);

struct RejectionScore {
  size_t inliers = 0;   ///< inlier loop closures in the truth
  size_t outliers = 0;  ///< outlier loop closures in the truth
  size_t kept_inliers = 0;
  size_t kept_outliers = 0;
  double precision = 0.0;  ///< kept inliers / kept loop closures (1 when none is kept)
  double recall = 0.0;     ///< kept inliers / inliers (1 when there are none)
};

/// Scores `rejected` (per g2o edge, 0-based: rejected[k] is edge number k + 1). Throws
/// ValueError when the truth names an edge beyond rejected.size().
RejectionScore ScoreRejection(const LoopClosureTruth& truth, const std::vector<bool>& rejected);

}  // namespace rendezvous::eval
