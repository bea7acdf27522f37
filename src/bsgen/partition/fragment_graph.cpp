// The fragment adjacency graph of a block grid and the measures of an assignment on it.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bsgen/partition/partition_detail.hpp"

namespace bsgen::partition_detail {

FragmentGraph build_graph(const BlockGrid& grid) {
  FragmentGraph g;
  g.nv = grid.num_fragments();
  g.xadj.assign(1, 0);
  for (int f = 0; f < g.nv; ++f) {
    std::vector<std::pair<int, int>> nb; // (neighbour, shared sides)
    for (const FragmentSide& s : grid.fragments[f].sides) {
      if (s.neighbour < 0) continue;
      if (s.neighbour >= g.nv)
        throw std::invalid_argument("rank partition: fragment " + std::to_string(f) + " names neighbour " +
                                    std::to_string(s.neighbour) + " outside the grid");
      if (s.neighbour == f) continue; // cannot be cut
      auto it = std::find_if(nb.begin(), nb.end(), [&](const auto& e) { return e.first == s.neighbour; });
      if (it == nb.end())
        nb.emplace_back(s.neighbour, 1);
      else
        ++it->second;
    }
    std::sort(nb.begin(), nb.end());
    for (const auto& [v, w] : nb) {
      g.adj.push_back(v);
      g.wgt.push_back(w);
    }
    g.xadj.push_back(static_cast<int>(g.adj.size()));
  }
  return g;
}

std::vector<long long> active_per_fragment(const BlockGrid& grid, std::span<const std::uint8_t> active) {
  const int nf = grid.num_fragments();
  const long long U = grid.triangles_per_fragment();
  if (!active.empty() && active.size() != grid.num_triangles())
    throw std::invalid_argument("rank partition: the active mask has " + std::to_string(active.size()) +
                                " entries, the grid " + std::to_string(grid.num_triangles()) + " triangles");
  std::vector<long long> a(nf, U);
  if (active.empty()) return a;
  for (int f = 0; f < nf; ++f) {
    long long c = 0;
    for (long long t = f * U; t < (f + 1) * U; ++t)
      c += active[t] != 0;
    a[f] = c;
  }
  return a;
}

int cut_of(const FragmentGraph& g, const std::vector<int>& part) {
  int cut = 0;
  for (int f = 0; f < g.nv; ++f)
    for (int e = g.xadj[f]; e < g.xadj[f + 1]; ++e)
      if (g.adj[e] > f && part[g.adj[e]] != part[f]) cut += g.wgt[e];
  return cut;
}

/// Ranks whose fragments do not form one connected piece of the fragment graph.
int split_parts(const FragmentGraph& g, const std::vector<int>& part, int nparts) {
  std::vector<char> seen(g.nv, 0), part_seen(nparts, 0);
  std::vector<int> stack;
  int split = 0;
  for (int s = 0; s < g.nv; ++s) {
    if (seen[s]) continue;
    if (part_seen[part[s]]++ == 1) ++split; // a second piece of this part
    seen[s] = 1;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int e = g.xadj[f]; e < g.xadj[f + 1]; ++e) {
        const int v = g.adj[e];
        if (!seen[v] && part[v] == part[f]) {
          seen[v] = 1;
          stack.push_back(v);
        }
      }
    }
  }
  return split;
}

bool connected(const FragmentGraph& g) {
  if (g.nv == 0) return true;
  std::vector<char> seen(g.nv, 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  int reached = 1;
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    for (int e = g.xadj[f]; e < g.xadj[f + 1]; ++e)
      if (!seen[g.adj[e]]) {
        seen[g.adj[e]] = 1;
        ++reached;
        stack.push_back(g.adj[e]);
      }
  }
  return reached == g.nv;
}

} // namespace bsgen::partition_detail
