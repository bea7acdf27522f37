// Signed distance to the coastline (fields/signed_distance.hpp) and point location in the input triangulation
// (fields/triangle_locator.hpp): hand values on a square with a square island, brute force and triangle location on
// the archipelago, orientation independence, determinism (the shared real meshes: e2e_blocks_test.cpp).
#include <algorithm>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "bsgen/examples/example_domains.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/geometry/segment_distance.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/mesh/mesh_projection.hpp"
#include "signed_distance_checks.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

using test::check_against_mesh;

// Hand values on the water square [0, 9]² with the island [3, 6]² (the same domain two ways).
void check_square_with_island(const Coastline& c) {
  const double r2 = std::sqrt(2.0);
  EXPECT_DOUBLE_EQ(signed_distance(c, {1, 1}), -1.0);      // water
  EXPECT_DOUBLE_EQ(signed_distance(c, {1.5, 4.5}), -1.5);  // water, nearest: x = 0 and x = 3 tie
  EXPECT_DOUBLE_EQ(signed_distance(c, {4.5, 4.5}), 1.5);   // inside the island
  EXPECT_DOUBLE_EQ(signed_distance(c, {4.5, 3.25}), 0.25); // inside the island near its south side
  EXPECT_DOUBLE_EQ(signed_distance(c, {-2, 4}), 2.0);      // outside
  EXPECT_DOUBLE_EQ(signed_distance(c, {-3, -4}), 5.0);     // outside, nearest is the corner
  EXPECT_DOUBLE_EQ(signed_distance(c, {12, 13}), 5.0);
  // On the contour: edges, vertices, island edges and corners.
  for (Vec2 p : {Vec2{4.5, 0}, Vec2{0, 0}, Vec2{9, 9}, Vec2{9, 2.25}, Vec2{3, 4}, Vec2{3, 3}, Vec2{6, 6}, Vec2{5, 6}}) {
    EXPECT_EQ(signed_distance(c, p), 0.0) << p.x << "," << p.y;
    EXPECT_EQ(domain_side(c, p), DomainSide::OnContour);
    EXPECT_TRUE(inside_domain(c, p));
  }
  // Reflex corners of the water (the island's corners): water outside the island corner, land inside.
  EXPECT_NEAR(signed_distance(c, {2.9, 2.9}), -0.1 * r2, 1e-15);
  EXPECT_NEAR(signed_distance(c, {6.1, 2.8}), -std::hypot(0.1, 0.2), 1e-15);
  EXPECT_NEAR(signed_distance(c, {2.95, 3.5}), -0.05, 1e-15);
  EXPECT_NEAR(signed_distance(c, {3.1, 3.1}), 0.1, 1e-15);
  EXPECT_NEAR(signed_distance(c, {5.99, 5.9}), 0.01, 1e-15);
  // Convex corners of the water (the outer square's corners).
  EXPECT_NEAR(signed_distance(c, {0.1, 0.1}), -0.1, 1e-15);
  EXPECT_NEAR(signed_distance(c, {-0.1, -0.1}), 0.1 * r2, 1e-15);
  EXPECT_NEAR(signed_distance(c, {-0.1, 0.05}), 0.1, 1e-15);
  EXPECT_NEAR(signed_distance(c, {8.9, 9.2}), 0.2, 1e-15);
  // 9 ± 1e-9 is not representable: compare with the represented offset.
  const double up = (9.0 + 1e-9) - 9.0, down = 9.0 - (9.0 - 1e-9);
  EXPECT_DOUBLE_EQ(signed_distance(c, {9.0 + 1e-9, 9.0 + 1e-9}), up * r2);
  EXPECT_DOUBLE_EQ(signed_distance(c, {9.0 - 1e-9, 9.0 - 1e-9}), -down);
  // Tiny offsets from an edge keep their sign.
  EXPECT_LT(signed_distance(c, {4.5, 1e-12}), 0.0);
  EXPECT_GT(signed_distance(c, {4.5, -1e-12}), 0.0);
  EXPECT_GT(signed_distance(c, {4.5, 3.0 + 1e-12}), 0.0);
  EXPECT_LT(signed_distance(c, {4.5, 3.0 - 1e-12}), 0.0);
  // Far away, also far outside the grid.
  EXPECT_DOUBLE_EQ(signed_distance(c, {1e7, 4.5}), 1e7 - 9.0);
  EXPECT_DOUBLE_EQ(signed_distance(c, {-3e12, -4e12}), 5e12);
  EXPECT_FALSE(inside_domain(c, {1e7, 4.5}));
  EXPECT_EQ(domain_side(c, {1, 1}), DomainSide::Inside);
  EXPECT_EQ(domain_side(c, {4, 4}), DomainSide::Outside);
}

TEST(SignedDistance, SquareWithIslandFromLoops) {
  check_square_with_island(
      Coastline::from_loops({{test::rectangle(0, 0, 9, 9), {}}, {test::rectangle(3, 3, 6, 6), {}}}));
}

TEST(SignedDistance, SquareWithIslandFromMesh) {
  check_square_with_island(build_coastline(test::grid_mesh(9, 9, 1.0, true)));
}

TEST(SignedDistance, ClockwiseInputDoesNotFlipTheSign) {
  // Loops in the "wrong" orientation, and a mesh with clockwise triangles.
  auto outer = test::rectangle(0, 0, 9, 9);
  std::reverse(outer.begin(), outer.end());
  auto island = test::rectangle(3, 3, 6, 6);
  std::reverse(island.begin(), island.end());
  check_square_with_island(Coastline::from_loops({{island, {}}, {outer, {}}}));
  OceanMesh mesh = test::grid_mesh(9, 9, 1.0, true);
  for (auto& t : mesh.triangles)
    std::swap(t[1], t[2]);
  check_square_with_island(build_coastline(mesh));
}

TEST(SignedDistance, SharpVerticesAndNarrowGaps) {
  // A land needle (a notch of the outer loop, 1e-3 wide at the top, a sharp tip at y = 1) and two islands separated
  // by a 1e-6 wide water gap: where pseudo-normal signs fail. The sign must follow the polygons exactly.
  const Coastline c =
      Coastline::from_loops({{{{0, 0}, {10, 0}, {10, 10}, {5.001, 10}, {5.0005, 1}, {5.0, 10}, {0, 10}}, {}},
                             {test::rectangle(1, 2, 2, 3), {}},
                             {test::rectangle(2 + 1e-6, 2, 3, 3), {}}});
  EXPECT_LT(signed_distance(c, {5.0005, 0.999}), 0.0); // below the tip: water
  EXPECT_GT(signed_distance(c, {5.0005, 5.0}), 0.0);   // in the needle: land
  EXPECT_GT(signed_distance(c, {5.0005, 1.0 + 1e-6}), 0.0);
  EXPECT_LT(signed_distance(c, {5.0005 + 1e-3, 5.0}), 0.0);
  EXPECT_LT(signed_distance(c, {5.0005 - 1e-3, 5.0}), 0.0);
  EXPECT_EQ(signed_distance(c, {5.0005, 1.0}), 0.0);
  // Same y as vertices (tip, island corners): the crossing rule must count them right.
  EXPECT_LT(signed_distance(c, {0.5, 1.0}), 0.0);
  EXPECT_LT(signed_distance(c, {8.0, 1.0}), 0.0);
  EXPECT_LT(signed_distance(c, {0.5, 2.0}), 0.0);
  EXPECT_LT(signed_distance(c, {4.0, 3.0}), 0.0);
  EXPECT_LT(signed_distance(c, {2.0, 10.0 - 1e-9}), 0.0);
  EXPECT_GT(signed_distance(c, {2.0, 10.0 + 1e-9}), 0.0);
  // The gap between the islands.
  EXPECT_NEAR(signed_distance(c, {2 + 5e-7, 2.5}), -5e-7, 1e-15);
  EXPECT_GT(signed_distance(c, {2 - 1e-7, 2.5}), 0.0);
  EXPECT_GT(signed_distance(c, {2 + 1.1e-6, 2.5}), 0.0);
  EXPECT_EQ(signed_distance(c, {2, 2.5}), 0.0);
  EXPECT_EQ(signed_distance(c, {2 + 1e-6, 2}), 0.0);
}

TEST(SignedDistance, ArchipelagoMatchesBruteForceAndTriangleLocation) {
  check_against_mesh(make_example({"archipelago", 0.0, 1}), 20000, 3);
  check_against_mesh(make_example({"archipelago", 0.0, 5}), 5000, 4);
}

TEST(SignedDistance, BatchIsDeterministicAcrossThreadCounts) {
  const Coastline c = build_coastline(make_example({"archipelago", 0.0, 1}));
  const auto pts = test::random_points(c.bbox(), 20000, 9, 0.1);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = signed_distance(c, std::span<const Vec2>(pts));
  omp_set_num_threads(std::max(2, saved));
  const auto two = signed_distance(c, std::span<const Vec2>(pts));
  omp_set_num_threads(saved);
  EXPECT_EQ(one, two);
}

TEST(SignedDistance, SignedNearestGivesTheProjection) {
  const Coastline c = Coastline::from_loops({{test::rectangle(0, 0, 9, 9), {}}, {test::rectangle(3, 3, 6, 6), {}}});
  const auto r = signed_nearest(c, {4.5, 2.5});
  EXPECT_DOUBLE_EQ(r.sdf, -0.5);
  EXPECT_EQ(r.hit.point, (Vec2{4.5, 3.0}));
  EXPECT_EQ(r.hit.kind, BoundaryKind::Island);
  const Coastline empty;
  EXPECT_TRUE(std::isinf(signed_distance(empty, {0, 0})));
  EXPECT_FALSE(inside_domain(empty, {0, 0}));
}

TEST(TriangleLocator, LocatesCentroidsVerticesAndOutsidePoints) {
  const OceanMesh mesh = make_example({"archipelago", 0.0, 1});
  const TriangleLocator loc(mesh);
  EXPECT_EQ(loc.num_triangles(), mesh.num_triangles());
  std::vector<int> smallest(mesh.num_nodes(), INT32_MAX);
  for (int t = 0; t < static_cast<int>(mesh.num_triangles()); ++t) {
    const auto& tr = mesh.triangles[t];
    const Vec2 g = (mesh.xy[tr[0]] + mesh.xy[tr[1]] + mesh.xy[tr[2]]) / 3.0;
    ASSERT_EQ(loc.locate(g), t);
    for (int v : tr)
      smallest[v] = std::min(smallest[v], t);
  }
  for (std::size_t v = 0; v < mesh.num_nodes(); ++v)
    ASSERT_EQ(loc.locate(mesh.xy[v]), smallest[v]) << v; // closed test, smallest index
  EXPECT_EQ(loc.locate({-1e9, 0}), -1);
  EXPECT_EQ(loc.locate({NAN, 0}), -1);
}

// locate_if over a subset (every third triangle) finds what a locator of that subset alone finds, at the nodes
// (shared by several triangles, so the predicate decides) and at random points.
TEST(TriangleLocator, LocateIfMatchesALocatorOfTheSubset) {
  const OceanMesh mesh = make_example({"archipelago", 0.0, 1});
  const TriangleLocator all(mesh);
  OceanMesh sub;
  sub.xy = mesh.xy;
  sub.depth = mesh.depth;
  std::vector<int> original;
  for (int t = 0; t < static_cast<int>(mesh.num_triangles()); ++t)
    if (t % 3 == 0) {
      sub.triangles.push_back(mesh.triangles[t]);
      original.push_back(t);
    }
  const TriangleLocator part(sub);
  std::vector<Vec2> pts = mesh.xy;
  const BBox box = [&] {
    BBox b;
    for (const Vec2 p : mesh.xy)
      b.add(p);
    return b;
  }();
  const auto extra = test::random_points(box, 5000, 11, 0.1);
  pts.insert(pts.end(), extra.begin(), extra.end());
  int found = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int s = part.locate(pts[i]);
    const int t = all.locate_if(pts[i], [](int u) { return u % 3 == 0; });
    ASSERT_EQ(t, s < 0 ? -1 : original[s]) << i;
    found += t >= 0;
  }
  EXPECT_GT(found, static_cast<int>(mesh.num_nodes()) / 2);
  EXPECT_EQ(all.locate_if({NAN, 0}, [](int) { return true; }), -1);
}

TEST(TriangleLocator, FindsEveryNodeIncludingTheBoundingBoxCorners) {
  // Spacing 0.1: the grid's top and right ends (origin + n·cell) round differently from the largest coordinates.
  for (int n : {3, 7, 10}) {
    const OceanMesh mesh = test::grid_mesh(n, n + 4, 0.1, false);
    const TriangleLocator loc(mesh);
    for (std::size_t v = 0; v < mesh.num_nodes(); ++v)
      ASSERT_GE(loc.locate(mesh.xy[v]), 0) << n << " node " << v;
  }
}

TEST(TriangleLocator, InterpolatesLinearFieldsExactly) {
  const OceanMesh mesh = test::grid_mesh(9, 9, 1.0, true);
  const TriangleLocator loc(mesh);
  std::vector<double> f(mesh.num_nodes());
  for (std::size_t v = 0; v < f.size(); ++v)
    f[v] = 2.0 * mesh.xy[v].x - 3.0 * mesh.xy[v].y + 1.0;
  for (Vec2 p : {Vec2{0.3, 0.7}, Vec2{8.9, 0.1}, Vec2{2.5, 7.5}, Vec2{0, 0}, Vec2{9, 9}, Vec2{3, 4.5}})
    EXPECT_NEAR(loc.interpolate(f, p, -99.0), 2.0 * p.x - 3.0 * p.y + 1.0, 1e-12) << p.x << "," << p.y;
  EXPECT_EQ(loc.interpolate(f, {4.5, 4.5}, -99.0), -99.0); // in the island
  EXPECT_EQ(loc.locate({4.5, 4.5}), -1);
  const auto b = loc.locate_barycentric({0.25, 0.5});
  ASSERT_GE(b.triangle, 0);
  EXPECT_NEAR(b.bary[0] + b.bary[1] + b.bary[2], 1.0, 1e-15);
  const std::vector<Vec2> pts{{0.3, 0.7}, {4.5, 4.5}, {20, 20}};
  const auto many = loc.locate(std::span<const Vec2>(pts));
  EXPECT_EQ(many, (std::vector<int>{loc.locate(pts[0]), -1, -1}));
}

} // namespace
} // namespace bsgen
