// Tests of the rank partition of the fragments.

#include "bsgen/partition/rank_partition.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "bsgen/core/error.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "test_support.hpp"

using namespace bsgen;

namespace {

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

/// Shared sides found from the node lists alone (a side of f and a side of g with the same nodes in reverse order),
/// ignoring the stored neighbour relations.
int brute_force_shared_sides(const BlockGrid& grid, const std::vector<int>& rank) {
  const int nf = grid.num_fragments();
  std::vector<std::vector<int>> sides; // side 4f+s, reversed
  for (int f = 0; f < nf; ++f)
    for (int s = 0; s < 4; ++s) {
      sides.push_back(grid.side_nodes(f, Side(s)));
      std::reverse(sides.back().begin(), sides.back().end());
    }
  int shared = 0;
  for (int f = 0; f < nf; ++f)
    for (int g = f + 1; g < nf; ++g)
      for (int s = 0; s < 4; ++s)
        for (int t = 0; t < 4; ++t)
          if (rank[f] != rank[g] && sides[4 * f + s] == grid.side_nodes(g, Side(t))) ++shared;
  return shared;
}

/// Every invariant of a RankPartition that does not depend on the method.
void expect_consistent(const BlockGrid& grid, std::span<const std::uint8_t> active, const RankPartition& r) {
  const int nf = grid.num_fragments();
  ASSERT_EQ(static_cast<int>(r.rank.size()), nf);
  ASSERT_EQ(static_cast<int>(r.comm_id.size()), nf);
  ASSERT_EQ(static_cast<int>(r.fragments_per_rank.size()), r.ranks);
  ASSERT_EQ(static_cast<int>(r.active_per_rank.size()), r.ranks);
  std::vector<int> next(r.ranks, 0);
  std::vector<long long> act(r.ranks, 0);
  const int U = grid.triangles_per_fragment();
  for (int f = 0; f < nf; ++f) {
    ASSERT_GE(r.rank[f], 0);
    ASSERT_LT(r.rank[f], r.ranks);
    EXPECT_EQ(r.comm_id[f], next[r.rank[f]]++) << "fragment " << f; // index among its rank's, by fragment id
    for (int t = f * U; t < (f + 1) * U; ++t)
      act[r.rank[f]] += active.empty() || active[t];
  }
  EXPECT_EQ(next, r.fragments_per_rank);
  EXPECT_EQ(act, r.active_per_rank);
  for (int c : r.fragments_per_rank)
    EXPECT_GE(c, 1);
  const long long total = std::accumulate(act.begin(), act.end(), 0LL);
  if (total > 0) {
    EXPECT_DOUBLE_EQ(r.active_imbalance, double(*std::max_element(act.begin(), act.end())) * r.ranks / total);
  }
  EXPECT_EQ(r.shared_sides, brute_force_shared_sides(grid, r.rank));
  EXPECT_EQ(r.rank[0], 0); // canonical numbering
}

void expect_exact(const BlockGrid& grid, const RankPartition& r) {
  for (int c : r.fragments_per_rank)
    EXPECT_EQ(c, grid.num_fragments() / r.ranks);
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

namespace {

BlockGrid real_block_grid(const std::filesystem::path& path, int blocks) {
  Diagnostics diag;
  const io::LoadedMesh lm = io::load_mesh(path.string(), {}, diag);
  Options opt;
  opt.blocks = blocks;
  const BlockStructure bs = build_block_structure(lm.metric, opt);
  return refine_blocks(bs.quads, {.n = 3});
}

void compare_on_real_mesh(const BlockGrid& grid, int P, const std::string& what) {
  SCOPED_TRACE(what);
  const auto t0 = std::chrono::steady_clock::now();
  const RankPartition r = partition_ranks(grid, {}, {.ranks = P});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const RankPartition idx = index_order_partition(grid, {}, P);
  expect_consistent(grid, {}, r);
  expect_exact(grid, r);
  EXPECT_LT(r.shared_sides, idx.shared_sides);
  std::cout << "[ figures  ] " << what << ": shared sides " << r.method << " " << r.shared_sides << " vs index order "
            << idx.shared_sides << "; split ranks " << r.split_ranks << " vs " << idx.split_ranks << " ("
            << seconds * 1e3 << " ms)\n";
}

} // namespace

// Slow under the sanitizers (20 s): the Release pass runs it.
TEST(RankPartitionRealSlow, BahamasAndGulfOfMexicoBeatIndexOrder) {
  BSGEN_REQUIRE_MESH(bahamas, "bahamas.14");
  compare_on_real_mesh(real_block_grid(bahamas, 84), 4, "Bahamas N_B=84 P=4");
  BSGEN_REQUIRE_MESH(gulf, "gulf_of_mexico.14");
  compare_on_real_mesh(real_block_grid(gulf, 300), 12, "Gulf of Mexico N_B=300 P=12");
}
