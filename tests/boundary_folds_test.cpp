// Folds at the grid boundary: the adaptation's guard (adapt/boundary_folds.hpp) and the collapse test of the coarse
// stages (simplify/boundary_crossing.hpp).
#include <cmath>
#include <numbers>
#include <span>

#include <gtest/gtest.h>

#include "bsgen/adapt/boundary_folds.hpp"
#include "bsgen/mesh/embedding.hpp"
#include "bsgen/mesh/halfedge_mesh.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/simplify/boundary_crossing.hpp"
#include "test_support.hpp"

using namespace bsgen;

namespace {

/// A strip of m quads along an arc turning through `turn`, radii 1 and 2.
std::vector<Vec2> strip_points(int m, double turn) {
  std::vector<Vec2> xy;
  for (int i = 0; i <= m; ++i) {
    const double a = turn * i / m;
    xy.push_back({std::cos(a), std::sin(a)});
    xy.push_back({2.0 * std::cos(a), 2.0 * std::sin(a)});
  }
  return xy;
}

std::vector<std::array<int, 3>> strip_triangles(int m) {
  std::vector<std::array<int, 3>> t;
  for (int i = 0; i < m; ++i) {
    const int a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;
    t.push_back({a, b, d});
    t.push_back({a, c, d});
  }
  return t;
}

/// The guard's preconditions for a test move: every triangle positive in both states, `before` embedded, and the
/// move folding the grid (so there is something to undo).
void expect_folding_move(std::span<const std::array<int, 3>> tris, std::span<const Vec2> before,
                         std::span<const Vec2> moved) {
  for (const auto& t : tris) {
    ASSERT_GT(orient2d(before[t[0]], before[t[1]], before[t[2]]), 0.0);
    ASSERT_GT(orient2d(moved[t[0]], moved[t[1]], moved[t[2]]), 0.0);
  }
  ASSERT_TRUE(check_embedding(before, tris).embedded());
  ASSERT_FALSE(check_embedding(moved, tris).embedded());
}

} // namespace

TEST(BoundaryFolds, MovesThatFoldTheStripAreUndone) {
  const int m = 16;
  auto tris = strip_triangles(m);
  const std::vector<Vec2> before = strip_points(m, std::numbers::pi);
  for (auto& t : tris)
    if (orient2d(before[t[0]], before[t[1]], before[t[2]]) < 0) std::swap(t[1], t[2]);
  std::vector<Vec2> after = strip_points(m, 2.5 * std::numbers::pi);
  ASSERT_NO_FATAL_FAILURE(expect_folding_move(tris, before, after));
  const OneRings rings = build_one_rings(static_cast<int>(before.size()), tris);
  const int returned = BoundaryFoldGuard(rings).revert(after, before);
  EXPECT_GT(returned, 0);
  EXPECT_TRUE(check_embedding(after, tris).embedded());
  for (const auto& t : tris)
    EXPECT_GT(orient2d(after[t[0]], after[t[1]], after[t[2]]), 0.0);
  // A move that does not fold is kept.
  std::vector<Vec2> fine = strip_points(m, 1.2 * std::numbers::pi);
  EXPECT_EQ(BoundaryFoldGuard(rings).revert(fine, before), 0);
  EXPECT_EQ(fine, strip_points(m, 1.2 * std::numbers::pi));
}

TEST(BoundaryFolds, AReturnLeavesNoSliverThatNeitherStateHas) {
  // Two triangles (x w v) and (w y v); v's move puts it inside a far triangle (its boundary edges cross that one's),
  // so v returns. w's move folds nothing, yet w kept beside v returned leaves both triangles almost flat (mean ratio
  // 0.01 and less, against 0.69 and 0.95 in the two states): w must return too.
  const std::vector<std::array<int, 3>> tris = {{0, 1, 2}, {1, 3, 2}, {4, 5, 6}};
  const std::vector<Vec2> before = {{0, 0}, {1, 0}, {0.5, 0.52}, {3, 3}, {0.5, 2.5}, {1.5, 2.5}, {1, 3.5}};
  std::vector<Vec2> moved = before;
  moved[1] = {2, 2};
  moved[2] = {1, 3};
  ASSERT_NO_FATAL_FAILURE(expect_folding_move(tris, before, moved));
  const OneRings rings = build_one_rings(static_cast<int>(before.size()), tris);
  std::vector<Vec2> result = moved;
  EXPECT_EQ(BoundaryFoldGuard(rings).revert(result, before), 2);
  EXPECT_TRUE(check_embedding(result, tris).embedded());
  for (const auto& t : tris) {
    const double q = mean_ratio(result[t[0]], result[t[1]], result[t[2]]);
    EXPECT_GE(q, 0.1 * std::min(mean_ratio(before[t[0]], before[t[1]], before[t[2]]),
                                mean_ratio(moved[t[0]], moved[t[1]], moved[t[2]])));
  }
}

TEST(BoundaryCrossing, ACollapseAcrossANotchFolds) {
  // 6 × 4 cells of 1 m with a notch of land one cell wide from the top (column 3, rows 1–3): the notch's walls are
  // boundary edges at x = 3 and x = 4.
  const OceanMesh om = test::cell_mesh(6, 4, 1.0, [](int i, int j) { return i == 3 && j >= 1; });
  HalfedgeMesh hm = to_halfedge(om);
  BoundaryEdgeGrid grid;
  grid.rebuild(hm);
  // The boundary halfedge on the notch's left wall from (3, 2) to (3, 3) (either direction).
  OpenMesh::HalfedgeHandle wall;
  for (auto h : hm.mesh.halfedges()) {
    if (!hm.mesh.is_boundary(h)) continue;
    const Vec2 a = hm.point(hm.mesh.from_vertex_handle(h)), b = hm.point(hm.mesh.to_vertex_handle(h));
    if (a.x == 3.0 && b.x == 3.0 && std::min(a.y, b.y) == 2.0 && std::max(a.y, b.y) == 3.0) wall = h;
  }
  ASSERT_TRUE(wall.is_valid());
  CollapsePlan plan;
  plan.halfedge = wall;
  plan.positioning = CollapsePositioning::BoundaryMidpoint;
  plan.position = {3.0, 2.5}; // on the wall: the notch keeps its shape
  EXPECT_FALSE(collapse_folds(hm, plan, grid));
  plan.position = {4.5, 2.5}; // across the notch, into the right half: the new edges cross the right wall
  EXPECT_TRUE(collapse_folds(hm, plan, grid));
  plan.position = {3.5, 2.5}; // into the notch, short of its far wall (outward, as a coarse mesh may): no fold
  EXPECT_FALSE(collapse_folds(hm, plan, grid));
}
