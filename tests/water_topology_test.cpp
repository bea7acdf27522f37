// Water pieces, the local closure, coast allowances, the closure repair and the topology audit on small synthetic
// inputs: a basin with a jetty (a strip of land one input cell wide) that water can pass only round its tip.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "bsgen/adapt/closure_repair.hpp"
#include "bsgen/adapt/coast_sides.hpp"
#include "bsgen/adapt/masking.hpp"
#include "bsgen/adapt/water_closure.hpp"
#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/input_water.hpp"
#include "bsgen/fields/water_pieces.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/metrics/topology_audit.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "test_support.hpp"

using namespace bsgen;

namespace {

/// 16 × 12 cells of 1 m; the jetty is column i = 8 from the bottom up to row 8 (x ∈ [8, 9], y ∈ [0, 9]): water
/// reaches one side from the other only round its tip at y = 9.
OceanMesh jetty_mesh() {
  return test::cell_mesh(16, 12, 1.0, [](int i, int j) { return i == 8 && j <= 8; });
}

double tri_area(const std::vector<Vec2>& xy, const std::array<int, 3>& t) {
  return 0.5 * orient2d(xy[t[0]], xy[t[1]], xy[t[2]]);
}

} // namespace

TEST(WaterPieces, TriangleAcrossTheJettyHasTwoPiecesOfExactArea) {
  const OceanMesh m = jetty_mesh();
  const InputWater water(m);
  // A triangle from x = 6 to 11 across the jetty at low y: the parts left (x < 8) and right (x > 9) of the jetty.
  const std::vector<Vec2> xy{{6.0, 1.0}, {11.0, 1.0}, {8.5, 3.5}};
  const std::vector<std::array<int, 3>> tris{{0, 1, 2}};
  const WaterPieces wp = water_pieces(xy, tris, water);
  ASSERT_EQ(wp.num_pieces(0), 2);
  // Left of x = 8: the triangle's part is the triangle (6,1), (8,1), (8,3) of area 2; the right part the same.
  EXPECT_NEAR(wp.area[wp.piece_start[0]], 2.0, 1e-9);
  EXPECT_NEAR(wp.area[wp.piece_start[0] + 1], 2.0, 1e-9);
  EXPECT_NEAR(wp.water_area[0], 4.0, 1e-9);
  EXPECT_NE(wp.body[0], -1);
  // Both pieces touch the bottom edge (edge 0, from node 0 to node 1), on disjoint intervals.
  int bottom = 0;
  for (int p = wp.piece_start[0]; p < wp.piece_start[1]; ++p)
    for (const WaterContact& c : wp.contacts_of(p))
      bottom += c.edge == 0;
  EXPECT_EQ(bottom, 2);
  // Hints: a triangle far in the water is given as all water (one piece, the whole area), one on no water has none.
  const std::vector<Vec2> xy2{{1, 10}, {2, 10}, {1, 11}, {8.2, 2}, {8.8, 2}, {8.5, 2.5}};
  const std::vector<std::array<int, 3>> t2{{0, 1, 2}, {3, 4, 5}};
  const Coastline coast = build_coastline(m);
  const std::vector<std::uint8_t> all{1, 1};
  const std::vector<WaterHint> hint = water_hints(xy2, t2, coast, all);
  EXPECT_EQ(hint[0], WaterHint::AllWater);
  EXPECT_EQ(hint[1], WaterHint::AllLand);
  const WaterPieces w2 = water_pieces(xy2, t2, water, hint);
  EXPECT_EQ(w2.num_pieces(0), 1);
  EXPECT_NEAR(w2.water_area[0], 0.5, 1e-12);
  EXPECT_EQ(w2.num_pieces(1), 0);
  // The same, clipped without hints.
  const WaterPieces w3 = water_pieces(xy2, t2, water);
  EXPECT_NEAR(w3.water_area[0], 0.5, 1e-12);
  EXPECT_EQ(w3.num_pieces(1), 0);
}

TEST(WaterAreas, AreTheWaterAreasOfThePieces) {
  const OceanMesh m = jetty_mesh();
  const InputWater water(m);
  const Coastline coast = build_coastline(m);
  // Triangles of many sizes over the basin and the jetty, clipped and with hints.
  std::vector<Vec2> xy;
  std::vector<std::array<int, 3>> tris;
  for (int i = 0; i < 60; ++i) {
    const double x = 0.3 + 0.25 * i, y = 0.2 + 0.17 * (i % 50), s = 0.4 + 0.1 * (i % 23);
    const int b = static_cast<int>(xy.size());
    xy.insert(xy.end(), {{x, y}, {x + s, y + 0.1 * s}, {x + 0.3 * s, y + s}});
    tris.push_back({b, b + 1, b + 2});
  }
  const std::vector<std::uint8_t> all(tris.size(), 1);
  const std::vector<WaterHint> hint = water_hints(xy, tris, coast, all);
  for (const bool hinted : {false, true}) {
    const std::span<const WaterHint> h = hinted ? std::span<const WaterHint>(hint) : std::span<const WaterHint>();
    const WaterPieces wp = water_pieces(xy, tris, water, h);
    const std::vector<double> wet = water_areas(xy, tris, water, h);
    ASSERT_EQ(wet.size(), tris.size());
    int partly = 0;
    for (std::size_t t = 0; t < tris.size(); ++t) {
      EXPECT_NEAR(wet[t], wp.water_area[t], 1e-12 * tri_area(xy, tris[t])) << t;
      partly += wet[t] > 0.0 && wet[t] < tri_area(xy, tris[t]) * (1 - 1e-9);
    }
    EXPECT_GT(partly, 5); // some triangles do cross the coast
  }
}

TEST(WaterClosure, BridgesAcrossTheJettyButNotAtItsTip) {
  const OceanMesh m = jetty_mesh();
  const InputWater water(m);
  // 0: across the jetty's root (water joined only 2 × 7 m away round the tip): a bridge. 1: across its tip, where
  // the water joins within a metre: not a bridge. 2, 3: two triangles sharing the edge x = 8.5 on the jetty, each
  // with water on its own side: a conflict.
  const std::vector<Vec2> xy{{6.0, 1.0},  {11.0, 1.0}, {8.5, 3.5}, {6.5, 8.5}, {10.5, 8.5},
                             {8.5, 10.5}, {8.5, 2.0},  {8.5, 5.0}, {7.0, 3.5}, {10.0, 3.5}};
  const std::vector<std::array<int, 3>> tris{{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {7, 6, 9}};
  const std::vector<std::array<int, 3>> nbr = triangle_neighbours(static_cast<int>(xy.size()), tris);
  ASSERT_EQ(nbr[2][0], 3);
  const WaterPieces wp = water_pieces(xy, tris, water);
  EXPECT_EQ(wp.num_pieces(0), 2);
  EXPECT_EQ(wp.num_pieces(1), 1); // round the tip the water is one piece inside the triangle
  const WaterClosure wc = find_water_closure(xy, tris, nbr, water, wp, 2.0);
  EXPECT_EQ(wc.bridge[0], 1);
  EXPECT_EQ(wc.bridge[1], 0);
  EXPECT_EQ(wc.bridge[2], 0);
  EXPECT_EQ(wc.bridge[3], 0);
  EXPECT_EQ(wc.conflict[2] & 1, 1) << "edge 0 of triangle 2 lies on the jetty";
  // With a generous distance the water round the tip counts as one: no bridge, no conflict.
  const WaterClosure loose = find_water_closure(xy, tris, nbr, water, wp, 50.0);
  EXPECT_EQ(loose.bridge[0], 0);
  EXPECT_EQ(loose.conflict[2], 0);
}

TEST(Masking, ClosureKeepsTheJettyClosedAndTheWaterRoundItOpen) {
  const OceanMesh m = jetty_mesh();
  const InputWater water(m);
  const Coastline coast = build_coastline(m);
  // A coarse grid over the basin whose triangles are larger than the jetty is wide.
  const QuadMesh qm = test::square_quads({-0.4, -0.3}, 6, 5, 2.8);
  const BlockGrid g = refine_blocks(qm, {.n = 3});
  const auto tris = g.triangles();
  const MaskResult closed = mask_grid(g.xy, tris, coast, {}, &water);
  EXPECT_GT(closed.counts.bridges + closed.counts.conflict_edges, 0);
  // The audit of the masked grid (no fitting): no active path across the jetty, and the water round its tip joined.
  TopologyAuditOptions ao;
  ao.sources = 60;
  const TopologyAudit a_closed = audit_topology(g.xy, tris, closed.active, water, coast, ao);
  EXPECT_EQ(a_closed.shortcuts, 0);
  std::vector<int> comp;
  std::vector<std::uint8_t> act = closed.active;
  EXPECT_EQ(active_components(g.xy.size(), tris, act, comp), 1) << "left and right of the jetty stay joined";
  // No active triangle is a bridge, and no active edge a conflict.
  const auto nbr = triangle_neighbours(static_cast<int>(g.xy.size()), tris);
  for (std::size_t t = 0; t < tris.size(); ++t) {
    if (!closed.active[t]) continue;
    EXPECT_EQ(closed.bridge[t], 0) << t;
    for (int k = 0; k < 3; ++k)
      if ((closed.conflict[t] >> k) & 1) {
        EXPECT_FALSE(nbr[t][k] >= 0 && closed.active[nbr[t][k]]) << t;
      }
  }
}

TEST(CoastAllowance, AVertexOnTheJettyKeepsToItsOwnSide) {
  const OceanMesh m = jetty_mesh();
  const InputWater water(m);
  const Coastline coast = build_coastline(m);
  // Vertex 0 stands on the jetty nearer its right coast (x = 8.7) with its active triangle on the left: its nearest
  // contour point is on the right coast (x = 9), but it may only go to the left one (x = 8).
  const std::vector<Vec2> xy{{8.7, 3.0}, {6.0, 2.0}, {6.0, 4.0}, {11.0, 3.0}};
  const std::vector<std::array<int, 3>> tris{{0, 2, 1}, {0, 1, 3}};
  const std::vector<std::uint8_t> active{1, 0};
  const WaterPieces wp = water_pieces(xy, tris, water);
  const std::vector<int> verts{0};
  const std::vector<double> reach{5.0};
  const std::vector<int> edge_segment = coast_segments_of_edges(water, coast);
  const CoastAllowance ca = coast_allowance(xy, tris, active, verts, reach, wp, water, edge_segment);
  ASSERT_TRUE(ca.restricted(0));
  const NearestHit free = coast.nearest(xy[0]);
  EXPECT_NEAR(free.point.x, 9.0, 1e-12);
  const NearestHit own = nearest_allowed(coast, &ca, 0, xy[0]);
  EXPECT_NEAR(own.point.x, 8.0, 1e-12);
  EXPECT_NEAR(own.point.y, 3.0, 1e-12);
}

TEST(ClosureRepair, MasksLandAndBridgesAtTheCurrentPositions) {
  const OceanMesh m = jetty_mesh();
  const InputWater water(m);
  // 0: a bridge across the jetty; 1: land (on the jetty, a sliver of water at one corner); 2: in open water.
  const std::vector<Vec2> xy{{6.0, 1.0}, {11.0, 1.0}, {8.5, 3.5},  {8.1, 4.0}, {8.9, 4.0},
                             {8.5, 6.5}, {1.0, 10.0}, {2.0, 10.0}, {1.0, 11.0}};
  const std::vector<std::array<int, 3>> tris{{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
  const auto nbr = triangle_neighbours(static_cast<int>(xy.size()), tris);
  std::vector<std::uint8_t> active{1, 1, 1};
  const ClosureRepairResult st = repair_closure(xy, tris, nbr, active, water, {}, {});
  EXPECT_EQ(st.bridges, 1);
  EXPECT_EQ(st.land, 1);
  EXPECT_EQ(active, (std::vector<std::uint8_t>{0, 0, 1}));
}

TEST(TopologyAudit, FindsLandTrianglesShortcutsAndSpuriousHoles) {
  const OceanMesh m = jetty_mesh();
  const InputWater water(m);
  const Coastline coast = build_coastline(m);
  // A fine grid of the whole box, every triangle active: the jetty is covered (land triangles, a shortcut across
  // it); masking a patch in open water leaves a hole that holds no island (spurious).
  const QuadMesh qm = test::square_quads({0.0, 0.0}, 8, 6, 2.0);
  const BlockGrid g = refine_blocks(qm, {.n = 5}); // 0.5 m cells
  const auto tris = g.triangles();
  std::vector<std::uint8_t> active(tris.size(), 1);
  TopologyAuditOptions ao;
  ao.sources = 80;
  const TopologyAudit all = audit_topology(g.xy, tris, active, water, coast, ao);
  EXPECT_EQ(all.overlapping_pairs_all, 0);
  EXPECT_GT(all.land_triangles, 10);
  EXPECT_GE(all.shortcuts, 1);
  EXPECT_EQ(all.spurious_holes, 0);
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Vec2 c = (g.xy[tris[t][0]] + g.xy[tris[t][1]] + g.xy[tris[t][2]]) / 3.0;
    if (c.x > 2.0 && c.x < 4.0 && c.y > 9.5 && c.y < 11.0) active[t] = 0;
  }
  const TopologyAudit holed = audit_topology(g.xy, tris, active, water, coast, ao);
  EXPECT_EQ(holed.grid_holes, 1);
  EXPECT_EQ(holed.spurious_holes, 1);
  // With only the water active (triangles mostly on the jetty masked) no land triangle is left; the jetty is closed.
  std::vector<std::uint8_t> wet(tris.size(), 0);
  const WaterPieces wp = water_pieces(g.xy, tris, water);
  for (std::size_t t = 0; t < tris.size(); ++t)
    wet[t] = wp.water_area[t] > 0.5 * tri_area(g.xy, tris[t]);
  const TopologyAudit w = audit_topology(g.xy, tris, wet, water, coast, ao);
  EXPECT_EQ(w.land_triangles, 0);
  EXPECT_EQ(w.shortcuts, 0);
}

TEST(TopologyAudit, ReportsCoveredAndUnresolvableIslands) {
  // A 20 × 20 basin of 1 m cells with a 4 × 4 island (resolvable by 0.5 m elements) and a 1 × 1 islet (not at 2 m).
  const OceanMesh m = test::cell_mesh(
      20, 20, 1.0, [](int i, int j) { return (i >= 4 && i < 8 && j >= 4 && j < 8) || (i == 14 && j == 14); });
  const InputWater water(m);
  const Coastline coast = build_coastline(m);
  const QuadMesh qm = test::square_quads({0.0, 0.0}, 10, 10, 2.0);
  const BlockGrid g = refine_blocks(qm, {.n = 5});
  const auto tris = g.triangles();
  std::vector<std::uint8_t> active(tris.size(), 1);
  const TopologyAudit a = audit_topology(g.xy, tris, active, water, coast, {});
  EXPECT_EQ(a.input_islands, 2);
  EXPECT_EQ(a.resolvable_islands, 1);
  EXPECT_EQ(a.covered_islands, 1) << "every triangle active: the island is covered";
  EXPECT_EQ(a.unresolvable_islands, 1);
  ASSERT_EQ(a.unresolvable.size(), 1u);
  EXPECT_GT(a.unresolvable[0].needed_factor, 1.0);
  // Masking the triangles over the island makes it a hole: not covered, not spurious.
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Vec2 c = (g.xy[tris[t][0]] + g.xy[tris[t][1]] + g.xy[tris[t][2]]) / 3.0;
    if (c.x > 4.0 && c.x < 8.0 && c.y > 4.0 && c.y < 8.0) active[t] = 0;
  }
  const TopologyAudit b = audit_topology(g.xy, tris, active, water, coast, {});
  EXPECT_EQ(b.covered_islands, 0);
  EXPECT_EQ(b.grid_holes, 1);
  EXPECT_EQ(b.spurious_holes, 0);
}
