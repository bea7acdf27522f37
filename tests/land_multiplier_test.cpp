// The land multiplier of the density DMO (adapt/land_multiplier.hpp): every node equals the definition evaluated with
// its own nearest-coast query (the Lipschitz skipping changes no value), on hand-made islands and on the archipelago;
// hand values; thread independence; argument errors.
#include <gtest/gtest.h>
#include <omp.h>

#include "bsgen/adapt/land_multiplier.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/fields/size_field.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

/// The definition at every node of `grid`, one query each.
void expect_definition(const ScalarGrid& grid, const ScalarGrid& size, const Coastline& coast, double factor,
                       double spared) {
  int land = 0;
  for (int i = 0; i < grid.nx(); ++i)
    for (int j = 0; j < grid.ny(); ++j) {
      const Vec2 p = grid.node(i, j);
      const SignedHit sh = signed_nearest(coast, p, -1);
      const double hv = size.value(p);
      double expected = 1.0;
      if (sh.sdf > 0 && hv > 0) {
        const CoastLoop& loop = coast.loops()[coast.segments()[sh.hit.segment].loop];
        if (!(loop.is_island() && -loop.signed_area < spared * hv * hv))
          expected = 1.0 + (factor - 1.0) * std::min(1.0, sh.sdf / hv);
      }
      land += sh.sdf > 0;
      ASSERT_EQ(grid.at(i, j), expected) << "node " << i << "," << j;
    }
  EXPECT_GT(land, grid.nx() * grid.ny() / 20); // enough land that skipped nodes were checked
}

// Water [0, 100]² with a large island [20, 60]² and a small one [80, 82]², inside a box with land all round.
struct LandMultiplierIslands : ::testing::Test {
  Coastline coast = Coastline::from_loops({{test::rectangle(0, 0, 100, 100), {}},
                                           {test::rectangle(20, 20, 60, 60), {}},
                                           {test::rectangle(80, 80, 82, 82), {}}});
  ScalarGrid size{BBox{{-40, -40}, {140, 140}}, 91, 91, 3.0};
};

TEST_F(LandMultiplierIslands, EveryNodeIsTheDefinition) {
  for (const double spared : {0.0, 10.0, 100.0})
    for (const double factor : {1.0, 4.0, 16.0}) {
      SCOPED_TRACE(::testing::Message() << "spared " << spared << ", factor " << factor);
      expect_definition(land_multiplier(size, coast, factor, spared, 20000.0), size, coast, factor, spared);
    }
}

TEST_F(LandMultiplierIslands, HandValues) {
  const ScalarGrid m = land_multiplier(size, coast, 16.0, 10.0, 20000.0);
  EXPECT_EQ(m.value({10, 10}), 1.0);   // water
  EXPECT_EQ(m.value({40, 40}), 16.0);  // 20 inside the large island (1600 > 10 h² = 90): fully inflated
  EXPECT_EQ(m.value({81, 81}), 1.0);   // the small island (4 < 90) is spared
  EXPECT_EQ(m.value({-30, 50}), 16.0); // 30 onto the land round the water
}

TEST_F(LandMultiplierIslands, ThreadCountDoesNotMatter) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const ScalarGrid one = land_multiplier(size, coast, 16.0, 10.0, 20000.0);
  omp_set_num_threads(std::max(2, threads));
  const ScalarGrid two = land_multiplier(size, coast, 16.0, 10.0, 20000.0);
  omp_set_num_threads(threads);
  ASSERT_EQ(one.nx(), two.nx());
  ASSERT_EQ(one.ny(), two.ny());
  for (int i = 0; i < one.nx(); ++i)
    for (int j = 0; j < one.ny(); ++j)
      ASSERT_EQ(one.at(i, j), two.at(i, j));
}

TEST_F(LandMultiplierIslands, RejectsBadArguments) {
  EXPECT_THROW(land_multiplier(ScalarGrid{}, coast, 16.0, 10.0, 1e4), std::invalid_argument);
  EXPECT_THROW(land_multiplier(size, Coastline{}, 16.0, 10.0, 1e4), std::invalid_argument);
  EXPECT_THROW(land_multiplier(size, coast, 0.5, 10.0, 1e4), std::invalid_argument);
  EXPECT_THROW(land_multiplier(size, coast, 16.0, -1.0, 1e4), std::invalid_argument);
}

// A fractal mainland, islands of every size and a graded size field.
TEST(LandMultiplier, ArchipelagoEveryNodeIsTheDefinition) {
  const OceanMesh mesh = make_example({"archipelago"});
  const MeshFields fields = build_fields(mesh);
  const Coastline coast = build_coastline(mesh);
  const ScalarGrid m = land_multiplier(fields.size, coast, 16.0, 10.0, 60000.0);
  EXPECT_GT(m.nx() * m.ny(), 20000);
  expect_definition(m, fields.size, coast, 16.0, 10.0);
}

} // namespace
} // namespace bsgen
