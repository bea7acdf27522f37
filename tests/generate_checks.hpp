#pragma once
// The generated grid's checks, shared by the unit tests of generate_grid and its end-to-end tests on the shared meshes.

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "bsgen/adapt/masking.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/report/grid_report.hpp"

namespace bsgen::test {

/// A generated grid and its report.
struct Case {
  GeneratedGrid g;
  GridReport r;
};

/// The grid of `metric` at `blocks` blocks of refinement `n`, with or without masks (and the density's outside size
/// factor when positive), measured and summarised on stdout.
inline Case run(const OceanMesh& metric, int blocks, int n, bool masks = true, double outside_size_factor = 0.0) {
  Options o;
  if (outside_size_factor > 0.0) o.adapt.density.outside_size_factor = outside_size_factor;
  o.blocks = blocks;
  o.refine.n = n;
  o.adapt.masks = masks;
  Case c{generate_grid(metric, o), {}};
  c.r = measure_grid(c.g, metric);
  const auto& f = c.r.fidelity;
  std::printf("[generate] N_B %d n %d masks %d: |F| %zu mu %.3f q %.3f/%.3f cfl %.1f-%.1f (input %.1f-%.1f) "
              "fidelity p95 %.3f/%.3f h, islands %d/%d, boundary %d/%d on coast, %.2f s\n",
              blocks, n, masks, c.r.active_triangles, c.r.masked_fraction, c.r.active_quality.min,
              c.r.active_quality.mean, c.r.active_cfl.min, c.r.active_cfl.max, c.r.input_cfl.min, c.r.input_cfl.max,
              f.grid_to_coast.p95_relative, f.coast_to_grid.p95_relative, f.islands.visible, f.islands.resolvable,
              c.g.adapt.report.boundary_on_contour, c.g.adapt.report.boundary_vertices, c.g.total_seconds);
  return c;
}

/// The properties every generated grid must have, masked or not.
inline void expect_valid_grid(const Case& c, int blocks, int n) {
  const int U = 2 * (n - 1) * (n - 1);
  EXPECT_EQ(c.g.grid.num_fragments(), blocks);
  EXPECT_EQ(c.r.triangles, static_cast<std::size_t>(blocks) * U);
  EXPECT_EQ(c.g.adapt.active.size(), c.r.triangles);
  EXPECT_EQ(check_block_grid(c.g.grid), "");
  EXPECT_EQ(c.r.all_quality.inverted, 0u) << "masked triangles must stay untangled too";
  EXPECT_GT(c.r.all_quality.min, 0.0);
  EXPECT_EQ(c.r.active_quality.count, c.r.active_triangles);
  for (double d : c.g.grid.depth)
    ASSERT_TRUE(std::isfinite(d));
}

/// Masked runs: the quality targets of the final grid.
inline void expect_masked_targets(const Case& c, double max_mu = 0.15) {
  EXPECT_GE(c.r.active_quality.min, 0.30);
  EXPECT_LE(c.r.masked_fraction, max_mu);
  EXPECT_GT(c.r.masked_fraction, 0.0);
  // CFL of the same order as the input's (within a factor 10 at both ends).
  EXPECT_GT(c.r.active_cfl.min, c.r.input_cfl.min / 10);
  EXPECT_LT(c.r.active_cfl.max, c.r.input_cfl.max * 10);
  // The active boundary follows the coast: 95 % of its points within 0.25 h of it, and all mapped vertices on it.
  EXPECT_LT(c.r.fidelity.grid_to_coast.p95_relative, 0.25);
  const AdaptStepsResult& a = c.g.adapt.report;
  EXPECT_GE(a.boundary_on_contour, a.boundary_vertices * 98 / 100);
  EXPECT_EQ(count_non_manifold_vertices(c.g.grid.num_nodes(), c.g.grid.triangles(), c.g.adapt.active), 0);
}

} // namespace bsgen::test
