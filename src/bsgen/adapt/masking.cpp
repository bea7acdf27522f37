#include "bsgen/adapt/masking.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "bsgen/adapt/water_closure.hpp"
#include "bsgen/core/cpu_features.hpp"
#include "bsgen/core/error.hpp"
#include "bsgen/core/side_by_side.hpp"
#include "bsgen/core/union_find.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/mesh/embedding.hpp"
#include "bsgen/metrics/quality.hpp"

namespace bsgen {
namespace {

using Tri = std::array<int, 3>;

/// Triangle adjacency across edges and vertex → triangle incidence.
struct Topo {
  int nv = 0;
  int nt = 0;
  const std::vector<Tri>* tri = nullptr;
  std::vector<Tri> nbr; ///< nbr[t][k]: triangle across edge (tri[t][k], tri[t][(k+1)%3]), −1 on the grid boundary
  std::vector<int> off; ///< CSR vertex → triangles
  std::vector<int> list;
  std::span<const int> tris_of(int v) const {
    return {list.data() + off[v], static_cast<std::size_t>(off[v + 1] - off[v])};
  }
};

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

/// Edge-connected components of the active triangles, labelled in order of their smallest triangle (the order a
/// search from each unlabelled triangle in index order gives); −1 for masked ones. Returns their number. Two scans
/// with a union-find whose roots are the smallest indices: most neighbours lie in the same block, a few indices
/// away, where a depth-first search jumped across the grid (5 ms a call at 4000 × 128, about 30 calls a masking).
int components(const Topo& tp, const std::vector<std::uint8_t>& active, std::vector<int>& comp) {
  const int nt = tp.nt, half = nt / 2;
  // The two index halves are united side by side (a find from one half never leaves it, since unions stay inside
  // it), the edges across them afterwards. The sets are the components whatever the order, and each root is its
  // set's smallest index, so the labels below are the same as from one sequential scan. Sequential, this was most of
  // the masking's sequential time (about 20 calls at 4000 × 128).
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

/// The fans (edge-connected groups around v) of the triangles at v with active[t] == want, each sorted, the groups
/// in order of their smallest triangle.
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

/// First (component-before, body) key whose wet active triangles lie in two components now: returns the key and the
/// first component; {−1, −1} when none.
struct Split {
  std::int64_t key = -1;
  int comp = -1;
};
Split find_split(const Topo& tp, const std::vector<std::uint8_t>& active, const std::vector<int>& before,
                 const std::vector<int>& body, const std::vector<int>& comp, int num_bodies) {
  int num_before = 0;
  for (int t = 0; t < tp.nt; ++t)
    num_before = std::max(num_before, before[t] + 1);
  const std::int64_t keys = static_cast<std::int64_t>(num_before) * num_bodies;
  if (keys <= (std::int64_t{1} << 22)) { // a flat table: the map's lookups were most of a strait check's time
    std::vector<int> first(static_cast<std::size_t>(keys), -1);
    for (int t = 0; t < tp.nt; ++t) {
      if (!active[t] || body[t] < 0 || before[t] < 0) continue;
      const std::int64_t key = static_cast<std::int64_t>(before[t]) * num_bodies + body[t];
      int& f = first[static_cast<std::size_t>(key)];
      if (f < 0)
        f = comp[t];
      else if (f != comp[t])
        return {key, f};
    }
    return {};
  }
  std::map<std::int64_t, int> first;
  for (int t = 0; t < tp.nt; ++t) {
    if (!active[t] || body[t] < 0 || before[t] < 0) continue;
    const std::int64_t key = static_cast<std::int64_t>(before[t]) * num_bodies + body[t];
    auto [it, inserted] = first.emplace(key, comp[t]);
    if (!inserted && it->second != comp[t]) return {key, it->second};
  }
  return {};
}

struct Masker {
  const Topo& tp;
  const std::vector<Vec2>& xy;
  const Coastline& coast;
  const MaskOptions& opt;
  std::vector<std::uint8_t> active, locked, just;
  std::vector<double> frac;
  std::vector<int> body;
  int num_bodies = 1;
  int restored_total = 0;

  /// The components of the current active set, kept from the last restore() for the next apply()'s `before`; only
  /// valid while `components_current` (anything else that changes `active` clears it). A full labelling of the grid
  /// per call was most of masking's sequential time (about 30 calls at 4000 × 128).
  std::vector<int> current_components;
  bool components_current = false;

  std::vector<double> dist;       ///< Dijkstra scratch (reset through `touched`)
  std::vector<std::uint8_t> mark; ///< bounded-search scratch of stays_connected (all zero between calls)
  std::vector<int> pred, touched;

  /// The local closure (rule 0), when the input's water is known: the pieces, and per triangle whether it may never
  /// be active (a bridge, or masked for good by rule 4) and which of its edges are conflicts (bit k).
  const WaterPieces* pieces = nullptr;
  std::vector<std::uint8_t> forbidden, conflict;
  int forced_total = 0;

  bool closure() const { return pieces != nullptr; }
  /// Edge k of t may join two active triangles: both wet, neither forbidden, and no conflict (closure only).
  bool edge_ok(int t, int k) const {
    const int n = tp.nbr[t][k];
    return n >= 0 && body[t] >= 0 && body[n] >= 0 && !forbidden[t] && !forbidden[n] && !((conflict[t] >> k) & 1);
  }
  /// t has a conflict edge towards an active triangle.
  bool conflicts_with_active(int t) const {
    for (int k = 0; k < 3; ++k)
      if (((conflict[t] >> k) & 1) && tp.nbr[t][k] >= 0 && active[tp.nbr[t][k]]) return true;
    return false;
  }
  /// The closure allows t to become active now (always true without the input's water).
  bool may_unmask(int t) const {
    if (forbidden[t]) return false;
    return !closure() || (body[t] >= 0 && !conflicts_with_active(t));
  }

  /// Cheapest chain (Dijkstra; active triangles cost 0, just-masked ones of former component K cost 1 + 4·fraction)
  /// from the triangles `sources` to an active triangle whose component is flagged in `target`; unmasks and locks
  /// it. Returns the number of triangles unmasked (0 if none is reachable).
  int reconnect(const std::vector<int>& sources, const std::vector<int>& comp, const std::vector<std::uint8_t>& target,
                const std::vector<int>& before, int K) {
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
    for (int t : sources) {
      dist[t] = 0.0;
      touched.push_back(t);
      pq.emplace(0.0, t);
    }
    int found = -1;
    while (!pq.empty()) {
      const auto [d, t] = pq.top();
      pq.pop();
      if (d > dist[t]) continue;
      if (active[t] && comp[t] >= 0 && target[comp[t]]) {
        found = t;
        break;
      }
      for (int k = 0; k < 3; ++k) {
        const int n = tp.nbr[t][k];
        if (n < 0) continue;
        double c;
        if (active[n])
          c = 0.0;
        else if (just[n] && before[n] == K && may_unmask(n) && (!closure() || edge_ok(t, k)))
          c = 1.0 + 4.0 * frac[n];
        else
          continue;
        if (d + c < dist[n]) {
          if (dist[n] == std::numeric_limits<double>::infinity()) touched.push_back(n);
          dist[n] = d + c;
          pred[n] = t;
          pq.emplace(d + c, n);
        }
      }
    }
    int restored = 0;
    if (found >= 0) {
      std::vector<int> chain;
      for (int t = found; t >= 0; t = pred[t])
        if (!active[t]) chain.push_back(t);
      for (const int t : chain)
        active[t] = 1;
      // A conflict between two triangles of the chain that are not consecutive on it (the search checked each step
      // against the active set only): the chain would join what the input keeps apart, so it is not taken.
      const bool clean =
          !closure() || std::none_of(chain.begin(), chain.end(), [&](int t) { return conflicts_with_active(t); });
      for (const int t : chain) {
        if (!clean) {
          active[t] = 0;
          continue;
        }
        locked[t] = 1;
        just[t] = 0;
        ++restored;
      }
    }
    for (int t : touched) {
      dist[t] = std::numeric_limits<double>::infinity();
      pred[t] = -1;
    }
    touched.clear();
    return restored;
  }

  /// Rule 6 after a rule masked the triangles flagged in `just`: while the wet active triangles of one (former
  /// component, body) key lie in several components, every piece but the largest is joined to the nearest other
  /// piece of its key by reconnect(). Rounds repeat until no key is split (or nothing can be joined).
  /// Returns the number of triangles unmasked.
  int restore(const std::vector<int>& before) {
    if (dist.empty()) {
      dist.assign(tp.nt, std::numeric_limits<double>::infinity());
      pred.assign(tp.nt, -1);
    }
    int restored = 0;
    std::vector<int> comp;
    for (;;) {
      const int nc = components(tp, active, comp);
      std::vector<std::pair<std::int64_t, int>> pairs; // (key, component) of wet active triangles
      for (int t = 0; t < tp.nt; ++t)
        if (active[t] && body[t] >= 0 && before[t] >= 0) {
          const std::pair<std::int64_t, int> p{static_cast<std::int64_t>(before[t]) * num_bodies + body[t], comp[t]};
          // Neighbouring indices mostly share their pair: skipping repeats shrinks the sort from all wet triangles
          // to a few per component (the same set after sort + unique).
          if (pairs.empty() || pairs.back() != p) pairs.push_back(p);
        }
      std::sort(pairs.begin(), pairs.end());
      pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
      bool any_split = false;
      for (std::size_t i = 0; i < pairs.size();) {
        std::size_t j = i;
        while (j < pairs.size() && pairs[j].first == pairs[i].first)
          ++j;
        if (j - i > 1) {
          any_split = true;
          break;
        }
        i = j;
      }
      if (!any_split) break;
      // Triangles per component (CSR) for the sources.
      std::vector<int> coff(nc + 1, 0), clist;
      for (int t = 0; t < tp.nt; ++t)
        if (comp[t] >= 0) ++coff[comp[t] + 1];
      for (int c = 0; c < nc; ++c)
        coff[c + 1] += coff[c];
      clist.resize(coff[nc]);
      {
        std::vector<int> fill(coff.begin(), coff.end() - 1);
        for (int t = 0; t < tp.nt; ++t)
          if (comp[t] >= 0) clist[fill[comp[t]]++] = t;
      }
      int round = 0;
      std::vector<std::uint8_t> target(nc, 0);
      for (std::size_t i = 0; i < pairs.size();) {
        std::size_t j = i;
        while (j < pairs.size() && pairs[j].first == pairs[i].first)
          ++j;
        if (j - i > 1) {
          const int K = static_cast<int>(pairs[i].first / num_bodies);
          std::size_t largest = i;
          for (std::size_t k = i + 1; k < j; ++k)
            if (coff[pairs[k].second + 1] - coff[pairs[k].second] >
                coff[pairs[largest].second + 1] - coff[pairs[largest].second])
              largest = k;
          for (std::size_t k = i; k < j; ++k) {
            if (k == largest) continue;
            const int src = pairs[k].second;
            for (std::size_t q = i; q < j; ++q)
              target[pairs[q].second] = q != k;
            const std::vector<int> sources(clist.begin() + coff[src], clist.begin() + coff[src + 1]);
            round += reconnect(sources, comp, target, before, K);
            for (std::size_t q = i; q < j; ++q)
              target[pairs[q].second] = 0;
          }
        }
        i = j;
      }
      restored += round;
      if (round == 0) break; // nothing joinable (cannot happen: the just-masked triangles of K reconnect K)
    }
    // Either exit leaves `comp` labelling the current active set (no split, or nothing changed in the last round).
    current_components = std::move(comp);
    components_current = true;
    return restored;
  }

  /// Masks the listed triangles (skipping locked or masked ones) as one rule step, then applies rule 6. Returns the
  /// net number masked.
  int apply(const std::vector<int>& to_mask) {
    const bool changes = std::any_of(to_mask.begin(), to_mask.end(), [&](int t) { return active[t] && !locked[t]; });
    if (!changes) return 0;
    std::vector<int> before;
    if (opt.keep_straits) {
      if (components_current)
        before = std::move(current_components);
      else
        components(tp, active, before);
      components_current = false;
    }
    int masked = 0;
    for (int t : to_mask)
      if (active[t] && !locked[t]) {
        active[t] = 0;
        just[t] = 1;
        ++masked;
      }
    int restored = 0;
    if (opt.keep_straits && masked > 0) restored = restore(before);
    restored_total += restored;
    for (int t : to_mask)
      just[t] = 0;
    return masked - restored;
  }

  void boundary_flags(std::vector<std::uint8_t>& bvert, std::vector<std::uint8_t>* bedges_count) const {
    bvert.assign(tp.nv, 0);
    if (bedges_count) bedges_count->assign(tp.nt, 0);
    for (int t = 0; t < tp.nt; ++t) {
      if (!active[t]) continue;
      for (int k = 0; k < 3; ++k) {
        const int n = tp.nbr[t][k];
        if (n < 0 || !active[n]) {
          bvert[(*tp.tri)[t][k]] = 1;
          bvert[(*tp.tri)[t][(k + 1) % 3]] = 1;
          if (bedges_count) ++(*bedges_count)[t];
        }
      }
    }
  }

  /// True when the current active set splits a water body relative to the components `before`.
  bool splits(const std::vector<int>& before) const {
    std::vector<int> comp;
    components(tp, active, comp);
    return find_split(tp, active, before, body, comp, num_bodies).key >= 0;
  }

  /// True when masking `dropped` (already inactive) split no component: the active triangles next to the dropped
  /// ones are still mutually connected. Every remaining triangle of a component that lost triangles reaches one of
  /// those neighbours, so this is the whole condition. A bounded search decides most cases locally; beyond the bound
  /// the global component comparison decides (a component count per non-manifold vertex made masking quadratic:
  /// Mediterranean N_B = 2000, a fifth of the adaptation time).
  bool stays_connected(const std::vector<int>& dropped) {
    std::vector<int> seeds;
    for (int t : dropped)
      for (int n : tp.nbr[t])
        if (n >= 0 && active[n]) seeds.push_back(n);
    std::sort(seeds.begin(), seeds.end());
    seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
    if (seeds.size() <= 1) return true;
    if (mark.empty()) mark.assign(tp.nt, 0);
    // Breadth first: the other seeds are usually a few triangles away around v (a depth-first walk wandered off and
    // hit the bound, and the global fallback was most of rule 4's time).
    std::vector<int> visited{seeds[0]};
    mark[seeds[0]] = 1;
    std::size_t found = 0; // seeds reached
    const auto is_seed = [&](int t) { return std::binary_search(seeds.begin(), seeds.end(), t); };
    found += 1;
    constexpr std::size_t limit = 4096;
    for (std::size_t head = 0; head < visited.size() && found < seeds.size() && visited.size() < limit; ++head) {
      const int t = visited[head];
      for (int n : tp.nbr[t])
        if (n >= 0 && active[n] && !mark[n]) {
          mark[n] = 1;
          visited.push_back(n);
          if (is_seed(n)) ++found;
        }
    }
    for (int t : visited)
      mark[t] = 0;
    if (found == seeds.size()) return true;
    // Undecided locally (or truly split): the exact comparison against the components before the drop.
    for (int t : dropped)
      active[t] = 1;
    std::vector<int> before;
    components(tp, active, before);
    for (int t : dropped)
      active[t] = 0;
    return !splits(before);
  }

  /// Unmasking `gap` (masked triangles at v, one fan of them) keeps the closure: each may be unmasked, and every edge
  /// at v that it makes active on both sides (towards an active triangle or within the gap) may join them.
  bool gap_allowed(int v, const std::vector<int>& gap) const {
    for (const int g : gap)
      if (!may_unmask(g)) return false;
    if (!closure()) return true;
    for (const int g : gap) {
      const Tri& tv = (*tp.tri)[g];
      for (int k = 0; k < 3; ++k) {
        if (tv[k] != v && tv[(k + 1) % 3] != v) continue;
        const int n = tp.nbr[g][k];
        if (n < 0) continue;
        const bool other_active = active[n] || std::find(gap.begin(), gap.end(), n) != gap.end();
        if (other_active && !edge_ok(g, k)) return false;
      }
    }
    return true;
  }

  void manifold(MaskCounts& counts) {
    components_current = false; // it masks and unmasks on its own
    // Only a vertex with both active and masked triangles can be non-manifold, and only one whose triangles changed
    // since its last check can have become so: each pass visits those, in index order, and decides exactly as a full
    // scan would (a full scan of fans per pass was half the masking time at 4000 × 128).
    std::vector<std::uint8_t> dirty(tp.nv, 1);
    const auto touch = [&](const std::vector<int>& changed) {
      for (const int t : changed)
        for (const int u : (*tp.tri)[t])
          dirty[u] = 1;
    };
    for (int pass = 0;; ++pass) {
      const bool may_mask = pass < opt.manifold_passes;
      bool any = false;
      for (int v = 0; v < tp.nv; ++v) {
        if (!dirty[v]) continue;
        dirty[v] = 0;
        const auto inc = tp.tris_of(v);
        const auto n_active = std::count_if(inc.begin(), inc.end(), [&](int t) { return active[t] != 0; });
        if (n_active == 0 || n_active == static_cast<std::ptrdiff_t>(inc.size())) continue;
        const auto fans = fans_at(tp, v, active, true);
        if (fans.size() <= 1) continue;
        any = true;
        std::size_t keep = 0;
        for (std::size_t i = 1; i < fans.size(); ++i)
          if (fans[i].size() > fans[keep].size()) keep = i;
        const auto drop_fans = [&](bool check_connected) {
          std::vector<int> drop;
          bool has_locked = false;
          for (std::size_t i = 0; i < fans.size(); ++i)
            if (i != keep)
              for (int t : fans[i]) {
                drop.push_back(t);
                has_locked = has_locked || locked[t];
              }
          if (check_connected && has_locked) return false;
          for (int t : drop)
            active[t] = 0;
          if (check_connected && opt.keep_straits && !stays_connected(drop)) {
            for (int t : drop)
              active[t] = 1;
            return false;
          }
          if (!check_connected) { // masked for good: no gap may bring them back
            for (int t : drop) {
              forbidden[t] = 1;
              locked[t] = 0;
            }
            forced_total += static_cast<int>(drop.size());
          } else {
            counts.manifold_masked += static_cast<int>(drop.size());
          }
          touch(drop);
          return true;
        };
        if (may_mask && drop_fans(true)) continue;
        // Unmask the smallest masked gap at v that the closure allows: it joins two fans and never disconnects
        // anything.
        const auto gaps = fans_at(tp, v, active, false);
        std::size_t best = gaps.size();
        for (std::size_t i = 0; i < gaps.size(); ++i)
          if ((best == gaps.size() || gaps[i].size() < gaps[best].size()) && gap_allowed(v, gaps[i])) best = i;
        if (best == gaps.size()) {
          drop_fans(false);
          continue;
        }
        for (int t : gaps[best])
          active[t] = 1;
        touch(gaps[best]);
        counts.manifold_unmasked += static_cast<int>(gaps[best].size());
      }
      if (!any || pass > opt.manifold_passes + tp.nt) break;
    }
  }
};

bool point_in_loop(const Coastline& coast, const CoastLoop& loop, Vec2 p) {
  bool in = false;
  for (int s = loop.first; s < loop.first + loop.count; ++s) {
    const Vec2 a = coast.segments()[s].a, b = coast.segments()[s].b;
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

// The crossing parities of the samples p_k = (px, py)[k], k < n, against the contour segments `local`: flip[k] is
// toggled for each segment (a, b) that crosses the closed segment g → p_k: a and b strictly on opposite sides of the
// line g p_k (a vertex ON the line counts as left, consistently for both segments sharing it, so the parity is right
// when the line passes through a contour vertex) and g, p_k strictly on opposite sides of (a, b). The samples are the
// inner loop so that it vectorises (samples outside with a branch per segment was most of the masking's
// classification); every orientation takes orient2d's operations in its order (no FMA contraction).
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
[[gnu::always_inline]] inline void crossing_parities(Vec2 g, const double* px, const double* py, int n,
                                                     const std::vector<std::array<Vec2, 2>>& local,
                                                     std::int64_t* flip) {
  for (const auto& s : local) {
    const Vec2 a = s[0], b = s[1];
    const Vec2 ag = a - g, bg = b - g, ba = b - a;
    const double og = orient2d(a, b, g);
    if (og == 0.0) continue; // g on the segment's line: crosses() is false for every sample
    const bool g_left = og > 0.0;
    for (int k = 0; k < n; ++k) {
      const double ux = px[k] - g.x, uy = py[k] - g.y;
      const bool la = ux * ag.y - uy * ag.x >= 0.0, lb = ux * bg.y - uy * bg.x >= 0.0;
      const double op = ba.x * (py[k] - a.y) - ba.y * (px[k] - a.x);
      const bool opposite = g_left ? op < 0.0 : op > 0.0;
      flip[k] ^= static_cast<std::int64_t>((la != lb) & opposite);
    }
  }
}
[[gnu::target("avx512f,avx512dq,avx512bw,avx512vl")]] void
crossing_parities_avx512(Vec2 g, const double* px, const double* py, int n,
                         const std::vector<std::array<Vec2, 2>>& local, std::int64_t* flip) {
  crossing_parities(g, px, py, n, local, flip);
}
void crossing_parities_generic(Vec2 g, const double* px, const double* py, int n,
                               const std::vector<std::array<Vec2, 2>>& local, std::int64_t* flip) {
  crossing_parities(g, px, py, n, local, flip);
}
#pragma GCC pop_options

/// Midpoint-rule outside fraction; *inside_point gets the first sample in the water (unchanged if none).
/// Each sample's status is the centroid's status flipped by the parity of the crossings of centroid → sample with the
/// contour segments within the triangle's circumdisk around the centroid (the only ones that can cross): a few
/// segments per sample instead of a bucket cell's. Falls back to domain_side when the centroid is on the contour.
double sample_fraction(const Coastline& coast, Vec2 a, Vec2 b, Vec2 c, int level, Vec2* inside_point,
                       const DomainSide* centroid_side = nullptr) {
  const int m = 1 << level;
  const Vec2 e1 = (b - a) / m, e2 = (c - a) / m;
  const Vec2 g = (a + b + c) / 3.0;
  const DomainSide gs = centroid_side ? *centroid_side : domain_side(coast, g);
  // The m² samples in their order: two per lattice cell, (i + 1/3, j + 1/3) then (i + 2/3, j + 2/3).
  const int n = m * m;
  std::vector<double> px(n), py(n);
  {
    int k = 0;
    const auto add = [&](double u, double v) {
      const Vec2 p = a + u * e1 + v * e2;
      px[k] = p.x;
      py[k++] = p.y;
    };
    for (int i = 0; i < m; ++i)
      for (int j = 0; i + j < m; ++j) {
        add(i + 1.0 / 3.0, j + 1.0 / 3.0);
        if (i + j < m - 1) add(i + 2.0 / 3.0, j + 2.0 / 3.0);
      }
  }
  std::vector<std::int64_t> flip(n, 0);
  if (gs != DomainSide::OnContour) {
    const double r = std::max({distance(g, a), distance(g, b), distance(g, c)});
    std::vector<std::array<Vec2, 2>> local;
    for (const NearestHit& h : coast.within(g, r * (1.0 + 1e-9) + 1e-300)) {
      const CoastSegment& seg = coast.segments()[h.segment];
      local.push_back({seg.a, seg.b});
    }
    static const bool avx512 = cpu_has_avx512();
    (avx512 ? crossing_parities_avx512 : crossing_parities_generic)(g, px.data(), py.data(), n, local, flip.data());
  }
  int outside = 0;
  bool have = false;
  for (int k = 0; k < n; ++k) {
    const bool out = gs == DomainSide::OnContour ? domain_side(coast, {px[k], py[k]}) == DomainSide::Outside
                                                 : (gs == DomainSide::Outside) != (flip[k] != 0);
    if (out)
      ++outside;
    else if (!have) {
      have = true;
      if (inside_point) *inside_point = {px[k], py[k]};
    }
  }
  return static_cast<double>(outside) / (static_cast<double>(m) * m);
}

/// Vertices outside beyond round-off: sdf > `tolerance` × their shortest incident edge.
std::vector<std::uint8_t> outside_vertices(const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                                           const std::vector<double>& sdf, double tolerance) {
  const int nv = static_cast<int>(nodes.size());
  std::vector<double> h(nv, std::numeric_limits<double>::infinity());
  for (const Tri& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const double l = distance(nodes[t[k]], nodes[t[(k + 1) % 3]]);
      h[t[k]] = std::min(h[t[k]], l);
      h[t[(k + 1) % 3]] = std::min(h[t[(k + 1) % 3]], l);
    }
  std::vector<std::uint8_t> outside(nv, 0);
  for (int v = 0; v < nv; ++v)
    outside[v] = sdf[v] > tolerance * (std::isfinite(h[v]) ? h[v] : 0.0);
  return outside;
}

/// Per triangle: the signed distance of its centroid, the radius of the disk about the centroid through its farthest
/// vertex, and, with the input's water, the side it lies on when no contour segment meets it (−1 water, +1 land, 0
/// crossed).
struct TriangleSides {
  std::vector<double> centroid_sdf, radius;
  std::vector<std::int8_t> side_known;
};

/// The sides of every triangle (TriangleSides); without the input's water also its outside fraction (mk.frac, by
/// samples where the coast crosses it) and its water body (mk.body, from `loop_body`: water_body_of_loops). Parallel,
/// deterministic.
TriangleSides classify_triangles(Masker& mk, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                                 const std::vector<double>& sdf, const std::vector<int>& loop_body, bool with_water) {
  const Coastline& coast = mk.coast;
  const int nt = static_cast<int>(triangles.size());
  // One water body (a single outer coast, all islands inside it: the Mediterranean, the Gulf of Mexico) names every
  // wet point without a nearest-coast query; that was one query per wet triangle, half of this classification.
  const bool one_body =
      !loop_body.empty() && std::all_of(loop_body.begin(), loop_body.end(), [&](int b) { return b == loop_body[0]; });
  // `seed`: the thread's previous answer, a segment near p (speed only; nearest() is exact).
  auto body_of = [&](Vec2 p, int& seed) {
    if (one_body) return loop_body[0];
    const int s = coast.nearest(p, seed).segment;
    if (s >= 0) seed = s;
    return s < 0 ? -1 : loop_body[coast.segments()[s].loop];
  };
  TriangleSides out;
  out.centroid_sdf.resize(nt);
  out.radius.resize(nt);
  out.side_known.assign(nt, 0);
#pragma omp parallel
  {
    int seed = -1;
#pragma omp for schedule(dynamic, 64)
    for (int t = 0; t < nt; ++t) {
      const Tri& v = triangles[t];
      const Vec2 a = nodes[v[0]], b = nodes[v[1]], c = nodes[v[2]];
      const Vec2 g = (a + b + c) / 3.0;
      const double r = std::max({distance(g, a), distance(g, b), distance(g, c)});
      // sdf is 1-Lipschitz: a vertex with |sdf_v| ≥ |g − v| + r puts g on its side with |sdf(g)| ≥ r, so the triangle
      // is wholly on that side and the centroid needs no query (most interior triangles).
      double s = 0.0;
      bool bounded = false;
      for (int k = 0; k < 3 && !bounded; ++k) {
        const double sv = sdf[v[k]], m = std::fabs(sv) - distance(g, nodes[v[k]]);
        if (sv != 0.0 && m >= r) {
          s = sv > 0.0 ? m : -m;
          bounded = true;
        }
      }
      if (!bounded) s = signed_distance(coast, g, seed);
      out.centroid_sdf[t] = s;
      out.radius[t] = r;
      if (with_water) {
        // The pieces below give the fraction and the body exactly; a triangle no contour segment meets is wholly on
        // its centroid's side and needs no clipping.
        if (std::fabs(s) < r) {
          bool crossed = false;
          for (const NearestHit& h : coast.within(g, r * (1.0 + 1e-9) + 1e-300)) {
            const CoastSegment& seg = coast.segments()[h.segment];
            if (segment_meets_closed_triangle(seg.a, seg.b, a, b, c)) {
              crossed = true;
              break;
            }
          }
          out.side_known[t] = crossed ? 0 : (s < 0.0 ? -1 : 1);
        } else {
          out.side_known[t] = s < 0.0 ? -1 : 1;
        }
        continue;
      }
      Vec2 wet_point = g;
      bool wet;
      if (std::fabs(s) >= r) { // the disk around g through the farthest vertex misses the coast: all in or all out
        mk.frac[t] = s > 0.0 ? 1.0 : 0.0;
        wet = s <= 0.0;
      } else {
        const DomainSide gs = s < 0.0 ? DomainSide::Inside : s > 0.0 ? DomainSide::Outside : DomainSide::OnContour;
        mk.frac[t] = sample_fraction(coast, a, b, c, mk.opt.area_sample_level, &wet_point, &gs);
        wet = mk.frac[t] < 1.0;
      }
      // Prefer the deepest vertex (or the centroid) as the point naming the water body.
      int deepest = 0;
      for (int k = 1; k < 3; ++k)
        if (sdf[v[k]] < sdf[v[deepest]]) deepest = k;
      if (sdf[v[deepest]] < 0.0 && sdf[v[deepest]] <= s) {
        wet = true;
        wet_point = nodes[v[deepest]];
      } else if (s < 0.0) {
        wet = true;
        wet_point = g;
      }
      if (wet) mk.body[t] = body_of(wet_point, seed);
    }
  }
  return out;
}

/// With the input's water: the exact pieces of every triangle not known to lie on one side (res.pieces), the water
/// margins of the triangles wholly in the water, the outside fraction and body of every triangle from its pieces,
/// and for keep_land_closed the closure's bridges and conflict edges (mk.forbidden, mk.conflict, counted in
/// res.counts).
void classify_by_water(Masker& mk, MaskResult& res, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                       const InputWater& water, const TriangleSides& sides) {
  const int nt = static_cast<int>(triangles.size());
  std::vector<WaterHint> hint(nt, WaterHint::Unknown);
  for (int t = 0; t < nt; ++t)
    if (sides.side_known[t]) hint[t] = sides.side_known[t] > 0 ? WaterHint::AllLand : WaterHint::AllWater;
  res.pieces = water_pieces(nodes, triangles, water, hint);
  res.water_margin.assign(nt, -1.0);
  for (int t = 0; t < nt; ++t)
    if (sides.centroid_sdf[t] < 0.0 && -sides.centroid_sdf[t] >= sides.radius[t])
      res.water_margin[t] = -sides.centroid_sdf[t] - sides.radius[t];
  mk.num_bodies = std::max(1, water.num_bodies());
  const WaterPieces& wp = res.pieces;
  for (int t = 0; t < nt; ++t) {
    const Tri& v = triangles[t];
    const double area = 0.5 * orient2d(nodes[v[0]], nodes[v[1]], nodes[v[2]]);
    mk.frac[t] = area > 0.0 ? std::clamp(1.0 - wp.water_area[t] / area, 0.0, 1.0) : (wp.num_pieces(t) ? 0.0 : 1.0);
    int largest = -1;
    for (int p = wp.piece_start[t]; p < wp.piece_start[t + 1]; ++p)
      if (largest < 0 || wp.area[p] > wp.area[largest]) largest = p;
    mk.body[t] = largest >= 0 ? wp.body[largest] : -1;
  }
  if (mk.opt.keep_land_closed) {
    mk.pieces = &res.pieces;
    WaterClosure wc = find_water_closure(nodes, triangles, mk.tp.nbr, water, wp, mk.opt.closure_distance);
    mk.forbidden = std::move(wc.bridge);
    mk.conflict = std::move(wc.conflict);
    res.counts.bridges = static_cast<int>(std::count(mk.forbidden.begin(), mk.forbidden.end(), 1));
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k)
        res.counts.conflict_edges += ((mk.conflict[t] >> k) & 1) && mk.tp.nbr[t][k] > t;
  }
}

/// Rule 0, the closure: every bridge, and of every conflict edge with both sides still in, the side with less water
/// (ties: the higher index). Returns the net number masked.
int mask_closure(Masker& mk, const WaterPieces& pieces) {
  const int nt = static_cast<int>(mk.active.size());
  std::vector<std::uint8_t> drop(mk.forbidden);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3 && !drop[t]; ++k) {
      const int u = mk.tp.nbr[t][k];
      if (!((mk.conflict[t] >> k) & 1) || u < 0 || drop[u]) continue;
      const double wt = pieces.water_area[t], wu = pieces.water_area[u];
      drop[wt < wu || (wt == wu && t > u) ? t : u] = 1;
    }
  std::vector<int> list;
  for (int t = 0; t < nt; ++t)
    if (drop[t]) list.push_back(t);
  return mk.apply(list);
}

/// Rule 1: triangles whose three vertices and centroid are outside. Returns the net number masked.
int mask_outside(Masker& mk, const std::vector<Tri>& triangles, const std::vector<std::uint8_t>& outside,
                 const std::vector<double>& centroid_sdf) {
  std::vector<int> list;
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t) {
    const Tri& v = triangles[t];
    if (outside[v[0]] && outside[v[1]] && outside[v[2]] && centroid_sdf[t] > 0.0) list.push_back(t);
  }
  return mk.apply(list);
}

/// Rule 2: active triangles with more than `major_outside` of their area outside. Returns the net number masked.
int mask_major_outside(Masker& mk, double major_outside) {
  std::vector<int> list;
  for (int t = 0; t < static_cast<int>(mk.active.size()); ++t)
    if (mk.active[t] && mk.frac[t] > major_outside) list.push_back(t);
  return mk.apply(list);
}

/// Rule 3, in Jacobi passes until stable: the active triangles of an outside active-boundary vertex farther from the
/// coast than all its active neighbours (only near islands with opt.vertex_rule_islands_only). Adds to
/// counts.vertex_rule and counts.vertices_masked.
void mask_by_vertex_rule(Masker& mk, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                         const std::vector<std::uint8_t>& outside, const std::vector<double>& sdf, MaskCounts& counts) {
  const int nv = static_cast<int>(nodes.size());
  const Coastline& coast = mk.coast;
  std::vector<std::uint8_t> candidate(outside);
  if (mk.opt.vertex_rule_islands_only)
#pragma omp parallel for schedule(dynamic, 256)
    for (int v = 0; v < nv; ++v)
      if (candidate[v]) {
        const int s = coast.nearest(nodes[v]).segment;
        candidate[v] = s >= 0 && coast.loops()[coast.segments()[s].loop].is_island();
      }
  std::vector<std::uint8_t> bvert;
  for (;;) {
    mk.boundary_flags(bvert, nullptr);
    std::vector<int> list;
    int nverts = 0;
    for (int v = 0; v < nv; ++v) {
      if (!bvert[v] || !candidate[v]) continue;
      bool all_closer = true;
      bool any_active = false;
      for (int t : mk.tp.tris_of(v)) {
        if (!mk.active[t]) continue;
        any_active = true;
        for (int u : triangles[t])
          if (u != v && !(std::fabs(sdf[u]) < sdf[v])) all_closer = false;
      }
      if (!any_active || !all_closer) continue;
      ++nverts;
      for (int t : mk.tp.tris_of(v))
        if (mk.active[t] && !mk.locked[t]) list.push_back(t);
    }
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    const int net = mk.apply(list);
    if (net <= 0) break;
    counts.vertex_rule += net;
    counts.vertices_masked += nverts;
  }
}

/// Rule 5: active triangles with three active-boundary vertices and two or more active-boundary edges whose image on
/// the coast (each vertex at its nearest contour point) is worse than opt.zigzag_quality. Returns the net number
/// masked (rule 4 follows).
int mask_zigzags(Masker& mk, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles) {
  const int nt = static_cast<int>(triangles.size());
  std::vector<std::uint8_t> bvert, bedges;
  mk.boundary_flags(bvert, &bedges);
  // Three nearest-coast queries per candidate: flagged in parallel, listed in index order.
  std::vector<std::uint8_t> zigzag(nt, 0);
#pragma omp parallel
  {
    int seed = -1; // the thread's previous answer (speed only; nearest() is exact)
#pragma omp for schedule(dynamic, 1024)
    for (int t = 0; t < nt; ++t) {
      const Tri& v = triangles[t];
      if (!mk.active[t] || mk.locked[t] || bedges[t] < 2 || !bvert[v[0]] || !bvert[v[1]] || !bvert[v[2]]) continue;
      Vec2 q[3];
      for (int k = 0; k < 3; ++k) {
        const NearestHit hit = mk.coast.nearest(nodes[v[k]], seed);
        seed = hit.segment;
        q[k] = hit.point;
      }
      zigzag[t] = mean_ratio(q[0], q[1], q[2]) < mk.opt.zigzag_quality;
    }
  }
  std::vector<int> list;
  for (int t = 0; t < nt; ++t)
    if (zigzag[t]) list.push_back(t);
  return mk.apply(list);
}

} // namespace

double outside_area_fraction(const Coastline& coast, Vec2 a, Vec2 b, Vec2 c, int level) {
  return sample_fraction(coast, a, b, c, std::clamp(level, 0, 8), nullptr);
}

std::vector<int> water_body_of_loops(const Coastline& coast) {
  const auto& loops = coast.loops();
  std::vector<int> body(loops.size());
  for (std::size_t l = 0; l < loops.size(); ++l) {
    body[l] = static_cast<int>(l);
    if (!loops[l].is_island() || loops[l].count == 0) continue;
    const Vec2 p = coast.segments()[loops[l].first].a;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t o = 0; o < loops.size(); ++o)
      if (!loops[o].is_island() && loops[o].signed_area < best && point_in_loop(coast, loops[o], p)) {
        best = loops[o].signed_area;
        body[l] = static_cast<int>(o);
      }
  }
  return body;
}

int count_non_manifold_vertices(std::size_t num_nodes, const std::vector<std::array<int, 3>>& triangles,
                                const std::vector<std::uint8_t>& active) {
  const Topo tp = build_topo(num_nodes, triangles);
  int bad = 0;
  for (int v = 0; v < tp.nv; ++v)
    bad += fans_at(tp, v, active, true).size() > 1;
  return bad;
}

int active_components(std::size_t num_nodes, const std::vector<std::array<int, 3>>& triangles,
                      const std::vector<std::uint8_t>& active, std::vector<int>& component) {
  const Topo tp = build_topo(num_nodes, triangles);
  return components(tp, active, component);
}

MaskResult mask_grid(const std::vector<Vec2>& nodes, const std::vector<std::array<int, 3>>& triangles,
                     const Coastline& coast, const MaskOptions& opt, const InputWater* water, Progress* progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto report = [progress](double fraction) {
    if (progress) progress->update(fraction);
  };
  if (!(opt.major_outside > 0.0 && opt.major_outside <= 1.0))
    throw OptionError("masking: major_outside must be in (0, 1]");
  if (opt.area_sample_level < 0 || opt.area_sample_level > 8)
    throw OptionError("masking: area_sample_level must be in 0..8");
  if (!(opt.coast_tolerance >= 0.0) || !std::isfinite(opt.zigzag_quality) || opt.manifold_passes < 0)
    throw OptionError("masking: coast_tolerance must be >= 0, zigzag_quality finite, manifold_passes >= 0");
  if (!(opt.closure_distance > 0.0) || !std::isfinite(opt.closure_distance))
    throw OptionError("masking: closure_distance must be > 0");
  if (water && water->empty()) water = nullptr;
  const Topo tp = build_topo(nodes.size(), triangles);
  const int nt = tp.nt, nv = tp.nv;

  MaskResult res;
  res.sdf = signed_distance(coast, std::span<const Vec2>(nodes));
  report(0.2);
  const std::vector<std::uint8_t> outside = outside_vertices(nodes, triangles, res.sdf, opt.coast_tolerance);

  const std::vector<int> loop_body = water_body_of_loops(coast);
  Masker mk{tp, nodes, coast, opt, {}, {}, {}, {},      {}, std::max<int>(1, static_cast<int>(loop_body.size())),
            0,  {},    false, {},  {}, {}, {}, nullptr, {}, {},
            0};
  mk.active.assign(nt, 1);
  mk.locked.assign(nt, 0);
  mk.just.assign(nt, 0);
  mk.frac.assign(nt, 0.0);
  mk.body.assign(nt, -1);
  const TriangleSides sides = classify_triangles(mk, nodes, triangles, res.sdf, loop_body, water != nullptr);
  res.counts = {};
  report(0.6); // the signed distances and the area fractions: most of the work
  mk.forbidden.assign(nt, 0);
  mk.conflict.assign(nt, 0);
  if (water) classify_by_water(mk, res, nodes, triangles, *water, sides);
  // The rules in their order (masking.hpp), each seeing the result of the ones before.
  if (mk.closure()) res.counts.closure = mask_closure(mk, res.pieces);
  res.counts.outside = mask_outside(mk, triangles, outside, sides.centroid_sdf);
  res.counts.major_outside = mask_major_outside(mk, opt.major_outside);
  if (opt.vertex_rule) mask_by_vertex_rule(mk, nodes, triangles, outside, res.sdf, res.counts);
  report(0.8);
  mk.manifold(res.counts); // rule 4
  report(0.85);
  if (opt.zigzag_rule) {
    res.counts.zigzag = mask_zigzags(mk, nodes, triangles);
    mk.manifold(res.counts);
  }

  res.counts.strait_restored = mk.restored_total;
  res.counts.manifold_forced = mk.forced_total;
  if (mk.closure()) {
    res.bridge.assign(nt, 0);
    for (int t = 0; t < nt; ++t)
      res.bridge[t] = mk.forbidden[t] && res.pieces.num_pieces(t) > 1; // the bridges, not rule 4's forced ones
    res.conflict = mk.conflict;
  }
  res.active = std::move(mk.active);
  res.outside_fraction = std::move(mk.frac);
  res.body = std::move(mk.body);
  res.active_triangles = static_cast<int>(std::count(res.active.begin(), res.active.end(), 1));
  res.masked_fraction = nt > 0 ? static_cast<double>(nt - res.active_triangles) / nt : 0.0;
  int non_manifold = 0;
#pragma omp parallel for schedule(dynamic, 4096) reduction(+ : non_manifold)
  for (int v = 0; v < nv; ++v) {
    const auto inc = tp.tris_of(v);
    if (std::any_of(inc.begin(), inc.end(), [&](int t) { return res.active[t] != 0; }))
      non_manifold += fans_at(tp, v, res.active, true).size() > 1;
  }
  res.non_manifold_vertices = non_manifold;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

} // namespace bsgen
