#include "bsgen/attributes/grid_attributes.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>
#include <omp.h>

#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "grid_attributes_checks.hpp"
#include "test_support.hpp"

using namespace bsgen;

namespace {

using test::circular_diff;
using test::kI;
using test::kL;
using test::kO;

/// Square [0,4]² contour, S side open sea, the rest land.
Coastline square_coast() {
  PolylineLoop loop;
  loop.points = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  loop.kinds = {kO, kL, kL, kL};
  return Coastline::from_loops({loop});
}

/// grid_mesh(4, 4): node (i, j) = 5j + i, cell (i, j) triangles 2(4j + i) (lower) and +1 (upper).
int nid(int i, int j) { return 5 * j + i; }
int tri(int i, int j, int upper) { return 2 * (4 * j + i) + upper; }

/// grid_mesh(4, 4) with the S side as one open segment (nodes 0 … 4, NETA order).
OceanMesh open_square_mesh() {
  OceanMesh m = test::grid_mesh(4, 4, 1.0);
  m.segments.push_back(test::open_segment({0, 1, 2, 3, 4}));
  return m;
}

} // namespace

TEST(GridAttributesKinds, PriorityAndMajority) {
  EXPECT_EQ(boundary_kind_rank(kO), 0);
  EXPECT_LT(boundary_kind_rank(BoundaryKind::River), boundary_kind_rank(BoundaryKind::Radiation));
  EXPECT_LT(boundary_kind_rank(BoundaryKind::Radiation), boundary_kind_rank(BoundaryKind::Island));
  EXPECT_LT(boundary_kind_rank(BoundaryKind::Island), boundary_kind_rank(kL));
  EXPECT_EQ(boundary_kind_rank(kI), 7);
  std::array<int, kBoundaryKindCount> v{};
  EXPECT_EQ(majority_kind(v), kI);
  v[int(kL)] = 3;
  v[int(kO)] = 2;
  EXPECT_EQ(majority_kind(v), kL);
  v[int(kO)] = 3; // tie → open sea
  EXPECT_EQ(majority_kind(v), kO);
  v = {};
  v[int(BoundaryKind::Island)] = 1;
  v[int(BoundaryKind::Radiation)] = 1;
  EXPECT_EQ(majority_kind(v), BoundaryKind::Radiation);
}

TEST(GridAttributesKinds, MidpointOutvoted) {
  // A tiny open piece right below the edge midpoint: one midpoint lookup would call the edge open, the five samples
  // (x = 0.4, 1.2, 2.0, 2.8, 3.6) vote 4:1 for land.
  PolylineLoop loop;
  loop.points = {{0, 0}, {1.95, 0}, {2.05, 0}, {4, 0}, {4, 4}, {0, 4}};
  loop.kinds = {kL, kO, kL, kL, kL, kL};
  const Coastline c = Coastline::from_loops({loop});
  EXPECT_EQ(c.kind_at({2.0, 0.01}), kO);
  EXPECT_EQ(classify_edge({0, 0.01}, {4, 0.01}, c), kL);
  EXPECT_EQ(classify_edge({1.96, 0.0}, {2.04, 0.0}, c), kO);
  EXPECT_EQ(classify_edge({0, 0}, {1, 1}, Coastline{}), kL); // empty coast: no-flow default
}

TEST(GridAttributesBoundary, AllActiveSquare) {
  const OceanMesh m = test::grid_mesh(4, 4, 1.0);
  const std::vector<std::uint8_t> active(m.triangles.size(), 1);
  const ActiveBoundary b = classify_active_boundary(m.xy, m.triangles, active, square_coast());
  ASSERT_EQ(b.edges.size(), 16u);
  EXPECT_EQ(b.edge_counts[int(kO)], 4);
  EXPECT_EQ(b.edge_counts[int(kL)], 12);
  EXPECT_EQ(b.edge_counts[int(kI)], 0);
  EXPECT_EQ(b.node_counts[int(kO)], 5);
  EXPECT_EQ(b.node_counts[int(kL)], 11);
  EXPECT_EQ(b.node_counts[int(kI)], 9);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(b.edge_kind[tri(i, 0, 0)][0], kO) << i; // S: (i,0) → (i+1,0)
    EXPECT_EQ(b.edge_kind[tri(3, i, 0)][1], kL) << i; // E
    EXPECT_EQ(b.edge_kind[tri(i, 3, 1)][1], kL) << i; // N
    EXPECT_EQ(b.edge_kind[tri(0, i, 1)][2], kL) << i; // W
  }
  for (int i = 0; i <= 4; ++i)
    EXPECT_EQ(b.node_kind[nid(i, 0)], kO) << i; // corners (0,0), (4,0) too: open sea first
  EXPECT_EQ(b.node_kind[nid(0, 1)], kL);
  EXPECT_EQ(b.node_kind[nid(4, 4)], kL);
  EXPECT_EQ(b.node_kind[nid(2, 2)], kI);
  // Deterministic order and orientation: increasing (triangle, local), domain on the left.
  for (std::size_t i = 0; i < b.edges.size(); ++i) {
    const auto& e = b.edges[i];
    if (i > 0) {
      const auto& p = b.edges[i - 1];
      EXPECT_LT(std::pair(p.triangle, p.local), std::pair(e.triangle, e.local));
    }
    EXPECT_EQ(e.a, m.triangles[e.triangle][e.local]);
    EXPECT_EQ(e.b, m.triangles[e.triangle][(e.local + 1) % 3]);
    EXPECT_EQ(b.edge_kind[e.triangle][e.local], e.kind);
  }
  const std::vector<int> codes = exastencils_mask_codes(m.triangles, active, b);
  for (int c : codes)
    EXPECT_EQ(c, 0);
}

TEST(GridAttributesBoundary, MaskedNotchAndCorner) {
  const OceanMesh m = test::grid_mesh(4, 4, 1.0);
  std::vector<std::uint8_t> active(m.triangles.size(), 1);
  // A notch in the open side (cell (1,0)) and the 2×2 NE corner block.
  for (int u = 0; u < 2; ++u) {
    active[tri(1, 0, u)] = 0;
    for (int i = 2; i < 4; ++i)
      for (int j = 2; j < 4; ++j)
        active[tri(i, j, u)] = 0;
  }
  const ActiveBoundary b = classify_active_boundary(m.xy, m.triangles, active, square_coast());
  ASSERT_EQ(b.edges.size(), 18u);
  EXPECT_EQ(b.edge_counts[int(kO)], 6);
  EXPECT_EQ(b.edge_counts[int(kL)], 12);
  // The notch walls are nearest to the open side (distance < 1 vs. ≥ 1 to the land sides).
  EXPECT_EQ(b.edge_kind[tri(0, 0, 0)][1], kO); // x = 1, y ∈ [0,1]
  EXPECT_EQ(b.edge_kind[tri(1, 1, 0)][0], kO); // y = 1, x ∈ [1,2]
  EXPECT_EQ(b.edge_kind[tri(2, 0, 1)][2], kO); // x = 2, y ∈ [0,1]
  // The corner block's walls follow the N and E land sides.
  EXPECT_EQ(b.edge_kind[tri(1, 2, 0)][1], kL); // x = 2, y ∈ [2,3]
  EXPECT_EQ(b.edge_kind[tri(2, 1, 1)][1], kL); // y = 2, x ∈ [2,3]
  EXPECT_EQ(b.edge_kind[tri(1, 2, 1)][0], kI); // interior diagonal
  for (int u = 0; u < 2; ++u)
    EXPECT_EQ(b.edge_kind[tri(3, 3, u)], (std::array{kI, kI, kI})); // masked
  EXPECT_EQ(b.node_counts[int(kO)], 7);
  EXPECT_EQ(b.node_counts[int(kL)], 11);
  EXPECT_EQ(b.node_counts[int(kI)], 7);
  EXPECT_EQ(b.node_kind[nid(1, 1)], kO);
  EXPECT_EQ(b.node_kind[nid(2, 1)], kO);
  EXPECT_EQ(b.node_kind[nid(2, 0)], kO);
  EXPECT_EQ(b.node_kind[nid(2, 2)], kL);
  EXPECT_EQ(b.node_kind[nid(4, 4)], kI); // no longer on the active boundary
  EXPECT_EQ(b.node_kind[nid(3, 3)], kI);

  const std::vector<int> codes = exastencils_mask_codes(m.triangles, active, b);
  std::vector<int> expected(m.triangles.size(), 0);
  expected[tri(1, 0, 0)] = expected[tri(1, 0, 1)] = -1100;
  expected[tri(2, 2, 0)] = expected[tri(2, 2, 1)] = -100;
  expected[tri(3, 2, 0)] = -100;
  expected[tri(3, 2, 1)] = kExastencilsMasked;
  expected[tri(2, 3, 0)] = kExastencilsMasked;
  expected[tri(2, 3, 1)] = -100;
  expected[tri(3, 3, 0)] = expected[tri(3, 3, 1)] = kExastencilsMasked;
  EXPECT_EQ(codes, expected);

  // Same result with one thread.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const ActiveBoundary b1 = classify_active_boundary(m.xy, m.triangles, active, square_coast());
  omp_set_num_threads(threads);
  EXPECT_EQ(b1.edge_kind, b.edge_kind);
  EXPECT_EQ(b1.node_kind, b.node_kind);
}

TEST(GridAttributesBoundary, MaskedTriangleTakesPrioritisedKind) {
  // Mask the SE corner cell [3,4]×[0,1]: its upper triangle touches the wall x = 3 (nearest the open S side) and the
  // wall y = 1 (nearest the E land side); the open sea code wins.
  const OceanMesh m = test::grid_mesh(4, 4, 1.0);
  std::vector<std::uint8_t> active(m.triangles.size(), 1);
  active[tri(3, 0, 0)] = active[tri(3, 0, 1)] = 0;
  const ActiveBoundary b = classify_active_boundary(m.xy, m.triangles, active, square_coast());
  EXPECT_EQ(b.edge_kind[tri(2, 0, 0)][1], kO); // x = 3, y ∈ [0,1]
  EXPECT_EQ(b.edge_kind[tri(3, 1, 0)][0], kL); // y = 1, x ∈ [3,4]
  EXPECT_EQ(b.node_kind[nid(3, 1)], kO);       // on an open and a land edge
  EXPECT_EQ(b.node_kind[nid(3, 0)], kO);
  EXPECT_EQ(b.node_kind[nid(4, 1)], kL);
  EXPECT_EQ(b.node_kind[nid(4, 0)], kI);
  const std::vector<int> codes = exastencils_mask_codes(m.triangles, active, b);
  EXPECT_EQ(codes[tri(3, 0, 1)], -1100);              // upper: both walls
  EXPECT_EQ(codes[tri(3, 0, 0)], kExastencilsMasked); // lower: grid boundary and the masked upper only
}

TEST(GridAttributesBoundary, BadInputThrows) {
  const OceanMesh m = test::grid_mesh(2, 2, 1.0);
  std::vector<std::uint8_t> active(m.triangles.size() - 1, 1);
  EXPECT_THROW(classify_active_boundary(m.xy, m.triangles, active, square_coast()), std::invalid_argument);
  active.push_back(1);
  auto tris = m.triangles;
  tris[0][1] = 99;
  EXPECT_THROW(classify_active_boundary(m.xy, tris, active, square_coast()), std::invalid_argument);
  const ActiveBoundary b = classify_active_boundary(m.xy, m.triangles, active, square_coast());
  EXPECT_THROW(exastencils_mask_codes(m.triangles, std::vector<std::uint8_t>(3, 1), b), std::invalid_argument);
}

TEST(GridAttributesFragments, SideKindsFollowCoast) {
  QuadMesh q;
  q.xy = {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}};
  q.depth = {1, 1, 1, 1, 1, 1};
  q.quads = {{0, 1, 4, 3}, {1, 2, 5, 4}};
  q.boundary = unshared_sides(q, quad_adjacency(q));
  const BlockGrid g = refine_blocks(q, {.n = 5});
  ASSERT_EQ(g.num_fragments(), 2);
  // Open sea along y = 0 for x ≤ 1.25: all of quad 0's S side, one of quad 1's four S edges.
  PolylineLoop loop;
  loop.points = {{0, 0}, {1.25, 0}, {2, 0}, {2, 1}, {0, 1}};
  loop.kinds = {kO, kL, kL, kL, kL};
  const auto kinds = fragment_side_kinds(g, Coastline::from_loops({loop}));
  ASSERT_EQ(kinds.size(), 2u);
  // Expected per quad side (S, E, N, W of the quad as listed).
  const std::array<std::array<BoundaryKind, 4>, 2> quad_side{{{kO, kI, kL, kL}, {kL, kL, kL, kI}}};
  for (int f = 0; f < 2; ++f) {
    const auto& fr = g.fragments[f];
    for (int s = 0; s < 4; ++s) {
      EXPECT_EQ(kinds[f][s], quad_side[fr.quad][(fr.rotation + s) % 4]) << "fragment " << f << " side " << s;
      EXPECT_EQ(kinds[f][s] == kI, fr.sides[s].neighbour >= 0);
    }
  }
  BlockGrid bad = g;
  bad.fragment_nodes.pop_back();
  EXPECT_THROW(fragment_side_kinds(bad, Coastline{}), std::invalid_argument);
}

TEST(GridAttributesDepth, LinearInsideFallbackOutside) {
  OceanMesh m = test::grid_mesh(4, 4, 1.0);
  for (std::size_t v = 0; v < m.xy.size(); ++v)
    m.depth[v] = 3.0 + 2.0 * m.xy[v].x - m.xy[v].y;
  const TriangleLocator loc(m);
  std::vector<Vec2> pts;
  for (int k = 0; k < 200; ++k)
    pts.push_back({0.02 * k, std::fmod(0.37 * k, 4.0)});
  pts.push_back({4.0, 4.0});
  const std::size_t inside = pts.size();
  pts.push_back({5.2, 2.1});   // nearest node (4, 2): 9
  pts.push_back({-1.0, -1.0}); // nearest node (0, 0): 3
  pts.push_back({std::numeric_limits<double>::quiet_NaN(), 0.0});
  const std::vector<double> d = interpolate_depth(pts, m, loc, nullptr);
  ASSERT_EQ(d.size(), pts.size());
  for (std::size_t i = 0; i < inside; ++i)
    EXPECT_NEAR(d[i], 3.0 + 2.0 * pts[i].x - pts[i].y, 1e-12) << i;
  EXPECT_DOUBLE_EQ(d[inside], 9.0);
  EXPECT_DOUBLE_EQ(d[inside + 1], 3.0);
  EXPECT_TRUE(std::isnan(d[inside + 2]));

  BBox box;
  box.add({-2, -2});
  box.add({6, 6});
  const ScalarGrid fb(box, 5, 5, 99.0);
  const std::vector<double> f = interpolate_depth(pts, m, loc, &fb);
  for (std::size_t i = 0; i < inside; ++i)
    EXPECT_EQ(f[i], d[i]);
  EXPECT_DOUBLE_EQ(f[inside], 99.0);
  EXPECT_DOUBLE_EQ(f[inside + 1], 99.0);

  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const std::vector<double> d1 = interpolate_depth(pts, m, loc, nullptr);
  omp_set_num_threads(threads);
  for (std::size_t i = 0; i < inside + 2; ++i)
    EXPECT_EQ(d1[i], d[i]);

  OceanMesh short_depth = m;
  short_depth.depth.pop_back();
  EXPECT_THROW(interpolate_depth(pts, short_depth, loc, nullptr), std::invalid_argument);
  EXPECT_THROW(interpolate_depth(pts, test::grid_mesh(2, 2), loc, nullptr), std::invalid_argument);
}

TEST(GridAttributesForcing, Fort15TableLinearAndPhaseWrap) {
  const OceanMesh in = open_square_mesh();
  const Coastline coast = build_coastline(in);
  io::Fort15 f15;
  io::BoundaryForcingConstituent m2, s2;
  m2.name = "M2";
  m2.frequency = 1.405189e-4;
  s2.name = "S2";
  s2.frequency = 1.454441e-4;
  for (int x = 0; x <= 4; ++x) {
    m2.amplitude.push_back(1.0 + 0.1 * x); // linear, constant phase: the complex value is linear too
    m2.phase_deg.push_back(30.0);
    s2.amplitude.push_back(0.5);
    s2.phase_deg.push_back(x % 2 == 0 ? 350.0 : 10.0);
  }
  f15.boundary_forcing = {m2, s2};
  f15.has_forcing_tables = true;
  f15.forcing_nodes = 5;

  // The new grid: spacing 0.5 over the same square, all active.
  const OceanMesh g = test::grid_mesh(8, 8, 0.5);
  const ActiveBoundary b =
      classify_active_boundary(g.xy, g.triangles, std::vector<std::uint8_t>(g.triangles.size(), 1), coast);
  const NodeForcing nf = interpolate_open_forcing(g.xy, b, in, coast, &f15, nullptr);
  EXPECT_EQ(nf.open_nodes, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  ASSERT_EQ(nf.names, (std::vector<std::string>{"M2", "S2"}));
  EXPECT_EQ(nf.frequency, (std::vector<double>{m2.frequency, s2.frequency}));
  ASSERT_EQ(nf.amplitude.size(), 2u);
  ASSERT_EQ(nf.amplitude[0].size(), g.xy.size());
  const double half_amp = 0.5 * std::cos(10.0 * std::numbers::pi / 180.0);
  for (int v : nf.open_nodes) {
    const double x = g.xy[v].x;
    EXPECT_NEAR(nf.amplitude[0][v], 1.0 + 0.1 * x, 1e-12) << v;
    EXPECT_NEAR(nf.phase_deg[0][v], 30.0, 1e-12) << v;
    const bool at_input_node = v % 2 == 0;
    const int xi = static_cast<int>(std::lround(x));
    EXPECT_NEAR(nf.amplitude[1][v], at_input_node ? 0.5 : half_amp, 1e-12) << v;
    EXPECT_LT(circular_diff(nf.phase_deg[1][v], at_input_node ? (xi % 2 == 0 ? 350.0 : 10.0) : 0.0), 1e-9) << v;
    EXPECT_GE(nf.phase_deg[1][v], 0.0);
    EXPECT_LT(nf.phase_deg[1][v], 360.0);
  }
  for (std::size_t v = 9; v < g.xy.size(); ++v) {
    EXPECT_EQ(nf.amplitude[0][v], 0.0);
    EXPECT_EQ(nf.phase_deg[1][v], 0.0);
  }

  // Inconsistent tables.
  io::Fort15 bad = f15;
  bad.boundary_forcing[1].amplitude.pop_back();
  EXPECT_THROW(interpolate_open_forcing(g.xy, b, in, coast, &bad, nullptr), std::invalid_argument);
  bad = f15;
  bad.boundary_forcing[0].amplitude.push_back(1.0);
  bad.boundary_forcing[0].phase_deg.push_back(1.0);
  EXPECT_THROW(interpolate_open_forcing(g.xy, b, in, coast, &bad, nullptr), std::invalid_argument);
  bad = f15;
  bad.boundary_forcing[1].amplitude.clear();
  bad.boundary_forcing[1].phase_deg.clear();
  EXPECT_THROW(interpolate_open_forcing(g.xy, b, in, coast, &bad, nullptr), std::invalid_argument);
  EXPECT_THROW(interpolate_open_forcing(std::vector<Vec2>(3), b, in, coast, &f15, nullptr), std::invalid_argument);
}

TEST(GridAttributesForcing, Fort17EdgesAveragedAtNodes) {
  const OceanMesh in = open_square_mesh();
  const Coastline coast = build_coastline(in);
  io::Fort17 f17;
  for (int e = 0; e < 4; ++e) {
    io::Fort17Edge edge;
    edge.nodes = {e, e + 1};
    edge.elements = {2 * e, -1};
    f17.edges.push_back(edge);
    f17.sea.push_back(e);
  }
  f17.constituents.push_back({{1.0, 2.0, 3.0, 4.0}, {0.0, 0.0, 0.0, 0.0}});
  // Node values: 1, 1.5, 2.5, 3.5, 4 (means of the adjacent edges); new nodes halfway between.
  const std::vector<double> node_value{1.0, 1.5, 2.5, 3.5, 4.0};
  const OceanMesh g = test::grid_mesh(8, 8, 0.5);
  const ActiveBoundary b =
      classify_active_boundary(g.xy, g.triangles, std::vector<std::uint8_t>(g.triangles.size(), 1), coast);
  const NodeForcing nf = interpolate_open_forcing(g.xy, b, in, coast, nullptr, &f17);
  ASSERT_EQ(nf.names, (std::vector<std::string>{"c0"}));
  EXPECT_EQ(nf.frequency, (std::vector<double>{0.0}));
  for (int v = 0; v <= 8; ++v) {
    const double expect = v % 2 == 0 ? node_value[v / 2] : 0.5 * (node_value[v / 2] + node_value[v / 2 + 1]);
    EXPECT_NEAR(nf.amplitude[0][v], expect, 1e-12) << v;
    EXPECT_LT(circular_diff(nf.phase_deg[0][v], 0.0), 1e-12) << v;
  }
  // A fort.15 with as many constituents (no tables) names them.
  io::Fort15 f15;
  f15.boundary_forcing.resize(1);
  f15.boundary_forcing[0].name = "K1";
  f15.boundary_forcing[0].frequency = 7.29e-5;
  const NodeForcing named = interpolate_open_forcing(g.xy, b, in, coast, &f15, &f17);
  EXPECT_EQ(named.names, (std::vector<std::string>{"K1"}));
  EXPECT_EQ(named.frequency, (std::vector<double>{7.29e-5}));
  EXPECT_EQ(named.amplitude, nf.amplitude);
  // No forcing source: no constituents, open nodes still listed.
  const NodeForcing none = interpolate_open_forcing(g.xy, b, in, coast, &f15, nullptr);
  EXPECT_TRUE(none.names.empty());
  EXPECT_TRUE(none.amplitude.empty());
  EXPECT_EQ(none.open_nodes.size(), 9u);
  // Group size ≠ sea list.
  io::Fort17 bad = f17;
  bad.constituents[0].efa.pop_back();
  EXPECT_THROW(interpolate_open_forcing(g.xy, b, in, coast, nullptr, &bad), std::invalid_argument);
}
