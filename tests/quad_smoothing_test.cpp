// Quad block smoothing (quad/quad_smoothing.hpp): hand-checkable cases and random jittered quad grids before and after
// smoothing (quad meshes of the real pipeline on the shared meshes: e2e_blocks_test.cpp).
#include "bsgen/quad/quad_smoothing.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "bsgen/core/error.hpp"
#include "quad_smoothing_checks.hpp"
#include "test_support.hpp"

namespace {

using namespace bsgen;

using test::expect_improved;
using test::identical;
using test::print;
using test::same_boundary;

QuadMesh finish(QuadMesh m) {
  m.depth.assign(m.xy.size(), 10.0);
  m.boundary = unshared_sides(m, quad_adjacency(m));
  return m;
}

/// n×n unit cells; interior nodes jittered uniformly by up to `jitter` per axis (re-drawn until every quad is
/// simple CCW, so the input is valid but may be non-convex).
QuadMesh jittered_grid(int n, double jitter, unsigned seed) {
  QuadMesh m;
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.xy.push_back({double(i), double(j)});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m.quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-jitter, jitter);
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) {
      const int v = id(i, j);
      for (int attempt = 0; attempt < 100; ++attempt) {
        m.xy[v] = {i + d(rng), j + d(rng)};
        bool ok = true;
        for (std::size_t q = 0; q < m.quads.size() && ok; ++q)
          ok = is_simple_ccw_quad(m.corners(q));
        if (ok) break;
        m.xy[v] = {double(i), double(j)};
      }
    }
  return finish(std::move(m));
}

} // namespace

TEST(QuadSmoothing, DisplacedCentreOfTwoByTwoGridReturnsToTheCentre) {
  QuadMesh m = jittered_grid(2, 0.0, 1);
  m.xy[4] = {1.6, 1.3};
  const QuadMesh before = m;
  const auto rep = smooth_quad_mesh(m);
  expect_improved(before, m, rep);
  // Within the resolution of the candidate grid (finest spacing 0.5·(1/3)³ of the ring extent).
  EXPECT_NEAR(m.xy[4].x, 1.0, 2e-2);
  EXPECT_NEAR(m.xy[4].y, 1.0, 2e-2);
  EXPECT_GT(rep.after.min_blossom, 0.97);
  EXPECT_EQ(rep.free_vertices, 1);
  EXPECT_EQ(rep.moved_vertices, 1);
}

TEST(QuadSmoothing, ReflexInteriorCornerIsMadeConvex) {
  // The centre of a 2×2 grid pushed so far that the quad at (1,1)… is non-convex at it.
  QuadMesh m = jittered_grid(2, 0.0, 1);
  m.xy[4] = {0.3, 0.35};
  ASSERT_EQ(check_quad_mesh(m), "");
  ASSERT_GT(quad_quality_stats(m).nonconvex, 0u);
  const QuadMesh before = m;
  const auto rep = smooth_quad_mesh(m);
  expect_improved(before, m, rep);
  EXPECT_EQ(rep.after.nonconvex, 0u);
}

TEST(QuadSmoothing, SquareGridIsAFixedPoint) {
  QuadMesh m = jittered_grid(5, 0.0, 1);
  const QuadMesh before = m;
  const auto rep = smooth_quad_mesh(m);
  EXPECT_EQ(rep.moves, 0);
  EXPECT_TRUE(identical(before, m));
  EXPECT_TRUE(rep.converged);
}

TEST(QuadSmoothing, ResplitFixesFlatBoundaryCorners) {
  // A 2×1 rectangle split along its (0,0)–(2,1) diagonal of the hexagon: both quads have a 180° corner at the middle
  // nodes of the long sides, which are boundary nodes (fixed). The re-split along (1,0)–(1,1) gives two unit squares.
  QuadMesh m;
  m.xy = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}};
  m.quads = {{0, 1, 2, 3}, {3, 4, 5, 0}};
  m = finish(std::move(m));
  ASSERT_EQ(check_quad_mesh(m), "");
  ASSERT_EQ(quad_quality_stats(m).nonconvex, 2u);
  const QuadMesh before = m;
  QuadSmoothingOptions no_resplit;
  no_resplit.resplit = false;
  QuadMesh fixed = m;
  EXPECT_EQ(smooth_quad_mesh(fixed, no_resplit).after.nonconvex, 2u); // no free vertex: nothing moves
  const auto rep = smooth_quad_mesh(m);
  EXPECT_EQ(rep.resplits, 1);
  EXPECT_EQ(rep.after.nonconvex, 0u);
  EXPECT_NEAR(rep.after.min_blossom, 1.0, 1e-12);
  EXPECT_EQ(check_quad_mesh(m), "");
  EXPECT_TRUE(same_boundary(before, m));
  EXPECT_EQ(m.num_quads(), 2u);
}

TEST(QuadSmoothing, JitteredGrids) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    for (double jitter : {0.3, 0.45}) {
      QuadMesh m = jittered_grid(20, jitter, seed);
      const QuadMesh before = m;
      const auto rep = smooth_quad_mesh(m);
      SCOPED_TRACE(testing::Message() << "seed " << seed << " jitter " << jitter);
      expect_improved(before, m, rep);
      EXPECT_EQ(rep.after.nonconvex, 0u);
      EXPECT_GT(rep.after.mean_blossom, 0.9);
      if (seed == 1) print("grid 20x20 jitter " + std::to_string(jitter), rep);
    }
  }
}

TEST(QuadSmoothing, VectorisedEvaluationIsBitIdentical) {
  // Heavy jitter makes non-convex and non-simple candidate quads (the lanes the scalar simplicity test decides);
  // 3 and 16 candidates per axis cover partial and full batches of eight.
  for (unsigned seed : {1u, 2u, 3u}) {
    for (double jitter : {0.2, 0.6, 0.9}) {
      for (int grid : {3, 7, 16}) {
        SCOPED_TRACE(testing::Message() << "seed " << seed << " jitter " << jitter << " grid " << grid);
        const QuadMesh raw = jittered_grid(14, jitter, seed);
        QuadSmoothingOptions o;
        o.grid_size = grid;
        QuadMesh vec = raw, ref = raw;
        const auto rv = smooth_quad_mesh(vec, o);
        o.vectorised = false;
        const auto rr = smooth_quad_mesh(ref, o);
        EXPECT_TRUE(identical(vec, ref));
        EXPECT_EQ(rv.moves, rr.moves);
        EXPECT_EQ(rv.updates, rr.updates);
        EXPECT_EQ(rv.resplits, rr.resplits);
      }
    }
  }
}

TEST(QuadSmoothing, MetricsAllImproveOnAJitteredGrid) {
  for (QuadCornerMetric metric : {QuadCornerMetric::Condition, QuadCornerMetric::Angle, QuadCornerMetric::Combined}) {
    QuadMesh m = jittered_grid(12, 0.4, 9);
    const QuadMesh before = m;
    QuadSmoothingOptions o;
    o.metric = metric;
    const auto rep = smooth_quad_mesh(m, o);
    expect_improved(before, m, rep, o);
  }
}

TEST(QuadSmoothing, QuadMetricQualityMatchesConditionQuality) {
  const std::array<Vec2, 4> q{Vec2{0, 0}, Vec2{2, 0.2}, Vec2{1.7, 1.1}, Vec2{-0.2, 0.9}};
  EXPECT_DOUBLE_EQ(quad_metric_quality(q, QuadCornerMetric::Condition), condition_quality(q));
  // Angle metric of a convex quad is the Blossom quality η.
  EXPECT_NEAR(quad_metric_quality(q, QuadCornerMetric::Angle), blossom_quality(q), 1e-12);
  const std::array<Vec2, 4> sq{Vec2{0, 0}, Vec2{1, 0}, Vec2{1, 1}, Vec2{0, 1}};
  EXPECT_DOUBLE_EQ(quad_metric_quality(sq, QuadCornerMetric::Combined), 1.0);
  // A reflex corner gives a negative value under every metric.
  const std::array<Vec2, 4> dart{Vec2{0, 0}, Vec2{2, 1}, Vec2{0, 2}, Vec2{0.5, 1}};
  for (QuadCornerMetric metric : {QuadCornerMetric::Condition, QuadCornerMetric::Angle, QuadCornerMetric::Combined})
    EXPECT_LT(quad_metric_quality(dart, metric), 0.0);
}

TEST(QuadSmoothing, InvalidOptionsAndMeshesThrow) {
  QuadMesh m = jittered_grid(3, 0.0, 1);
  QuadSmoothingOptions o;
  o.grid_size = 2;
  EXPECT_THROW(smooth_quad_mesh(m, o), OptionError);
  o = {};
  o.depth = 0;
  EXPECT_THROW(smooth_quad_mesh(m, o), OptionError);
  o = {};
  o.tolerance = NAN;
  EXPECT_THROW(smooth_quad_mesh(m, o), OptionError);
  QuadMesh bad = m;
  std::swap(bad.quads[0][1], bad.quads[0][3]); // clockwise quad
  EXPECT_THROW(smooth_quad_mesh(bad), std::invalid_argument);
}
