#pragma once
// Disjoint sets over 0 … n−1 with path halving; the smaller index becomes the root, so roots do not depend on the
// order of the unions.

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace bsgen {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  /// Makes x a set of its own again (to reuse the structure for a subset without an O(n) reset).
  void reset(int x) { parent[x] = x; }
  int find(int x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

} // namespace bsgen
