#include <algorithm>
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <omp.h>

#include "bsgen/core/error.hpp"
#include "bsgen/fields/harmonic_extension.hpp"
#include "bsgen/fields/size_field.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

// n×n nodes on [0, side]², each cell split along its diagonal, CCW.
OceanMesh structured_square(int n, double side) {
  OceanMesh m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      m.xy.push_back({side * i / (n - 1), side * j / (n - 1)});
  m.depth.assign(m.xy.size(), 10.0);
  auto id = [n](int i, int j) { return i * n + j; };
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// An L-shaped domain (the square minus its upper-right quarter) so that the extension has a re-entrant region.
OceanMesh l_shape(int n, double side) {
  OceanMesh m = structured_square(n, side);
  std::vector<std::array<int, 3>> keep;
  for (const auto& t : m.triangles) {
    const Vec2 c = (m.xy[t[0]] + m.xy[t[1]] + m.xy[t[2]]) / 3.0;
    if (!(c.x > side / 2 && c.y > side / 2)) keep.push_back(t);
  }
  m.triangles = keep; // nodes of the removed quarter stay unused, which the field builders tolerate
  return m;
}

double linear(Vec2 p) { return 2.0 + 0.3 * p.x + 0.1 * p.y; }

TEST(SizeFieldTest, VertexMeanEdgeLengthByHand) {
  OceanMesh m;
  m.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.depth.assign(4, 1.0);
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const auto h = vertex_mean_edge_length(m);
  EXPECT_NEAR(h[0], (2.0 + std::sqrt(2.0)) / 3.0, 1e-15); // edges to 1, 2 (diagonal), 3; the diagonal once
  EXPECT_NEAR(h[1], 1.0, 1e-15);
  EXPECT_NEAR(h[2], (2.0 + std::sqrt(2.0)) / 3.0, 1e-15);
  EXPECT_NEAR(h[3], 1.0, 1e-15);
}

TEST(SizeFieldTest, GridGeometry) {
  const OceanMesh m = structured_square(11, 10.0); // h = 1 at corners… ≥ 1 everywhere
  const auto h = vertex_mean_edge_length(m);
  FieldOptions o;
  const ScalarGrid g = field_grid(m, h, o);
  EXPECT_DOUBLE_EQ(g.box().lo.x, -1.0);
  EXPECT_DOUBLE_EQ(g.box().hi.y, 11.0);
  EXPECT_LE(g.hx(), 1.0 + 1e-12); // resolves the small elements: spacing ≤ the 5 % quantile of h (= 1)
  o.max_nodes = 100;
  o.min_nodes_per_side = 2;
  const ScalarGrid c = field_grid(m, h, o);
  EXPECT_LE(c.nx() * c.ny(), 100);
  EXPECT_GE(c.nx() * c.ny(), 64);
  o.nx = 7;
  o.ny = 9;
  const ScalarGrid e = field_grid(m, h, o);
  EXPECT_EQ(e.nx(), 7);
  EXPECT_EQ(e.ny(), 9);
  o = {};
  o.cells_per_min_h = 0;
  EXPECT_THROW(field_grid(m, h, o), OptionError);
  EXPECT_THROW(field_grid(OceanMesh{}, {}, FieldOptions{}), OptionError);
}

TEST(SizeFieldTest, LinearFieldReproducedInsideMesh) {
  const OceanMesh m = l_shape(9, 8.0);
  std::vector<double> v;
  for (Vec2 p : m.xy)
    v.push_back(linear(p));
  const ScalarGrid geometry(BBox{{-0.8, -0.8}, {8.8, 8.8}}, 49, 49);
  const ScalarGrid g = build_field(m, v, geometry);
  int inside = 0;
  for (int i = 0; i < g.nx(); ++i)
    for (int j = 0; j < g.ny(); ++j) {
      const Vec2 p = g.node(i, j);
      const double e = 1e-9; // node coordinates carry round-off
      const bool in = p.x >= -e && p.y >= -e && p.x <= 8 + e && p.y <= 8 + e && !(p.x > 4 + e && p.y > 4 + e);
      if (!in) continue;
      ++inside;
      EXPECT_NEAR(g.at(i, j), linear(p), 1e-12) << p.x << " " << p.y;
    }
  EXPECT_EQ(inside, 1281); // 41² − 20² nodes in the closed L
  // Bilinear interpolation of a linear field is exact in cells whose nodes are all inside.
  EXPECT_NEAR(g.value({1.234, 2.345}), linear({1.234, 2.345}), 1e-12);
}

TEST(SizeFieldTest, ConstantStaysConstantAndBounded) {
  const OceanMesh m = l_shape(9, 8.0);
  const ScalarGrid geometry(BBox{{-0.8, -0.8}, {8.8, 8.8}}, 40, 37);
  const ScalarGrid c = build_field(m, std::vector<double>(m.xy.size(), 3.5), geometry);
  for (double x : c.values())
    EXPECT_NEAR(x, 3.5, 1e-12);
  // Non-linear values: the field stays inside [min, max] of the vertex values (maximum principle).
  std::vector<double> v;
  for (Vec2 p : m.xy)
    v.push_back(1.0 + std::sin(p.x) * std::cos(0.7 * p.y) + 0.1 * p.x * p.y);
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& t : m.triangles)
    for (int k : t)
      lo = std::min(lo, v[k]), hi = std::max(hi, v[k]);
  const ScalarGrid g = build_field(m, v, geometry);
  for (double x : g.values()) {
    EXPECT_GE(x, lo);
    EXPECT_LE(x, hi);
  }
}

TEST(SizeFieldTest, ExtensionIsHarmonic) {
  const OceanMesh m = l_shape(9, 8.0);
  std::vector<double> v;
  for (Vec2 p : m.xy)
    v.push_back(1.0 + p.x * p.x + 0.5 * p.y);
  const ScalarGrid geometry(BBox{{-1.6, -1.6}, {9.6, 9.6}}, 113, 113);
  ScalarGrid g(geometry.box(), geometry.nx(), geometry.ny());
  std::vector<std::uint8_t> fixed;
  const std::size_t nfixed = rasterise(m, v, g, fixed);
  EXPECT_GT(nfixed, 0u);
  HarmonicOptions ho;
  ho.tolerance = 1e-9;
  const HarmonicResult r = harmonic_extension(g, fixed, ho);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.levels, 1);
  const int nx = g.nx(), ny = g.ny();
  double worst = 0.0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      if (fixed[g.index(i, j)]) continue;
      double s = 0;
      int n = 0;
      if (i > 0) s += g.at(i - 1, j), ++n;
      if (i + 1 < nx) s += g.at(i + 1, j), ++n;
      if (j > 0) s += g.at(i, j - 1), ++n;
      if (j + 1 < ny) s += g.at(i, j + 1), ++n;
      worst = std::max(worst, std::abs(g.at(i, j) - s / n));
    }
  EXPECT_LT(worst, 1e-6 * 70.0); // discrete Laplace residual, relative to the field's scale (max ≈ 70)
}

// The pair solve (size and depth in one SIMD sweep) must give exactly the fields of two single solves, also when the
// two fields converge after different numbers of iterations (one is constant, so its lane is frozen at once).
TEST(SizeFieldTest, PairSolveBitIdenticalToSingleSolves) {
  const OceanMesh m = l_shape(9, 8.0);
  std::vector<double> a, b, c(m.xy.size(), 7.0);
  for (Vec2 p : m.xy) {
    a.push_back(1.0 + p.x * p.x + 0.5 * p.y);
    b.push_back(std::sin(p.x) + 3.0 * std::cos(0.3 * p.y));
  }
  const ScalarGrid geometry(BBox{{-1.6, -1.6}, {9.6, 9.6}}, 113, 97);
  for (const auto* second : {&b, &c}) {
    ScalarGrid ga(geometry.box(), geometry.nx(), geometry.ny()), gb = ga, sa = ga, sb = ga;
    std::vector<std::uint8_t> fixed, fixed2;
    rasterise(m, a, ga, fixed);
    rasterise(m, *second, gb, fixed2);
    EXPECT_EQ(fixed, fixed2);
    sa = ga, sb = gb;
    const HarmonicResult ra = harmonic_extension(sa, fixed);
    const HarmonicResult rb = harmonic_extension(sb, fixed);
    const auto r = harmonic_extension_pair(ga, gb, fixed);
    EXPECT_EQ(ga.values(), sa.values());
    EXPECT_EQ(gb.values(), sb.values());
    EXPECT_EQ(r[0].iterations, ra.iterations);
    EXPECT_EQ(r[1].iterations, rb.iterations);
    EXPECT_TRUE(r[0].converged && r[1].converged);
  }
  ScalarGrid small(BBox{{0, 0}, {1, 1}}, 4, 4);
  ScalarGrid other(BBox{{0, 0}, {1, 1}}, 5, 4);
  EXPECT_THROW(harmonic_extension_pair(small, other, std::vector<std::uint8_t>(16, 1)), OptionError);
}

// Rasterisation steps the barycentric coordinates along grid columns: the values must still match the direct
// barycentric interpolation of the containing triangle on an irregular mesh.
TEST(SizeFieldTest, RasteriseMatchesDirectBarycentrics) {
  OceanMesh m = structured_square(7, 6.0);
  for (std::size_t v = 0; v < m.xy.size(); ++v) // jitter the interior nodes deterministically
    if (m.xy[v].x > 0 && m.xy[v].x < 6 && m.xy[v].y > 0 && m.xy[v].y < 6)
      m.xy[v] += Vec2{0.21 * std::sin(3.0 * v), 0.17 * std::cos(5.0 * v)};
  std::vector<double> val;
  for (std::size_t v = 0; v < m.xy.size(); ++v)
    val.push_back(std::cos(1.3 * v) * 10.0);
  ScalarGrid g(BBox{{-0.5, -0.5}, {6.5, 6.5}}, 141, 131);
  std::vector<std::uint8_t> fixed;
  const std::size_t n = rasterise(m, val, g, fixed);
  std::size_t count = 0, checked = 0;
  for (int i = 0; i < g.nx(); ++i)
    for (int j = 0; j < g.ny(); ++j) {
      const Vec2 p = g.node(i, j);
      const bool in_square = p.x >= 0 && p.y >= 0 && p.x <= 6 && p.y <= 6;
      count += fixed[g.index(i, j)];
      if (in_square && p.x > 1e-9 && p.y > 1e-9 && p.x < 6 - 1e-9 && p.y < 6 - 1e-9) {
        EXPECT_TRUE(fixed[g.index(i, j)]) << p.x << " " << p.y;
      }
      if (!fixed[g.index(i, j)]) continue;
      for (const auto& t : m.triangles) { // the value of any triangle containing the node
        const Vec2 a = m.xy[t[0]], b = m.xy[t[1]], c = m.xy[t[2]];
        const double A = orient2d(a, b, c);
        const double wa = orient2d(b, c, p) / A, wb = orient2d(c, a, p) / A, wc = 1.0 - wa - wb;
        if (wa < 1e-9 || wb < 1e-9 || wc < 1e-9) continue; // strictly inside only: unambiguous
        EXPECT_NEAR(g.at(i, j), wa * val[t[0]] + wb * val[t[1]] + wc * val[t[2]], 1e-12);
        ++checked;
        break;
      }
    }
  EXPECT_EQ(count, n);
  EXPECT_GT(checked, 12000u); // of the ~14.6k nodes in the square, all but those within 1e-9 of an edge
}

TEST(SizeFieldTest, HarmonicRejectsNoFixedNode) {
  ScalarGrid g(BBox{{0, 0}, {1, 1}}, 4, 4);
  EXPECT_THROW(harmonic_extension(g, std::vector<std::uint8_t>(16, 0)), OptionError);
  EXPECT_THROW(harmonic_extension(g, std::vector<std::uint8_t>(3, 1)), OptionError);
}

TEST(SizeFieldTest, CoarseGridFallsBackToNearestNodes) {
  const OceanMesh m = structured_square(3, 1.0);
  // 2×2 grid nodes at the enlarged box corners: no node lies in a triangle.
  const ScalarGrid g = build_field(m, std::vector<double>(m.xy.size(), 2.0), ScalarGrid(BBox{{-1, -1}, {2, 2}}, 2, 2));
  for (double x : g.values())
    EXPECT_DOUBLE_EQ(x, 2.0);
}

TEST(SizeFieldTest, BuildFieldsAndDeterminism) {
  OceanMesh m = l_shape(17, 1600.0);
  for (std::size_t i = 0; i < m.xy.size(); ++i)
    m.depth[i] = 5.0 + 0.01 * m.xy[i].x + 0.002 * m.xy[i].y;
  FieldOptions o;
  o.max_nodes = 20000;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const MeshFields one = build_fields(m, o);
  omp_set_num_threads(std::max(2, threads));
  const MeshFields two = build_fields(m, o);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.size.values(), two.size.values());
  EXPECT_EQ(one.depth.values(), two.depth.values());
  // build_fields (one shared rasterisation) equals build_field per field.
  const ScalarGrid geometry = field_grid(m, vertex_mean_edge_length(m), o);
  EXPECT_EQ(build_field(m, m.depth, geometry, o.harmonic).values(), one.depth.values());
  EXPECT_EQ(build_field(m, vertex_mean_edge_length(m), geometry, o.harmonic).values(), one.size.values());
  EXPECT_NEAR(one.size.value({50, 50}), 100.0 * (2 + std::sqrt(2.0)) / 3.0 * 1.0, 40.0);
  EXPECT_NEAR(one.depth.value({800, 400}), 5.0 + 8.0 + 0.8, 1e-9);
  m.crs.kind = CoordinateKind::Geographic;
  EXPECT_THROW(build_fields(m, o), OptionError);
}

} // namespace
} // namespace bsgen
