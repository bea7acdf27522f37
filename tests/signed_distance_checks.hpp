#pragma once
// The signed distance's checks, shared by its unit tests and its end-to-end tests on the shared meshes.

#include <algorithm>
#include <cmath>
#include <random>
#include <span>

#include <gtest/gtest.h>

#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/geometry/segment_distance.hpp"
#include "test_support.hpp"

namespace bsgen::test {

/// The distance from `p` to the nearest segment of `c`, over all segments.
inline double brute_distance(const Coastline& c, Vec2 p) {
  double best = INFINITY;
  for (const auto& s : c.segments())
    best = std::min(best, segment_distance2(p, s.a, s.b));
  return std::sqrt(best);
}

// Every random point: |sdf| equals brute force, and sdf < 0 exactly when the point is in a triangle of the mesh.
inline void check_against_mesh(const OceanMesh& mesh, int n, unsigned seed) {
  const Coastline c = build_coastline(mesh);
  const TriangleLocator loc(mesh);
  auto pts = test::random_points(c.bbox(), n, seed, 0.1);
  // Boundary vertices (sdf 0) and points very close to the contour on both sides.
  std::mt19937 rng(seed);
  for (std::size_t s = 0; s < c.size(); s += 3) {
    const auto& sg = c.segments()[s];
    pts.push_back(sg.a);
    const Vec2 d = sg.b - sg.a;
    const Vec2 nrm = Vec2{-d.y, d.x} / norm(d);
    const double f = std::uniform_real_distribution<double>(0.05, 0.95)(rng);
    pts.push_back(sg.a + d * f + nrm * (1e-6 * norm(d)));
    pts.push_back(sg.a + d * f - nrm * (1e-6 * norm(d)));
  }
  const auto batch = signed_distance(c, std::span<const Vec2>(pts));
  int inside = 0, outside = 0, on = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double sdf = signed_distance(c, pts[i]);
    ASSERT_EQ(batch[i], sdf) << i;
    const double d = brute_distance(c, pts[i]);
    if (sdf == 0.0) {
      ++on;
      ASSERT_LT(d, 1e-9 * norm(c.bbox().size())) << i;
      ASSERT_GE(loc.locate(pts[i]), 0) << i; // a contour point is in a closed triangle
      continue;
    }
    ASSERT_EQ(std::fabs(sdf), d) << i;
    const bool in_mesh = loc.locate(pts[i]) >= 0;
    ASSERT_EQ(sdf < 0.0, in_mesh) << i << " at " << pts[i].x << "," << pts[i].y << " sdf " << sdf;
    (sdf < 0 ? inside : outside)++;
  }
  EXPECT_GT(inside, n / 20);
  EXPECT_GT(outside, n / 20);
  EXPECT_GT(on, 0);
}

} // namespace bsgen::test
