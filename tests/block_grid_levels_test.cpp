#include "bsgen/refine/block_grid_levels.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "bsgen/adapt/coarse_level_start.hpp"
#include "bsgen/dmo/dmo_metrics.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "test_support.hpp"

using namespace bsgen;

namespace {

/// 3 × 2 squares, sheared and stretched by an affine map: the bilinear refinement is affine, so linear interpolation
/// of its even sub-lattice reproduces it.
QuadMesh affine_quads() {
  QuadMesh m = test::square_quads({0.0, 0.0}, 3, 2, 1.0);
  for (Vec2& p : m.xy)
    p = {2.0 * p.x + 0.7 * p.y + 5.0, -0.3 * p.x + 1.5 * p.y - 2.0};
  return m;
}

/// A curved domain: the lattice bent so the bilinear blocks are not parallelograms.
QuadMesh curved_quads() {
  QuadMesh m = test::square_quads({0.0, 0.0}, 4, 3, 1.0);
  for (Vec2& p : m.xy) {
    const double r = 3.0 + p.y, a = 1.0 - 0.25 * p.x; // counter-clockwise quads stay counter-clockwise
    p = {r * std::cos(a), r * std::sin(a)};
  }
  return m;
}

std::vector<std::uint8_t> interior_of(const BlockGrid& g, const OneRings& rings) {
  std::vector<std::uint8_t> m(g.num_nodes());
  for (int v = 0; v < g.num_nodes(); ++v)
    m[v] = rings.kind[v] == OneRings::Closed;
  return m;
}

} // namespace

TEST(BlockGridLevels, CoarseLevelNeedsAnEvenNumberOfCells) {
  BlockGrid g;
  for (int n : {3, 5, 9, 17, 7})
    EXPECT_TRUE((g.n = n, has_coarse_level(g))) << n;
  for (int n : {0, 1, 2, 4, 6, 8})
    EXPECT_FALSE((g.n = n, has_coarse_level(g))) << n;
  const BlockGrid four = refine_blocks(affine_quads(), {.n = 4});
  EXPECT_THROW(coarsen_block_grid(four), std::invalid_argument);
}

TEST(BlockGridLevels, CoarseGridIsTheEvenSubLatticeAndTheCoarserRefinement) {
  for (const QuadMesh& quads : {affine_quads(), curved_quads()}) {
    const BlockGrid fine = refine_blocks(quads, {.n = 9});
    ASSERT_EQ(check_block_grid(fine), "");
    const CoarseBlockGrid c = coarsen_block_grid(fine);
    EXPECT_EQ(check_block_grid(c.grid), "");
    ASSERT_EQ(c.grid.n, 5);
    ASSERT_EQ(c.grid.num_fragments(), fine.num_fragments());
    ASSERT_EQ(c.fine_node.size(), c.grid.xy.size());
    for (std::size_t k = 1; k < c.fine_node.size(); ++k)
      EXPECT_LT(c.fine_node[k - 1], c.fine_node[k]); // numbered in fine order
    // The refinement with n = 5 puts its nodes at the same bilinear parameters (j/4 = 2j/8 exactly).
    const BlockGrid direct = refine_blocks(quads, {.n = 5});
    for (int f = 0; f < fine.num_fragments(); ++f) {
      EXPECT_EQ(c.grid.fragments[f].rotation, fine.fragments[f].rotation);
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) {
          const int v = c.grid.node(f, i, j);
          EXPECT_EQ(c.fine_node[v], fine.node(f, 2 * i, 2 * j));
          EXPECT_EQ(c.grid.xy[v], fine.xy[fine.node(f, 2 * i, 2 * j)]);
          EXPECT_EQ(c.grid.depth[v], fine.depth[fine.node(f, 2 * i, 2 * j)]);
          if (direct.fragments[f].rotation == fine.fragments[f].rotation) {
            const Vec2 d = direct.xy[direct.node(f, i, j)];
            EXPECT_NEAR(c.grid.xy[v].x, d.x, 1e-12);
            EXPECT_NEAR(c.grid.xy[v].y, d.y, 1e-12);
          }
        }
    }
    // A second level down to n = 3, then n = 2 (the quads split in two), then none.
    const CoarseBlockGrid c2 = coarsen_block_grid(c.grid);
    EXPECT_EQ(c2.grid.n, 3);
    EXPECT_EQ(check_block_grid(c2.grid), "");
    const CoarseBlockGrid c3 = coarsen_block_grid(c2.grid);
    EXPECT_EQ(c3.grid.n, 2);
    EXPECT_EQ(c3.grid.num_nodes(), static_cast<int>(quads.xy.size()));
    EXPECT_FALSE(has_coarse_level(c3.grid));
  }
}

TEST(BlockGridLevels, ProlongationInterpolatesLinearly) {
  BlockGrid fine = refine_blocks(affine_quads(), {.n = 9});
  const OneRings rings = build_one_rings(fine.num_nodes(), fine.triangles());
  const std::vector<std::uint8_t> movable = interior_of(fine, rings);
  CoarseBlockGrid c = coarsen_block_grid(fine);
  // Unchanged coarse positions reproduce the affine grid.
  const std::vector<Vec2> original = fine.xy;
  prolongate_block_grid(c, movable, fine);
  for (int v = 0; v < fine.num_nodes(); ++v) {
    EXPECT_NEAR(fine.xy[v].x, original[v].x, 1e-12) << v;
    EXPECT_NEAR(fine.xy[v].y, original[v].y, 1e-12) << v;
  }
  // Moved coarse nodes: coarse nodes copied, the others at the midpoint of the coarse edge they lie on; fixed nodes
  // stay.
  for (std::size_t k = 0; k < c.grid.xy.size(); ++k)
    c.grid.xy[k] += Vec2{0.01 * static_cast<double>(k % 7), -0.02 * static_cast<double>(k % 5)};
  prolongate_block_grid(c, movable, fine);
  const auto coarse_at = [&c](int f, int i, int j) { return c.grid.xy[c.grid.node(f, i, j)]; };
  for (int f = 0; f < fine.num_fragments(); ++f)
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j) {
        const int v = fine.node(f, i, j), I = i / 2, J = j / 2;
        if (!movable[v]) {
          EXPECT_EQ(fine.xy[v], original[v]);
          continue;
        }
        Vec2 want;
        if (i % 2 == 0 && j % 2 == 0)
          want = coarse_at(f, I, J);
        else if (i % 2 == 0)
          want = 0.5 * (coarse_at(f, I, J) + coarse_at(f, I, J + 1));
        else if (j % 2 == 0)
          want = 0.5 * (coarse_at(f, I, J) + coarse_at(f, I + 1, J));
        else
          want = 0.5 * (coarse_at(f, I, J + 1) + coarse_at(f, I + 1, J));
        EXPECT_EQ(fine.xy[v], want) << f << " " << i << " " << j;
      }
  EXPECT_EQ(check_block_grid(fine), "");
  // Mismatches.
  EXPECT_THROW(prolongate_block_grid(c, std::vector<std::uint8_t>(3, 1), fine), std::invalid_argument);
  CoarseBlockGrid other = coarsen_block_grid(refine_blocks(test::square_quads({0.0, 0.0}, 1, 1), {.n = 9}));
  EXPECT_THROW(prolongate_block_grid(other, movable, fine), std::invalid_argument);
  BlockGrid five = refine_blocks(affine_quads(), {.n = 5});
  EXPECT_THROW(prolongate_block_grid(c, std::vector<std::uint8_t>(five.xy.size(), 1), five), std::invalid_argument);
}

TEST(CoarseLevelStart, MovesTheInteriorOnlyAndKeepsTheGridUntangled) {
  BlockGrid g = refine_blocks(curved_quads(), {.n = 9});
  const OneRings rings = build_one_rings(g.num_nodes(), g.triangles());
  const std::vector<Vec2> original = g.xy;
  // A size field that grows fast along x: the density sweeps must move the interior.
  const dmo::DensityMeanRatio density{[](Vec2 p) { return 0.05 + 0.2 * std::fabs(p.x); }, 0.35};
  const DmoParams params{.max_iterations = 10, .compute_stats = false};
  const CoarseStartResult s = start_from_coarse_levels(g, rings, 2, params, density);
  EXPECT_EQ(s.levels, 2);
  EXPECT_EQ(s.prolongated, 2);
  EXPECT_GT(s.updates, 0);
  EXPECT_EQ(check_block_grid(g), "");
  int moved = 0;
  for (int v = 0; v < g.num_nodes(); ++v) {
    if (rings.kind[v] != OneRings::Closed)
      EXPECT_EQ(g.xy[v], original[v]) << v;
    else
      moved += g.xy[v] != original[v];
  }
  EXPECT_GT(moved, 0);
  // Same result again (deterministic), nothing without levels or without a coarser level.
  BlockGrid again = refine_blocks(curved_quads(), {.n = 9});
  start_from_coarse_levels(again, rings, 2, params, density);
  EXPECT_EQ(again.xy, g.xy);
  BlockGrid none = refine_blocks(curved_quads(), {.n = 9});
  EXPECT_EQ(start_from_coarse_levels(none, rings, 0, params, density).levels, 0);
  EXPECT_EQ(none.xy, original);
  BlockGrid even = refine_blocks(curved_quads(), {.n = 4});
  const std::vector<Vec2> even_xy = even.xy;
  const OneRings even_rings = build_one_rings(even.num_nodes(), even.triangles());
  EXPECT_EQ(start_from_coarse_levels(even, even_rings, 1, params, density).levels, 0);
  EXPECT_EQ(even.xy, even_xy);
}

TEST(CoarseLevelStart, UndoesAProlongationThatWouldFold) {
  // One block of 4 × 4 cells on [0, 4]². The fixed boundary node (row 0, column 1) is lifted to y = 1.1, and the
  // fine interior node (1, 1) to y = 1.6 so the fine grid is valid; interpolation puts (1, 1) back at (1, 1), below
  // the boundary node, and folds the triangle between them.
  BlockGrid g = refine_blocks(test::square_quads({0.0, 0.0}, 1, 1, 4.0), {.n = 5});
  ASSERT_EQ(g.fragments[0].rotation % 2, 0); // rows along y, columns along x
  const auto at = [&g](int i, int j) -> Vec2& { return g.xy[g.node(0, i, j)]; };
  ASSERT_EQ(at(0, 1), (Vec2{1.0, 0.0}));
  at(0, 1) = {1.0, 1.1};
  at(1, 1) = {1.0, 1.6};
  ASSERT_EQ(check_block_grid(g), "");
  const std::vector<Vec2> before = g.xy;
  const OneRings rings = build_one_rings(g.num_nodes(), g.triangles());
  const CoarseStartResult s = start_from_coarse_levels(g, rings, 1, DmoParams{.compute_stats = false}, dmo::MeanRatio{});
  EXPECT_EQ(s.levels, 1);
  EXPECT_EQ(s.prolongated, 0);
  EXPECT_EQ(g.xy, before);
}
