#pragma once
// The water-topology audit's checks, shared by its unit tests and its end-to-end tests on the shared meshes.

#include <cstdio>

#include <gtest/gtest.h>

#include "bsgen/metrics/topology_audit.hpp"
#include "bsgen/pipeline/generate.hpp"

namespace bsgen::test {

/// The grid of `metric` at `blocks` blocks of refinement `n`, default options otherwise.
inline GeneratedGrid generate(const OceanMesh& metric, int blocks, int n) {
  Options o;
  o.blocks = blocks;
  o.refine.n = n;
  return generate_grid(metric, o);
}

/// Prints the audit `a` of the grid `g` of case `what`.
inline void print(const char* what, int blocks, int n, const GeneratedGrid& g, const TopologyAudit& a) {
  std::printf("[topology] %s N_B %d n %d: active %d, folds %d, land %d, shortcuts %d (%d pairs, ratio min %.2f), "
              "spurious holes %d of %d, islands covered %d of %d resolvable, closed straits %d, %.2f s\n",
              what, blocks, n, g.adapt.mask.active_triangles, a.overlapping_pairs_all, a.land_triangles, a.shortcuts,
              a.shortcut_pairs, a.path_ratio_min, a.spurious_holes, a.grid_holes, a.covered_islands,
              a.resolvable_islands, a.closed_straits, a.seconds);
}

/// Expects the audit to find no fold, no land triangle, no shortcut, no spurious hole and no covered island.
inline void expect_clean(const TopologyAudit& a) {
  EXPECT_EQ(a.overlapping_pairs_all, 0);
  EXPECT_EQ(a.land_triangles, 0);
  EXPECT_EQ(a.shortcuts, 0);
  EXPECT_EQ(a.spurious_holes, 0);
  EXPECT_EQ(a.covered_islands, 0);
}

} // namespace bsgen::test
