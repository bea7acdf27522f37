#pragma once
// The fragment graph and the improvement of an assignment of fragments to parts, behind partition_ranks (internal to
// partition/): fragment_graph.cpp builds and measures the graph, assignment_refinement.cpp balances an assignment
// and lowers its cut.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "bsgen/refine/block_grid.hpp"

namespace bsgen::partition_detail {

/// Fragment adjacency in CSR form: neighbours in increasing order, weight = number of sides the two share.
struct FragmentGraph {
  int nv = 0;
  std::vector<int> xadj{0};
  std::vector<int> adj;
  std::vector<int> wgt;
};

/// The fragment graph of `grid` (self-neighbours left out). Throws std::invalid_argument for a neighbour index
/// outside the grid.
FragmentGraph build_graph(const BlockGrid& grid);

/// Active triangles per fragment (all U of each without a mask). Throws std::invalid_argument when `active` is
/// neither empty nor one entry per triangle.
std::vector<long long> active_per_fragment(const BlockGrid& grid, std::span<const std::uint8_t> active);

/// Summed weight of the graph edges between fragments of different parts: the shared sides.
int cut_of(const FragmentGraph& g, const std::vector<int>& part);

/// Ranks whose fragments do not form one connected piece of the fragment graph.
int split_parts(const FragmentGraph& g, const std::vector<int>& part, int nparts);

/// Whether the fragment graph is one connected piece (true when it is empty).
bool connected(const FragmentGraph& g);

/// The assignment being improved: parts, their loads (fragment counts or active weights) and fragment counts.
struct State {
  const FragmentGraph& g;
  const std::vector<long long>& w; ///< per-fragment load
  std::vector<int> part;
  std::vector<long long> load;
  std::vector<int> count;

  State(const FragmentGraph& graph, const std::vector<long long>& weights, std::vector<int> initial, int nparts)
      : g(graph), w(weights), part(std::move(initial)), load(nparts, 0), count(nparts, 0) {
    for (int f = 0; f < g.nv; ++f) {
      load[part[f]] += w[f];
      ++count[part[f]];
    }
  }

  /// Shared sides between fragment f and the fragments of part q.
  int conn(int f, int q) const {
    int c = 0;
    for (int e = g.xadj[f]; e < g.xadj[f + 1]; ++e)
      if (part[g.adj[e]] == q) c += g.wgt[e];
    return c;
  }
  /// Decrease of the cut when f moves to part q.
  int gain(int f, int q) const { return conn(f, q) - conn(f, part[f]); }
  /// Distinct parts other than f's own that f touches, increasing.
  std::vector<int> neighbour_parts(int f) const {
    std::vector<int> q;
    for (int e = g.xadj[f]; e < g.xadj[f + 1]; ++e) {
      const int p = part[g.adj[e]];
      if (p != part[f] && std::find(q.begin(), q.end(), p) == q.end()) q.push_back(p);
    }
    std::sort(q.begin(), q.end());
    return q;
  }
  int shared_weight(int a, int b) const {
    for (int e = g.xadj[a]; e < g.xadj[a + 1]; ++e)
      if (g.adj[e] == b) return g.wgt[e];
    return 0;
  }
  void move(int f, int q) {
    load[part[f]] -= w[f];
    --count[part[f]];
    part[f] = q;
    load[q] += w[f];
    ++count[q];
  }
  /// The fragment of part p that moves to part q at the least cut increase (restricted to fragments touching q
  /// unless `any`); −1 when none. Never empties p.
  int best_mover(int p, int q, bool any) const {
    if (count[p] <= 1) return -1;
    int best = -1, best_gain = std::numeric_limits<int>::min();
    for (int f = 0; f < g.nv; ++f) {
      if (part[f] != p) continue;
      const int c = conn(f, q);
      if (!any && c == 0) continue;
      const int gf = c - conn(f, p);
      if (gf > best_gain) {
        best_gain = gf;
        best = f;
      }
    }
    return best;
  }
};

/// Moves fragments until every part holds exactly `target` fragments (unit weights); see assignment_refinement.cpp.
void rebalance_exact(State& s, long long target);

/// Active mode: moves fragments between adjacent parts while that lowers the larger load of the pair below the
/// heavier part's load; see assignment_refinement.cpp.
void rebalance_weighted(State& s);

/// Every part gets at least one fragment: an empty part takes the most peripheral fragment of the part with the most
/// fragments.
void fill_empty_parts(State& s);

/// Pairwise swaps (and, when loads are weights, single moves) that lower the cut, in at most `max_passes` passes.
/// Swaps keep the fragment counts; in weighted mode no change raises the larger load of its two parts.
void refine_swaps(State& s, bool weighted, int max_passes);

} // namespace bsgen::partition_detail
