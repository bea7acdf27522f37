#include "bsgen/refine/structured_refinement.hpp"

#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "bsgen/core/error.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/metrics/quad_quality.hpp"
#include "bsgen/quad/blossom_quad.hpp"
#include "bsgen/quad/parity_split.hpp"
#include "refinement_checks.hpp"
#include "test_support.hpp"

using namespace bsgen;

namespace {

using test::bilinear_grid;
using test::expect_valid_refinement;

QuadMesh single_quad(std::array<Vec2, 4> c) {
  QuadMesh m;
  m.xy.assign(c.begin(), c.end());
  m.depth = {1, 2, 3, 4};
  m.quads = {{0, 1, 2, 3}};
  m.boundary = unshared_sides(m, quad_adjacency(m));
  return m;
}

/// A grid mesh (optionally with a hole, i.e. an island) whose non-boundary nodes are jittered by up to `amount`·h,
/// each move kept only if its triangles keep a mean ratio ≥ 0.15.
OceanMesh jittered(int nx, int ny, bool hole, double amount, unsigned seed) {
  OceanMesh m = test::grid_mesh(nx, ny, 1.0, hole);
  std::vector<char> fixed(m.num_nodes(), 0);
  for (const auto& e : boundary_edges(m))
    fixed[e.a] = fixed[e.b] = 1;
  std::vector<std::vector<int>> inc(m.num_nodes());
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int v : m.triangles[t])
      inc[v].push_back(static_cast<int>(t));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-amount, amount);
  auto q = [&](int t) {
    const auto& tr = m.triangles[t];
    const Vec2 a = m.xy[tr[0]], b = m.xy[tr[1]], c = m.xy[tr[2]];
    return 3.4641016151377544 * orient2d(a, b, c) / (norm2(b - a) + norm2(c - b) + norm2(a - c));
  };
  for (std::size_t v = 0; v < m.xy.size(); ++v) {
    if (fixed[v]) continue;
    const Vec2 old = m.xy[v];
    m.xy[v] += Vec2{d(rng), d(rng)};
    for (int t : inc[v])
      if (q(t) < 0.15) {
        m.xy[v] = old;
        break;
      }
  }
  // Random diagonals: flip the shared diagonal of each grid cell pair with probability 1/2 where both stay valid.
  std::bernoulli_distribution flip(0.5);
  for (std::size_t t = 0; t + 1 < m.triangles.size(); t += 2) {
    auto& t0 = m.triangles[t];
    auto& t1 = m.triangles[t + 1];
    // grid_mesh cells: (a, b, c), (a, c, e) → (a, b, e), (b, c, e).
    if (t0[0] != t1[0] || t0[2] != t1[1] || !flip(rng)) continue;
    const int a = t0[0], b = t0[1], c = t0[2], e = t1[2];
    if (orient2d(m.xy[a], m.xy[b], m.xy[e]) > 0 && orient2d(m.xy[b], m.xy[c], m.xy[e]) > 0) {
      t0 = {a, b, e};
      t1 = {b, c, e};
    }
  }
  return m;
}

} // namespace

TEST(StructuredRefinement, CanonicalCellRotations) {
  // Rotation 1: SW is quad corner 1 = canonical (0, n−1); SE is corner 2 = (n−1, n−1).
  EXPECT_EQ(canonical_cell(5, 1, 0, 0), (std::array<int, 2>{0, 4}));
  EXPECT_EQ(canonical_cell(5, 1, 0, 4), (std::array<int, 2>{4, 4}));
  EXPECT_EQ(canonical_cell(5, 1, 4, 4), (std::array<int, 2>{4, 0}));
  EXPECT_EQ(canonical_cell(5, 1, 4, 0), (std::array<int, 2>{0, 0}));
  EXPECT_EQ(canonical_cell(5, 2, 0, 0), (std::array<int, 2>{4, 4}));
  EXPECT_EQ(canonical_cell(5, 3, 0, 0), (std::array<int, 2>{4, 0}));
  EXPECT_EQ(canonical_cell(5, 4, 1, 2), (std::array<int, 2>{1, 2}));
  EXPECT_EQ(canonical_cell(5, -1, 1, 2), canonical_cell(5, 3, 1, 2));
}

TEST(StructuredRefinement, OrientationPicksTheBetterDiagonal) {
  // A rhombus with a 60° corner at quad corner 0: splitting along the short diagonal (1–3) gives two equilateral
  // triangles, so rotation 0 (SE–NW = quad corners 1–3) wins; with corner 0 at the obtuse angle, rotation 1 wins.
  const double h = std::sqrt(3.0) / 2.0;
  const QuadMesh a = single_quad({Vec2{0, 0}, {1, 0}, {1.5, h}, {0.5, h}});
  RefinementResult rep;
  BlockGrid g = refine_blocks(a, {.n = 2}, &rep);
  EXPECT_EQ(g.fragments[0].rotation, 0);
  EXPECT_NEAR(rep.quality.min, 1.0, 1e-12);
  EXPECT_EQ(max_angle_rotation(a.corners(0)), 0); // the authors' rule agrees here
  const QuadMesh b = single_quad({Vec2{1, 0}, {1.5, h}, {0.5, h}, {0, 0}});
  g = refine_blocks(b, {.n = 5}, &rep);
  EXPECT_EQ(g.fragments[0].rotation, 1);
  EXPECT_EQ(rep.rotated_blocks, 1);
  EXPECT_GT(rep.blocks[0].chosen.min, rep.blocks[0].other.min);
  EXPECT_EQ(check_block_grid(g), "");
  // Forcing rotation 0 gives the worse one.
  RefinementResult first;
  refine_blocks(b, {.n = 5, .orientation = OrientationRule::First}, &first);
  EXPECT_LT(first.quality.min, rep.quality.min);
}

TEST(StructuredRefinement, NonConvexQuadHasNoInvertedTriangle) {
  // An arrowhead with a reflex corner at quad corner 2 (1, 1): the bilinear centre (1.25, 1.25) lies outside it.
  const std::array<Vec2, 4> c = {Vec2{0, 0}, {4, 0}, {1, 1}, {0, 4}};
  ASSERT_TRUE(is_simple_ccw_quad(c));
  ASSERT_FALSE(is_convex(c));
  const QuadMesh m = single_quad(c);
  for (int n : {3, 5, 9, 17}) {
    SCOPED_TRACE(n);
    // The plain bilinear placement is tangled in both orientations.
    const auto bil = bilinear_grid(m, 0, n);
    EXPECT_LT(structured_quality(bil, n, 0).min, 0.0);
    EXPECT_LT(structured_quality(bil, n, 1).min, 0.0);
    for (OrientationRule rule : {OrientationRule::MeanRatio, OrientationRule::MaxAngle, OrientationRule::First}) {
      RefinementResult rep;
      const BlockGrid g = refine_blocks(m, {.n = n, .orientation = rule}, &rep);
      ASSERT_EQ(check_block_grid(g), "");
      // The SE–NW diagonal must pass through the reflex corner: rotation 1 (SE = quad corner 2).
      EXPECT_EQ(g.fragments[0].rotation, 1);
      EXPECT_TRUE(rep.blocks[0].repaired);
      EXPECT_FALSE(rep.blocks[0].convex);
      EXPECT_EQ(rep.nonconvex_blocks, 1);
      EXPECT_GT(rep.quality.min, 0.05);
      EXPECT_EQ(rep.blocks[0].rule_overridden, rule == OrientationRule::First);
      // Sides stay straight and uniform (shared with any neighbour): S side nodes on the segment c1 → c2.
      const auto s = g.side_nodes(0, Side::S);
      for (int t = 0; t < n; ++t) {
        const Vec2 want = c[1] + (c[2] - c[1]) * (double(t) / (n - 1));
        EXPECT_NEAR(distance(g.xy[s[t]], want), 0.0, 1e-12);
      }
    }
  }
}

TEST(StructuredRefinement, NonConvexBlockInsideAMesh) {
  // The arrowhead quad and a convex neighbour that fills its notch, sharing the reflex corner and two sides.
  QuadMesh m;
  m.xy = {{0, 0}, {4, 0}, {1, 1}, {0, 4}, {4, 4}};
  m.depth.assign(m.xy.size(), 5.0);
  m.quads = {{0, 1, 2, 3}, {1, 4, 3, 2}};
  m.boundary = unshared_sides(m, quad_adjacency(m));
  ASSERT_EQ(check_quad_mesh(m), "");
  for (int n : {5, 9}) {
    RefinementResult rep;
    const BlockGrid g = refine_blocks(m, {.n = n}, &rep);
    expect_valid_refinement(m, g, rep, n);
    EXPECT_EQ(rep.nonconvex_blocks, 1);
    EXPECT_TRUE(rep.blocks[0].repaired);
    EXPECT_FALSE(rep.blocks[1].repaired);
  }
}

TEST(StructuredRefinement, JitteredGridsThroughBlossomQuad) {
  for (unsigned seed : {1u, 2u, 3u}) {
    for (bool hole : {false, true}) {
      OceanMesh tri = jittered(18, 14, hole, 0.35, seed);
      ASSERT_EQ(split_for_even_parity(tri), 0);
      const QuadMesh qm = blossom_quad(tri);
      for (int n : {2, 5, 9}) {
        SCOPED_TRACE(testing::Message() << "seed " << seed << " hole " << hole << " n " << n);
        RefinementResult rep;
        const BlockGrid g = refine_blocks(qm, {.n = n}, &rep);
        expect_valid_refinement(qm, g, rep, n);
        if (hole) {
          bool island = false;
          for (const auto& f : g.fragments)
            for (const auto& s : f.sides)
              island = island || s.kind == BoundaryKind::Island;
          EXPECT_TRUE(island);
        }
      }
    }
  }
}

TEST(StructuredRefinement, DeterministicForAnyThreadCount) {
  OceanMesh tri = jittered(30, 20, true, 0.35, 7);
  ASSERT_EQ(split_for_even_parity(tri), 0);
  const QuadMesh qm = blossom_quad(tri);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const BlockGrid a = refine_blocks(qm, {.n = 9});
  omp_set_num_threads(std::max(2, saved));
  const BlockGrid b = refine_blocks(qm, {.n = 9});
  omp_set_num_threads(saved);
  EXPECT_EQ(a.xy, b.xy);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.fragment_nodes, b.fragment_nodes);
}

TEST(StructuredRefinement, RejectsBadOptionsAndMeshes) {
  const QuadMesh sq = single_quad({Vec2{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_THROW(refine_blocks(sq, {.n = 1}), OptionError);
  EXPECT_THROW(refine_blocks(sq, {.n = 0}), OptionError);
  RefinementOptions bad_dmo{.n = 5};
  bad_dmo.repair_dmo.grid_size = 1;
  EXPECT_THROW(refine_blocks(sq, bad_dmo), OptionError);
  QuadMesh cw = sq; // clockwise quad
  cw.quads = {{0, 3, 2, 1}};
  cw.boundary = unshared_sides(cw, quad_adjacency(cw));
  EXPECT_THROW(refine_blocks(cw, {.n = 3}), std::invalid_argument);
  QuadMesh missing = sq; // an unshared side not in the boundary list
  missing.boundary.pop_back();
  EXPECT_THROW(refine_blocks(missing, {.n = 3}), std::invalid_argument);
  QuadMesh out_of_range = sq;
  out_of_range.quads = {{0, 1, 2, 7}};
  EXPECT_THROW(refine_blocks(out_of_range, {.n = 3}), std::invalid_argument);
  QuadMesh no_depth = sq;
  no_depth.depth.clear();
  EXPECT_THROW(refine_blocks(no_depth, {.n = 3}), std::invalid_argument);
  // An empty mesh is a valid, empty grid.
  const BlockGrid empty = refine_blocks(QuadMesh{}, {.n = 5});
  EXPECT_EQ(empty.num_fragments(), 0);
  EXPECT_EQ(check_block_grid(empty), "");
}
