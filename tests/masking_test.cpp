#include "bsgen/adapt/masking.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "bsgen/core/error.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

/// Two square basins [0,4]² and [6,10]×[0,4] joined by a strait of width `w` around y = 2, a circular island of
/// radius 0.8 at (2, 2) in the left basin.
Coastline strait_domain(double w) {
  const double lo = 2.0 - w / 2, hi = 2.0 + w / 2;
  PolylineLoop outer{
      {{0, 0}, {4, 0}, {4, lo}, {6, lo}, {6, 0}, {10, 0}, {10, 4}, {6, 4}, {6, hi}, {4, hi}, {4, 4}, {0, 4}}, {}};
  PolylineLoop island;
  for (int i = 0; i < 64; ++i) {
    const double a = 2.0 * M_PI * i / 64;
    island.points.push_back({2.0 + 0.8 * std::cos(a), 2.0 + 0.8 * std::sin(a)});
  }
  return Coastline::from_loops({outer, island});
}

Vec2 centroid(const std::vector<Vec2>& xy, const std::array<int, 3>& t) {
  return (xy[t[0]] + xy[t[1]] + xy[t[2]]) / 3.0;
}

double area(const std::vector<Vec2>& xy, const std::array<int, 3>& t) {
  return 0.5 * orient2d(xy[t[0]], xy[t[1]], xy[t[2]]);
}

/// Exact area of polygon `p` clipped to x ≤ c (Sutherland–Hodgman against one half-plane).
double area_left_of(const std::vector<Vec2>& p, double c) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i], b = p[(i + 1) % p.size()];
    const bool ia = a.x <= c, ib = b.x <= c;
    if (ia) out.push_back(a);
    if (ia != ib) out.push_back(a + (b - a) * ((c - a.x) / (b.x - a.x)));
  }
  double s = 0;
  for (std::size_t i = 0; i < out.size(); ++i)
    s += cross(out[i], out[(i + 1) % out.size()]);
  return 0.5 * s;
}

struct StraitCase {
  BlockGrid grid;
  std::vector<std::array<int, 3>> tris;
  Coastline coast;
};

StraitCase strait_case(double w) {
  StraitCase c;
  const QuadMesh qm = test::square_quads({-0.5, -0.5}, 11, 5);
  EXPECT_EQ(check_quad_mesh(qm), "");
  c.grid = refine_blocks(qm, {.n = 5}); // cells of 0.25
  c.tris = c.grid.triangles();
  c.coast = strait_domain(w);
  return c;
}

/// True when one active component holds triangles of both basins.
bool basins_connected(const StraitCase& c, const std::vector<std::uint8_t>& active) {
  std::vector<int> comp;
  active_components(c.grid.xy.size(), c.tris, active, comp);
  for (std::size_t t = 0; t < c.tris.size(); ++t)
    for (std::size_t u = 0; u < c.tris.size(); ++u)
      if (comp[t] >= 0 && comp[t] == comp[u] && centroid(c.grid.xy, c.tris[t]).x < 3.5 &&
          centroid(c.grid.xy, c.tris[u]).x > 6.5)
        return true;
  return false;
}

TEST(Masking, OutsideAreaFractionMatchesExactClipping) {
  const Coastline sq = Coastline::from_loops({PolylineLoop{{{-50, -50}, {1, -50}, {1, 50}, {-50, 50}}, {}}});
  const std::vector<std::array<Vec2, 3>> cases = {{{{0.5, 0.2}, {1.5, 0.3}, {0.8, 0.9}}},
                                                  {{{0.9, 0.0}, {1.05, 0.1}, {0.95, 0.4}}},
                                                  {{{0.0, 0.0}, {3.0, 0.0}, {1.2, 2.0}}},
                                                  {{{0.99, 0.0}, {1.6, 0.2}, {1.3, 0.8}}}};
  for (const auto& t : cases) {
    const std::vector<Vec2> poly{t[0], t[1], t[2]};
    const double exact = 1.0 - area_left_of(poly, 1.0) / (0.5 * orient2d(t[0], t[1], t[2]));
    EXPECT_NEAR(outside_area_fraction(sq, t[0], t[1], t[2], 4), exact, 0.01);
    EXPECT_NEAR(outside_area_fraction(sq, t[0], t[1], t[2], 6), exact, 0.003);
  }
  // Fully inside / outside.
  EXPECT_EQ(outside_area_fraction(sq, {0, 0}, {0.5, 0}, {0, 0.5}), 0.0);
  EXPECT_EQ(outside_area_fraction(sq, {2, 0}, {2.5, 0}, {2, 0.5}), 1.0);
}

// The crossing-parity classification of the area samples agrees with domain_side at every sample: triangles of
// every size scattered over a fractal archipelago, the samples placed as outside_area_fraction places them.
TEST(Masking, OutsideAreaFractionCountsTheSamplesOutside) {
  const Coastline c = build_coastline(make_example({"archipelago", 0.0, 1}));
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> ux(c.bbox().lo.x, c.bbox().hi.x), uy(c.bbox().lo.y, c.bbox().hi.y);
  const double span = std::max(c.bbox().size().x, c.bbox().size().y);
  int mixed = 0;
  for (int k = 0; k < 400; ++k) {
    const double w = span * std::pow(10.0, -3.0 + 2.5 * (k % 8) / 7.0);
    const Vec2 a{ux(rng), uy(rng)};
    std::uniform_real_distribution<double> off(-w, w);
    const Vec2 b = a + Vec2{off(rng), off(rng)}, d = a + Vec2{off(rng), off(rng)};
    const int level = 1 + k % 4, m = 1 << level;
    const Vec2 e1 = (b - a) / m, e2 = (d - a) / m;
    int outside = 0;
    for (int i = 0; i < m; ++i)
      for (int j = 0; i + j < m; ++j) {
        outside += domain_side(c, a + (i + 1.0 / 3.0) * e1 + (j + 1.0 / 3.0) * e2) == DomainSide::Outside;
        if (i + j < m - 1)
          outside += domain_side(c, a + (i + 2.0 / 3.0) * e1 + (j + 2.0 / 3.0) * e2) == DomainSide::Outside;
      }
    const double f = outside_area_fraction(c, a, b, d, level);
    ASSERT_EQ(f, double(outside) / (m * m)) << k;
    mixed += f > 0.0 && f < 1.0;
  }
  EXPECT_GT(mixed, 40); // many triangles straddle the coast
}

TEST(Masking, IslandAndThinStrait) {
  const StraitCase c = strait_case(0.06); // thinner than a cell: rule 2 alone would cut it
  const auto t0 = std::chrono::steady_clock::now();
  const MaskResult r = mask_grid(c.grid.xy, c.tris, c.coast);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.active.size(), c.tris.size());
  ASSERT_EQ(r.sdf.size(), c.grid.xy.size());
  EXPECT_EQ(r.non_manifold_vertices, 0);
  EXPECT_EQ(count_non_manifold_vertices(c.grid.xy.size(), c.tris, r.active), 0);
  double out_area = 0, total = 0;
  int island_inner = 0, inside_tris = 0;
  for (std::size_t t = 0; t < c.tris.size(); ++t) {
    const auto& v = c.tris[t];
    const Vec2 g = centroid(c.grid.xy, v);
    const double sg = signed_distance(c.coast, g);
    const bool all_out = r.sdf[v[0]] > 1e-9 && r.sdf[v[1]] > 1e-9 && r.sdf[v[2]] > 1e-9 && sg > 0;
    EXPECT_TRUE(!all_out || !r.active[t]) << "fully outside triangle " << t << " active";
    const bool all_in = r.sdf[v[0]] < 0 && r.sdf[v[1]] < 0 && r.sdf[v[2]] < 0 && r.outside_fraction[t] == 0.0;
    inside_tris += all_in;
    EXPECT_TRUE(!all_in || r.active[t]) << "water triangle " << t << " masked";
    if (distance(g, {2, 2}) < 0.5) {
      ++island_inner;
      EXPECT_FALSE(r.active[t]) << "island interior triangle " << t;
    }
    out_area += r.outside_fraction[t] * area(c.grid.xy, v);
    total += area(c.grid.xy, v);
  }
  EXPECT_GT(island_inner, 10);
  EXPECT_GT(inside_tris, 400);
  // Equal-area triangles: μ is the outside area fraction up to the partially covered coast triangles.
  const double outside_share = out_area / total;
  EXPECT_NEAR(r.masked_fraction, outside_share, 0.03) << "outside area share " << outside_share;
  EXPECT_NEAR(r.masked_fraction, double(c.tris.size() - r.active_triangles) / c.tris.size(), 1e-15);
  // The strait stays open, and it is rule 6 that keeps it open.
  EXPECT_TRUE(basins_connected(c, r.active));
  EXPECT_GT(r.counts.strait_restored, 0);
  MaskOptions no_straits;
  no_straits.keep_straits = false;
  const MaskResult cut = mask_grid(c.grid.xy, c.tris, c.coast, no_straits);
  EXPECT_FALSE(basins_connected(c, cut.active));
  EXPECT_EQ(cut.non_manifold_vertices, 0);
  // A wide strait (0.6) needs no protection and stays open.
  const StraitCase wide = strait_case(0.6);
  const MaskResult rw = mask_grid(wide.grid.xy, wide.tris, wide.coast);
  EXPECT_TRUE(basins_connected(wide, rw.active));
  EXPECT_EQ(rw.non_manifold_vertices, 0);
  std::cout << "strait grid: |T| " << c.tris.size() << ", mu " << r.masked_fraction << " (outside area share "
            << outside_share << "), restored " << r.counts.strait_restored << ", rule counts " << r.counts.outside
            << "/" << r.counts.major_outside << "/" << r.counts.vertex_rule << "/" << r.counts.manifold_masked << "-"
            << r.counts.manifold_unmasked << "/" << r.counts.zigzag << ", " << secs << " s\n";
}

TEST(Masking, SeparateWaterBodiesStaySeparate) {
  // Two basins with their own outer coasts under one grid: the land between them is masked, and rule 6 (which
  // reopens a water body that masking split) must not join them, as it would with a single body.
  StraitCase c = strait_case(0.6);
  c.coast = Coastline::from_loops(
      {PolylineLoop{{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {}}, PolylineLoop{{{6, 0}, {10, 0}, {10, 4}, {6, 4}}, {}}});
  ASSERT_EQ(water_body_of_loops(c.coast), (std::vector<int>{0, 1}));
  const MaskResult r = mask_grid(c.grid.xy, c.tris, c.coast);
  EXPECT_FALSE(basins_connected(c, r.active));
  EXPECT_EQ(r.counts.strait_restored, 0);
  int left = 0, right = 0;
  for (std::size_t t = 0; t < c.tris.size(); ++t) {
    if (!r.active[t]) continue;
    const double x = centroid(c.grid.xy, c.tris[t]).x;
    left += x < 4.0;
    right += x > 6.0;
    EXPECT_FALSE(x > 4.25 && x < 5.75) << "active triangle " << t << " on the land between the basins";
  }
  EXPECT_GT(left, 400);
  EXPECT_GT(right, 400);
}

TEST(Masking, VertexRuleOnIslandsOnlyByDefault) {
  // Rule 3 masks a boundary vertex farther from the coast than all its active neighbours. By default it applies only
  // near islands (where it opens the island's hole); the paper applies it on every coast.
  StraitCase c = strait_case(0.6);
  // A mainland coast at an angle to the grid lines, so that some boundary vertices stick out towards the land.
  PolylineLoop outer{{{0.05, 0.1}, {10.1, -0.2}, {10.2, 4.1}, {-0.1, 4.25}}, {}};
  PolylineLoop island;
  for (int i = 0; i < 64; ++i) {
    const double a = 2.0 * M_PI * i / 64;
    island.points.push_back({2.0 + 0.8 * std::cos(a), 2.0 + 0.8 * std::sin(a)});
  }
  c.coast = Coastline::from_loops({outer, island});
  MaskOptions paper;
  paper.vertex_rule_islands_only = false;
  const MaskResult dflt = mask_grid(c.grid.xy, c.tris, c.coast), all = mask_grid(c.grid.xy, c.tris, c.coast, paper);
  EXPECT_GT(all.counts.vertex_rule, dflt.counts.vertex_rule);
  EXPECT_GT(dflt.counts.vertex_rule, 0) << "the island still needs the rule";
  EXPECT_GT(dflt.active_triangles, all.active_triangles);
  int differ = 0;
  for (std::size_t t = 0; t < c.tris.size(); ++t) {
    if (dflt.active[t] == all.active[t]) continue;
    ++differ;
    const int seg = c.coast.nearest(centroid(c.grid.xy, c.tris[t])).segment;
    EXPECT_FALSE(c.coast.loops()[c.coast.segments()[seg].loop].is_island()) << "triangle " << t << " by the island";
  }
  EXPECT_GT(differ, 0);
  EXPECT_EQ(dflt.non_manifold_vertices, 0);
}

TEST(Masking, DeterministicForAnyThreadCount) {
  const StraitCase c = strait_case(0.06);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const MaskResult a = mask_grid(c.grid.xy, c.tris, c.coast);
  omp_set_num_threads(std::max(2, saved));
  const MaskResult b = mask_grid(c.grid.xy, c.tris, c.coast);
  omp_set_num_threads(saved);
  EXPECT_EQ(a.active, b.active);
  EXPECT_EQ(a.sdf, b.sdf);
  EXPECT_EQ(a.outside_fraction, b.outside_fraction);
}

TEST(Masking, RejectsBadOptionsAndInput) {
  const Coastline sq = Coastline::from_loops({PolylineLoop{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {}}});
  const std::vector<Vec2> xy{{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  const std::vector<std::array<int, 3>> ok{{0, 1, 2}, {3, 2, 1}};
  EXPECT_NO_THROW(mask_grid(xy, ok, sq));
  MaskOptions bad;
  bad.major_outside = 0.0;
  EXPECT_THROW(mask_grid(xy, ok, sq, bad), OptionError);
  bad = {};
  bad.area_sample_level = 9;
  EXPECT_THROW(mask_grid(xy, ok, sq, bad), OptionError);
  EXPECT_THROW(mask_grid(xy, {{0, 1, 7}}, sq), std::invalid_argument);
  EXPECT_THROW(mask_grid(xy, {{0, 1, 1}}, sq), std::invalid_argument);
  EXPECT_THROW(mask_grid(xy, {{0, 1, 2}, {0, 1, 3}}, sq), std::invalid_argument);
  // A bad edge is named by the smallest triangle that has it: three triangles on edge 1–2, or edge 3–1 twice in the
  // same direction (edge 2–5, triangles 2 and 3; the first two are fine).
  const std::vector<Vec2> xy6{{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 2}, {3, 0}};
  const auto message = [&](const std::vector<std::array<int, 3>>& tris) {
    try {
      mask_grid(xy6, tris, sq);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{0, 1, 2}, {3, 2, 1}, {2, 1, 4}}).find("edge of triangle 0 is not manifold"), std::string::npos);
  EXPECT_NE(message({{0, 1, 2}, {3, 2, 1}, {5, 4, 2}, {2, 5, 0}}).find("edge of triangle 2 is not manifold"),
            std::string::npos);
  // The unit square itself: nothing is masked.
  const MaskResult r = mask_grid(xy, ok, sq);
  EXPECT_EQ(r.active_triangles, 2);
  EXPECT_EQ(r.masked_fraction, 0.0);
}

TEST(Masking, CountsBowTies) {
  // 2×2 squares, each split SW–NE; the two squares on one diagonal active: a bow-tie at the centre node 4.
  const std::vector<Vec2> xy{{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}, {0, 2}, {1, 2}, {2, 2}};
  const std::vector<std::array<int, 3>> tris{{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4},
                                             {3, 4, 7}, {3, 7, 6}, {4, 5, 8}, {4, 8, 7}};
  std::vector<std::uint8_t> active{1, 1, 0, 0, 0, 0, 1, 1};
  EXPECT_EQ(count_non_manifold_vertices(xy.size(), tris, active), 1);
  std::vector<int> comp;
  EXPECT_EQ(active_components(xy.size(), tris, active, comp), 2);
  active[3] = 1; // joins the fans at node 4
  EXPECT_EQ(count_non_manifold_vertices(xy.size(), tris, active), 0);
  EXPECT_EQ(active_components(xy.size(), tris, active, comp), 1);
}

} // namespace
} // namespace bsgen
