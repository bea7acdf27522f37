#include "bsgen/mesh/topology.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace bsgen;

TEST(Topology, GridWithHoleHasOuterLoopAndIsland) {
  OceanMesh m = test::grid_mesh(6, 6, 2.0, true);
  auto loops = boundary_loops(m);
  ASSERT_EQ(loops.size(), 2u);
  int outer = loops[0].is_island() ? 1 : 0;
  EXPECT_NEAR(loops[outer].signed_area, 144.0, 1e-9);     // 12 m × 12 m, CCW
  EXPECT_NEAR(loops[1 - outer].signed_area, -16.0, 1e-9); // the 2×2-cell hole of 4 m × 4 m, CW
  EXPECT_EQ(loops[outer].nodes.size(), 24u);
  EXPECT_EQ(loops[1 - outer].nodes.size(), 8u);
  EXPECT_TRUE(loops[1 - outer].is_island());
}

TEST(Topology, ComponentsCountsDisjointPieces) {
  OceanMesh a = test::grid_mesh(2, 2);
  Components c1 = connected_components(a);
  EXPECT_EQ(c1.count, 1);
  // Add a disjoint copy shifted far away.
  const int off = static_cast<int>(a.xy.size());
  OceanMesh b = a;
  for (auto p : a.xy)
    b.xy.push_back({p.x + 100, p.y});
  for (auto d : a.depth)
    b.depth.push_back(d);
  for (auto t : a.triangles)
    b.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  Components c2 = connected_components(b);
  EXPECT_EQ(c2.count, 2);
  EXPECT_EQ(c2.of_triangle.front(), 0);
  EXPECT_EQ(c2.of_triangle.back(), 1);
  EXPECT_EQ(boundary_loops(b).size(), 2u);
}

TEST(Topology, BoundaryEdgesDefaultKindsAndSegmentOverride) {
  OceanMesh m = test::grid_mesh(6, 6, 1.0, true);
  auto edges = boundary_edges(m);
  EXPECT_EQ(edges.size(), 32u);
  int island = 0, land = 0;
  for (const auto& e : edges)
    (e.kind == BoundaryKind::Island ? island : land) +=
        (e.kind == BoundaryKind::Island || e.kind == BoundaryKind::Land);
  EXPECT_EQ(island, 8);
  EXPECT_EQ(land, 24);
  // Name the south side (nodes 0..6) open sea.
  m.segments.push_back(test::open_segment({0, 1, 2, 3, 4, 5, 6}));
  int sea = 0;
  for (const auto& e : boundary_edges(m))
    sea += e.kind == BoundaryKind::OpenSea;
  EXPECT_EQ(sea, 6);
  // Derived segments: one open run, one land run, one island loop, in ADCIRC order.
  auto segs = segments_from_edges(m, boundary_edges(m));
  ASSERT_EQ(segs.size(), 3u);
  EXPECT_EQ(segs[0].kind, BoundaryKind::OpenSea);
  EXPECT_EQ(segs[0].nodes.size(), 7u);
  EXPECT_EQ(segs[1].kind, BoundaryKind::Land);
  EXPECT_EQ(segs[1].nodes.size(), 19u);
  EXPECT_EQ(segs[2].kind, BoundaryKind::Island);
  EXPECT_TRUE(segs[2].closed);
  EXPECT_EQ(segs[2].nodes.size(), 8u);
}
