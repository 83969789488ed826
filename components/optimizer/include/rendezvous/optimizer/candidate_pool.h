// The pool of candidate inter-robot edges that persists while two local maps grow (Lazaro et al.
// IROS 2013, Sec. IV-B): aligned again at every step, candidates marked as outliers too often
// are removed.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rendezvous/optimizer/local_map_alignment.h"

namespace rendezvous::optimizer {

struct PooledCandidate {
  uint64_t id = 0;  ///< given by CandidatePool::Add, unique in the pool's lifetime
  CandidateEdge edge;
  int outlier_marks = 0;  ///< accepted alignments this candidate was an outlier of
};

/// One CandidatePool::Align. The id lists are ascending.
struct PoolAlignment {
  LocalMapAlignment alignment;  ///< its indices refer to the candidates evaluated, in pool order
  std::vector<uint64_t> inliers;
  std::vector<uint64_t> outliers;  ///< marked once more (only when aligned)
  std::vector<uint64_t> dropped;   ///< reached max_outlier_marks in this call
  /// Candidates naming a node outside the current local maps (it left the window or has not
  /// arrived yet): not evaluated, left in the pool unchanged.
  std::vector<uint64_t> skipped;
};

class CandidatePool {
 public:
  /// Throws ConfigError for invalid params.
  explicit CandidatePool(const LocalMapAlignmentParams& params = {});

  /// Adds a candidate and returns its id. Throws ValueError for a non-finite pose, a
  /// non-rotation or an information that is not finite and positive definite.
  uint64_t Add(const CandidateEdge& edge);

  /// The caller's own test of an alignment's inliers (pool ids); false (and why) rejects it.
  using Acceptance = std::function<bool(const std::vector<uint64_t>& inliers, std::string* why)>;

  /// AlignLocalMaps over the pooled candidates both of whose nodes are in the maps. When it
  /// aligns and `accept` (if given) accepts the inliers, each evaluated outlier gets one more
  /// mark and those with max_outlier_marks leave the pool; a rejected alignment ends
  /// kTooFewInliers with accept's reason and marks nothing. Throws ValueError for a malformed
  /// local map.
  PoolAlignment Align(const LocalMap& a, const LocalMap& b, const Acceptance& accept = nullptr);

  const std::vector<PooledCandidate>& kept() const { return kept_; }
  /// Candidates removed for too many outlier marks, in the order they left.
  const std::vector<PooledCandidate>& dropped() const { return dropped_; }
  const LocalMapAlignmentParams& params() const { return params_; }

 private:
  LocalMapAlignmentParams params_;
  std::vector<PooledCandidate> kept_;
  std::vector<PooledCandidate> dropped_;
  uint64_t next_id_ = 0;
};

}  // namespace rendezvous::optimizer
