// Maximum clique: exact branch and bound with a colouring bound, and a greedy heuristic.
#include <algorithm>
#include <numeric>

#include "rendezvous/optimizer/robust.h"

namespace rendezvous::optimizer {

std::vector<int> HeuristicMaxClique(const AdjacencyList& adjacency) {
  // Pattabiraman et al. 2015, the greedy heuristic: for each vertex v, candidates are its
  // neighbours of degree >= the best size; repeatedly add the candidate of largest degree and keep
  // only the candidates adjacent to it.
  const int n = static_cast<int>(adjacency.size());
  std::vector<std::vector<char>> adj(n, std::vector<char>(n, 0));
  for (int v = 0; v < n; ++v) {
    for (int u : adjacency[v]) adj[v][u] = 1;
  }
  std::vector<int> best;
  for (int v = 0; v < n; ++v) {
    if (static_cast<int>(adjacency[v].size()) + 1 <= static_cast<int>(best.size())) continue;
    std::vector<int> clique{v};
    std::vector<int> cand;
    for (int u : adjacency[v]) {
      if (adjacency[u].size() + 1 > best.size()) cand.push_back(u);
    }
    while (!cand.empty()) {
      const int pick = *std::max_element(cand.begin(), cand.end(), [&](int a, int b) {
        return adjacency[a].size() != adjacency[b].size()
                   ? adjacency[a].size() < adjacency[b].size()
                   : a > b;
      });
      clique.push_back(pick);
      std::vector<int> next;
      for (int u : cand) {
        if (u != pick && adj[pick][u]) next.push_back(u);
      }
      cand.swap(next);
    }
    if (clique.size() > best.size()) best = clique;
  }
  std::sort(best.begin(), best.end());
  return best;
}

namespace {

struct MaxCliqueSearch {
  std::vector<std::vector<char>> adj;
  std::vector<int> current;
  std::vector<int> best;
  size_t nodes = 0;
  size_t budget = 0;
  bool aborted = false;

  // Greedy colouring of `cand` in its order (Tomita and Seki 2003, NUMBER-SORT): returns the
  // vertices sorted by colour and each one's colour; a clique within the vertices up to k has
  // at most colour[k] members.
  void ColourSort(const std::vector<int>& cand, std::vector<int>* order,
                  std::vector<int>* colour) const {
    std::vector<std::vector<int>> classes;
    for (int v : cand) {
      size_t c = 0;
      for (; c < classes.size(); ++c) {
        bool clash = false;
        for (int u : classes[c]) {
          if (adj[v][u]) {
            clash = true;
            break;
          }
        }
        if (!clash) break;
      }
      if (c == classes.size()) classes.emplace_back();
      classes[c].push_back(v);
    }
    order->clear();
    colour->clear();
    for (size_t c = 0; c < classes.size(); ++c) {
      for (int v : classes[c]) {
        order->push_back(v);
        colour->push_back(static_cast<int>(c) + 1);
      }
    }
  }

  void Expand(std::vector<int> cand) {
    if (aborted) return;
    if (++nodes > budget) {
      aborted = true;
      return;
    }
    std::vector<int> order, colour;
    ColourSort(cand, &order, &colour);
    for (int k = static_cast<int>(order.size()) - 1; k >= 0; --k) {
      if (current.size() + colour[k] <= best.size()) return;  // the bound
      const int v = order[k];
      current.push_back(v);
      std::vector<int> next;
      for (int i = 0; i < k; ++i) {
        if (adj[v][order[i]]) next.push_back(order[i]);
      }
      if (next.empty()) {
        if (current.size() > best.size()) best = current;
      } else {
        Expand(std::move(next));
      }
      current.pop_back();
      if (aborted) return;
    }
  }
};

}  // namespace

MaxCliqueResult MaxClique(const AdjacencyList& adjacency, size_t node_budget) {
  const int n = static_cast<int>(adjacency.size());
  MaxCliqueResult result;
  MaxCliqueSearch s;
  s.adj.assign(n, std::vector<char>(n, 0));
  for (int v = 0; v < n; ++v) {
    for (int u : adjacency[v]) s.adj[v][u] = 1;
  }
  s.best = HeuristicMaxClique(adjacency);  // a good lower bound prunes most of the tree
  s.budget = node_budget;
  // Vertices by decreasing degree: the colouring bound is tighter in this order.
  std::vector<int> cand(n);
  std::iota(cand.begin(), cand.end(), 0);
  std::stable_sort(cand.begin(), cand.end(),
                   [&](int a, int b) { return adjacency[a].size() > adjacency[b].size(); });
  if (n > 0) s.Expand(cand);
  result.members = s.best;
  std::sort(result.members.begin(), result.members.end());
  result.exact = !s.aborted;
  result.nodes = s.nodes;
  return result;
}

}  // namespace rendezvous::optimizer
