#pragma once
// Disjoint sets over 0..n-1 (path halving): the plateaus of the flat-region search, the bright
// regions of local cutting, the groups of paints joined by borders.

#include <numeric>
#include <vector>

namespace shadescan {

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(static_cast<std::size_t>(n)) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int find(int x) {
    while (parent_[static_cast<std::size_t>(x)] != x) {
      auto& p = parent_[static_cast<std::size_t>(x)];
      p = parent_[static_cast<std::size_t>(p)];
      x = p;
    }
    return x;
  }
  // Joins the sets of a and b; the root of b's set becomes the root of both.
  void unite(int a, int b) { parent_[static_cast<std::size_t>(find(a))] = find(b); }

 private:
  std::vector<int> parent_;
};

}  // namespace shadescan
