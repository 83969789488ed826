// Disjoint sets over the elements 0..n-1: which elements are joined by a chain of links.
#pragma once

#include <cstddef>
#include <vector>

namespace rendezvous {

/// Union-find (disjoint-set forest) with path halving and union by size: n-1 Unions and any
/// number of Finds cost O(n α(n)) in all, α the inverse Ackermann function (Tarjan 1975).
/// Which element a set's root is depends on the order of the Unions; callers should compare
/// roots, not keep them: Labels() and Groups() number the sets in order of their lowest element.
class UnionFind {
 public:
  /// n singletons, {0} .. {n-1}.
  explicit UnionFind(size_t n);

  /// Number of elements.
  size_t size() const { return parent_.size(); }
  /// Number of disjoint sets.
  size_t NumSets() const { return num_sets_; }

  /// The root of the set holding x (x < size(), else aborts). Halves the path it walks.
  size_t Find(size_t x);
  /// Joins the sets of a and b; false when they were already one set.
  bool Union(size_t a, size_t b);
  /// True when a and b are in the same set.
  bool Connected(size_t a, size_t b) { return Find(a) == Find(b); }
  /// Number of elements in the set holding x.
  size_t SetSize(size_t x) { return size_[Find(x)]; }

  /// Per element, its set's number: 0 for the set of element 0, then 1, 2, ... for the sets in
  /// order of their lowest element.
  std::vector<int> Labels();
  /// The sets, each its elements in increasing order, the sets in order of their lowest element.
  std::vector<std::vector<size_t>> Groups();

 private:
  std::vector<size_t> parent_;
  std::vector<size_t> size_;  ///< valid at roots: elements in the set
  size_t num_sets_;
};

}  // namespace rendezvous
