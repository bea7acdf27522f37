// Unit tests of pull_boundary_to_coast and crosses_coast (adapt/boundary_pull.hpp).

#include <gtest/gtest.h>

#include <set>

#include "bsgen/adapt/boundary_pull.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/metrics/quality.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

/// The points and triangles of an n × n grid of squares over [lo, hi]², each cut into two CCW triangles.
OceanMesh square_lattice(int n, double lo, double hi) {
  OceanMesh m = test::grid_mesh(n, n, (hi - lo) / n);
  for (Vec2& p : m.xy)
    p = {lo + p.x, lo + p.y};
  return m;
}

/// square_lattice with its one-rings and its boundary vertices.
struct Grid : test::RingedTriangles {
  std::vector<int> boundary;
  Grid(int n, double lo, double hi) : Grid(square_lattice(n, lo, hi)) {}
  explicit Grid(OceanMesh m) : RingedTriangles(std::move(m.xy), std::move(m.triangles)) {
    for (int v = 0; v < static_cast<int>(xy.size()); ++v)
      if (rings.kind[v] == OneRings::Open) boundary.push_back(v);
  }
  double min_quality() const {
    double q = 1;
    for (const auto& t : tris)
      q = std::min(q, mean_ratio(xy[t[0]], xy[t[1]], xy[t[2]]));
    return q;
  }
};

Coastline square_coast(double lo, double hi) {
  return Coastline::from_loops({PolylineLoop{{{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}}, {}}});
}

TEST(BoundaryPull, PullsALandMarginOntoTheCoast) {
  // The grid overhangs the water square by a fifth of an element on every side.
  Grid g(10, -0.02, 1.02);
  const Coastline coast = square_coast(0.0, 1.0);
  const BoundaryPullResult st = pull_boundary_to_coast(g.xy, g.rings, g.boundary, coast);
  EXPECT_EQ(st.candidates, 40);
  EXPECT_EQ(st.pulled, 40);
  EXPECT_GE(st.reached, 36); // the corners may stop short
  EXPECT_NEAR(st.before_m, 36 * 0.02 + 4 * 0.02 * std::sqrt(2.0), 1e-9);
  EXPECT_LT(st.after_m, 0.25 * st.before_m);
  std::set<std::pair<double, double>> seen;
  for (const int v : g.boundary) {
    EXPECT_GE(signed_distance(coast, g.xy[v]), -1e-12) << "vertex " << v << " entered the water";
    EXPECT_TRUE(seen.insert({g.xy[v].x, g.xy[v].y}).second) << "two vertices share a position";
  }
  EXPECT_GT(g.min_quality(), 0.4);
}

TEST(BoundaryPull, NeverTakesAFanBelowTheFloor) {
  // A margin of two elements: pulling a vertex all the way would crush its fan's triangles.
  Grid g(10, -0.2, 1.2);
  const double q_before = g.min_quality();
  const Coastline coast = square_coast(0.0, 1.0);
  BoundaryPullOptions opt;
  opt.min_quality = 0.45;
  for (int r = 0; r < 3; ++r)
    pull_boundary_to_coast(g.xy, g.rings, g.boundary, coast, opt);
  EXPECT_GE(g.min_quality(), std::min(q_before, opt.min_quality) - 1e-12);
  for (const int v : g.boundary)
    EXPECT_GE(signed_distance(coast, g.xy[v]), -1e-12);
}

TEST(BoundaryPull, KeepsBoundaryEdgesOutOfTheWater) {
  // Narrow slots of water cut into the land below the square, each between two columns of the grid, reaching down to
  // just above the grid's bottom row: a vertex pulled straight up would put its bottom edge across a slot (the slot's
  // water would fall outside the grid). No boundary edge may cross the coast after pulling, as none did before.
  Grid g(5, 0.0, 1.0); // columns 0, 0.2, …, 1
  for (Vec2& p : g.xy)
    p.y -= 0.1;
  PolylineLoop water;
  water.points.push_back({0, 0});
  for (const double x : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    water.points.push_back({x - 0.005, 0});
    water.points.push_back({x - 0.005, -0.095});
    water.points.push_back({x + 0.005, -0.095});
    water.points.push_back({x + 0.005, 0});
  }
  for (const Vec2 p : {Vec2{1, 0}, Vec2{1, 0.9}, Vec2{0, 0.9}}) // the grid's sides and top are coast
    water.points.push_back(p);
  const Coastline coast = Coastline::from_loops({water});
  const auto crossings = [&] {
    int n = 0;
    for (const int v : g.boundary)
      n += crosses_coast(coast, g.xy[g.rings.fan(v).back()], g.xy[v]);
    return n;
  };
  ASSERT_EQ(crossings(), 0);
  const BoundaryPullResult st = pull_boundary_to_coast(g.xy, g.rings, g.boundary, coast);
  EXPECT_GT(st.pulled, 0);
  EXPECT_EQ(crossings(), 0);
  for (int i = 1; i < 5; ++i) // bottom-row vertices between slots cannot rise to the coast at y = 0
    EXPECT_LT(g.xy[i].y, -0.09) << i;
}

TEST(BoundaryPull, LeavesWaterAndCoastVerticesAlone) {
  Grid g(4, 0.0, 1.0);
  const std::vector<Vec2> before = g.xy;
  const Coastline coast = square_coast(-0.5, 1.5); // the whole grid is water
  const BoundaryPullResult st = pull_boundary_to_coast(g.xy, g.rings, g.boundary, coast);
  EXPECT_EQ(st.candidates, 0);
  EXPECT_EQ(g.xy, before);
  const Coastline on = square_coast(0.0, 1.0); // the grid boundary is the coast
  EXPECT_EQ(pull_boundary_to_coast(g.xy, g.rings, g.boundary, on).candidates, 0);
  EXPECT_EQ(g.xy, before);
}

TEST(BoundaryPull, DoesNotHeadForWaterBehindItsFan) {
  // A strip of grid [0, 1] × [0, 0.3] on land; the nearest water lies below it (y < −0.05), behind the fans of the
  // bottom row. That coast belongs to another part of the domain (across a spit narrower than the margin): moving
  // there would lay the fan over whatever grid covers that water, so the vertex stays.
  Grid g(5, 0.0, 1.0);
  for (Vec2& p : g.xy)
    p.y *= 0.3;
  const Coastline coast = Coastline::from_loops({PolylineLoop{{{-1, -1}, {2, -1}, {2, -0.05}, {-1, -0.05}}, {}}});
  const BoundaryPullResult st = pull_boundary_to_coast(g.xy, g.rings, g.boundary, coast);
  EXPECT_EQ(st.candidates, static_cast<int>(g.boundary.size()));
  for (int i = 1; i < 5; ++i) // interior columns of the bottom row
    EXPECT_DOUBLE_EQ(g.xy[i].y, 0.0) << "bottom vertex " << i << " left its fan behind";
}

TEST(CrossesCoast, ProperCrossingsOnly) {
  const Coastline coast = square_coast(0.0, 1.0);
  EXPECT_TRUE(crosses_coast(coast, {0.5, -0.5}, {0.5, 0.5}));
  EXPECT_FALSE(crosses_coast(coast, {0.5, -0.5}, {0.5, 0.0})); // ends on the coast
  EXPECT_FALSE(crosses_coast(coast, {0.2, 0.0}, {0.8, 0.0}));  // runs along it
  EXPECT_FALSE(crosses_coast(coast, {0.2, 0.2}, {0.8, 0.8}));  // inside
  EXPECT_TRUE(crosses_coast(coast, {-0.5, 0.5}, {1.5, 0.5}));  // across the whole square
  EXPECT_FALSE(crosses_coast(Coastline{}, {0, 0}, {1, 1}));
}

} // namespace
} // namespace bsgen
