#include "bsgen/adapt/masking_detail.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "bsgen/core/side_by_side.hpp"
#include "bsgen/core/union_find.hpp"

namespace bsgen::masking_detail {

Topo build_topo(std::size_t num_nodes, const std::vector<Tri>& tris) {
  if (num_nodes > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
      tris.size() > static_cast<std::size_t>(std::numeric_limits<int>::max() / 3))
    throw std::invalid_argument("mask_grid: grid too large for int indices");
  Topo tp;
  tp.nv = static_cast<int>(num_nodes);
  tp.nt = static_cast<int>(tris.size());
  tp.tri = &tris;
  tp.nbr.assign(tris.size(), Tri{-1, -1, -1});
  tp.off.assign(num_nodes + 1, 0);
  for (int t = 0; t < tp.nt; ++t) {
    const Tri& v = tris[t];
    for (int k = 0; k < 3; ++k)
      if (v[k] < 0 || v[k] >= tp.nv)
        throw std::invalid_argument("mask_grid: triangle " + std::to_string(t) + " has node index out of range");
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2])
      throw std::invalid_argument("mask_grid: triangle " + std::to_string(t) + " repeats a vertex");
    for (int k = 0; k < 3; ++k)
      ++tp.off[v[k] + 1];
  }
  for (int v = 0; v < tp.nv; ++v)
    tp.off[v + 1] += tp.off[v];
  tp.list.resize(tp.off[tp.nv]);
  {
    std::vector<int> fill(tp.off.begin(), tp.off.end() - 1);
    for (int t = 0; t < tp.nt; ++t)
      for (int k = 0; k < 3; ++k)
        tp.list[fill[tris[t][k]]++] = t;
  }
  // Neighbours across each edge from the fans (a few triangles per vertex) instead of sorting 3T edge keys: linear
  // and parallel. A bad edge (in more than two triangles, or twice in the same direction) is reported as the sort
  // did: the one of smallest key (min·nv + max), named by its smallest triangle.
  std::int64_t bad_key = std::numeric_limits<std::int64_t>::max();
  int bad_tri = -1;
#pragma omp parallel
  {
    std::int64_t my_key = std::numeric_limits<std::int64_t>::max();
    int my_tri = -1;
#pragma omp for schedule(dynamic, 1024)
    for (int t = 0; t < tp.nt; ++t) {
      const Tri& v = tris[t];
      for (int k = 0; k < 3; ++k) {
        const int a = v[k], b = v[(k + 1) % 3];
        int other = -1, count = 0, smallest = t;
        bool same_direction = false;
        for (const int u : tp.tris_of(a)) {
          if (u == t) continue;
          const Tri& w = tris[u];
          const int ka = w[0] == a ? 0 : w[1] == a ? 1 : 2;
          if (w[(ka + 1) % 3] == b) {
            same_direction = true;
          } else if (w[(ka + 2) % 3] != b) {
            continue;
          }
          other = u;
          ++count;
          smallest = std::min(smallest, u);
        }
        if (count > 1 || same_direction) {
          const std::int64_t key = static_cast<std::int64_t>(std::min(a, b)) * tp.nv + std::max(a, b);
          if (key < my_key) my_key = key, my_tri = smallest;
        } else if (count == 1) {
          tp.nbr[t][k] = other;
        }
      }
    }
#pragma omp critical(bsgen_build_topo)
    if (my_key < bad_key) bad_key = my_key, bad_tri = my_tri;
  }
  if (bad_tri >= 0)
    throw std::invalid_argument("mask_grid: an edge of triangle " + std::to_string(bad_tri) +
                                " is not manifold (shared by more than two triangles or in the same direction)");
  return tp;
}

// Two scans with a union-find whose roots are the smallest indices: most neighbours lie in the same block, a few
// indices away, where a depth-first search jumped across the grid.
int components(const Topo& tp, const std::vector<std::uint8_t>& active, std::vector<int>& comp) {
  const int nt = tp.nt, half = nt / 2;
  // The two index halves are united side by side (a find from one half never leaves it, since unions stay inside
  // it), the edges across them afterwards. The sets are the components whatever the order, and each root is its
  // set's smallest index, so the labels below are the same as from one sequential scan. Sequential, this was most of
  // the masking's sequential time.
  UnionFind sets(0);
  sets.parent.resize(static_cast<std::size_t>(nt));
  std::vector<std::pair<int, int>> across;
  const auto unite_range = [&](int lo, int hi, std::vector<std::pair<int, int>>* cross) {
    std::iota(sets.parent.begin() + lo, sets.parent.begin() + hi, lo);
    for (int t = lo; t < hi; ++t) {
      if (!active[t]) continue;
      for (const int n : tp.nbr[t]) {
        if (n < 0 || n >= t || !active[n]) continue; // later neighbours join when they are scanned
        if (n >= lo)
          sets.unite(n, t);
        else if (cross)
          cross->emplace_back(n, t);
      }
    }
  };
  run_side_by_side([&] { unite_range(0, half, nullptr); }, [&] { unite_range(half, nt, &across); });
  for (const auto& [n, t] : across)
    sets.unite(n, t);
  comp.resize(static_cast<std::size_t>(nt));
  int nc = 0;
  // Parents only decrease and only join active triangles, so parent[t] is an active triangle of t's set with
  // parent[t] ≤ t: labelled already, or t itself (a root). One look-up per triangle instead of a find().
  for (int t = 0; t < nt; ++t) {
    if (!active[t]) {
      comp[t] = -1;
      continue;
    }
    const int p = sets.parent[t];
    comp[t] = p == t ? nc++ : comp[p];
  }
  return nc;
}

std::vector<std::vector<int>> fans_at(const Topo& tp, int v, const std::vector<std::uint8_t>& active, bool want) {
  const auto inc = tp.tris_of(v);
  UnionFind fans(inc.size());
  auto local = [&](int t) { return static_cast<int>(std::find(inc.begin(), inc.end(), t) - inc.begin()); };
  for (std::size_t i = 0; i < inc.size(); ++i) {
    const int t = inc[i];
    if ((active[t] != 0) != want) continue;
    const Tri& tv = (*tp.tri)[t];
    for (int k = 0; k < 3; ++k) {
      if (tv[k] != v && tv[(k + 1) % 3] != v) continue; // the edge opposite v
      const int n = tp.nbr[t][k];
      if (n >= 0 && (active[n] != 0) == want) fans.unite(static_cast<int>(i), local(n));
    }
  }
  std::map<int, std::vector<int>> groups; // keyed by root = smallest local index of the group
  for (std::size_t i = 0; i < inc.size(); ++i)
    if ((active[inc[i]] != 0) == want) groups[fans.find(static_cast<int>(i))].push_back(inc[i]);
  std::vector<std::vector<int>> out;
  for (auto& [root, g] : groups) {
    std::sort(g.begin(), g.end());
    out.push_back(std::move(g));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.front() < b.front(); });
  return out;
}

} // namespace bsgen::masking_detail

namespace bsgen {

int count_non_manifold_vertices(std::size_t num_nodes, const std::vector<std::array<int, 3>>& triangles,
                                const std::vector<std::uint8_t>& active) {
  const masking_detail::Topo tp = masking_detail::build_topo(num_nodes, triangles);
  int bad = 0;
  for (int v = 0; v < tp.nv; ++v)
    bad += masking_detail::fans_at(tp, v, active, true).size() > 1;
  return bad;
}

int active_components(std::size_t num_nodes, const std::vector<std::array<int, 3>>& triangles,
                      const std::vector<std::uint8_t>& active, std::vector<int>& component) {
  const masking_detail::Topo tp = masking_detail::build_topo(num_nodes, triangles);
  return masking_detail::components(tp, active, component);
}

} // namespace bsgen
