// Improvement of an assignment of fragments to parts: exact balancing of fragment counts, diffusion of active load,
// filling of empty parts, and the cut-lowering swap refinement.
#include <algorithm>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include "bsgen/partition/partition_detail.hpp"

namespace bsgen::partition_detail {

namespace {

/// Path of parts from an overfull part to the nearest underfull one through the part adjacency (BFS from all overfull
/// parts in increasing order); empty when no underfull part is reachable.
std::vector<int> chain_to_underfull(const State& s, long long target) {
  const int np = static_cast<int>(s.load.size());
  std::vector<std::pair<int, int>> pairs;
  for (int f = 0; f < s.g.nv; ++f)
    for (int e = s.g.xadj[f]; e < s.g.xadj[f + 1]; ++e) {
      const int a = s.part[f], b = s.part[s.g.adj[e]];
      if (a != b) pairs.emplace_back(a, b);
    }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<int> start(np + 1, 0);
  for (const auto& pr : pairs)
    ++start[pr.first + 1];
  for (int p = 0; p < np; ++p)
    start[p + 1] += start[p];
  std::vector<int> from(np, -2), queue;
  for (int p = 0; p < np; ++p)
    if (s.load[p] > target) {
      from[p] = -1;
      queue.push_back(p);
    }
  for (std::size_t h = 0; h < queue.size(); ++h) {
    const int p = queue[h];
    for (int k = start[p]; k < start[p + 1]; ++k) {
      const int q = pairs[k].second;
      if (from[q] != -2) continue;
      from[q] = p;
      if (s.load[q] < target) {
        std::vector<int> path{q};
        while (from[path.back()] >= 0)
          path.push_back(from[path.back()]);
        std::reverse(path.begin(), path.end());
        return path;
      }
      queue.push_back(q);
    }
  }
  return {};
}

} // namespace

/// Moves fragments until every part holds exactly `target` fragments (unit weights). Each step lowers the total
/// overflow by one, so it ends after at most N_B steps: a direct move of a boundary fragment from an overfull part to
/// an adjacent underfull one (least cut increase), else a chain of such moves through parts at the target size, else
/// (no underfull part reachable: another component of the grid, or an empty part) the most peripheral fragment of
/// the most overfull part.
void rebalance_exact(State& s, long long target) {
  const int np = static_cast<int>(s.load.size());
  for (;;) {
    bool over = false;
    for (int p = 0; p < np; ++p)
      over |= s.load[p] > target;
    if (!over) return;
    // Direct move.
    int bf = -1, bq = -1, bg = std::numeric_limits<int>::min();
    for (int f = 0; f < s.g.nv; ++f) {
      if (s.load[s.part[f]] <= target) continue;
      for (int q : s.neighbour_parts(f)) {
        if (s.load[q] >= target) continue;
        const int gf = s.gain(f, q);
        if (gf > bg) {
          bg = gf;
          bf = f;
          bq = q;
        }
      }
    }
    if (bf >= 0) {
      s.move(bf, bq);
      continue;
    }
    // Chain through parts at the target size.
    const std::vector<int> path = chain_to_underfull(s, target);
    bool moved = false;
    if (!path.empty()) {
      for (std::size_t k = 0; k + 1 < path.size(); ++k) {
        const int f = s.best_mover(path[k], path[k + 1], false);
        if (f < 0) break; // cannot happen (the parts touch); the fallback below still makes progress
        s.move(f, path[k + 1]);
        moved = k + 2 == path.size();
      }
    }
    if (moved) continue;
    // Fallback: restart the loop with whatever the chain left; an overfull part still exists and gives its most
    // peripheral fragment to the first underfull part.
    int p = -1, q = -1;
    for (int r = 0; r < np; ++r) {
      if (s.load[r] > target && (p < 0 || s.load[r] > s.load[p])) p = r;
      if (s.load[r] < target && q < 0) q = r;
    }
    if (p < 0) continue; // the partial chain already fixed it
    s.move(s.best_mover(p, q, true), q);
  }
}

/// Active mode: diffusion of load between adjacent parts. A move of a fragment of weight w > 0 from part a to an
/// adjacent part b is improving when both end below a's current load (load[b] + w < load[a]); among the improving
/// moves, the one from the heaviest part that leaves the pair's larger load smallest (then the least cut increase) is
/// made. Moves from lighter parts let load flow towards light parts the heaviest one does not touch. Every move makes
/// the descending-sorted load vector lexicographically smaller, so this ends (a cap guards the running time).
void rebalance_weighted(State& s) {
  for (long long iter = 0; iter < 4LL * s.g.nv + 16; ++iter) {
    std::tuple<long long, long long, int, int, int> best{1, 0, 0, -1, -1};
    for (int f = 0; f < s.g.nv; ++f) {
      const int a = s.part[f];
      if (s.w[f] == 0 || s.count[a] <= 1 || -s.load[a] > std::get<0>(best)) continue;
      for (int b : s.neighbour_parts(f)) {
        if (s.load[b] + s.w[f] >= s.load[a]) continue;
        const std::tuple<long long, long long, int, int, int> key{
            -s.load[a], std::max(s.load[a] - s.w[f], s.load[b] + s.w[f]), -s.gain(f, b), f, b};
        if (key < best) best = key;
      }
    }
    if (std::get<3>(best) < 0) return;
    s.move(std::get<3>(best), std::get<4>(best));
  }
}

/// Every part gets at least one fragment: an empty part takes the most peripheral fragment of the part with the most
/// fragments.
void fill_empty_parts(State& s) {
  const int np = static_cast<int>(s.load.size());
  for (int q = 0; q < np; ++q) {
    if (s.count[q] > 0) continue;
    int p = 0;
    for (int r = 1; r < np; ++r)
      if (s.count[r] > s.count[p]) p = r;
    s.move(s.best_mover(p, q, true), q);
  }
}

/// Pairwise swaps (and, when loads are weights, single moves) that lower the cut. Swaps keep the fragment counts; in
/// weighted mode a change is accepted only if the larger load of the two parts does not grow, so the maximum load
/// never increases. Every accepted change lowers the integer cut, so the refinement ends.
void refine_swaps(State& s, bool weighted, int max_passes) {
  struct Cand {
    int p, q, gain, f;
  };
  for (int pass = 0; pass < max_passes; ++pass) {
    std::vector<Cand> cand;
    for (int f = 0; f < s.g.nv; ++f) {
      const int p = s.part[f];
      const int internal = s.conn(f, p);
      for (int q : s.neighbour_parts(f))
        cand.push_back({p, q, s.conn(f, q) - internal, f});
    }
    std::sort(cand.begin(), cand.end(), [](const Cand& a, const Cand& b) {
      return std::tie(a.p, a.q, b.gain, a.f) < std::tie(b.p, b.q, a.gain, b.f);
    });
    bool changed = false;
    auto pair_ok = [&](int p, int q, long long lp, long long lq) {
      return !weighted || std::max(lp, lq) <= std::max(s.load[p], s.load[q]);
    };
    if (weighted) {
      // Single moves (the candidates are still exact until the first move of a fragment touching them, so recheck).
      for (const Cand& c : cand) {
        if (s.part[c.f] != c.p || s.count[c.p] <= 1) continue;
        const int gf = s.gain(c.f, c.q);
        if (gf > 0 && pair_ok(c.p, c.q, s.load[c.p] - s.w[c.f], s.load[c.q] + s.w[c.f])) {
          s.move(c.f, c.q);
          changed = true;
        }
      }
      if (changed) continue; // recompute the candidates
    }
    // Best swap per pair of parts, from the lists sorted by decreasing gain.
    struct Swap {
      int value, a, b;
    };
    std::vector<Swap> swaps;
    std::size_t i = 0;
    while (i < cand.size()) {
      std::size_t j = i;
      while (j < cand.size() && cand[j].p == cand[i].p && cand[j].q == cand[i].q)
        ++j;
      const int p = cand[i].p, q = cand[i].q;
      if (p < q) {
        const auto lo = std::lower_bound(cand.begin(), cand.end(), Cand{q, p, std::numeric_limits<int>::max(), -1},
                                         [](const Cand& a, const Cand& b) {
                                           return std::tie(a.p, a.q, b.gain, a.f) < std::tie(b.p, b.q, a.gain, b.f);
                                         });
        std::size_t k0 = static_cast<std::size_t>(lo - cand.begin()), k1 = k0;
        while (k1 < cand.size() && cand[k1].p == q && cand[k1].q == p)
          ++k1;
        int best = 0, ba = -1, bb = -1;
        for (std::size_t x = i; x < j && k0 < k1; ++x) {
          if (cand[x].gain + cand[k0].gain <= best) break;
          for (std::size_t y = k0; y < k1; ++y) {
            if (cand[x].gain + cand[y].gain <= best) break;
            const int v = cand[x].gain + cand[y].gain - 2 * s.shared_weight(cand[x].f, cand[y].f);
            if (v > best) {
              best = v;
              ba = cand[x].f;
              bb = cand[y].f;
            }
          }
        }
        if (ba >= 0) swaps.push_back({best, ba, bb});
      }
      i = j;
    }
    std::sort(swaps.begin(), swaps.end(),
              [](const Swap& x, const Swap& y) { return std::tie(y.value, x.a, x.b) < std::tie(x.value, y.a, y.b); });
    for (const Swap& sw : swaps) {
      const int p = s.part[sw.a], q = s.part[sw.b];
      if (p == q) continue;
      const int v = s.gain(sw.a, q) + s.gain(sw.b, p) - 2 * s.shared_weight(sw.a, sw.b);
      if (v <= 0) continue;
      const long long lp = s.load[p] - s.w[sw.a] + s.w[sw.b], lq = s.load[q] - s.w[sw.b] + s.w[sw.a];
      if (!pair_ok(p, q, lp, lq)) continue;
      s.move(sw.a, q);
      s.move(sw.b, p);
      changed = true;
    }
    if (!changed) return;
  }
}

} // namespace bsgen::partition_detail
