// Collapse rules on tiny hand-made meshes: every positioning case of Figure 2, the invalid cases, features.

#include <cmath>

#include <gtest/gtest.h>

#include "bsgen/mesh/halfedge_mesh.hpp"
#include "bsgen/simplify/collapse_rules.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

using OpenMesh::EdgeHandle;
using OpenMesh::VertexHandle;

// Boundary chain a(0) → b(1) → c(2) → d(3) with the domain on its left, closed by an apex P(4) above it:
// triangles (a,b,P), (b,c,P), (c,d,P). b–c is edge under test; kinds are Land unless set.
HalfedgeMesh chain_fan(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Vec2 apex = {0.0, 3.0}) {
  OceanMesh om;
  om.xy = {a, b, c, d, apex};
  om.depth = {1, 1, 1, 1, 1};
  om.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}};
  return to_halfedge(om);
}

EdgeHandle edge(const HalfedgeMesh& hm, int i, int j) {
  auto h = hm.mesh.find_halfedge(VertexHandle(i), VertexHandle(j));
  EXPECT_TRUE(h.is_valid()) << i << "-" << j;
  return hm.mesh.edge_handle(h);
}

void set_kind(HalfedgeMesh& hm, int i, int j, BoundaryKind k) { hm.mesh.property(hm.kind, edge(hm, i, j)) = k; }

int survivor(const HalfedgeMesh& hm, const CollapsePlan& p) { return hm.mesh.to_vertex_handle(p.halfedge).idx(); }

TEST(CollapseRules, BothConcaveGoesToMidpoint) { // Figure 2a: a hill seen from the domain above
  auto hm = chain_fan({-2, 0}, {-0.5, 0.5}, {0.5, 0.5}, {2, 0});
  EXPECT_LT(boundary_turn_angle(hm, VertexHandle(1)), 0.0);
  const auto p = plan_collapse(hm, edge(hm, 1, 2), {});
  ASSERT_TRUE(p.valid()) << p.reason;
  EXPECT_EQ(p.positioning, CollapsePositioning::BoundaryMidpoint);
  EXPECT_DOUBLE_EQ(p.position.x, 0.0);
  EXPECT_DOUBLE_EQ(p.position.y, 0.5);
}

TEST(CollapseRules, BothConvexGoesToIntersectionOfNeighbourLines) { // Figure 2b: a valley
  auto hm = chain_fan({-2, 1}, {-0.5, 0}, {0.5, 0}, {2, 1});
  EXPECT_GT(boundary_turn_angle(hm, VertexHandle(1)), 0.0);
  const auto p = plan_collapse(hm, edge(hm, 1, 2), {});
  ASSERT_TRUE(p.valid()) << p.reason;
  EXPECT_EQ(p.positioning, CollapsePositioning::BoundaryIntersection);
  // Line a→b: y = −(2/3)(x + 0.5); at x = 0 it meets its mirror image c→d.
  EXPECT_NEAR(p.position.x, 0.0, 1e-12);
  EXPECT_NEAR(p.position.y, -1.0 / 3.0, 1e-12);
  // The covering property: b and c lie on the new boundary a–x–d.
  const auto q = apply_collapse(hm, p);
  EXPECT_TRUE(hm.mesh.is_boundary(q));
  EXPECT_NEAR(orient2d({-2, 1}, p.position, {-0.5, 0}), 0.0, 1e-12);
}

TEST(CollapseRules, ConvexAndConcaveKeepsTheConvexVertex) { // Figure 2c
  auto hm = chain_fan({-2, 1}, {-0.5, 0}, {0.5, 0}, {2, -0.5});
  EXPECT_GT(boundary_turn_angle(hm, VertexHandle(1)), 0.0);
  EXPECT_LT(boundary_turn_angle(hm, VertexHandle(2)), 0.0);
  const auto p = plan_collapse(hm, edge(hm, 1, 2), {});
  ASSERT_TRUE(p.valid()) << p.reason;
  EXPECT_EQ(p.positioning, CollapsePositioning::BoundaryConvexVertex);
  EXPECT_EQ(survivor(hm, p), 1);
  EXPECT_EQ(p.position, (Vec2{-0.5, 0}));
  // Mirrored: the convex vertex is c.
  auto hm2 = chain_fan({-2, -0.5}, {-0.5, 0}, {0.5, 0}, {2, 1});
  const auto p2 = plan_collapse(hm2, edge(hm2, 1, 2), {});
  ASSERT_TRUE(p2.valid()) << p2.reason;
  EXPECT_EQ(survivor(hm2, p2), 2);
  EXPECT_EQ(p2.position, (Vec2{0.5, 0}));
}

TEST(CollapseRules, ParallelNeighbourEdgesAreInvalid) {
  // A U-turn: both corners turn 90°, the lines a–b and c–d are parallel.
  auto hm = chain_fan({-0.5, 2}, {-0.5, 0}, {0.5, 0}, {0.5, 2}, {0.0, 3.0});
  const auto p = plan_collapse(hm, edge(hm, 1, 2), {});
  EXPECT_FALSE(p.valid());
  EXPECT_STREQ(p.reason, "turn angles too large");
  CollapseRules loose;
  loose.max_turn_sum_deg = 190.0;
  const auto p2 = plan_collapse(hm, edge(hm, 1, 2), loose);
  EXPECT_FALSE(p2.valid());
  EXPECT_STREQ(p2.reason, "boundary edges parallel");
}

TEST(CollapseRules, QualityThresholdRejectsSlivers) {
  // Flat valley: the intersection is far below and the fan triangles degenerate.
  auto hm = chain_fan({-2, 0.1}, {-0.5, 0}, {0.5, 0}, {2, 0.1}, {0.0, 0.4});
  CollapseRules strict;
  strict.min_mean_ratio = 0.9;
  const auto p = plan_collapse(hm, edge(hm, 1, 2), strict);
  EXPECT_FALSE(p.valid());
  EXPECT_STREQ(p.reason, "mean ratio below threshold");
}

TEST(CollapseRules, FeatureStaysAndTwoFeaturesNeverMerge) {
  auto hill = chain_fan({-2, 0}, {-0.5, 0.5}, {0.5, 0.5}, {2, 0});
  set_kind(hill, 0, 1, BoundaryKind::OpenSea); // b = 1 is where open sea meets land
  EXPECT_TRUE(is_feature_vertex(hill, VertexHandle(1)));
  EXPECT_FALSE(is_feature_vertex(hill, VertexHandle(2)));
  const auto p = plan_collapse(hill, edge(hill, 1, 2), {});
  ASSERT_TRUE(p.valid()) << p.reason;
  EXPECT_EQ(p.positioning, CollapsePositioning::Feature);
  EXPECT_EQ(survivor(hill, p), 1);
  EXPECT_EQ(p.position, (Vec2{-0.5, 0.5}));
  const VertexHandle s = apply_collapse(hill, p);
  EXPECT_EQ(hill.point(s), (Vec2{-0.5, 0.5}));
  EXPECT_TRUE(is_feature_vertex(hill, s)); // the kinds on either side survive
  EXPECT_EQ(hill.mesh.property(hill.kind, edge(hill, 0, 1)), BoundaryKind::OpenSea);
  EXPECT_EQ(hill.mesh.property(hill.kind, edge(hill, 1, 3)), BoundaryKind::Land);

  // Feature next to a convex vertex: moving the convex vertex would uncover the domain.
  auto valley = chain_fan({-2, 1}, {-0.5, 0}, {0.5, 0}, {2, 1});
  set_kind(valley, 0, 1, BoundaryKind::OpenSea);
  EXPECT_STREQ(plan_collapse(valley, edge(valley, 1, 2), {}).reason, "feature next to a convex vertex");

  auto two = chain_fan({-2, 0}, {-0.5, 0.5}, {0.5, 0.5}, {2, 0});
  set_kind(two, 0, 1, BoundaryKind::OpenSea);
  set_kind(two, 2, 3, BoundaryKind::OpenSea);
  EXPECT_STREQ(plan_collapse(two, edge(two, 1, 2), {}).reason, "two features");

  // Land ↔ Island is no feature (both are walls).
  auto walls = chain_fan({-2, 0}, {-0.5, 0.5}, {0.5, 0.5}, {2, 0});
  set_kind(walls, 0, 1, BoundaryKind::Island);
  EXPECT_FALSE(is_feature_vertex(walls, VertexHandle(1)));
  // A custom position may not move a feature.
  const auto h = hill.mesh.find_halfedge(VertexHandle(3), s);
  ASSERT_TRUE(h.is_valid());
  EXPECT_STREQ(collapse_violation(hill, h, {0.0, 0.0}, {}), "feature would move");
}

TEST(CollapseRules, InteriorCases) {
  const auto om = test::grid_mesh(4, 4); // node (i, j) = j·5 + i, spacing 1
  auto hm = to_halfedge(om);
  auto id = [](int i, int j) { return j * 5 + i; };
  // interior–interior: midpoint
  const auto p = plan_collapse(hm, edge(hm, id(1, 1), id(2, 1)), {});
  ASSERT_TRUE(p.valid()) << p.reason;
  EXPECT_EQ(p.positioning, CollapsePositioning::InteriorMidpoint);
  EXPECT_EQ(p.position, (Vec2{1.5, 1.0}));
  // interior–boundary: the boundary vertex survives in place
  const auto q = plan_collapse(hm, edge(hm, id(1, 1), id(1, 0)), {});
  ASSERT_TRUE(q.valid()) << q.reason;
  EXPECT_EQ(q.positioning, CollapsePositioning::TowardsBoundary);
  EXPECT_EQ(survivor(hm, q), id(1, 0));
  EXPECT_EQ(q.position, (Vec2{1.0, 0.0}));
  // Canal: in a strip one cell wide every interior edge joins the two sides; collapsing one would cut the mesh.
  auto strip = to_halfedge(test::grid_mesh(3, 1));
  const auto c = plan_collapse(strip, edge(strip, 0, 5), {}); // (0,0)–(1,1) diagonal
  EXPECT_FALSE(c.valid());
  EXPECT_STREQ(c.reason, "interior edge joins two boundary vertices");
  // Executing the interior collapse keeps a valid mesh with two faces less.
  const std::size_t before = hm.mesh.n_faces();
  apply_collapse(hm, p);
  hm.mesh.garbage_collection();
  EXPECT_EQ(hm.mesh.n_faces(), before - 2);
}

TEST(CollapseRules, ThreeEdgeLoopIsKept) {
  OceanMesh om;
  om.xy = {{0, 0}, {1, 0}, {0.5, 0.8}};
  om.depth = {1, 1, 1};
  om.triangles = {{0, 1, 2}};
  auto hm = to_halfedge(om);
  EXPECT_STREQ(plan_collapse(hm, edge(hm, 0, 1), {}).reason, "boundary loop has three edges");
}

TEST(CollapseRules, LinkConditionAgreesWithOpenMesh) {
  // Every halfedge of a grid with a hole and of a strip (all vertices on the boundary), before and after a few
  // collapses that create valence-3 vertices.
  for (auto om : {test::grid_mesh(6, 6, 1.0, true), test::grid_mesh(5, 1)}) {
    auto hm = to_halfedge(om);
    for (int round = 0; round < 4; ++round) {
      std::size_t tested = 0;
      for (auto h : hm.mesh.halfedges()) {
        if (hm.mesh.status(h).deleted()) continue;
        EXPECT_EQ(link_condition_ok(hm, h), hm.mesh.is_collapse_ok(h)) << h.idx();
        ++tested;
      }
      EXPECT_GT(tested, 0u);
      // Collapse the first interior edge that both tests allow, to vary the configurations.
      for (auto e : hm.mesh.edges()) {
        if (hm.mesh.status(e).deleted()) continue;
        const auto p = plan_collapse(hm, e, {});
        if (p.valid()) {
          apply_collapse(hm, p);
          break;
        }
      }
    }
  }
}

} // namespace
} // namespace bsgen
