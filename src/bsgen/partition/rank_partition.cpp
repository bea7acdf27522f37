#include "bsgen/partition/rank_partition.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <metis.h>

#include "bsgen/core/error.hpp"
#include "bsgen/partition/partition_detail.hpp"

namespace bsgen {

using partition_detail::active_per_fragment;
using partition_detail::build_graph;
using partition_detail::connected;
using partition_detail::cut_of;
using partition_detail::fill_empty_parts;
using partition_detail::FragmentGraph;
using partition_detail::rebalance_exact;
using partition_detail::rebalance_weighted;
using partition_detail::refine_swaps;
using partition_detail::split_parts;
using partition_detail::State;

namespace {

/// Renumbers parts in the order of their smallest fragment, so equal partitions compare equal.
void canonical_numbering(std::vector<int>& part, int nparts) {
  std::vector<int> map(nparts, -1);
  int next = 0;
  for (int& p : part) {
    if (map[p] < 0) map[p] = next++;
    p = map[p];
  }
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
