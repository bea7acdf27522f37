// raise_cfl (adapt/cfl_raise.hpp) on small structured grids with a squeezed column of vertices.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "bsgen/adapt/cfl_raise.hpp"
#include "bsgen/core/error.hpp"
#include "bsgen/metrics/quality.hpp"

namespace bsgen {
namespace {

/// A (k+1) × (k+1) node square of side k·100 m split into 2k² triangles, with column `squeezed` of nodes moved
/// `shift` metres towards column squeezed − 1 (so the edges between the two are 100 − shift long).
struct CflRaiseStrip {
  std::vector<Vec2> xy;
  std::vector<std::array<int, 3>> tris;
  int k = 0;
  int node(int i, int j) const { return j * (k + 1) + i; }
};

CflRaiseStrip squeezed_square(int k, int squeezed, double shift) {
  CflRaiseStrip s;
  s.k = k;
  for (int j = 0; j <= k; ++j)
    for (int i = 0; i <= k; ++i)
      s.xy.push_back({100.0 * i - (i == squeezed && j > 0 && j < k ? shift : 0.0), 100.0 * j});
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) {
      const int a = s.node(i, j), b = s.node(i + 1, j), c = s.node(i + 1, j + 1), d = s.node(i, j + 1);
      s.tris.push_back({a, b, c});
      s.tris.push_back({a, c, d});
    }
  return s;
}

double min_quotient(const CflRaiseStrip& s, const std::vector<double>& depth, const std::vector<std::uint8_t>& active) {
  double lo = 1e300;
  for (std::size_t t = 0; t < s.tris.size(); ++t) {
    if (!active[t]) continue;
    const auto& v = s.tris[t];
    for (int e = 0; e < 3; ++e) {
      const int a = v[e], b = v[(e + 1) % 3];
      lo = std::min(lo, std::sqrt(norm2(s.xy[b] - s.xy[a])) / std::sqrt(0.5 * (depth[a] + depth[b])));
    }
  }
  return lo;
}

double min_quality(const CflRaiseStrip& s) {
  double lo = 1.0;
  for (const auto& v : s.tris)
    lo = std::min(lo, mean_ratio(s.xy[v[0]], s.xy[v[1]], s.xy[v[2]]));
  return lo;
}

TEST(CflRaise, TargetScalesWithTheElementRatio) {
  const CflRaiseOptions o;
  EXPECT_DOUBLE_EQ(cfl_target(o, 36.5, 1000, 2000), 0.9 * 36.5);          // within 3x: the input's
  EXPECT_NEAR(cfl_target(o, 36.5, 1000, 12000), 0.9 * 36.5 * 0.5, 1e-12); // 12x: sqrt(3/12)
  EXPECT_EQ(cfl_target(o, std::nan(""), 1000, 2000), 0.0);                // no wet input: no target
  CflRaiseOptions off;
  off.target_factor = 0.0;
  EXPECT_EQ(cfl_target(off, 36.5, 1000, 2000), 0.0);
}

TEST(CflRaise, SpreadsASqueezedColumnAndLeavesTheBoundary) {
  CflRaiseStrip s = squeezed_square(8, 4, 60.0); // edges of 40 m between columns 3 and 4, 160 m beyond
  const std::vector<Vec2> before = s.xy;
  std::vector<double> depth(s.xy.size(), 16.0); // quotient of a 100 m edge: 25
  const std::vector<std::uint8_t> active(s.tris.size(), 1);
  const auto depth_at = [](Vec2) { return 16.0; };
  const double target = 20.0; // 80 m edges
  EXPECT_NEAR(min_quotient(s, depth, active), 10.0, 1e-9);
  const CflRaiseResult r = raise_cfl(s.xy, s.tris, active, depth, depth_at, target);
  EXPECT_EQ(r.below_before, 14); // between columns 3 and 4 the triangles with a 40 m edge: 2 a row, 1 in the end rows
  EXPECT_NEAR(r.min_before, 10.0, 1e-9);
  EXPECT_GE(r.min_after, 0.95 * target) << "min " << r.min_after;
  EXPECT_NEAR(min_quotient(s, depth, active), r.min_after, 1e-9);
  EXPECT_GT(min_quality(s), 0.0);
  // The square's boundary nodes stay where they were.
  for (int j = 0; j <= s.k; ++j)
    for (int i = 0; i <= s.k; ++i)
      if (i == 0 || j == 0 || i == s.k || j == s.k) {
        EXPECT_EQ(s.xy[s.node(i, j)], before[s.node(i, j)]);
      }
}

TEST(CflRaise, NeverLowersQualityBelowTheFloorAndIsRepeatable) {
  CflRaiseStrip a = squeezed_square(8, 4, 60.0), b = a;
  std::vector<double> da(a.xy.size(), 16.0), db = da;
  const std::vector<std::uint8_t> active(a.tris.size(), 1);
  const auto depth_at = [](Vec2) { return 16.0; };
  const double q0 = min_quality(a);
  CflRaiseOptions o;
  o.quality_floor = 0.6;
  raise_cfl(a.xy, a.tris, active, da, depth_at, 30.0, o); // beyond reach: 120 m everywhere does not fit
  raise_cfl(b.xy, b.tris, active, db, depth_at, 30.0, o);
  EXPECT_EQ(a.xy, b.xy);
  EXPECT_GE(min_quality(a), std::min(q0, 0.6) - 1e-12);
}

TEST(CflRaise, MaskedNeighboursHoldVerticesBack) {
  CflRaiseStrip s = squeezed_square(8, 4, 60.0);
  std::vector<double> depth(s.xy.size(), 16.0);
  // Mask every triangle left of column 4: the squeezed column's nodes touch masked triangles and may not move.
  std::vector<std::uint8_t> active(s.tris.size(), 1);
  for (std::size_t t = 0; t < s.tris.size(); ++t) {
    const Vec2 c = (s.xy[s.tris[t][0]] + s.xy[s.tris[t][1]] + s.xy[s.tris[t][2]]) / 3.0;
    if (c.x < 340.0) active[t] = 0;
  }
  const std::vector<Vec2> before = s.xy;
  const CflRaiseResult r = raise_cfl(
      s.xy, s.tris, active, depth, [](Vec2) { return 16.0; }, 30.0);
  EXPECT_GT(r.below_before, 0); // the active strip right of column 4 has 160 m edges: 40 < 30 · 4 only there
  for (int j = 1; j < s.k; ++j)
    EXPECT_EQ(s.xy[s.node(4, j)], before[s.node(4, j)]);
}

TEST(CflRaise, NeverMovesAVertexOntoDryGround) {
  CflRaiseStrip s = squeezed_square(8, 4, 60.0);
  // Dry right of x = 345 m: the squeezed nodes (x = 340) may move right only 5 m.
  const auto depth_at = [](Vec2 p) { return p.x > 345.0 ? 0.0 : 16.0; };
  std::vector<double> depth(s.xy.size());
  for (std::size_t v = 0; v < s.xy.size(); ++v)
    depth[v] = depth_at(s.xy[v]);
  const std::vector<std::uint8_t> active(s.tris.size(), 1);
  const CflRaiseResult r = raise_cfl(s.xy, s.tris, active, depth, depth_at, 20.0);
  EXPECT_GT(r.moved_vertices, 0);
  for (int j = 1; j < s.k; ++j) {
    EXPECT_LE(s.xy[s.node(4, j)].x, 345.0);
    EXPECT_EQ(depth[s.node(4, j)], 16.0);
  }
}

TEST(CflRaise, RefusesImpossibleOptions) {
  CflRaiseOptions o;
  o.rings = 0;
  EXPECT_THROW(o.validate(), OptionError);
  o = {};
  o.grid = 1;
  EXPECT_THROW(o.validate(), OptionError);
  o = {};
  o.quality_floor = 2.0;
  EXPECT_THROW(o.validate(), OptionError);
}

} // namespace
} // namespace bsgen
