#include <cmath>

#include <gtest/gtest.h>

#include "bsgen/core/error.hpp"
#include "bsgen/mesh/mesh_projection.hpp"
#include "bsgen/metrics/cfl.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

OceanMesh two_triangles() {
  OceanMesh m;
  m.xy = {{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  m.depth = {1, 4, 9, 16};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(CflTest, TwoTrianglesByHand) {
  const auto c = cfl_quotients(two_triangles());
  ASSERT_EQ(c.size(), 2u);
  // Triangle 0: edges 4/√2.5, 3/√6.5, 5/√5 → min 3/√6.5. Triangle 1: 5/√5, 4/√12.5, 3/√8.5 → min 3/√8.5.
  EXPECT_NEAR(c[0], 3 / std::sqrt(6.5), 1e-14);
  EXPECT_NEAR(c[1], 3 / std::sqrt(8.5), 1e-14);
  const CflStats s = cfl_stats(c);
  EXPECT_EQ(s.count, 2u);
  EXPECT_EQ(s.dry, 0u);
  EXPECT_DOUBLE_EQ(s.min, c[1]);
  EXPECT_DOUBLE_EQ(s.max, c[0]);
}

TEST(CflTest, MinAltitudeRule) {
  const auto c = cfl_quotients(two_triangles(), {CflRule::MinAltitude, 0.0});
  // Both triangles: area 6, longest edge 5 → altitude 2.4; mean depths 14/3 and 26/3.
  EXPECT_NEAR(c[0], 2.4 / std::sqrt(14.0 / 3), 1e-14);
  EXPECT_NEAR(c[1], 2.4 / std::sqrt(26.0 / 3), 1e-14);
}

TEST(CflTest, DryElementsAreNaNAndCounted) {
  OceanMesh m = two_triangles();
  m.depth[1] = -0.5; // only in triangle 0
  auto c = cfl_quotients(m);
  EXPECT_TRUE(std::isnan(c[0]));
  EXPECT_NEAR(c[1], 3 / std::sqrt(8.5), 1e-14);
  CflStats s = cfl_stats(c);
  EXPECT_EQ(s.dry, 1u);
  EXPECT_EQ(s.count, 1u);
  m.depth[1] = 0.0; // zero depth is dry too
  EXPECT_TRUE(std::isnan(cfl_quotients(m)[0]));
  // A floor: depth 1 at node 0 (in both) is dry below min_depth 2.
  c = cfl_quotients(two_triangles(), {CflRule::MinEdge, 2.0});
  s = cfl_stats(c);
  EXPECT_EQ(s.dry, 2u);
  EXPECT_EQ(s.count, 0u);
  EXPECT_TRUE(std::isnan(s.min));
}

TEST(CflTest, RejectsGeographicAndBadFloor) {
  OceanMesh m = two_triangles();
  EXPECT_THROW(cfl_quotients(m, {CflRule::MinEdge, -1.0}), OptionError);
  m.crs.kind = CoordinateKind::Geographic;
  EXPECT_THROW(cfl_quotients(m), OptionError);
}

} // namespace
} // namespace bsgen
