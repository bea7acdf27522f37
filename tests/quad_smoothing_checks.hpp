#pragma once
// Quad smoothing's checks, shared by its unit tests and its end-to-end tests on the shared meshes.

#include <cmath>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "bsgen/metrics/quad_quality.hpp"
#include "bsgen/quad/quad_smoothing.hpp"

namespace bsgen::test {

/// Whether `a` and `b` have the same boundary sides, kinds and side end positions.
inline bool same_boundary(const QuadMesh& a, const QuadMesh& b) {
  if (a.boundary.size() != b.boundary.size()) return false;
  for (std::size_t i = 0; i < a.boundary.size(); ++i) {
    const auto &x = a.boundary[i], &y = b.boundary[i];
    if (x.a != y.a || x.b != y.b || x.kind != y.kind) return false;
    if (!(a.xy[x.a] == b.xy[y.a]) || !(a.xy[x.b] == b.xy[y.b])) return false;
  }
  return true;
}

/// The contract's postconditions, plus the observed improvement every test case must show.
inline void expect_improved(const QuadMesh& before, const QuadMesh& after, const QuadSmoothingResult& rep,
                            const QuadSmoothingOptions& o = {}, bool expect_fewer_nonconvex = true) {
  EXPECT_EQ(after.num_quads(), before.num_quads());
  EXPECT_EQ(check_quad_mesh(after), "");
  EXPECT_TRUE(same_boundary(before, after));
  EXPECT_EQ(rep.after.invalid, 0u);
  for (std::size_t q = 0; q < after.num_quads(); ++q)
    ASSERT_TRUE(is_simple_ccw_quad(after.corners(q))) << "quad " << q;
  const QuadQualityStats b = quad_quality_stats(before), a = quad_quality_stats(after);
  EXPECT_EQ(rep.before.nonconvex, b.nonconvex);
  EXPECT_EQ(rep.after.nonconvex, a.nonconvex);
  EXPECT_LE(a.nonconvex, b.nonconvex);
  if (b.nonconvex > 0 && expect_fewer_nonconvex) {
    EXPECT_LT(a.nonconvex, b.nonconvex);
  }
  // Guaranteed for the chosen metric.
  EXPECT_GE(rep.metric_min_after, rep.metric_min_before);
  EXPECT_GE(rep.metric_mean_after, rep.metric_mean_before);
  double mn = INFINITY;
  for (std::size_t q = 0; q < after.num_quads(); ++q)
    mn = std::min(mn, quad_metric_quality(after.corners(q), o.metric));
  EXPECT_DOUBLE_EQ(mn, rep.metric_min_after);
  // Observed for η and the condition measure on every case here.
  EXPECT_GE(a.min_blossom, b.min_blossom);
  EXPECT_GT(a.mean_blossom, b.mean_blossom);
  EXPECT_GE(a.min_condition, b.min_condition);
  EXPECT_GT(a.mean_condition, b.mean_condition);
}

/// Prints the smoothing report `r` of case `name`.
inline void print(const std::string& name, const QuadSmoothingResult& r) {
  std::cout << name << ": nonconvex " << r.before.nonconvex << " -> " << r.after.nonconvex << ", eta min/mean "
            << r.before.min_blossom << "/" << r.before.mean_blossom << " -> " << r.after.min_blossom << "/"
            << r.after.mean_blossom << ", condition min/mean " << r.before.min_condition << "/"
            << r.before.mean_condition << " -> " << r.after.min_condition << "/" << r.after.mean_condition
            << "; sweeps " << r.sweeps << ", moves " << r.moves << ", resplits " << r.resplits << ", "
            << r.seconds * 1e3 << " ms\n";
}

/// Whether `a` and `b` have the same quads and bit-identical node positions.
inline bool identical(const QuadMesh& a, const QuadMesh& b) {
  if (a.quads != b.quads || a.xy.size() != b.xy.size()) return false;
  for (std::size_t i = 0; i < a.xy.size(); ++i)
    if (!(a.xy[i] == b.xy[i])) return false;
  return true;
}

} // namespace bsgen::test
