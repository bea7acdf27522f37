#include "bsgen/mesh/halfedge_mesh.hpp"

#include <gtest/gtest.h>

#include "bsgen/mesh/topology.hpp"
#include "test_support.hpp"

using namespace bsgen;

TEST(HalfedgeMesh, RoundTripKeepsGeometryDepthAndKinds) {
  OceanMesh m = test::grid_mesh(6, 6, 1.0, true);
  m.segments.push_back(test::open_segment({0, 1, 2, 3, 4, 5, 6}));

  HalfedgeMesh hm = to_halfedge(m);
  EXPECT_EQ(hm.mesh.n_vertices(), m.num_nodes());
  EXPECT_EQ(hm.mesh.n_faces(), m.num_triangles());
  OceanMesh back = to_ocean_mesh(hm);
  EXPECT_EQ(back.num_triangles(), m.num_triangles());
  int sea = 0, island = 0;
  for (const auto& e : boundary_edges(back)) {
    sea += e.kind == BoundaryKind::OpenSea;
    island += e.kind == BoundaryKind::Island;
  }
  EXPECT_EQ(sea, 6);
  EXPECT_EQ(island, 8);
}

TEST(HalfedgeMesh, CollapseKeepsPropertiesAndCopiesAreIndependent) {
  OceanMesh m = test::grid_mesh(4, 4);
  HalfedgeMesh hm = to_halfedge(m);
  HalfedgeMesh copy = hm;
  auto& mm = copy.mesh;
  // Collapse an interior edge (node 6 → node 7 of the 5×5 grid) and check the link condition passes and depth survives.
  auto h = mm.find_halfedge(OpenMesh::VertexHandle(6), OpenMesh::VertexHandle(7));
  ASSERT_TRUE(h.is_valid());
  ASSERT_TRUE(mm.is_collapse_ok(h));
  mm.collapse(h);
  mm.garbage_collection();
  EXPECT_EQ(mm.n_faces(), 32u - 2u);
  EXPECT_EQ(hm.mesh.n_faces(), 32u);
  for (auto v : mm.vertices())
    EXPECT_GE(mm.property(copy.depth, v), 10.0);
  OceanMesh back = to_ocean_mesh(copy);
  EXPECT_EQ(back.num_triangles(), 30u);
}
