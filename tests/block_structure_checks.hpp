#pragma once
// The block-structure stage's checks, shared by its unit tests and its end-to-end tests on the shared meshes.

#include <string>

#include <gtest/gtest.h>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/metrics/quad_quality.hpp"
#include "bsgen/pipeline/block_structure.hpp"

namespace bsgen::test {

/// The properties every result must have.
inline void expect_valid_blocks(const OceanMesh& input, const BlockStructure& bs, int blocks, const std::string& what) {
  SCOPED_TRACE(what);
  const QuadMesh& q = bs.quads;
  ASSERT_EQ(q.num_quads(), static_cast<std::size_t>(blocks));
  EXPECT_EQ(check_quad_mesh(q), "");
  EXPECT_TRUE(non_manifold_nodes(q).empty());
  for (std::size_t f = 0; f < q.num_quads(); ++f) {
    const auto& v = q.quads[f];
    const std::array<Vec2, 4> p{q.xy[v[0]], q.xy[v[1]], q.xy[v[2]], q.xy[v[3]]};
    ASSERT_TRUE(is_simple_ccw_quad(p)) << "quad " << f;
    ASSERT_GE(valid_diagonal(p), 0) << "quad " << f;
  }
  // The quads tile exactly the remeshed triangles.
  double quad_area_sum = 0.0, tri_area = 0.0;
  for (std::size_t f = 0; f < q.num_quads(); ++f)
    quad_area_sum += quad_area(q, f);
  for (const auto& t : bs.remeshed.triangles)
    tri_area += 0.5 * orient2d(bs.remeshed.xy[t[0]], bs.remeshed.xy[t[1]], bs.remeshed.xy[t[2]]);
  EXPECT_NEAR(quad_area_sum, tri_area, 1e-9 * tri_area);
  EXPECT_EQ(bs.remeshed.num_triangles(), static_cast<std::size_t>(2 * blocks));
  // No stage leaves a non-manifold vertex or an inverted triangle.
  for (const OceanMesh* m : {&bs.simplified, &bs.remeshed}) {
    for (const auto& t : m->triangles)
      ASSERT_GT(orient2d(m->xy[t[0]], m->xy[t[1]], m->xy[t[2]]), 0.0);
    std::vector<int> starts(m->num_nodes(), 0);
    for (const auto& e : boundary_edges(*m))
      ++starts[e.a];
    for (int c : starts)
      ASSERT_LE(c, 1); // a pinch vertex would start two boundary edges
  }
  // Open-sea boundary survives when the input has one.
  bool input_open = false, quad_open = false;
  for (const auto& e : boundary_edges(input))
    input_open |= e.kind == BoundaryKind::OpenSea;
  for (const auto& e : q.boundary)
    quad_open |= e.kind == BoundaryKind::OpenSea;
  EXPECT_EQ(input_open, quad_open);
  // Strict convexity is the rule (the paper tolerates a few, Fig. 1c).
  EXPECT_LE(bs.blossom.quality.nonconvex, q.num_quads() / 10 + 1);
}

/// §3.1: the simplified mesh covers the input domain — every input node is inside it or within a small fraction of
/// the nearest coarse boundary edge's length of its boundary (nearly straight boundary vertices, with turn angles
/// below the 3° convexity threshold, are collapsed to the midpoint and may cut off a thin sliver). The exception are
/// the dead-end channels closed before simplifying: only nodes of their triangles (3 per triangle at most) may lie
/// farther out.
inline void expect_covers(const OceanMesh& input, const BlockStructure& bs) {
  const TriangleLocator loc(bs.simplified);
  const Coastline coast = build_coastline(bs.simplified);
  std::size_t outside = 0, far_out = 0;
  for (Vec2 p : input.xy) {
    if (loc.locate(p) >= 0) continue;
    ++outside;
    const NearestHit hit = coast.nearest(p);
    const CoastSegment& seg = coast.segments()[hit.segment];
    far_out += hit.distance / distance(seg.a, seg.b) >= 0.03;
  }
  EXPECT_LE(far_out, 3 * bs.simplify.channel_triangles) << outside << " input nodes outside the simplified mesh, "
                                                        << bs.simplify.channel_triangles << " channel triangles closed";
}

/// The block structure of `metric` with `blocks` blocks and default options.
inline BlockStructure run(const OceanMesh& metric, int blocks) {
  Options opt;
  opt.blocks = blocks;
  return build_block_structure(metric, opt);
}

} // namespace bsgen::test
