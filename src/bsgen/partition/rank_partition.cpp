#include "bsgen/partition/rank_partition.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <metis.h>

#include "bsgen/core/error.hpp"

namespace bsgen {

namespace {

/// Fragment adjacency in CSR form: neighbours in increasing order, weight = number of sides the two share.
struct FragmentGraph {
  int nv = 0;
  std::vector<int> xadj{0};
  std::vector<int> adj;
  std::vector<int> wgt;
};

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

/// Renumbers parts in the order of their smallest fragment, so equal partitions compare equal.
void canonical_numbering(std::vector<int>& part, int nparts) {
  std::vector<int> map(nparts, -1);
  int next = 0;
  for (int& p : part) {
    if (map[p] < 0) map[p] = next++;
    p = map[p];
  }
}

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

/// One METIS run with fixed options; false when METIS reports an error (the candidate is then skipped).
bool run_metis(const FragmentGraph& g, const std::vector<long long>& vw, int nparts, bool recursive, bool contig,
               int ufactor, std::vector<int>& part) {
  if (g.adj.empty()) return false;
  idx_t nv = g.nv, ncon = 1, np = nparts, objval = 0;
  std::vector<idx_t> xadj(g.xadj.begin(), g.xadj.end()), adj(g.adj.begin(), g.adj.end()),
      wgt(g.wgt.begin(), g.wgt.end()), vwgt(vw.size()), out(g.nv, 0);
  for (std::size_t k = 0; k < vw.size(); ++k)
    vwgt[k] = static_cast<idx_t>(std::max<long long>(vw[k], 1)); // a fully masked fragment still costs a little
  idx_t opt[METIS_NOPTIONS];
  METIS_SetDefaultOptions(opt);
  opt[METIS_OPTION_OBJTYPE] = METIS_OBJTYPE_CUT;
  opt[METIS_OPTION_SEED] = 20240517;
  opt[METIS_OPTION_NCUTS] = nparts <= 32 ? 4 : 1; // METIS dominates the time; many parts: one cut per candidate
  opt[METIS_OPTION_NITER] = 20;
  opt[METIS_OPTION_UFACTOR] = ufactor;
  opt[METIS_OPTION_NUMBERING] = 0;
  if (!recursive) opt[METIS_OPTION_CONTIG] = contig ? 1 : 0;
  const int rc = recursive ? METIS_PartGraphRecursive(&nv, &ncon, xadj.data(), adj.data(), vwgt.data(), nullptr,
                                                      wgt.data(), &np, nullptr, nullptr, opt, &objval, out.data())
                           : METIS_PartGraphKway(&nv, &ncon, xadj.data(), adj.data(), vwgt.data(), nullptr, wgt.data(),
                                                 &np, nullptr, nullptr, opt, &objval, out.data());
  if (rc != METIS_OK) return false;
  part.assign(out.begin(), out.end());
  for (int p : part)
    if (p < 0 || p >= nparts) return false;
  return true;
}

void check_ranks(int nb, int ranks, BalanceMode mode) {
  if (ranks < 1) throw OptionError("--ranks must be at least 1 (got " + std::to_string(ranks) + ")");
  if (ranks > nb) {
    const int near = nearest_divisible_blocks(nb, ranks);
    throw FeasibilityError("--ranks " + std::to_string(ranks) + " exceeds the " + std::to_string(nb) +
                               " fragments (every rank needs at least one); nearest valid: --blocks " +
                               std::to_string(mode == BalanceMode::Fragments ? near : ranks),
                           mode == BalanceMode::Fragments ? near : ranks);
  }
  if (mode == BalanceMode::Fragments && nb % ranks != 0) {
    const int near = nearest_divisible_blocks(nb, ranks);
    throw FeasibilityError("--ranks " + std::to_string(ranks) + " does not divide --blocks " + std::to_string(nb) +
                               " (ExaStencils needs exactly N_B/P fragments per rank; use --balance active to "
                               "balance active triangles instead); nearest valid: --blocks " +
                               std::to_string(near),
                           near);
  }
}

} // namespace

int nearest_divisible_blocks(int blocks, int ranks) {
  if (ranks < 1) throw OptionError("--ranks must be at least 1 (got " + std::to_string(ranks) + ")");
  if (blocks <= ranks) return ranks;
  const long long lo = static_cast<long long>(blocks / ranks) * ranks, hi = lo + ranks;
  if (lo == blocks) return blocks;
  const long long pick = (blocks - lo < hi - blocks) ? lo : hi;
  return pick > std::numeric_limits<int>::max() ? static_cast<int>(lo) : static_cast<int>(pick);
}

int count_shared_sides(const BlockGrid& grid, const std::vector<int>& rank) {
  if (rank.size() != grid.fragments.size())
    throw std::invalid_argument("count_shared_sides: " + std::to_string(rank.size()) + " ranks for " +
                                std::to_string(grid.fragments.size()) + " fragments");
  const int nf = grid.num_fragments();
  int shared = 0;
  for (int f = 0; f < nf; ++f)
    for (const FragmentSide& s : grid.fragments[f].sides) {
      if (s.neighbour >= nf) throw std::invalid_argument("count_shared_sides: neighbour index out of range");
      if (s.neighbour > f && rank[s.neighbour] != rank[f]) ++shared; // each shared side seen from both fragments
    }
  return shared;
}

RankPartition describe_partition(const BlockGrid& grid, std::span<const std::uint8_t> active, int ranks,
                                 std::vector<int> rank, std::string method) {
  const int nf = grid.num_fragments();
  if (static_cast<int>(rank.size()) != nf)
    throw std::invalid_argument("describe_partition: " + std::to_string(rank.size()) + " ranks for " +
                                std::to_string(nf) + " fragments");
  if (ranks < 1) throw std::invalid_argument("describe_partition: ranks < 1");
  const std::vector<long long> act = active_per_fragment(grid, active);
  RankPartition r;
  r.ranks = ranks;
  r.method = std::move(method);
  r.fragments_per_rank.assign(ranks, 0);
  r.active_per_rank.assign(ranks, 0);
  r.comm_id.assign(nf, 0);
  for (int f = 0; f < nf; ++f) {
    const int p = rank[f];
    if (p < 0 || p >= ranks)
      throw std::invalid_argument("describe_partition: fragment " + std::to_string(f) + " has rank " +
                                  std::to_string(p) + " outside [0, " + std::to_string(ranks) + ")");
    r.comm_id[f] = r.fragments_per_rank[p]++;
    r.active_per_rank[p] += act[f];
  }
  long long total = 0, mx = 0;
  for (long long a : r.active_per_rank) {
    total += a;
    mx = std::max(mx, a);
  }
  r.active_imbalance = total > 0 ? static_cast<double>(mx) * ranks / static_cast<double>(total) : 1.0;
  r.shared_sides = count_shared_sides(grid, rank);
  r.split_ranks = split_parts(build_graph(grid), rank, ranks);
  r.rank = std::move(rank);
  return r;
}

RankPartition index_order_partition(const BlockGrid& grid, std::span<const std::uint8_t> active, int ranks) {
  const int nf = grid.num_fragments();
  check_ranks(nf, ranks, BalanceMode::Fragments);
  const int per = nf / ranks;
  std::vector<int> rank(nf);
  for (int f = 0; f < nf; ++f)
    rank[f] = f / per;
  return describe_partition(grid, active, ranks, std::move(rank), "index-order");
}

RankPartition partition_ranks(const BlockGrid& grid, std::span<const std::uint8_t> active,
                              const RankPartitionOptions& options) {
  const int nf = grid.num_fragments();
  const int P = options.ranks;
  check_ranks(nf, P, options.balance);
  const std::vector<long long> act = active_per_fragment(grid, active);
  const FragmentGraph g = build_graph(grid);
  if (P == 1) return describe_partition(grid, active, P, std::vector<int>(nf, 0), "trivial");
  if (P == nf) {
    std::vector<int> rank(nf);
    for (int f = 0; f < nf; ++f)
      rank[f] = f;
    return describe_partition(grid, active, P, std::move(rank), "trivial");
  }

  const bool weighted = options.balance == BalanceMode::Active;
  const std::vector<long long> unit(nf, 1);
  const std::vector<long long>& w = weighted ? act : unit;
  const long long target = nf / P;

  struct Run {
    const char* method;
    bool recursive, contig;
    int ufactor;
  };
  std::vector<Run> runs;
  if (connected(g)) {
    runs.push_back({"metis-kway-contig", false, true, 1});
    runs.push_back({"metis-kway-contig", false, true, 30});
  }
  runs.push_back({"metis-kway", false, false, 1});
  runs.push_back({"metis-kway", false, false, 30});
  runs.push_back({"metis-recursive", true, false, 1});
  runs.push_back({"metis-recursive", true, false, 30});

  struct Result {
    std::vector<int> part;
    std::string method;
    long long max_load;
    int cut, split;
  };
  std::vector<Result> results;
  auto finish = [&](std::vector<int> initial, const std::string& method) {
    State s(g, w, std::move(initial), P);
    fill_empty_parts(s);
    if (weighted)
      rebalance_weighted(s);
    else
      rebalance_exact(s, target);
    refine_swaps(s, weighted, options.refinement_passes);
    canonical_numbering(s.part, P);
    Result r{s.part, method, *std::max_element(s.load.begin(), s.load.end()), cut_of(g, s.part),
             split_parts(g, s.part, P)};
    results.push_back(std::move(r));
  };
  for (const Run& run : runs) {
    std::vector<int> part;
    if (run_metis(g, w, P, run.recursive, run.contig, run.ufactor, part)) finish(std::move(part), run.method);
  }
  {
    // The authors' assignment, refined: guarantees the result is never worse than it (Fragments mode).
    std::vector<int> part(nf);
    const int per = std::max(1, nf / P);
    for (int f = 0; f < nf; ++f)
      part[f] = std::min(P - 1, f / per);
    finish(std::move(part), "index-order+refined");
  }

  long long best_load = std::numeric_limits<long long>::max();
  for (const Result& r : results)
    best_load = std::min(best_load, r.max_load);
  const double limit = static_cast<double>(best_load) * (1.0 + std::max(0.0, options.active_tolerance));
  const Result* best = nullptr;
  for (const Result& r : results) {
    if (weighted && static_cast<double>(r.max_load) > limit) continue;
    if (!best || std::tie(r.cut, r.split) < std::tie(best->cut, best->split)) best = &r;
  }
  return describe_partition(grid, active, P, best->part, best->method);
}

} // namespace bsgen
