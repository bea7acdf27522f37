// Tests of the final grid on built-in examples: structured refinement, DMO, masking, boundary fitting (the shared
// real meshes: e2e_pipeline_test.cpp).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <omp.h>

#include "bsgen/adapt/masking.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/report/grid_report.hpp"
#include "generate_checks.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

using test::Case;
using test::expect_masked_targets;
using test::expect_valid_grid;
using test::run;

TEST(Generate, ArchipelagoKeepsItsSmallIslandsAndTheStrait) {
  const OceanMesh m = make_example({"archipelago", 0, 1});
  const Case c = run(m, 120, 9);
  expect_valid_grid(c, 120, 9);
  expect_masked_targets(c);
  // All 7 islands (3 of them smaller than a block) come back as holes through masking.
  EXPECT_EQ(c.r.fidelity.islands.islands, 7);
  EXPECT_EQ(c.r.fidelity.islands.visible, c.r.fidelity.islands.resolvable);
  EXPECT_GE(c.r.fidelity.islands.visible, 6);
  // The strait (3 elements of the input wide) stays open: the water is one edge-connected active region.
  std::vector<int> comp;
  EXPECT_EQ(active_components(c.g.grid.num_nodes(), c.g.grid.triangles(), c.g.adapt.active, comp), 1);
}

TEST(Generate, ArchipelagoWithoutMasksPutsTheBoundaryOnTheCoast) {
  const OceanMesh m = make_example({"archipelago", 0, 1});
  const Case c = run(m, 60, 5, false);
  expect_valid_grid(c, 60, 5);
  EXPECT_EQ(c.r.active_triangles, c.r.triangles);
  const AdaptStepsResult& a = c.g.adapt.report;
  EXPECT_EQ(a.boundary_on_contour, a.boundary_vertices);
}

TEST(Generate, IsDeterministicForAnyThreadCount) {
  const OceanMesh m = make_example({"archipelago", 3000.0, 2});
  Options o;
  o.blocks = 40;
  o.refine.n = 5;
  const GeneratedGrid a = generate_grid(m, o);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const GeneratedGrid b = generate_grid(m, o);
  omp_set_num_threads(threads);
  EXPECT_EQ(a.grid.xy, b.grid.xy);
  EXPECT_EQ(a.grid.depth, b.grid.depth);
  EXPECT_EQ(a.adapt.active, b.adapt.active);
  EXPECT_EQ(a.mask_codes, b.mask_codes);
}

} // namespace
} // namespace bsgen
