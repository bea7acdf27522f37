#pragma once
// Assignment of the N_B fragments (blocks) of a block grid to P MPI ranks.
//
// A parallel solver gives every rank one rank set of fragments (the ExaStencils files call it a "block"); halo data is exchanged across every fragment
// side whose two fragments live on different ranks, so the number of such shared sides is the communication volume
// to minimise, and the per-rank work is what to balance. ExaStencils requires exactly N_B/P fragments per rank
// (BalanceMode::Fragments); a solver that skips masked cells is balanced by active triangles instead
// (BalanceMode::Active).
//
// Method (Fragments mode): METIS (k-way, with the contiguity constraint when the grid is connected and without, and
// recursive bisection, each with a tight and a loose imbalance tolerance) on the fragment adjacency graph — one vertex
// per fragment, one edge per pair of fragments sharing a side, weighted by the number of sides they share, so the
// graph's edge cut equals the shared-side count. METIS only balances approximately, so each result is followed by an
// exact rebalancing step (boundary fragments move from overfull to underfull ranks, directly or along a chain of
// adjacent ranks, always the move that raises the cut least) and a size-preserving pairwise swap refinement
// (Kernighan–Lin style) that only accepts swaps lowering the cut. The index-order assignment, refined the same way, is
// one more candidate, so the result is never worse than the authors' assignment. The candidate with the fewest shared
// sides wins.
//
// Everything is serial and uses fixed METIS options (seed, cuts, iterations), so the result depends only on the grid.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bsgen/refine/block_grid.hpp"

namespace bsgen {

/// What a rank partition balances.
enum class BalanceMode {
  Fragments, ///< exactly N_B/P fragments per rank (ExaStencils' default mode); P must divide N_B
  Active,    ///< active (unmasked) triangles per rank; fragment counts may differ (every rank gets ≥ 1 fragment)
};

struct RankPartitionOptions {
  /// P, the number of MPI ranks: 1 ≤ P ≤ N_B; in Fragments mode P must divide N_B.
  int ranks = 1;
  /// What to balance (see BalanceMode).
  BalanceMode balance = BalanceMode::Fragments;
  /// Active mode: among the candidates whose largest active load is within this fraction of the best candidate's,
  /// the one with the fewest shared sides is taken (a little imbalance for less communication).
  double active_tolerance = 0.01;
  /// Cap on swap-refinement passes per candidate (each pass applies only cut-lowering swaps; the cut is an integer,
  /// so the refinement also stops by itself).
  int refinement_passes = 64;
};

struct RankPartition {
  int ranks = 0;                          ///< P
  std::vector<int> rank;                  ///< per fragment: its rank in [0, P)
  std::vector<int> comm_id;               ///< per fragment: its index among its rank's fragments, by fragment id
  std::vector<int> fragments_per_rank;    ///< P entries
  std::vector<long long> active_per_rank; ///< P entries: active triangles (all U per fragment without a mask)
  double active_imbalance = 1.0;          ///< max/mean of active_per_rank (1 when no triangle is active)
  int shared_sides = 0; ///< fragment sides whose two fragments are on different ranks, each side counted once
  int split_ranks = 0;  ///< ranks whose fragments are not connected through shared sides (0 is the goal)
  std::string method;   ///< how `rank` was obtained: "trivial", "index-order", "metis-kway", "metis-kway-contig",
                        ///< "metis-recursive", or "index-order+refined"
};

/// The multiple of `ranks` nearest to `blocks`, at least `ranks` (a tie goes to the larger one, which keeps at least
/// the requested resolution). Throws OptionError when ranks < 1.
int nearest_divisible_blocks(int blocks, int ranks);

/// Fragment sides whose two fragments have different ranks, each shared side counted once (two fragments sharing two
/// sides count two). Preconditions: rank.size() == N_B; the neighbour relations are mutual (check_block_grid).
/// Throws std::invalid_argument when rank has the wrong size or a neighbour index is out of range.
int count_shared_sides(const BlockGrid& grid, const std::vector<int>& rank);

/// Fills a RankPartition (comm ids, per-rank counts, active loads, imbalance, shared sides, split ranks) from a given
/// assignment; `method` is copied into the result. `active`: empty (everything active) or one entry per triangle of the
/// grid (nonzero = active). Throws std::invalid_argument when rank has the wrong size or a value outside [0, ranks),
/// or when `active` has the wrong size.
RankPartition describe_partition(const BlockGrid& grid, std::span<const std::uint8_t> active, int ranks,
                                 std::vector<int> rank, std::string method);

/// Partitions the fragments of `grid` over options.ranks ranks as described at the top of this file.
/// `active`: empty or one entry per triangle (nonzero = active), used for the reported loads and, in Active mode, as
/// the weights. Postconditions: every rank owns ≥ 1 fragment; in Fragments mode exactly N_B/P each; ranks are numbered
/// in the order of their smallest fragment id (the rank of fragment 0 is 0). P = 1 and (in Fragments mode) P = N_B are
/// answered directly (method "trivial": every fragment alone has the same cut under any numbering).
/// Throws OptionError when P < 1, FeasibilityError (an OptionError; nearest() = the nearest valid N_B, see
/// nearest_divisible_blocks) when P > N_B or, in Fragments mode, P does not divide N_B; std::invalid_argument when
/// `active` has the wrong size or a neighbour index is out of range.
RankPartition partition_ranks(const BlockGrid& grid, std::span<const std::uint8_t> active,
                              const RankPartitionOptions& options);

/// The authors' assignment for comparison: fragment f goes to rank f / (N_B/P), method "index-order".
/// Throws as partition_ranks in Fragments mode.
RankPartition index_order_partition(const BlockGrid& grid, std::span<const std::uint8_t> active, int ranks);

} // namespace bsgen
