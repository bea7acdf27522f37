// The contour (fields/coastline.hpp): loops and orientation, exact nearest/within against brute force, kind_at.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "bsgen/core/error.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/geometry/segment_distance.hpp"
#include "bsgen/io/fort14.hpp"
#include "mesh_checks.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

using test::expect_water_on_left;

// The (distance², id) minimum over all segments, computed the slow way.
std::pair<double, int> brute_nearest(const Coastline& c, Vec2 p) {
  double best = INFINITY;
  int id = -1;
  for (int s = 0; s < static_cast<int>(c.size()); ++s) {
    const double d2 = segment_distance2(p, c.segments()[s].a, c.segments()[s].b);
    if (d2 < best) {
      best = d2;
      id = s;
    }
  }
  return {best, id};
}

TEST(Coastline, FromLoopsNormalisesOrientation) {
  // Outer square given clockwise, island given counter-clockwise: both wrong, both fixed.
  auto outer = test::rectangle(0, 0, 9, 9);
  std::reverse(outer.begin(), outer.end());
  const Coastline c = Coastline::from_loops({{outer, {}}, {test::rectangle(3, 3, 6, 6), {}}});
  ASSERT_EQ(c.loops().size(), 2u);
  ASSERT_EQ(c.size(), 8u);
  EXPECT_DOUBLE_EQ(c.loops()[0].signed_area, 81.0);
  EXPECT_DOUBLE_EQ(c.loops()[1].signed_area, -9.0);
  EXPECT_FALSE(c.loops()[0].is_island());
  EXPECT_TRUE(c.loops()[1].is_island());
  for (int s = 0; s < 8; ++s) {
    const auto& sg = c.segments()[s];
    EXPECT_EQ(c.segments()[sg.next].a, sg.b);
    EXPECT_EQ(c.segments()[sg.prev].b, sg.a);
    EXPECT_EQ(c.segments()[sg.next].prev, s);
    EXPECT_EQ(sg.kind, sg.loop == 0 ? BoundaryKind::Land : BoundaryKind::Island);
  }
  EXPECT_EQ(c.bbox().lo, (Vec2{0, 0}));
  EXPECT_EQ(c.bbox().hi, (Vec2{9, 9}));
}

TEST(Coastline, FromLoopsKeepsKindsWhenReversing) {
  // Clockwise square (0,0) → (0,9) → (9,9) → (9,0): edge 2 is the right side x = 9, OpenSea.
  PolylineLoop loop{{{0, 0}, {0, 9}, {9, 9}, {9, 0}},
                    {BoundaryKind::Land, BoundaryKind::Land, BoundaryKind::OpenSea, BoundaryKind::Land}};
  const Coastline c = Coastline::from_loops({loop});
  int open = 0;
  for (const auto& s : c.segments())
    if (s.kind == BoundaryKind::OpenSea) {
      ++open;
      EXPECT_EQ(s.a, (Vec2{9, 0})); // now counter-clockwise: upward along x = 9
      EXPECT_EQ(s.b, (Vec2{9, 9}));
    }
  EXPECT_EQ(open, 1);
  EXPECT_EQ(c.kind_at({9.5, 4}), BoundaryKind::OpenSea);
  EXPECT_EQ(c.kind_at({-0.5, 4}), BoundaryKind::Land);
}

TEST(Coastline, FromLoopsRejectsBadInput) {
  EXPECT_THROW(Coastline::from_loops({{{{0, 0}, {1, 0}}, {}}}), OptionError);
  EXPECT_THROW(Coastline::from_loops({{test::rectangle(0, 0, 1, 1), {BoundaryKind::Land}}}), OptionError);
  EXPECT_THROW(Coastline::from_loops({{{{0, 0}, {1, 0}, {NAN, 1}}, {}}}), OptionError);
}

TEST(Coastline, EmptyCoastline) {
  const Coastline c;
  EXPECT_TRUE(c.empty());
  const auto h = c.nearest({1, 2});
  EXPECT_EQ(h.segment, -1);
  EXPECT_TRUE(std::isinf(h.distance));
  EXPECT_EQ(c.kind_at({1, 2}), BoundaryKind::Interior);
  EXPECT_TRUE(c.within({1, 2}, 10).empty());
}

TEST(Coastline, BuildFromGridMeshWithIsland) {
  const OceanMesh mesh = test::grid_mesh(9, 9, 1.0, true);
  const Coastline c = build_coastline(mesh);
  ASSERT_EQ(c.loops().size(), 2u);
  ASSERT_EQ(c.size(), 36u + 12u);
  int islands = 0;
  for (const auto& l : c.loops()) {
    islands += l.is_island();
    EXPECT_DOUBLE_EQ(std::fabs(l.signed_area), l.is_island() ? 9.0 : 81.0);
    for (int k = l.first; k < l.first + l.count; ++k) {
      const auto& s = c.segments()[k];
      EXPECT_EQ(s.kind, l.is_island() ? BoundaryKind::Island : BoundaryKind::Land);
      EXPECT_EQ(mesh.xy[s.node_a], s.a);
      EXPECT_EQ(mesh.xy[s.node_b], s.b);
      EXPECT_EQ(c.segments()[s.next].node_a, s.node_b);
    }
  }
  EXPECT_EQ(islands, 1);
  expect_water_on_left(c, mesh, 1e-3);
}

TEST(Coastline, ClockwiseTrianglesAreReoriented) {
  OceanMesh mesh = test::grid_mesh(9, 9, 1.0, true);
  for (auto& t : mesh.triangles)
    std::swap(t[1], t[2]);
  const Coastline c = build_coastline(mesh);
  ASSERT_EQ(c.loops().size(), 2u);
  int islands = 0;
  for (const auto& l : c.loops())
    islands += l.is_island();
  EXPECT_EQ(islands, 1);
  for (const auto& s : c.segments())
    EXPECT_EQ(s.kind, c.loops()[s.loop].is_island() ? BoundaryKind::Island : BoundaryKind::Land);
  expect_water_on_left(c, mesh, 1e-3);
}

TEST(Coastline, NearestOnHandPicked) {
  const Coastline c = Coastline::from_loops({{test::rectangle(0, 0, 9, 9), {}}, {test::rectangle(3, 3, 6, 6), {}}});
  auto h = c.nearest({1, 2});
  EXPECT_DOUBLE_EQ(h.distance, 1.0);
  EXPECT_EQ(h.point, (Vec2{0, 2}));
  h = c.nearest({4.5, 4});
  EXPECT_DOUBLE_EQ(h.distance, 1.0);
  EXPECT_DOUBLE_EQ(h.point.y, 3.0);
  EXPECT_EQ(h.kind, BoundaryKind::Island);
  h = c.nearest({-3, -4});
  EXPECT_DOUBLE_EQ(h.distance, 5.0);
  EXPECT_EQ(h.point, (Vec2{0, 0}));
  h = c.nearest({1e9, 9});
  EXPECT_DOUBLE_EQ(h.distance, 1e9 - 9);
  // From (2, 4): the island's west side at 1, its south side (corner (3, 3)) at √2, the outer west side at 2.
  const auto w = c.within({2, 4}, 1.5);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_DOUBLE_EQ(w[0].distance, 1.0);
  EXPECT_EQ(w[0].point, (Vec2{3, 4}));
  EXPECT_DOUBLE_EQ(w[1].distance, std::sqrt(2.0));
  EXPECT_EQ(w[1].point, (Vec2{3, 3}));
  EXPECT_EQ(c.within({2, 4}, 2.0).size(), 3u);
  EXPECT_EQ(c.within({2, 4}, 0.99).size(), 0u);
}

TEST(Coastline, NearestEqualsBruteForceOnArchipelago) {
  const OceanMesh mesh = make_example({"archipelago", 0.0, 1});
  const Coastline c = build_coastline(mesh);
  EXPECT_EQ(c.loops().size(), 8u); // mainland + 7 islands
  auto pts = test::random_points(c.bbox(), 3000, 7, 0.2);
  // Points on and next to the contour, and far away.
  for (int s = 0; s < static_cast<int>(c.size()); s += 7) {
    pts.push_back(c.segments()[s].a);
    pts.push_back(midpoint(c.segments()[s].a, c.segments()[s].b) + Vec2{1e-6, -2e-6});
  }
  pts.push_back({-1e8, 3e7});
  pts.push_back({5e6, 5e6});
  const auto batch = c.nearest(std::span<const Vec2>(pts));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto [d2, id] = brute_nearest(c, pts[i]);
    const auto h = c.nearest(pts[i]);
    ASSERT_EQ(h.segment, id) << i;
    ASSERT_EQ(h.distance, std::sqrt(d2)) << i;
    ASSERT_EQ(batch[i].segment, id) << i;
    ASSERT_EQ(batch[i].distance, h.distance) << i;
    // Seeding with any segment does not change the answer.
    ASSERT_EQ(c.nearest(pts[i], static_cast<int>(i % c.size())).segment, id) << i;
  }
}

// Clusters of 8×8 candidates (DMO levels) at every size, from far inside one element to spanning the domain (which
// takes the per-point fallback): the same point and segment as nearest() for every member.
TEST(Coastline, NearestClusterEqualsNearest) {
  const OceanMesh mesh = make_example({"archipelago", 0.0, 1});
  const Coastline c = build_coastline(mesh);
  const auto centres = test::random_points(c.bbox(), 300, 5, 0.05);
  const double span = std::max(c.bbox().size().x, c.bbox().size().y);
  std::vector<Vec2> pts(64);
  std::vector<NearestHit> hits(64);
  int checked = 0;
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const double w = span * std::pow(10.0, -5.0 + 5.0 * double(k % 11) / 10.0); // 1e-5 … 1 × the domain
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j)
        pts[i * 8 + j] = centres[k] + Vec2{w * (j / 7.0 - 0.5), w * (i / 7.0 - 0.5)};
    // Snap a few members onto the contour: ties between two segments at a shared vertex.
    pts[0] = c.segments()[k % c.size()].a;
    // No seed, a good one (the centre's own segment: the gathering radius comes from it) or an arbitrary one.
    const int seed = k % 3 == 0 ? -1 : k % 3 == 1 ? c.nearest(centres[k]).segment : static_cast<int>(k % c.size());
    c.nearest_cluster(pts, hits, seed);
    for (int i = 0; i < 64; ++i) {
      const NearestHit h = c.nearest(pts[i]);
      ASSERT_EQ(hits[i].segment, h.segment) << k << " " << i;
      ASSERT_EQ(hits[i].point.x, h.point.x) << k << " " << i;
      ASSERT_EQ(hits[i].point.y, h.point.y) << k << " " << i;
      ASSERT_EQ(hits[i].distance, h.distance) << k << " " << i;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 300 * 64);
}

TEST(Coastline, WithinEqualsBruteForce) {
  const OceanMesh mesh = make_example({"archipelago", 0.0, 2});
  const Coastline c = build_coastline(mesh);
  const auto pts = test::random_points(c.bbox(), 200, 11, 0.05);
  for (const Vec2 p : pts) {
    const double r = 4000.0;
    const auto w = c.within(p, r);
    std::vector<int> expect;
    for (int s = 0; s < static_cast<int>(c.size()); ++s)
      if (segment_distance2(p, c.segments()[s].a, c.segments()[s].b) <= r * r) expect.push_back(s);
    std::vector<int> got;
    for (std::size_t k = 0; k < w.size(); ++k) {
      got.push_back(w[k].segment);
      if (k > 0) {
        ASSERT_LE(w[k - 1].distance, w[k].distance);
      }
    }
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, expect);
  }
}

TEST(Coastline, KindAtVertexTieUsesBisector) {
  // Square domain [0, 6]²; the right side x = 6 is OpenSea. Near the corner (6, 6), the nearest point is the corner
  // for every point in the quadrant x > 6, y > 6: the bisector y − 6 = x − 6 decides.
  PolylineLoop loop{test::rectangle(0, 0, 6, 6),
                    {BoundaryKind::Land, BoundaryKind::OpenSea, BoundaryKind::Land, BoundaryKind::Land}};
  const Coastline c = Coastline::from_loops({loop});
  EXPECT_EQ(c.kind_at({6.3, 6.1}), BoundaryKind::OpenSea); // below the bisector: beside the open side's end
  EXPECT_EQ(c.kind_at({6.1, 6.3}), BoundaryKind::Land);
  EXPECT_EQ(c.kind_at({6.3, 5.9}), BoundaryKind::OpenSea); // projects into the open side
  EXPECT_EQ(c.kind_at({5.9, 6.3}), BoundaryKind::Land);
  EXPECT_EQ(c.kind_at({5.0, 3.0}), BoundaryKind::OpenSea);
  EXPECT_EQ(c.kind_at({6.3, -0.1}), BoundaryKind::OpenSea);
  EXPECT_EQ(c.kind_at({6.1, -0.3}), BoundaryKind::Land);
  // On the bisector the tie keeps the smaller segment id (the open side is segment 1, the top segment 2).
  const auto h = c.classify({6.5, 6.5});
  EXPECT_EQ(h.segment, 1);
  EXPECT_EQ(h.t, 1.0);
  // The chosen segment's parameter follows the choice.
  const auto g = c.classify({6.1, 6.3});
  EXPECT_EQ(g.segment, 2);
  EXPECT_EQ(g.t, 0.0);
}

TEST(Coastline, KindAtOnMeshWithOpenSea) {
  // Grid mesh 0..6 with the right side listed as an open boundary.
  OceanMesh mesh = test::grid_mesh(6, 6, 1.0, false);
  mesh.segments.push_back(test::open_segment({6, 13, 20, 27, 34, 41, 48})); // the nodes j * 7 + 6
  const Coastline c = build_coastline(mesh);
  int n_open = 0;
  for (const auto& s : c.segments())
    n_open += s.kind == BoundaryKind::OpenSea;
  EXPECT_EQ(n_open, 6);
  for (double y = 0.25; y < 6; y += 0.5) {
    EXPECT_EQ(c.kind_at({5.8, y}), BoundaryKind::OpenSea) << y;
    EXPECT_EQ(c.kind_at({6.2, y}), BoundaryKind::OpenSea) << y;
    EXPECT_EQ(c.kind_at({0.2, y}), BoundaryKind::Land) << y;
  }
  EXPECT_EQ(c.kind_at({6.3, 6.1}), BoundaryKind::OpenSea);
  EXPECT_EQ(c.kind_at({6.1, 6.3}), BoundaryKind::Land);
}

TEST(Coastline, HarbourArcsHaveTheirKinds) {
  const OceanMesh mesh = make_example({"harbour", 0.0, 1});
  const Coastline c = build_coastline(mesh);
  const double ri = HarbourGeometry::inner_radius, ro = HarbourGeometry::outer_radius;
  for (double th = 0.1; th < 1.5; th += 0.1) {
    const Vec2 u{std::cos(th), std::sin(th)};
    EXPECT_EQ(c.kind_at(u * (ro - 500.0)), BoundaryKind::OpenSea) << th;
    EXPECT_EQ(c.kind_at(u * (ro + 500.0)), BoundaryKind::OpenSea) << th;
    EXPECT_EQ(c.kind_at(u * (ri + 500.0)), BoundaryKind::Land) << th;
  }
}

} // namespace
} // namespace bsgen
