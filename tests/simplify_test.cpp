// Simplification stage (paper §3.1) on the archipelago example and small grids: face count, manifoldness, CCW
// triangles above the quality threshold, covering of the input domain, islands (the shared real meshes:
// e2e_blocks_test.cpp).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "bsgen/core/error.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/fields/size_field.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/simplify/collapse_rules.hpp"
#include "bsgen/simplify/edge_collapse_simplification.hpp"
#include "simplify_checks.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

using test::expect_sound;
using test::holes;
using test::Outcome;
using test::simplify_and_check;

TEST(Simplify, ArchipelagoIslands) {
  ExampleOptions eo;
  eo.name = "archipelago";
  const OceanMesh input = make_example(eo);
  const ArchipelagoLayout layout = describe_archipelago(1);
  ASSERT_EQ(holes(input), layout.islands.size());
  const Outcome o = simplify_and_check(input, 100);
  expect_sound(o, 100);
  // Which islands remain: an island survives when some coarse hole loop lies within its (slightly grown) box.
  auto survives = [&](const ArchipelagoIsland& isl) {
    for (const auto& loop : boundary_loops(o.coarse)) {
      if (!loop.is_island()) continue;
      BBox grown = isl.box;
      const double pad = 0.5 * isl.radius;
      grown.add(grown.lo - Vec2{pad, pad});
      grown.add(grown.hi + Vec2{pad, pad});
      bool all = true;
      for (int v : loop.nodes)
        all = all && grown.contains(o.coarse.xy[v]);
      if (all) return true;
    }
    return false;
  };
  for (const auto& isl : layout.islands) {
    if (isl.cls == IslandClass::Large) {
      EXPECT_TRUE(survives(isl)) << "large island lost";
    }
    if (isl.cls == IslandClass::Small) {
      EXPECT_FALSE(survives(isl)) << "small island kept at " << isl.centre.x;
    }
  }
}

TEST(Simplify, GridWithHoleClosesTheIsland) {
  // A 12×12 grid with a 4×4 hole: at 8 faces the hole cannot survive (it would need ≥ 3 edges of its own).
  const OceanMesh input = test::grid_mesh(12, 12, 1.0, true);
  ASSERT_EQ(holes(input), 1u);
  const Outcome o = simplify_and_check(input, 4);
  expect_sound(o, 4);
  EXPECT_EQ(holes(o.coarse), 0u);
  EXPECT_GE(o.stats.islands_removed, 1u);
}

TEST(Simplify, BadOptionsThrow) {
  const OceanMesh input = test::grid_mesh(4, 4);
  const MeshFields fields = build_fields(input);
  SimplifyOptions opt;
  EXPECT_THROW(simplify_to_faces(input, fields.size, opt), OptionError); // no target
  opt.target_faces = 4;
  opt.size_samples = 0;
  EXPECT_THROW(simplify_to_faces(input, fields.size, opt), OptionError);
  opt.size_samples = 4;
  EXPECT_THROW(simplify_to_faces(input, ScalarGrid{}, opt), OptionError);
  OceanMesh geo = input;
  geo.crs.kind = CoordinateKind::Geographic;
  EXPECT_THROW(simplify_to_faces(geo, fields.size, opt), OptionError);
}

} // namespace
} // namespace bsgen
