// The boundary index of the virtual contractions (bridges) and the bridge planner's clearance test, in particular
// across long boundary edges, which the index lists apart instead of widening every query by their length.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "bsgen/mesh/halfedge_mesh.hpp"
#include "bsgen/simplify/virtual_contraction.hpp"

namespace bsgen {
namespace {

/// Appends an nx × ny grid of unit squares (two CCW triangles each) with lower-left corner `origin`.
void add_strip(OceanMesh& m, Vec2 origin, int nx, int ny) {
  const int base = static_cast<int>(m.xy.size());
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      m.xy.push_back(origin + Vec2{double(i), double(j)});
      m.depth.push_back(10.0);
    }
  const auto id = [&](int i, int j) { return base + j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
}

/// Two land-walled strips of water with a 0.5-wide gap of land between them (outside the mesh) and,
/// optionally, a long thin triangle lying in the gap whose vertices are 50 units away.
OceanMesh two_strips(bool obstacle) {
  OceanMesh m;
  m.title = "strips";
  add_strip(m, {0.0, 0.0}, 10, 1);
  add_strip(m, {0.0, 1.5}, 10, 1);
  if (obstacle) {
    const int b = static_cast<int>(m.xy.size());
    for (const Vec2 p : {Vec2{-50.0, 1.2}, Vec2{60.0, 1.25}, Vec2{-50.0, 1.3}}) {
      m.xy.push_back(p);
      m.depth.push_back(10.0);
    }
    m.triangles.push_back({b, b + 1, b + 2});
  }
  return m;
}

OpenMesh::VertexHandle vertex_at(const HalfedgeMesh& hm, Vec2 p) {
  for (auto v : hm.mesh.vertices())
    if (hm.point(v) == p) return v;
  return OpenMesh::VertexHandle();
}

TEST(BoundaryIndex, LongestEdgesAreListedAndBoundTheRest) {
  const HalfedgeMesh hm = to_halfedge(two_strips(true));
  BoundaryIndex index;
  index.rebuild(hm);
  EXPECT_FALSE(index.stale());
  const auto& m = hm.mesh;
  std::size_t boundary_edges = 0;
  for (auto e : m.edges()) {
    if (!m.is_boundary(e)) continue;
    ++boundary_edges;
    const auto h = m.halfedge_handle(e, 0);
    const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
    const double len = distance(hm.point(a), hm.point(b));
    const bool listed = std::any_of(index.long_edges().begin(), index.long_edges().end(), [&](const auto& l) {
      return (l[0] == a && l[1] == b) || (l[0] == b && l[1] == a);
    });
    EXPECT_TRUE(listed || len <= index.edge_bound()) << len << " > " << index.edge_bound();
    if (listed) {
      EXPECT_GT(len, index.edge_bound());
    }
  }
  EXPECT_LE(index.long_edges().size(), BoundaryIndex::kLongEdges);
  EXPECT_GE(index.long_edges().size(), 3u);   // the obstacle's three edges
  EXPECT_LE(index.edge_bound(), 1.0 + 1e-12); // so the unit edges set the slack, not the 110-unit ones
  EXPECT_GT(boundary_edges, index.long_edges().size());

  const std::size_t before = index.long_edges().size();
  index.note_edge(OpenMesh::VertexHandle(0), OpenMesh::VertexHandle(1), 0.5 * index.edge_bound());
  EXPECT_EQ(index.long_edges().size(), before);
  index.note_edge(OpenMesh::VertexHandle(0), OpenMesh::VertexHandle(1), 2.0 * index.edge_bound() + 1.0);
  EXPECT_EQ(index.long_edges().size(), before + 1);
}

TEST(PlanBridge, ALongEdgeAcrossTheQuadBlocksTheBridge) {
  for (const bool obstacle : {false, true}) {
    SCOPED_TRACE(obstacle);
    const HalfedgeMesh hm = to_halfedge(two_strips(obstacle));
    BoundaryIndex index;
    index.rebuild(hm);
    const auto v = vertex_at(hm, {5.0, 1.0}), w = vertex_at(hm, {5.0, 1.5});
    ASSERT_TRUE(v.is_valid() && w.is_valid());
    const BridgePlan plan = plan_bridge(hm, v, w, index, 0.1);
    // The obstacle's vertices are 45–55 units away, far beyond the unit edges' slack: only the long-edge list
    // finds its edges crossing the gap.
    EXPECT_EQ(plan.valid, !obstacle);
    if (plan.valid) {
      EXPECT_GE(plan.quality, 0.1);
      EXPECT_TRUE(std::find(plan.quad.begin(), plan.quad.end(), v) != plan.quad.end());
      EXPECT_TRUE(std::find(plan.quad.begin(), plan.quad.end(), w) != plan.quad.end());
    }
  }
}

} // namespace
} // namespace bsgen
