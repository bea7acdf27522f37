// Boundary fitting (adapt/boundary_fitting.hpp) and coastline fidelity (metrics/fidelity.hpp) on analytic domains.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bsgen/adapt/boundary_fitting.hpp"
#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/metrics/fidelity.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

/// A 4×4-block grid over [0, 4]² and a coast that is a slightly smaller, wavy square inside it.
struct FitCase {
  BlockGrid grid;
  std::vector<std::array<int, 3>> tris;
  OneRings rings;
  FanTriangles slots;
  Coastline coast;
};

FitCase fit_case() {
  FitCase c;
  c.grid = refine_blocks(test::square_quads({0, 0}, 4, 4), {.n = 5});
  c.tris = c.grid.triangles();
  c.rings = build_one_rings(c.grid.num_nodes(), c.tris);
  c.slots = build_fan_triangles(c.rings, c.tris);
  // The square [0.05, 3.95]² with its sides waved by ±0.02 (40 points per side).
  PolylineLoop loop;
  const Vec2 corner[4] = {{0.05, 0.05}, {3.95, 0.05}, {3.95, 3.95}, {0.05, 3.95}};
  for (int s = 0; s < 4; ++s) {
    const Vec2 a = corner[s], b = corner[(s + 1) % 4], d = b - a, n{-d.y / 3.9, d.x / 3.9};
    for (int i = 0; i < 40; ++i) {
      const double t = i / 40.0;
      loop.points.push_back(a + t * d + 0.02 * std::sin(6 * M_PI * t) * n);
    }
  }
  c.coast = Coastline::from_loops({loop});
  return c;
}

double min_quality(const std::vector<Vec2>& xy, const std::vector<std::array<int, 3>>& tris) {
  double q = 1;
  for (const auto& t : tris)
    q = std::min(q, mean_ratio(xy[t[0]], xy[t[1]], xy[t[2]]));
  return q;
}

TEST(BoundaryFitting, FanTrianglesNameTheFanSlots) {
  const FitCase c = fit_case();
  for (int v = 0; v < c.rings.n_vertices(); ++v) {
    const auto fan = c.rings.fan(v);
    for (std::size_t k = 0; k + 1 < fan.size(); ++k) {
      const auto& t = c.tris[c.slots.slot_triangle[c.rings.offsets[v] + k]];
      int hits = 0;
      for (int x : t)
        hits += x == v || x == fan[k] || x == fan[k + 1];
      EXPECT_EQ(hits, 3);
    }
  }
}

TEST(BoundaryFitting, ChainsFollowTheActiveBoundary) {
  const FitCase c = fit_case();
  std::vector<std::uint8_t> active(c.tris.size(), 1);
  const BoundaryChains all = trace_active_boundary(c.grid.num_nodes(), c.tris, active);
  EXPECT_EQ(all.vertices.size(), 4u * 16u); // 17 nodes per side, 4 sides
  EXPECT_EQ(all.non_manifold, 0);
  for (int v : all.vertices) {
    EXPECT_EQ(all.prev[all.next[v]], v);
    // Interior on the left: the outer square runs counter-clockwise.
    const Vec2 d = c.grid.xy[all.next[v]] - c.grid.xy[v], m = c.grid.xy[v] - Vec2{2, 2};
    EXPECT_GT(cross(m, d), 0.0);
  }
  // Masking the corner triangle of the SW cell cuts the corner off: its vertex leaves the chain, whose two
  // neighbours now follow each other.
  active[0] = 0;
  const BoundaryChains cut = trace_active_boundary(c.grid.num_nodes(), c.tris, active);
  EXPECT_EQ(cut.vertices.size(), all.vertices.size() - 1);
  const int sw = c.tris[0][0];
  EXPECT_EQ(cut.next[sw], -1);
  EXPECT_EQ(cut.next[c.tris[0][2]], c.tris[0][1]);
}

TEST(BoundaryFitting, ChainsFromNeighboursAreTheChainsFromEdges) {
  const FitCase c = fit_case();
  const auto nbrs = triangle_neighbours(c.grid.num_nodes(), c.tris);
  std::mt19937 rng(7);
  // Random masks, dense and sparse (several components, holes, pinched vertices): the same chains either way.
  for (const double keep : {0.95, 0.7, 0.4}) {
    std::vector<std::uint8_t> active(c.tris.size());
    std::bernoulli_distribution on(keep);
    for (auto& a : active)
      a = on(rng);
    const BoundaryChains a = trace_active_boundary(c.grid.num_nodes(), c.tris, active);
    const BoundaryChains b = trace_active_boundary(c.grid.num_nodes(), c.tris, active, nbrs);
    EXPECT_EQ(a.vertices, b.vertices) << keep;
    EXPECT_EQ(a.next, b.next) << keep;
    EXPECT_EQ(a.prev, b.prev) << keep;
    EXPECT_EQ(a.non_manifold, b.non_manifold) << keep;
    EXPECT_FALSE(a.vertices.empty());
  }
}

TEST(BoundaryFitting, MapsAndSmoothsOntoTheCoastWithoutTangling) {
  FitCase c = fit_case();
  std::vector<std::uint8_t> active(c.tris.size(), 1);
  const BoundaryChains chains = trace_active_boundary(c.grid.num_nodes(), c.tris, active);
  BoundaryFitOptions o;
  o.min_quality = 0.2;
  BoundaryFitResult s;
  for (int r = 0; r < 5; ++r) {
    s = map_boundary_to_contour(c.grid.xy, c.rings, c.slots, active, chains, c.coast, o);
    smooth_boundary_on_contour(c.grid.xy, c.rings, c.slots, active, chains, c.coast, o);
  }
  s = boundary_distance_stats(c.grid.xy, c.rings, chains, c.coast, o);
  EXPECT_EQ(s.on_contour, s.boundary_vertices);
  EXPECT_LT(s.max_distance, 1e-9);
  EXPECT_GT(min_quality(c.grid.xy, c.tris), 0.0);
  EXPECT_EQ(check_block_grid(c.grid), "");
  // Smoothing spreads the vertices along the coast: neighbouring boundary edges differ by less than a factor 3.
  for (int v : chains.vertices) {
    const double a = norm(c.grid.xy[v] - c.grid.xy[chains.prev[v]]), b = norm(c.grid.xy[chains.next[v]] - c.grid.xy[v]);
    EXPECT_LT(std::max(a, b), 3 * std::min(a, b));
  }
}

TEST(BoundaryFitting, NeverDegeneratesATriangle) {
  // A coast far inside the grid: full mapping would crush the boundary cells, so vertices stop part-way.
  FitCase c = fit_case();
  PolylineLoop small;
  for (int i = 0; i < 40; ++i)
    small.points.push_back({2 + 0.3 * std::cos(2 * M_PI * i / 40), 2 + 0.3 * std::sin(2 * M_PI * i / 40)});
  const Coastline coast = Coastline::from_loops({small});
  std::vector<std::uint8_t> active(c.tris.size(), 1);
  const BoundaryChains chains = trace_active_boundary(c.grid.num_nodes(), c.tris, active);
  const double q0 = min_quality(c.grid.xy, c.tris);
  const BoundaryFitResult s = map_boundary_to_contour(c.grid.xy, c.rings, c.slots, active, chains, coast, {});
  EXPECT_GT(s.rejected + s.partial, 0);
  EXPECT_GE(min_quality(c.grid.xy, c.tris), std::min(0.3, q0) - 1e-12);
}

TEST(BoundaryFitting, SeparatesVerticesThatMetOnOnePoint) {
  // Two separate triangles; the slide put vertex 2 onto vertex 5 and moved vertex 1 along with it.
  const std::vector<std::array<int, 3>> tris = {{0, 1, 2}, {3, 4, 5}};
  const std::vector<Vec2> before = {{0, 0}, {1, 0}, {0, 1}, {-1, 2}, {-0.5, 2}, {-0.5, 2.5}};
  std::vector<Vec2> xy = before;
  xy[1] = {2, 0};
  xy[2] = {-0.5, 2.5};
  const OneRings rings = build_one_rings(6, tris);
  const std::vector<std::uint8_t> active(2, 1);
  const BoundaryChains chains = trace_active_boundary(6, tris, active);
  ASSERT_EQ(chains.vertices.size(), 6u);
  // Vertex 2 returns (it moved; 5 did not). The triangle (0, 1, 2) with only 2 returned is a sliver worse than both
  // states, so vertex 1 returns too.
  EXPECT_EQ(separate_coincident_vertices(xy, before, rings, chains), 2);
  EXPECT_EQ(xy, before);

  // A move that meets no other vertex stays.
  xy = before;
  xy[2] = {0, 1.5};
  EXPECT_EQ(separate_coincident_vertices(xy, before, rings, chains), 0);
  EXPECT_EQ(xy[2], (Vec2{0, 1.5}));
}

TEST(Fidelity, ExactGridHasZeroDistanceAndSeesTheIsland) {
  // A 4×4 square grid with a 1×1 hole (island) of masked triangles, against the same coast.
  const BlockGrid g = refine_blocks(test::square_quads({0, 0}, 4, 4), {.n = 5});
  const auto tris = g.triangles();
  std::vector<std::uint8_t> active(tris.size(), 1);
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Vec2 m = (g.xy[tris[t][0]] + g.xy[tris[t][1]] + g.xy[tris[t][2]]) / 3.0;
    if (m.x > 1.5 && m.x < 2.5 && m.y > 1.5 && m.y < 2.5) active[t] = 0;
  }
  const Coastline coast = Coastline::from_loops(
      {{{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {}}, {{{1.5, 1.5}, {1.5, 2.5}, {2.5, 2.5}, {2.5, 1.5}}, {}}});
  BBox box;
  box.add({-1, -1});
  box.add({5, 5});
  const ScalarGrid h(box, 7, 7, 0.25);
  const Fidelity f = measure_fidelity(g.xy, tris, active, coast, h);
  EXPECT_LT(f.hausdorff, 1e-12);
  EXPECT_EQ(f.islands.islands, 1);
  EXPECT_EQ(f.islands.resolvable, 1);
  EXPECT_EQ(f.islands.visible, 1);
  // Without the hole the island is not visible, and the coast → grid distance is the island's half width.
  std::vector<std::uint8_t> all(tris.size(), 1);
  const Fidelity g2 = measure_fidelity(g.xy, tris, all, coast, h);
  EXPECT_EQ(g2.islands.visible, 0);
  EXPECT_EQ(g2.islands.missing, std::vector<int>{1});
  EXPECT_NEAR(g2.coast_to_grid.max, 1.5, 1e-12);
  EXPECT_NEAR(g2.coast_to_grid.max_relative, 1.5 / 0.25, 1e-9);
  EXPECT_LT(g2.grid_to_coast.max, 1e-12);
}

} // namespace
} // namespace bsgen
