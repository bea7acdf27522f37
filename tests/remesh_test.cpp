// Remeshing stage (paper §3.2): unit tests of the edge split, the valence flip rule (hand-computed valences with the
// boundary correction) and the exact-count pass on small grids; the whole stage after the simplification on the
// archipelago example: exact count 2·N_B, manifold, CCW, quality improved, boundary kinds and features kept,
// relative-length spread reduced (the shared real meshes: e2e_blocks_test.cpp).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "bsgen/core/error.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/fields/size_field.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/remesh/edge_split.hpp"
#include "bsgen/remesh/exact_count.hpp"
#include "bsgen/remesh/isotropic_remeshing.hpp"
#include "bsgen/remesh/valence_flip.hpp"
#include "bsgen/simplify/collapse_rules.hpp"
#include "bsgen/simplify/edge_collapse_simplification.hpp"
#include "remesh_checks.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

using OpenMesh::EdgeHandle;
using OpenMesh::VertexHandle;
using test::edges_of_kind;
using test::expect_sound;
using test::kinds_consistent;
using test::simplify_and_remesh;
using test::StageOutcome;

VertexHandle grid_vertex(int nx, int i, int j) { return VertexHandle(j * (nx + 1) + i); }

// ---- edge split ----

TEST(RemeshSplit, InteriorAndBoundarySplits) {
  HalfedgeMesh hm = to_halfedge(test::grid_mesh(3, 3));
  const auto& m = hm.mesh;
  const std::size_t f0 = m.n_faces();
  const BoundaryKind bkind =
      hm.mesh.property(hm.kind, m.edge_handle(m.find_halfedge(grid_vertex(3, 0, 0), grid_vertex(3, 1, 0))));
  ASSERT_NE(bkind, BoundaryKind::Interior);
  // Interior diagonal (1,1)–(2,2): two more triangles, the new vertex at the midpoint with the mean depth.
  const EdgeHandle ei = m.edge_handle(m.find_halfedge(grid_vertex(3, 1, 1), grid_vertex(3, 2, 2)));
  const VertexHandle vi = split_edge_midpoint(hm, ei);
  EXPECT_EQ(m.n_faces(), f0 + 2);
  EXPECT_EQ(hm.point(vi), (Vec2{1.5, 1.5}));
  EXPECT_DOUBLE_EQ(m.property(hm.depth, vi), 11.5); // depth 10 + i: (11 + 12) / 2
  EXPECT_EQ(m.property(hm.origin, vi), -1);
  EXPECT_EQ(m.valence(vi), 4u);
  EXPECT_FALSE(m.is_boundary(vi));
  // Boundary edge (0,0)–(1,0): one more triangle; both halves keep the kind; the new vertex is no feature.
  const EdgeHandle eb = m.edge_handle(m.find_halfedge(grid_vertex(3, 0, 0), grid_vertex(3, 1, 0)));
  const VertexHandle vb = split_edge_midpoint(hm, eb);
  EXPECT_EQ(m.n_faces(), f0 + 3);
  EXPECT_TRUE(m.is_boundary(vb));
  EXPECT_EQ(m.valence(vb), 3u);
  EXPECT_FALSE(is_feature_vertex(hm, vb));
  int boundary_halves = 0;
  for (auto h : m.voh_range(vb)) {
    const EdgeHandle s = m.edge_handle(h);
    if (m.is_boundary(s)) {
      ++boundary_halves;
      EXPECT_EQ(m.property(hm.kind, s), bkind);
    }
  }
  EXPECT_EQ(boundary_halves, 2);
  EXPECT_TRUE(kinds_consistent(hm));
  const MeshCheck c = check_mesh(hm, 0.1);
  EXPECT_EQ(c.nonmanifold_vertices, 0u);
  EXPECT_EQ(c.inverted, 0u);
  EXPECT_EQ(c.faces, f0 + 3);
}

TEST(RemeshSplit, LongEdgePassSplitsOnlyAboveThreshold) {
  // Unit grid (edges 1 and √2) with h ≡ 1: threshold 1.2 splits exactly the 4 diagonals of a 2×2 grid.
  HalfedgeMesh hm = to_halfedge(test::grid_mesh(2, 2));
  ScalarGrid h(BBox{{-1, -1}, {3, 3}}, 5, 5, 1.0);
  EXPECT_NEAR(relative_edge_length(
                  hm, h, hm.mesh.edge_handle(hm.mesh.find_halfedge(grid_vertex(2, 0, 0), grid_vertex(2, 1, 1)))),
              std::sqrt(2.0), 1e-12);
  EXPECT_EQ(split_long_edges(hm, h, 1.2), 4u);
  EXPECT_EQ(hm.mesh.n_faces(), 16u);
  EXPECT_EQ(split_long_edges(hm, h, 1.2), 0u); // now every edge is ≤ 1
}

// ---- valence flips ----

TEST(RemeshFlip, EnergyFormula) {
  // Two valence-7 ends and two valence-5 opposites: e = 1 + 1, e' = 0 + 0 → flip.
  EXPECT_EQ(valence_energy(7, 7, 5, 5), 2);
  EXPECT_EQ(flipped_valence_energy(7, 7, 5, 5), 0);
  // Regular: e = 0, e' = 1 + 1 → keep.
  EXPECT_EQ(valence_energy(6, 6, 6, 6), 0);
  EXPECT_EQ(flipped_valence_energy(6, 6, 6, 6), 2);
  // Mixed: ends 8 and 6, opposites 4 and 6: e = 2 + 2 = 4, e' = max(1, 1) + max(1, 1) = 2.
  EXPECT_EQ(valence_energy(8, 6, 4, 6), 4);
  EXPECT_EQ(flipped_valence_energy(8, 6, 4, 6), 2);
}

TEST(RemeshFlip, CorrectedValenceOnGrid) {
  // 4×4 grid, diagonals (i,j)–(i+1,j+1). Interior: 6 neighbours. Straight side (α = π): 4 neighbours + 3.
  // Corner (0,0) (α = π/2, with the diagonal): 3 + floor(1.5π/(π/3)) = 3 + 4; corner (4,0): 2 + 4.
  const int nx = 4;
  const HalfedgeMesh hm = to_halfedge(test::grid_mesh(nx, nx));
  EXPECT_EQ(corrected_valence(hm, grid_vertex(nx, 2, 2)), 6);
  EXPECT_EQ(corrected_valence(hm, grid_vertex(nx, 2, 0)), 7);
  EXPECT_EQ(corrected_valence(hm, grid_vertex(nx, 0, 2)), 7);
  EXPECT_EQ(corrected_valence(hm, grid_vertex(nx, 0, 0)), 7);
  EXPECT_EQ(corrected_valence(hm, grid_vertex(nx, nx, 0)), 6);
  EXPECT_EQ(corrected_valence(hm, grid_vertex(nx, 0, nx)), 6);
  EXPECT_EQ(corrected_valence(hm, grid_vertex(nx, nx, nx)), 7);
  // Edge (0,0)–(1,1): ends 7, 6; opposites (1,0), (0,1) both 7: e = 1 + 1 = 2, e' = max(0, 1) + max(2, 2) = 3.
  const auto& m = hm.mesh;
  EXPECT_FALSE(
      flip_reduces_irregularity(hm, m.edge_handle(m.find_halfedge(grid_vertex(nx, 0, 0), grid_vertex(nx, 1, 1)))));
  // Boundary edges are never flipped.
  const EdgeHandle b = m.edge_handle(m.find_halfedge(grid_vertex(nx, 0, 0), grid_vertex(nx, 1, 0)));
  EXPECT_FALSE(flip_reduces_irregularity(hm, b));
  EXPECT_STREQ(flip_violation(hm, b, 0.3), "boundary edge");
}

TEST(RemeshFlip, PassUndoesAnIrregularFlip) {
  const int nx = 6;
  HalfedgeMesh hm = to_halfedge(test::grid_mesh(nx, nx));
  auto& m = hm.mesh;
  // Flip the diagonal of cell (2,2): (2,2), (3,3) drop to valence 5, (3,2), (2,3) rise to 7.
  m.flip(m.edge_handle(m.find_halfedge(grid_vertex(nx, 2, 2), grid_vertex(nx, 3, 3))));
  EXPECT_EQ(corrected_valence(hm, grid_vertex(nx, 2, 2)), 5);
  EXPECT_EQ(corrected_valence(hm, grid_vertex(nx, 3, 2)), 7);
  const EdgeHandle anti = m.edge_handle(m.find_halfedge(grid_vertex(nx, 3, 2), grid_vertex(nx, 2, 3)));
  ASSERT_TRUE(anti.is_valid());
  EXPECT_TRUE(flip_reduces_irregularity(hm, anti)); // ends 7, 7, opposites 5, 5: 2 → 0
  EXPECT_EQ(flip_violation(hm, anti, 0.3), nullptr);
  const std::size_t flips = valence_flip_pass(hm);
  EXPECT_GE(flips, 1u);
  for (int j = 1; j < nx; ++j)
    for (int i = 1; i < nx; ++i)
      EXPECT_EQ(m.valence(grid_vertex(nx, i, j)), 6u) << i << " " << j;
  EXPECT_TRUE(kinds_consistent(hm));
  EXPECT_EQ(check_mesh(hm, 0.1).inverted, 0u);
}

TEST(RemeshFlip, TanglingFlipRefused) {
  // Edge v1 = (0,0) – v2 = (2,0) with v3 = (1,1) above and v4 = (2.5,−0.2) below: the quad v1 v4 v2 v3 is not convex
  // at v2, so the new triangle (v4, v2, v3) would be clockwise.
  OceanMesh om;
  om.xy = {{0, 0}, {2, 0}, {1, 1}, {2.5, -0.2}};
  om.depth = {1, 1, 1, 1};
  om.triangles = {{0, 1, 2}, {1, 0, 3}};
  const HalfedgeMesh hm = to_halfedge(om);
  const auto& m = hm.mesh;
  const EdgeHandle e = m.edge_handle(m.find_halfedge(VertexHandle(0), VertexHandle(1)));
  ASSERT_FALSE(m.is_boundary(e));
  EXPECT_STREQ(flip_violation(hm, e, 0.0), "tangling");
}

TEST(RemeshFlip, QualityFlipRepairsASliver) {
  // Edge (0,0)–(2,0) with v3 = (1, 0.1) above (a sliver, q ≈ 0.12) and v4 = (1, −1) below: the diagonal v3–v4 is
  // better for both triangles.
  OceanMesh om;
  om.xy = {{0, 0}, {2, 0}, {1, 0.1}, {1, -1}};
  om.depth = {1, 1, 1, 1};
  om.triangles = {{0, 1, 2}, {1, 0, 3}};
  HalfedgeMesh hm = to_halfedge(om);
  EXPECT_EQ(quality_flip_pass(hm, 0.3), 1u);
  const auto& m = hm.mesh;
  EXPECT_TRUE(m.find_halfedge(VertexHandle(2), VertexHandle(3)).is_valid());
  EXPECT_FALSE(m.find_halfedge(VertexHandle(0), VertexHandle(1)).is_valid());
  const MeshCheck c = check_mesh(hm, 0.0);
  EXPECT_EQ(c.inverted, 0u);
  EXPECT_GT(c.min_quality, 0.3);
  EXPECT_EQ(quality_flip_pass(hm, 0.3), 0u); // nothing left to repair
}

// ---- exact count ----

struct GridCase {
  HalfedgeMesh hm;
  ScalarGrid size;
};

GridCase small_grid(int n, bool hole = false) {
  const OceanMesh om = test::grid_mesh(n, n, 1.0, hole);
  return {to_halfedge(om), build_fields(om).size};
}

void expect_valid(const HalfedgeMesh& hm, std::size_t faces, double min_q) {
  const MeshCheck c = check_mesh(hm, min_q);
  EXPECT_EQ(c.faces, faces);
  EXPECT_EQ(c.nonmanifold_vertices, 0u);
  EXPECT_EQ(c.inverted, 0u);
  EXPECT_EQ(c.below_quality, 0u) << "min " << c.min_quality;
  EXPECT_TRUE(kinds_consistent(hm));
}

TEST(RemeshExactCount, HitsTargetsAroundTheCount) {
  CollapseRules rules;
  for (int delta : {-3, 5, 1, -1, 0, -40, 60}) {
    SCOPED_TRACE(delta);
    GridCase g = small_grid(8); // 128 triangles
    const std::size_t n = g.hm.mesh.n_faces();
    const std::size_t target = n + delta;
    const ExactCountResult st = force_face_count(g.hm, g.size, target, rules);
    EXPECT_EQ(live_faces(g.hm), target);
    if (delta > 0) {
      EXPECT_GT(st.splits, 0u);
    }
    if (delta < 0) {
      EXPECT_GT(st.collapses, 0u);
    }
    expect_valid(g.hm, target, 0.1);
  }
}

TEST(RemeshExactCount, UnreachableTargetThrows) {
  GridCase g = small_grid(9, true); // a hole of 3×3 cells: the topology needs more than one triangle
  CollapseRules rules;
  try {
    force_face_count(g.hm, g.size, 1, rules);
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("nearest feasible"), std::string::npos) << e.what();
  }
  EXPECT_THROW(force_face_count(g.hm, g.size, 0, rules), OptionError);
}

TEST(RemeshStage, SmallGridExactTargets) {
  for (int delta : {-3, 5, 1}) {
    SCOPED_TRACE(delta);
    GridCase g = small_grid(8);
    const int target = static_cast<int>(g.hm.mesh.n_faces()) + delta;
    const RemeshResult r = remesh_to_faces(g.hm, g.size, target, {});
    EXPECT_EQ(r.faces, static_cast<std::size_t>(target));
    expect_valid(g.hm, target, 0.1);
  }
}

TEST(RemeshStage, BadOptionsThrow) {
  GridCase g = small_grid(4);
  RemeshOptions o;
  EXPECT_THROW(remesh_to_faces(g.hm, g.size, 0, o), OptionError);
  EXPECT_THROW(remesh_to_faces(g.hm, ScalarGrid{}, 10, o), OptionError);
  o.split_factor = 0.9;
  EXPECT_THROW(remesh_to_faces(g.hm, g.size, 10, o), OptionError);
  o = {};
  o.size_samples = 0;
  EXPECT_THROW(remesh_to_faces(g.hm, g.size, 10, o), OptionError);
  o = {};
  o.min_mean_ratio = 1.0;
  EXPECT_THROW(remesh_to_faces(g.hm, g.size, 10, o), OptionError);
}

TEST(RemeshStageSlow, ArchipelagoRandomBlockCounts) {
  ExampleOptions eo;
  eo.name = "archipelago";
  const OceanMesh input = make_example(eo);
  std::mt19937 rng(20240611u); // fixed seed: a reproducible "random" sweep
  std::uniform_int_distribution<int> pick(20, 1500);
  for (int k = 0; k < 4; ++k) {
    const int blocks = pick(rng);
    SCOPED_TRACE(blocks);
    const StageOutcome o = simplify_and_remesh(input, blocks);
    expect_sound(o, blocks, 0.4); // measured min 0.500 … 0.503
  }
}

} // namespace
} // namespace bsgen
