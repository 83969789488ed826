#include "rendezvous/optimizer/candidate_pool.h"

#include <unordered_set>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {

CandidatePool::CandidatePool(const LocalMapAlignmentParams& params) : params_(params) {
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError("local_map_alignment", why);
}

uint64_t CandidatePool::Add(const CandidateEdge& edge) {
  CheckCandidateEdge(edge, "pool candidate (a " + std::to_string(edge.a) + " -> b " +
                               std::to_string(edge.b) + ")");
  kept_.push_back({next_id_, edge, 0});
  return next_id_++;
}

PoolAlignment CandidatePool::Align(const LocalMap& a, const LocalMap& b, const Acceptance& accept) {
  std::unordered_set<uint64_t> nodes_a, nodes_b;
  for (const auto& n : a.nodes) nodes_a.insert(n.index);
  for (const auto& n : b.nodes) nodes_b.insert(n.index);
  PoolAlignment out;
  std::vector<size_t> evaluated;  // positions in kept_
  std::vector<CandidateEdge> edges;
  for (size_t i = 0; i < kept_.size(); ++i) {
    const CandidateEdge& e = kept_[i].edge;
    if (nodes_a.count(e.a) == 0 || nodes_b.count(e.b) == 0) {
      out.skipped.push_back(kept_[i].id);
      continue;
    }
    evaluated.push_back(i);
    edges.push_back(e);
  }
  out.alignment = AlignLocalMaps(a, b, edges, params_);
  const bool aligned = out.alignment.termination == LocalMapAlignmentTermination::kAligned;
  for (size_t k : out.alignment.inliers) out.inliers.push_back(kept_[evaluated[k]].id);
  for (size_t k : out.alignment.outliers) out.outliers.push_back(kept_[evaluated[k]].id);
  // Sec. IV-B: "the candidate edges that are marked as outliers for a certain number of times
  // are removed from the pool". Only an accepted alignment marks: a rejected one says nothing
  // about which candidates are wrong.
  if (!aligned) return out;
  if (accept) {
    std::string why;
    if (!accept(out.inliers, &why)) {
      out.alignment.termination = LocalMapAlignmentTermination::kTooFewInliers;
      out.alignment.message = why;
      return out;
    }
  }
  for (size_t k : out.alignment.outliers) ++kept_[evaluated[k]].outlier_marks;
  std::vector<PooledCandidate> still;
  still.reserve(kept_.size());
  for (auto& c : kept_) {
    if (c.outlier_marks >= params_.max_outlier_marks) {
      out.dropped.push_back(c.id);
      dropped_.push_back(std::move(c));
    } else {
      still.push_back(std::move(c));
    }
  }
  kept_ = std::move(still);
  return out;
}

}  // namespace rendezvous::optimizer
