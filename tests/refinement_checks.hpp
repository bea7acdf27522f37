#pragma once
// Structured refinement's checks, shared by its unit tests and its end-to-end tests on the shared meshes.

#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "bsgen/metrics/quad_quality.hpp"
#include "bsgen/refine/structured_refinement.hpp"

namespace bsgen::test {

/// Bilinear canonical-frame grid of quad q (the placement before any repair).
inline std::vector<Vec2> bilinear_grid(const QuadMesh& m, int q, int n) {
  const auto c = m.corners(q);
  std::vector<Vec2> g(n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = double(j) / (n - 1), v = double(i) / (n - 1);
      g[i * n + j] = (c[0] * (1 - u) + c[1] * u) * (1 - v) + (c[3] * (1 - u) + c[2] * u) * v;
    }
  return g;
}

/// Every promise of refine_blocks, checked against the quad mesh.
inline void expect_valid_refinement(const QuadMesh& m, const BlockGrid& g, const RefinementResult& rep, int n) {
  ASSERT_EQ(check_block_grid(g), "");
  ASSERT_EQ(g.num_fragments(), static_cast<int>(m.quads.size()));
  EXPECT_EQ(g.num_triangles(), m.quads.size() * std::size_t(2 * (n - 1) * (n - 1)));
  EXPECT_EQ(g.triangles().size(), g.num_triangles());
  EXPECT_GT(rep.quality.min, 0.0);
  // Node count: used quad nodes + (n−2) per coarse edge + (n−2)² per block.
  const std::size_t edges = (4 * m.quads.size() + m.boundary.size()) / 2;
  EXPECT_EQ(static_cast<std::size_t>(g.num_nodes()),
            m.num_nodes() + edges * (n - 2) + m.quads.size() * std::size_t((n - 2) * (n - 2)));
  // Boundary sides carry the quad mesh's boundary kinds.
  std::size_t boundary_sides = 0;
  for (int f = 0; f < g.num_fragments(); ++f)
    for (const auto& s : g.fragments[f].sides)
      boundary_sides += s.neighbour < 0;
  EXPECT_EQ(boundary_sides, m.boundary.size());
  for (const QuadBoundaryEdge& e : m.boundary) {
    const Fragment& fr = g.fragments[e.quad];
    const int k = (e.side - fr.rotation + 4) % 4;
    EXPECT_EQ(fr.sides[k].neighbour, -1);
    EXPECT_EQ(fr.sides[k].kind, e.kind);
    const auto nodes = g.side_nodes(e.quad, static_cast<Side>(k));
    EXPECT_EQ(g.source_node[nodes.front()], e.a);
    EXPECT_EQ(g.source_node[nodes.back()], e.b);
  }
  // Orientation: the chosen placement is at least as good as the other one, and as the other bilinear placement.
  ASSERT_EQ(rep.blocks.size(), m.quads.size());
  for (int q = 0; q < g.num_fragments(); ++q) {
    const BlockChoice& ch = rep.blocks[q];
    const int r = g.fragments[q].rotation;
    EXPECT_EQ(ch.rotation, r);
    EXPECT_GE(ch.chosen.min, ch.other.min) << "block " << q;
    const auto bil = bilinear_grid(m, q, n);
    EXPECT_GE(ch.chosen.min, structured_quality(bil, n, 1 - r).min) << "block " << q;
    // The reported quality is that of the block's actual triangles.
    std::vector<Vec2> own(n * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        own[i * n + j] = g.xy[g.node(q, i, j)];
    const TriangulationQuality actual = structured_quality(own, n, 0);
    EXPECT_DOUBLE_EQ(actual.min, ch.chosen.min);
    EXPECT_NEAR(actual.mean, ch.chosen.mean, 1e-12);
    if (!ch.repaired) {
      // Bilinear placement: positions match the map (edge nodes are linear, equal up to rounding).
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const auto ij = canonical_cell(n, r, i, j);
          const Vec2 want = bil[ij[0] * n + ij[1]];
          EXPECT_NEAR(distance(own[i * n + j], want), 0.0, 1e-9 * (1.0 + norm(want)));
        }
    }
  }
}

} // namespace bsgen::test
