// Tests of the rank partition of the fragments.

#include "bsgen/partition/rank_partition.hpp"

#include <algorithm>
#include <numeric>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "bsgen/core/error.hpp"
#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "rank_partition_checks.hpp"
#include "test_support.hpp"

using namespace bsgen;

namespace {

using test::brute_force_shared_sides;
using test::expect_consistent;
using test::expect_exact;

/// A k×m lattice of unit quads with its lower-left corner at (x0, 0), appended to `mesh` (quads listed row by row
/// unless `order` permutes them afterwards).
void add_lattice(QuadMesh& mesh, int k, int m, double x0) {
  const int base = static_cast<int>(mesh.xy.size());
  for (int y = 0; y <= m; ++y)
    for (int x = 0; x <= k; ++x) {
      mesh.xy.push_back({x0 + x, double(y)});
      mesh.depth.push_back(10.0 + x);
    }
  auto id = [&](int x, int y) { return base + y * (k + 1) + x; };
  for (int y = 0; y < m; ++y)
    for (int x = 0; x < k; ++x)
      mesh.quads.push_back({id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1)});
}

/// The block grid (n = 3) of a quad mesh whose quads are renumbered randomly when `shuffle_seed` is nonzero, so the
/// index order no longer follows the geometry.
BlockGrid refine(QuadMesh mesh, unsigned shuffle_seed = 0) {
  if (shuffle_seed) std::shuffle(mesh.quads.begin(), mesh.quads.end(), std::mt19937(shuffle_seed));
  mesh.boundary = unshared_sides(mesh, quad_adjacency(mesh));
  return refine_blocks(mesh, {.n = 3});
}

BlockGrid lattice_grid(int k, int m, unsigned shuffle_seed = 0) {
  QuadMesh mesh;
  add_lattice(mesh, k, m, 0.0);
  return refine(std::move(mesh), shuffle_seed);
}

} // namespace

TEST(RankPartition, NearestDivisibleBlocks) {
  EXPECT_EQ(nearest_divisible_blocks(300, 12), 300);
  EXPECT_EQ(nearest_divisible_blocks(301, 12), 300);
  EXPECT_EQ(nearest_divisible_blocks(307, 12), 312); // 5 up, 7 down
  EXPECT_EQ(nearest_divisible_blocks(30, 4), 32);    // tie 28/32 goes up
  EXPECT_EQ(nearest_divisible_blocks(30, 7), 28);
  EXPECT_EQ(nearest_divisible_blocks(5, 8), 8); // at least one fragment per rank
  EXPECT_EQ(nearest_divisible_blocks(0, 3), 3);
  EXPECT_THROW(nearest_divisible_blocks(10, 0), OptionError);
}

TEST(RankPartition, RefusesImpossibleRankCountsWithTheNearestValidBlockCount) {
  const BlockGrid grid = lattice_grid(10, 3); // N_B = 30
  auto nearest_of = [&](int ranks) {
    try {
      partition_ranks(grid, {}, {.ranks = ranks});
    } catch (const FeasibilityError& e) {
      EXPECT_NE(std::string(e.what()).find("nearest valid: --blocks " + std::to_string(e.nearest())), std::string::npos)
          << e.what();
      return e.nearest();
    }
    return -1LL;
  };
  EXPECT_EQ(nearest_of(4), 32);
  EXPECT_EQ(nearest_of(7), 28);
  EXPECT_EQ(nearest_of(31), 31);
  EXPECT_THROW(partition_ranks(grid, {}, {.ranks = 0}), OptionError);
  EXPECT_THROW(partition_ranks(grid, {}, {.ranks = -3}), OptionError);
  EXPECT_THROW(index_order_partition(grid, {}, 4), FeasibilityError);
  // Active mode needs no divisibility, only a fragment per rank.
  EXPECT_NO_THROW(partition_ranks(grid, {}, {.ranks = 4, .balance = BalanceMode::Active}));
  EXPECT_THROW(partition_ranks(grid, {}, {.ranks = 31, .balance = BalanceMode::Active}), FeasibilityError);
  // A mask of the wrong size.
  const std::vector<std::uint8_t> bad(5, 1);
  EXPECT_THROW(partition_ranks(grid, bad, {.ranks = 2}), std::invalid_argument);
}

TEST(RankPartition, TrivialRankCounts) {
  const BlockGrid grid = lattice_grid(4, 3);
  const RankPartition one = partition_ranks(grid, {}, {.ranks = 1});
  expect_consistent(grid, {}, one);
  EXPECT_EQ(one.shared_sides, 0);
  EXPECT_EQ(one.fragments_per_rank, std::vector<int>{12});
  const RankPartition all = partition_ranks(grid, {}, {.ranks = 12});
  expect_consistent(grid, {}, all);
  expect_exact(grid, all);
  EXPECT_EQ(all.shared_sides, 3 * 3 + 4 * 2); // every interior side of the 4×3 lattice
}

TEST(RankPartition, CountSharedSidesMatchesHandCount) {
  const BlockGrid grid = lattice_grid(4, 2); // quads row by row: fragment f at (f % 4, f / 4)
  // Left and right halves: the cut is the vertical line x = 2 through both rows.
  EXPECT_EQ(count_shared_sides(grid, {0, 0, 1, 1, 0, 0, 1, 1}), 2);
  // Rows: the horizontal line y = 1, four sides.
  EXPECT_EQ(count_shared_sides(grid, {0, 0, 0, 0, 1, 1, 1, 1}), 4);
  // Checkerboard: every one of the 3·2 + 4 = 10 interior sides.
  EXPECT_EQ(count_shared_sides(grid, {0, 1, 0, 1, 1, 0, 1, 0}), 10);
  EXPECT_THROW(count_shared_sides(grid, {0, 1}), std::invalid_argument);
  const RankPartition idx = index_order_partition(grid, {}, 2);
  EXPECT_EQ(idx.shared_sides, 4);
  EXPECT_EQ(idx.method, "index-order");
  expect_consistent(grid, {}, idx);
}

TEST(RankPartition, ExactSizesAndFewerSharedSidesThanIndexOrderOnShuffledNumbering) {
  const BlockGrid grid = lattice_grid(12, 10, 7); // 120 fragments, numbered at random
  for (int P : {2, 3, 4, 6, 8, 10, 24}) {
    SCOPED_TRACE("P = " + std::to_string(P));
    const RankPartition r = partition_ranks(grid, {}, {.ranks = P});
    const RankPartition idx = index_order_partition(grid, {}, P);
    expect_consistent(grid, {}, r);
    expect_exact(grid, r);
    expect_consistent(grid, {}, idx);
    EXPECT_LT(r.shared_sides, idx.shared_sides / 2) << r.method;
    // A compact layout: at most twice the cut of straight strips in both directions (a lower-bound-ish reference
    // P = a·b blocks of the 12×10 lattice cut by (a−1)·10 + (b−1)·12 sides; strips cut 10·(P−1) at most).
    EXPECT_LE(r.shared_sides, 10 * (P - 1)) << r.method;
    EXPECT_EQ(r.split_ranks, 0) << r.method;
  }
  // 12×10 into 2 halves: one straight line of 10 sides is optimal.
  EXPECT_EQ(partition_ranks(grid, {}, {.ranks = 2}).shared_sides, 10);
  // 6 ranks of 20: 3×2 blocks of 4×5 cut 2·10 + 12 = 32 sides; the heuristic stays within 25 % of that.
  EXPECT_LE(partition_ranks(grid, {}, {.ranks = 6}).shared_sides, 40);
}

TEST(RankPartition, DisconnectedGridStillGetsExactSizes) {
  // Two lattices far apart (9 and 25 fragments): with 2 ranks one rank must span both components.
  QuadMesh mesh;
  add_lattice(mesh, 3, 3, 0.0);
  add_lattice(mesh, 5, 5, 10.0);
  const BlockGrid grid = refine(std::move(mesh), 3);
  for (int P : {2, 17, 34}) {
    SCOPED_TRACE("P = " + std::to_string(P));
    const RankPartition r = partition_ranks(grid, {}, {.ranks = P});
    expect_consistent(grid, {}, r);
    expect_exact(grid, r);
    EXPECT_LE(r.shared_sides, index_order_partition(grid, {}, P).shared_sides);
  }
  const RankPartition two = partition_ranks(grid, {}, {.ranks = 2});
  EXPECT_EQ(two.split_ranks, 1);  // the rank holding the small lattice takes 8 more fragments from the big one
  EXPECT_LE(two.shared_sides, 6); // e.g. 8 fragments in a corner of the 5×5 lattice: a 3×3 block minus one, cut 6
}

TEST(RankPartition, RandomSweepKeepsExactSizesAndNeverLosesToIndexOrder) {
  std::mt19937 rng(20260101);
  for (int trial = 0; trial < 12; ++trial) {
    const int k = 2 + static_cast<int>(rng() % 12), m = 2 + static_cast<int>(rng() % 9);
    const BlockGrid grid = lattice_grid(k, m, 1 + static_cast<unsigned>(rng() % 1000));
    std::vector<int> divisors;
    for (int d = 1; d <= k * m; ++d)
      if ((k * m) % d == 0) divisors.push_back(d);
    const int P = divisors[rng() % divisors.size()];
    SCOPED_TRACE(std::to_string(k) + "x" + std::to_string(m) + " P=" + std::to_string(P));
    const RankPartition r = partition_ranks(grid, {}, {.ranks = P});
    expect_consistent(grid, {}, r);
    expect_exact(grid, r);
    EXPECT_LE(r.shared_sides, index_order_partition(grid, {}, P).shared_sides);
  }
}

TEST(RankPartition, DeterministicAcrossRunsAndThreadCounts) {
  const BlockGrid grid = lattice_grid(15, 12, 11);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const RankPartition a = partition_ranks(grid, {}, {.ranks = 9});
  const RankPartition b = partition_ranks(grid, {}, {.ranks = 9});
  omp_set_num_threads(2);
  const RankPartition c = partition_ranks(grid, {}, {.ranks = 9});
  const RankPartition d = partition_ranks(grid, {}, {.ranks = 9, .balance = BalanceMode::Active});
  omp_set_num_threads(1);
  const RankPartition e = partition_ranks(grid, {}, {.ranks = 9, .balance = BalanceMode::Active});
  omp_set_num_threads(saved);
  EXPECT_EQ(a.rank, b.rank);
  EXPECT_EQ(a.rank, c.rank);
  EXPECT_EQ(a.method, c.method);
  EXPECT_EQ(d.rank, e.rank);
}

TEST(RankPartition, ActiveModeBalancesAMaskedHalf) {
  const BlockGrid grid = lattice_grid(12, 8, 5); // 96 fragments, U = 8
  // Mask every triangle left of x = 6 and, to make the loads uneven per fragment, the lower triangles of x ∈ [6, 8).
  std::vector<std::uint8_t> active(grid.num_triangles(), 1);
  for (std::size_t t = 0; t < active.size(); ++t) {
    const auto tri = grid.triangle(t);
    const double cx = (grid.xy[tri[0]].x + grid.xy[tri[1]].x + grid.xy[tri[2]].x) / 3.0;
    if (cx < 6.0 || (cx < 8.0 && t % 2 == 0)) active[t] = 0;
  }
  const int P = 4;
  const RankPartition frag = partition_ranks(grid, active, {.ranks = P});
  const RankPartition act = partition_ranks(grid, active, {.ranks = P, .balance = BalanceMode::Active});
  expect_consistent(grid, active, frag);
  expect_exact(grid, frag);
  expect_consistent(grid, active, act);
  EXPECT_GT(frag.active_imbalance, 1.3); // compact equal-count parts: some lie mostly in the masked half
  EXPECT_LT(act.active_imbalance, 1.05);
  EXPECT_LT(act.active_imbalance, frag.active_imbalance);
  EXPECT_EQ(std::accumulate(act.fragments_per_rank.begin(), act.fragments_per_rank.end(), 0), 96);
  // Communication stays moderate: no worse than straight strips (7 interior lines of length 8 or 12).
  EXPECT_LE(act.shared_sides, 3 * 12);
  // Without a mask, Active mode balances whole fragments: U per fragment, so equal counts.
  const RankPartition plain = partition_ranks(grid, {}, {.ranks = P, .balance = BalanceMode::Active});
  expect_consistent(grid, {}, plain);
  EXPECT_LT(plain.active_imbalance, 1.0 + 1.5 / 24); // within one fragment of 24 per rank
}
