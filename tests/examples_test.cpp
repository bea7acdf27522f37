// Tests of the CGAL polygon mesher and the built-in example domains.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "bsgen/core/error.hpp"
#include "bsgen/examples/barrier_domain.hpp"
#include "bsgen/examples/cgal_mesher.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/examples/mesh_improve.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/mesh/validate.hpp"
#include "bsgen/metrics/quality.hpp"

namespace bsgen {
namespace {

/// Checks the OceanMesh invariants independently of the library's validator.
void expect_valid(const OceanMesh& m) {
  ASSERT_EQ(m.depth.size(), m.xy.size());
  ASSERT_GT(m.triangles.size(), 0u);
  std::vector<int> used(m.xy.size(), 0);
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles) {
    for (int v : t)
      ASSERT_TRUE(v >= 0 && v < static_cast<int>(m.xy.size()));
    ASSERT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    const Vec2 a = m.xy[t[0]], b = m.xy[t[1]], c = m.xy[t[2]];
    const double l2 = std::max({norm2(b - a), norm2(c - b), norm2(a - c)});
    ASSERT_GT(orient2d(a, b, c), 1e-6 * l2) << "clockwise or degenerate triangle";
    for (int k = 0; k < 3; ++k) {
      ++used[t[k]];
      ++directed[{t[k], t[(k + 1) % 3]}];
    }
  }
  for (std::size_t i = 0; i < used.size(); ++i) {
    EXPECT_GT(used[i], 0) << "node " << i << " unused";
    EXPECT_TRUE(std::isfinite(m.depth[i]) && is_finite(m.xy[i]));
  }
  // Edge-manifold and no overlaps: each directed edge once, so each undirected edge in at most 2 triangles.
  for (const auto& [e, n] : directed)
    EXPECT_EQ(n, 1) << "edge " << e.first << "-" << e.second;
}

double min_quality(const OceanMesh& m) {
  double q = 1.0;
  for (const auto& t : m.triangles)
    q = std::min(q, mean_ratio(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]]));
  return q;
}

/// Boundary edges directed with the water on the left (those whose reverse is in no triangle).
std::set<std::pair<int, int>> boundary_edge_set(const OceanMesh& m) {
  std::set<std::pair<int, int>> d;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      d.insert({t[k], t[(k + 1) % 3]});
  std::set<std::pair<int, int>> b;
  for (const auto& [a, c] : d)
    if (!d.count({c, a})) b.insert({a, c});
  return b;
}

struct Loop {
  std::vector<int> nodes;
  double area = 0.0; // > 0 outer, < 0 island
};

std::vector<Loop> loops_of(const OceanMesh& m) {
  const auto b = boundary_edge_set(m);
  std::map<int, int> next;
  for (const auto& [a, c] : b) {
    EXPECT_FALSE(next.count(a)) << "boundary node " << a << " with two outgoing boundary edges";
    next[a] = c;
  }
  std::set<int> seen;
  std::vector<Loop> loops;
  for (const auto& [start, unused] : next) {
    if (seen.count(start)) continue;
    Loop L;
    int v = start;
    do {
      seen.insert(v);
      L.nodes.push_back(v);
      v = next.at(v);
    } while (v != start && L.nodes.size() <= next.size());
    for (std::size_t i = 0; i < L.nodes.size(); ++i)
      L.area += 0.5 * cross(m.xy[L.nodes[i]], m.xy[L.nodes[(i + 1) % L.nodes.size()]]);
    loops.push_back(std::move(L));
  }
  return loops;
}

/// Every boundary edge is named by exactly one segment, in the water-on-the-left direction, and segments name only
/// boundary edges.
void expect_segments_cover_boundary(const OceanMesh& m) {
  const auto b = boundary_edge_set(m);
  std::map<std::pair<int, int>, int> named;
  for (const auto& s : m.segments) {
    ASSERT_GE(s.nodes.size(), 2u);
    const std::size_t n = s.nodes.size();
    for (std::size_t i = 0; i + 1 < n + (s.closed ? 1 : 0); ++i)
      ++named[{s.nodes[i], s.nodes[(i + 1) % n]}];
  }
  for (const auto& e : b)
    EXPECT_EQ(named[e], 1) << "boundary edge " << e.first << "-" << e.second;
  for (const auto& [e, n] : named)
    EXPECT_TRUE(b.count(e)) << "segment edge " << e.first << "-" << e.second;
}

void expect_identical(const OceanMesh& a, const OceanMesh& b) {
  ASSERT_EQ(a.xy.size(), b.xy.size());
  ASSERT_EQ(a.triangles, b.triangles);
  for (std::size_t i = 0; i < a.xy.size(); ++i) {
    ASSERT_EQ(a.xy[i], b.xy[i]);
    ASSERT_EQ(a.depth[i], b.depth[i]);
  }
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    EXPECT_EQ(a.segments[s].nodes, b.segments[s].nodes);
    EXPECT_EQ(a.segments[s].kind, b.segments[s].kind);
    EXPECT_EQ(a.segments[s].closed, b.segments[s].closed);
  }
  EXPECT_EQ(a.title, b.title);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---------------------------------------------------------------------------------------------------------------------

TEST(ExamplesMesher, SquareWithIslandKindsAndOrientation) {
  PolygonDomain d;
  // Outer given clockwise (normalised by the mesher); the east edge is open sea.
  d.outer.points = {{0, 0}, {0, 100}, {100, 100}, {100, 0}};
  d.outer.edge_kinds = {BoundaryKind::Land, BoundaryKind::Land, BoundaryKind::OpenSea, BoundaryKind::Land};
  d.islands.push_back(
      {{{40, 40}, {60, 40}, {60, 60}, {40, 60}}, std::vector<BoundaryKind>(4, BoundaryKind::Island), {}});
  d.size = [](Vec2 p) { return 5.0 + 0.1 * p.x; };
  d.depth = [](Vec2 p) { return 1.0 + p.x; };
  d.title = "square";
  MesherResult st;
  const OceanMesh m = mesh_polygon_domain(d, {}, &st);
  expect_valid(m);
  EXPECT_GE(min_quality(m), 0.5);
  EXPECT_DOUBLE_EQ(st.min_quality, min_quality(m));
  EXPECT_EQ(m.title, "square");
  EXPECT_EQ(m.crs.kind, CoordinateKind::Cartesian);
  for (std::size_t i = 0; i < m.xy.size(); ++i)
    EXPECT_DOUBLE_EQ(m.depth[i], 1.0 + m.xy[i].x);
  // No node inside the island; the water area is 100² − 20².
  double area = 0.0;
  for (const auto& t : m.triangles)
    area += 0.5 * orient2d(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]]);
  EXPECT_NEAR(area, 10000.0 - 400.0, 1e-6);
  for (Vec2 p : m.xy)
    EXPECT_FALSE(p.x > 40 + 1e-9 && p.x < 60 - 1e-9 && p.y > 40 + 1e-9 && p.y < 60 - 1e-9);
  const auto loops = loops_of(m);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(std::count_if(loops.begin(), loops.end(), [](const Loop& l) { return l.area < 0; }), 1);
  expect_segments_cover_boundary(m);
  // Segments: open sea first (edge 2, (100,100)→(100,0) as given clockwise: the east side), then land, then the island.
  ASSERT_EQ(m.segments.size(), 3u);
  EXPECT_EQ(m.segments[0].kind, BoundaryKind::OpenSea);
  EXPECT_EQ(m.segments[0].source, SegmentSource::OpenList);
  EXPECT_FALSE(m.segments[0].closed);
  for (int v : m.segments[0].nodes)
    EXPECT_DOUBLE_EQ(m.xy[v].x, 100.0);
  EXPECT_EQ(m.xy[m.segments[0].nodes.front()], (Vec2{100, 0})); // water on the left: south → north
  EXPECT_EQ(m.xy[m.segments[0].nodes.back()], (Vec2{100, 100}));
  EXPECT_EQ(m.segments[1].kind, BoundaryKind::Land);
  EXPECT_EQ(m.segments[1].source, SegmentSource::LandList);
  EXPECT_EQ(m.segments[1].code, 0);
  EXPECT_FALSE(m.segments[1].closed);
  EXPECT_EQ(m.segments[1].nodes.front(), m.segments[0].nodes.back());
  EXPECT_EQ(m.segments[1].nodes.back(), m.segments[0].nodes.front());
  EXPECT_EQ(m.segments[2].kind, BoundaryKind::Island);
  EXPECT_EQ(m.segments[2].code, 1);
  EXPECT_TRUE(m.segments[2].closed);
  // Finer near x = 0: more nodes on the west edge than on the east edge.
  int west = 0, east = 0;
  for (Vec2 p : m.xy)
    west += p.x == 0.0, east += p.x == 100.0;
  EXPECT_GT(west, east);
}

TEST(ExamplesMesher, RejectsMalformedDomains) {
  auto base = [] {
    PolygonDomain d;
    d.outer.points = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    d.outer.edge_kinds.assign(4, BoundaryKind::Land);
    d.size = [](Vec2) { return 1.0; };
    d.depth = [](Vec2) { return 1.0; };
    return d;
  };
  EXPECT_NO_THROW(mesh_polygon_domain(base()));
  auto d = base();
  d.outer.edge_kinds.pop_back();
  EXPECT_THROW(mesh_polygon_domain(d), OptionError);
  d = base();
  d.outer.points = {{0, 0}, {10, 10}, {10, 0}, {0, 10}}; // bow tie
  EXPECT_THROW(mesh_polygon_domain(d), OptionError);
  d = base();
  d.islands.push_back({{{20, 20}, {21, 20}, {21, 21}}, std::vector<BoundaryKind>(3, BoundaryKind::Island), {}});
  EXPECT_THROW(mesh_polygon_domain(d), OptionError); // outside
  d = base();
  d.islands.push_back({{{5, 5}, {12, 5}, {5, 6}}, std::vector<BoundaryKind>(3, BoundaryKind::Island), {}});
  EXPECT_THROW(mesh_polygon_domain(d), OptionError); // crosses the coast
  d = base();
  d.size = [](Vec2) { return -1.0; };
  EXPECT_THROW(mesh_polygon_domain(d), OptionError);
  d = base();
  d.size = [](Vec2) { return 1e-3; };
  MesherOptions small;
  small.max_triangles = 10000;
  EXPECT_THROW(mesh_polygon_domain(d, small), OptionError);
  d = base();
  d.depth = nullptr;
  EXPECT_THROW(mesh_polygon_domain(d), OptionError);
  d = base();
  d.outer.points[1] = {NAN, 0};
  EXPECT_THROW(mesh_polygon_domain(d), OptionError);
}

TEST(ExamplesDomains, NamesAndOptionErrors) {
  EXPECT_EQ(example_names(), (std::vector<std::string>{"archipelago", "barrier", "harbour", "inlet"}));
  EXPECT_THROW(make_example({"barrier", -1.0, 1}), OptionError);
  EXPECT_THROW(make_example({"barrier", 1e4, 1}), OptionError);
  EXPECT_THROW(make_example({"atlantis", 0, 1}), OptionError);
  EXPECT_THROW(make_example({"harbour", -5, 1}), OptionError);
  EXPECT_THROW(make_example({"harbour", NAN, 1}), OptionError);
  EXPECT_THROW(make_example({"harbour", 1e9, 1}), OptionError);
  EXPECT_THROW(make_example({"archipelago", 1e6, 1}), OptionError);
  EXPECT_THROW(describe_archipelago(1, -1.0), OptionError);
  try {
    make_example({"harbour", 10.0, 1}); // ~2·10⁸ triangles
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("triangles"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_example({"archipelago", 20.0, 1}), OptionError);
}

TEST(ExamplesDomains, HarbourGeometryDepthAndSegments) {
  using G = HarbourGeometry;
  const auto t0 = std::chrono::steady_clock::now();
  const OceanMesh m = make_example({"harbour", 0, 1});
  std::printf("[harbour default] %zu nodes, %zu triangles, %.3f s, min q %.3f\n", m.num_nodes(), m.num_triangles(),
              seconds_since(t0), min_quality(m));
  expect_valid(m);
  EXPECT_GE(min_quality(m), 0.5);
  EXPECT_GT(m.num_triangles(), 800u);
  EXPECT_LT(m.num_triangles(), 6000u);
  const auto loops = loops_of(m);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_GT(loops[0].area, 0.0);
  int inner = 0, outer = 0;
  for (int v : loops[0].nodes) {
    const Vec2 p = m.xy[v];
    const double r = norm(p);
    const bool on_inner = std::fabs(r - G::inner_radius) <= 1e-6 * G::inner_radius;
    const bool on_outer = std::fabs(r - G::outer_radius) <= 1e-6 * G::outer_radius;
    const bool on_side =
        (p.x == 0.0 || p.y == 0.0) && r >= G::inner_radius * (1 - 1e-12) && r <= G::outer_radius * (1 + 1e-12);
    EXPECT_TRUE(on_inner || on_outer || on_side) << "boundary node at (" << p.x << ", " << p.y << ")";
    EXPECT_TRUE(p.x >= 0.0 && p.y >= 0.0);
    if (on_inner) {
      EXPECT_NEAR(m.depth[v], G::inner_depth, 1e-9);
      ++inner;
    }
    if (on_outer) {
      EXPECT_NEAR(m.depth[v], G::outer_depth, 1e-9);
      ++outer;
    }
  }
  // Arcs discretised at ≈ 5 km: π/2·r/h nodes.
  EXPECT_GE(inner, 20);
  EXPECT_GE(outer, 48);
  double dmin = 1e9, dmax = 0;
  for (double z : m.depth)
    dmin = std::min(dmin, z), dmax = std::max(dmax, z);
  EXPECT_NEAR(dmin, 3.048, 1e-9);
  EXPECT_NEAR(dmax, 19.05, 1e-9);
  for (const Vec2 p : m.xy) {
    const double r = norm(p);
    EXPECT_TRUE(r >= G::inner_radius * (1 - 1e-9) && r <= G::outer_radius * (1 + 1e-9));
  }
  expect_segments_cover_boundary(m);
  ASSERT_EQ(m.segments.size(), 2u);
  const auto& open = m.segments[0];
  EXPECT_EQ(open.kind, BoundaryKind::OpenSea);
  EXPECT_EQ(open.source, SegmentSource::OpenList);
  EXPECT_FALSE(open.closed);
  for (int v : open.nodes)
    EXPECT_NEAR(norm(m.xy[v]), G::outer_radius, 1e-6 * G::outer_radius);
  EXPECT_EQ(m.xy[open.nodes.front()], (Vec2{G::outer_radius, 0.0}));
  EXPECT_EQ(m.xy[open.nodes.back()], (Vec2{0.0, G::outer_radius}));
  const auto& land = m.segments[1];
  EXPECT_EQ(land.kind, BoundaryKind::Land);
  EXPECT_EQ(land.source, SegmentSource::LandList);
  EXPECT_FALSE(land.closed);
  EXPECT_EQ(land.nodes.front(), open.nodes.back());
  EXPECT_EQ(land.nodes.back(), open.nodes.front());
}

TEST(ExamplesDomains, HarbourTriangleCountScalesAsInverseSquareOfSize) {
  const auto coarse = make_example({"harbour", 6000.0, 1});
  const auto t0 = std::chrono::steady_clock::now();
  const auto fine = make_example({"harbour", 3000.0, 1});
  std::printf("[harbour 3 km] %zu triangles, %.3f s\n", fine.num_triangles(), seconds_since(t0));
  expect_valid(fine);
  EXPECT_GE(min_quality(fine), 0.5);
  const double ratio = static_cast<double>(fine.num_triangles()) / coarse.num_triangles();
  EXPECT_GT(ratio, 3.2);
  EXPECT_LT(ratio, 4.8);
}

TEST(ExamplesDomains, HarbourIsDeterministic) {
  expect_identical(make_example({"harbour", 4000.0, 1}), make_example({"harbour", 4000.0, 1}));
}

/// Everything the archipelago promises, for one seed.
void check_archipelago(unsigned seed) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  const ArchipelagoLayout L = describe_archipelago(seed);
  const auto t0 = std::chrono::steady_clock::now();
  const OceanMesh m = make_example({"archipelago", 0, seed});
  std::printf("[archipelago seed %u] %zu nodes, %zu triangles, %.3f s, min q %.3f, draw %u\n", seed, m.num_nodes(),
              m.num_triangles(), seconds_since(t0), min_quality(m), L.draw);
  expect_valid(m);
  EXPECT_GE(min_quality(m), 0.5);
  EXPECT_GT(m.num_triangles(), 1000u);
  EXPECT_LT(m.num_triangles(), 15000u);

  // Extent ≈ 200 km × 150 km.
  BBox box;
  for (Vec2 p : m.xy)
    box.add(p);
  EXPECT_NEAR(box.size().x, 200000.0, 30000.0);
  EXPECT_NEAR(box.size().y, 150000.0, 30000.0);
  EXPECT_DOUBLE_EQ(box.hi.x, L.open_sea_x);

  // Islands: one loop per island, matching the layout's boxes; 1 large, 3 medium, ≥ 3 small (< 2.5 km across).
  ASSERT_EQ(L.islands.size(), 7u);
  const auto loops = loops_of(m);
  std::vector<const Loop*> holes;
  for (const auto& l : loops)
    if (l.area < 0) holes.push_back(&l);
  ASSERT_EQ(holes.size(), L.islands.size());
  EXPECT_EQ(loops.size(), L.islands.size() + 1);
  int large = 0, medium = 0, small = 0;
  for (const auto& isl : L.islands) {
    const double w = std::max(isl.box.size().x, isl.box.size().y);
    const auto [lo, hi] = isl.cls == IslandClass::Large    ? std::pair{25000.0, 40000.0}
                          : isl.cls == IslandClass::Medium ? std::pair{4000.0, 12000.0}
                                                           : std::pair{800.0, 2500.0};
    large += isl.cls == IslandClass::Large;
    medium += isl.cls == IslandClass::Medium;
    small += isl.cls == IslandClass::Small;
    EXPECT_GT(w, lo);
    EXPECT_LT(w, hi);
    int matches = 0;
    for (const Loop* l : holes) {
      BBox lb;
      for (int v : l->nodes)
        lb.add(m.xy[v]);
      matches += distance(lb.lo, isl.box.lo) < 1e-6 && distance(lb.hi, isl.box.hi) < 1e-6;
    }
    EXPECT_EQ(matches, 1) << "island at (" << isl.centre.x << ", " << isl.centre.y << ")";
  }
  EXPECT_EQ(large, 1);
  EXPECT_EQ(medium, 3);
  EXPECT_GE(small, 3);
  // No two islands' boxes touch.
  for (std::size_t i = 0; i < L.islands.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const BBox &a = L.islands[i].box, &b = L.islands[j].box;
      EXPECT_TRUE(a.hi.x < b.lo.x || b.hi.x < a.lo.x || a.hi.y < b.lo.y || b.hi.y < a.lo.y);
    }

  // The strait: 2–4 local sizes wide, walls exactly at y0 and y0 + width, water across it, ≥ 2 element rows.
  EXPECT_GE(L.strait_width / L.strait_size, 2.0);
  EXPECT_LE(L.strait_width / L.strait_size, 4.0);
  const double y0 = L.strait_y0, y1 = L.strait_y0 + L.strait_width, tol = 1e-6;
  auto in_strait_x = [&](Vec2 p) { return p.x > L.strait_x0 + tol && p.x < L.strait_x1 - tol; };
  std::set<int> bnodes;
  for (const auto& l : loops)
    bnodes.insert(l.nodes.begin(), l.nodes.end());
  std::vector<char> south_wall(m.xy.size(), 0), north_wall(m.xy.size(), 0);
  int south_n = 0, north_n = 0;
  for (int v : bnodes) {
    const Vec2 p = m.xy[v];
    if (!in_strait_x(p)) continue;
    if (std::fabs(p.y - y0) < tol) south_wall[v] = 1, ++south_n;
    if (std::fabs(p.y - y1) < tol) north_wall[v] = 1, ++north_n;
    EXPECT_FALSE(p.y > y0 + tol && p.y < y1 - tol) << "boundary node inside the strait";
  }
  EXPECT_GE(south_n, 40);
  EXPECT_GE(north_n, 40);
  for (const auto& t : m.triangles) {
    const bool s = south_wall[t[0]] || south_wall[t[1]] || south_wall[t[2]];
    const bool n = north_wall[t[0]] || north_wall[t[1]] || north_wall[t[2]];
    EXPECT_FALSE(s && n) << "a triangle spans the strait alone";
  }
  // Water along the whole strait: each of 10 stations has an interior node within one local size.
  for (int k = 0; k < 10; ++k) {
    const double x = L.strait_x0 + (k + 0.5) * (L.strait_x1 - L.strait_x0) / 10;
    bool found = false;
    for (std::size_t v = 0; v < m.xy.size() && !found; ++v)
      found = !bnodes.count(static_cast<int>(v)) && std::fabs(m.xy[v].x - x) < L.strait_size && m.xy[v].y > y0 + tol &&
              m.xy[v].y < y1 - tol;
    EXPECT_TRUE(found) << "no interior node in the strait near x = " << x;
  }
  // Narrowest water between the large island and the mainland = the strait width.
  const Loop* outer_loop = nullptr;
  const Loop* large_loop = nullptr;
  for (const auto& l : loops) {
    if (l.area > 0) outer_loop = &l;
    BBox lb;
    for (int v : l.nodes)
      lb.add(m.xy[v]);
    if (l.area < 0 && distance(lb.lo, L.islands[0].box.lo) < 1e-6) large_loop = &l;
  }
  ASSERT_TRUE(outer_loop && large_loop);
  double gap = std::numeric_limits<double>::infinity();
  for (int a : large_loop->nodes)
    for (int b : outer_loop->nodes)
      gap = std::min(gap, distance(m.xy[a], m.xy[b]));
  EXPECT_GE(gap, L.strait_width * (1 - 1e-9));
  EXPECT_LE(gap, L.strait_width * 1.05);

  // Segments: open sea (x = 200 km), mainland, seven closed island loops.
  expect_segments_cover_boundary(m);
  int open = 0, land = 0, island = 0;
  for (const auto& s : m.segments) {
    if (s.kind == BoundaryKind::OpenSea) {
      ++open;
      EXPECT_EQ(s.source, SegmentSource::OpenList);
      EXPECT_FALSE(s.closed);
      for (int v : s.nodes)
        EXPECT_DOUBLE_EQ(m.xy[v].x, L.open_sea_x);
    } else if (s.kind == BoundaryKind::Land) {
      ++land;
      EXPECT_FALSE(s.closed);
    } else if (s.kind == BoundaryKind::Island) {
      ++island;
      EXPECT_TRUE(s.closed);
      EXPECT_EQ(s.code, 1);
    }
  }
  EXPECT_EQ(open, 1);
  EXPECT_EQ(land, 1);
  EXPECT_EQ(island, 7);
  EXPECT_EQ(m.segments.front().kind, BoundaryKind::OpenSea);

  // Depth: 5 m on land vertices, deeper offshore, capped at 250 m.
  double dmin = 1e9, dmax = 0;
  for (double z : m.depth)
    dmin = std::min(dmin, z), dmax = std::max(dmax, z);
  EXPECT_NEAR(dmin, 5.0, 1e-9);
  EXPECT_GT(dmax, 100.0);
  EXPECT_LE(dmax, 250.0);
}

TEST(ExamplesDomains, ArchipelagoSeeds1To8) {
  for (unsigned seed = 1; seed <= 8; ++seed)
    check_archipelago(seed);
}

TEST(ExamplesDomains, ArchipelagoSeedChangesShapesDeterministically) {
  const auto a = describe_archipelago(1), b = describe_archipelago(2), a2 = describe_archipelago(1);
  EXPECT_NE(a.outer, b.outer);
  EXPECT_NE(a.islands[1].centre, b.islands[1].centre);
  EXPECT_EQ(a.outer, a2.outer);
  expect_identical(make_example({"archipelago", 0, 5}), make_example({"archipelago", 0, 5}));
}

TEST(ExamplesDomains, ArchipelagoTriangleCountScalesAsInverseSquareOfSize) {
  const auto coarse = make_example({"archipelago", 0, 2});
  const auto t0 = std::chrono::steady_clock::now();
  const auto fine = make_example({"archipelago", 1500.0, 2});
  std::printf("[archipelago 1.5 km] %zu triangles, %.3f s\n", fine.num_triangles(), seconds_since(t0));
  expect_valid(fine);
  EXPECT_GE(min_quality(fine), 0.5);
  const double ratio = static_cast<double>(fine.num_triangles()) / coarse.num_triangles();
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
}

TEST(ExamplesDomains, LibraryValidatorAcceptsExamplesUnchanged) {
  for (const auto& opt : {ExampleOptions{"harbour", 0, 1}, ExampleOptions{"archipelago", 0, 4}}) {
    const OceanMesh m = make_example(opt);
    OceanMesh copy = m;
    SourceLines lines;
    Diagnostics diag;
    EXPECT_NO_THROW(validate_mesh(copy, opt.name, lines, diag));
    EXPECT_TRUE(diag.warnings.empty()) << opt.name << ": " << (diag.warnings.empty() ? "" : diag.warnings.front());
    EXPECT_EQ(copy.triangles, m.triangles);
  }
}

TEST(ExamplesDomains, BarrierHasItsFeatures) {
  const BarrierLayout L = describe_barrier();
  const OceanMesh m = make_example({"barrier", 0.0, 1});
  EXPECT_GT(m.num_triangles(), 4000u);
  EXPECT_LT(m.num_triangles(), 20000u);
  const auto loops = boundary_loops(m);
  int islands = 0;
  for (const auto& l : loops)
    islands += l.is_island();
  EXPECT_EQ(islands, 3);
  EXPECT_EQ(loops.size(), 4u);
  EXPECT_EQ(connected_components(m).count, 1) << "the lagoon joins the sea through the inlet";
  const TriangleLocator loc(m);
  EXPECT_GE(loc.locate(L.lagoon_point()), 0);
  EXPECT_GE(loc.locate(L.sea_point()), 0);
  EXPECT_LT(loc.locate(L.head_point()), 0);
  for (const Vec2 c : L.island_centres)
    EXPECT_LT(loc.locate(c), 0);
  for (double x = 1000.0; x < L.spit_tip_x; x += 1000.0) {
    EXPECT_LT(loc.locate(L.spit_point(x)), 0) << x;
    EXPECT_GE(L.spit_width(x), L.spit_width_min - 1e-9);
    EXPECT_LE(L.spit_width(x), L.spit_width_max + 1e-9);
  }
  // The neck is land, and water lies either side of it.
  EXPECT_LT(loc.locate({L.neck_x, 20500.0}), 0);
  EXPECT_GE(loc.locate({L.neck_x - 500.0, 20500.0}), 0);
  EXPECT_GE(loc.locate({L.neck_x + 500.0, 20500.0}), 0);
  EXPECT_GT(quality_stats(triangle_quality(m)).min, 0.5);
}

} // namespace
} // namespace bsgen
