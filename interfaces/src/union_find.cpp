#include "rendezvous/interfaces/union_find.h"

#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <utility>

namespace rendezvous {

UnionFind::UnionFind(size_t n) : parent_(n), size_(n, 1), num_sets_(n) {
  std::iota(parent_.begin(), parent_.end(), size_t{0});
}

size_t UnionFind::Find(size_t x) {
  if (x >= parent_.size()) {
    std::fprintf(stderr, "UnionFind::Find: element %zu of %zu\n", x, parent_.size());
    std::abort();
  }
  // Path halving: every node on the way points to its grandparent afterwards.
  while (parent_[x] != x) {
    parent_[x] = parent_[parent_[x]];
    x = parent_[x];
  }
  return x;
}

bool UnionFind::Union(size_t a, size_t b) {
  a = Find(a);
  b = Find(b);
  if (a == b) return false;
  // The smaller tree goes under the larger, so trees stay O(log n) deep.
  if (size_[a] < size_[b]) std::swap(a, b);
  parent_[b] = a;
  size_[a] += size_[b];
  --num_sets_;
  return true;
}

std::vector<int> UnionFind::Labels() {
  std::vector<int> label_of_root(parent_.size(), -1);
  std::vector<int> labels(parent_.size());
  int next = 0;
  for (size_t i = 0; i < parent_.size(); ++i) {
    int& label = label_of_root[Find(i)];
    if (label < 0) label = next++;
    labels[i] = label;
  }
  return labels;
}

std::vector<std::vector<size_t>> UnionFind::Groups() {
  const std::vector<int> labels = Labels();
  std::vector<std::vector<size_t>> groups(num_sets_);
  for (size_t i = 0; i < labels.size(); ++i) groups[labels[i]].push_back(i);
  return groups;
}

}  // namespace rendezvous
