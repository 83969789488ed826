#include "graph_indexing.h"

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/union_find.h"

namespace rendezvous::optimizer {

std::vector<std::pair<int, int>> FactorEndpoints(const PoseGraph& graph) {
  std::vector<std::pair<int, int>> ends;
  ends.reserve(graph.NumFactors());
  for (const auto& f : graph.factors()) {
    ends.emplace_back(static_cast<int>(graph.IndexOf(f.from)),
                      static_cast<int>(graph.IndexOf(f.to)));
  }
  return ends;
}

std::vector<int> FreeBlockIndex(size_t num_variables, size_t anchor) {
  std::vector<int> block(num_variables);
  int next = 0;
  for (size_t i = 0; i < num_variables; ++i) block[i] = (i == anchor) ? -1 : next++;
  return block;
}

std::vector<std::pair<int, int>> FreeCouplings(const std::vector<std::pair<int, int>>& ends,
                                               const std::vector<int>& block) {
  std::vector<std::pair<int, int>> couplings;
  couplings.reserve(ends.size());
  for (auto [i, j] : ends) {
    if (block[i] >= 0 && block[j] >= 0) couplings.emplace_back(block[i], block[j]);
  }
  return couplings;
}

void RequireConnected(const PoseGraph& graph, const std::vector<std::pair<int, int>>& ends) {
  const size_t n = graph.NumVariables();
  UnionFind linked(n);
  for (auto [i, j] : ends) linked.Union(i, j);
  size_t unreached = 0, first = n;
  for (size_t i = 0; i < n; ++i) {
    if (!linked.Connected(i, 0)) {
      ++unreached;
      if (first == n) first = i;
    }
  }
  if (unreached > 0) {
    throw ProblemError("the pose graph is disconnected: " + std::to_string(unreached) + " of " +
                       std::to_string(n) + " variables (first: " + graph.KeyAt(first).ToString() +
                       ") are not linked to the anchor by any chain of factors");
  }
}

}  // namespace rendezvous::optimizer
