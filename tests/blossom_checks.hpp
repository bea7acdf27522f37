#pragma once
// Blossom-Quad's checks, shared by its unit tests and its end-to-end tests on the shared meshes.

#include <cmath>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "bsgen/mesh/topology.hpp"
#include "bsgen/quad/blossom_quad.hpp"

namespace bsgen::test {

/// The summed (signed) area of the triangles of `m`.
inline double triangle_area_sum(const OceanMesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += 0.5 * orient2d(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]]);
  return a;
}

/// Every property the quad conversion promises, against the triangle mesh it came from.
inline void expect_valid_conversion(const OceanMesh& tri, const QuadMesh& q) {
  ASSERT_EQ(q.quads.size() * 2, tri.triangles.size());
  EXPECT_EQ(check_quad_mesh(q), "");
  double area = 0.0;
  for (std::size_t i = 0; i < q.quads.size(); ++i) {
    const auto c = q.corners(i);
    EXPECT_TRUE(is_simple_ccw_quad(c)) << "quad " << i;
    area += quad_area(q, i);
  }
  const double ta = triangle_area_sum(tri);
  EXPECT_NEAR(area, ta, 1e-9 * std::abs(ta));
  EXPECT_TRUE(non_manifold_nodes(q).empty());
  // The boundary edges and their kinds are those of the triangle mesh.
  std::set<std::tuple<int, int, int>> want, got;
  for (const auto& e : boundary_edges(tri))
    want.insert({e.a, e.b, static_cast<int>(e.kind)});
  for (const auto& e : q.boundary)
    got.insert({e.a, e.b, static_cast<int>(e.kind)});
  EXPECT_EQ(got, want);
  EXPECT_EQ(q.xy.size(), tri.xy.size());
}

} // namespace bsgen::test
