#include <cmath>

#include <gtest/gtest.h>

#include "bsgen/core/error.hpp"
#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/metrics/relative_length.hpp"

namespace bsgen {
namespace {

ScalarGrid linear_grid() {
  ScalarGrid g(BBox{{0, 0}, {10, 5}}, 11, 6);
  for (int i = 0; i < g.nx(); ++i)
    for (int j = 0; j < g.ny(); ++j) {
      const Vec2 p = g.node(i, j);
      g.at(i, j) = 1.0 + 2.0 * p.x - 0.5 * p.y;
    }
  return g;
}

TEST(ScalarGridTest, LayoutAndBilinear) {
  const ScalarGrid g = linear_grid();
  EXPECT_DOUBLE_EQ(g.hx(), 1.0);
  EXPECT_DOUBLE_EQ(g.hy(), 1.0);
  EXPECT_EQ(g.index(2, 3), 2u * 6u + 3u);
  EXPECT_NEAR(g.value({3.3, 1.7}), 1.0 + 6.6 - 0.85, 1e-12);
  EXPECT_NEAR(g.value({10, 5}), 1.0 + 20 - 2.5, 1e-12); // the upper bound itself
  // Clamped to the box.
  EXPECT_NEAR(g.value({-4, 2}), g.value({0, 2}), 1e-15);
  EXPECT_NEAR(g.value({12, 9}), g.value({10, 5}), 1e-15);
  EXPECT_TRUE(std::isnan(g.value({NAN, 1})));
  EXPECT_THROW(ScalarGrid(BBox{{0, 0}, {1, 1}}, 1, 5), OptionError);
  EXPECT_THROW(ScalarGrid(BBox{{0, 0}, {0, 1}}, 3, 3), OptionError);
}

TEST(ScalarGridTest, MeanAlongLinearIsMidpointValue) {
  const ScalarGrid g = linear_grid();
  const Vec2 p{1.2, 0.4}, q{8.7, 4.1};
  EXPECT_NEAR(g.mean_along(p, q), g.value(midpoint(p, q)), 1e-12);
  EXPECT_NEAR(g.mean_along(p, q, 3), g.value(midpoint(p, q)), 1e-12);
  EXPECT_NEAR(g.mean_along(p, q, 1), g.value(midpoint(p, q)), 1e-12);
  // Two samples = the endpoints' mean.
  EXPECT_NEAR(g.mean_along(p, q, 2), 0.5 * (g.value(p) + g.value(q)), 1e-12);
  EXPECT_THROW(g.mean_along(p, q, 0), OptionError);
}

TEST(RelativeLengthTest, ConstantField) {
  const ScalarGrid h(BBox{{0, 0}, {100, 100}}, 5, 5, 2.5);
  EXPECT_NEAR(relative_length(h, {10, 10}, {12.5, 10}), 1.0, 1e-15);
  EXPECT_NEAR(relative_length(h, {10, 10}, {13, 14}), 2.0, 1e-15); // |Δp| = 5
  EXPECT_NEAR(position_error(h, {10, 10}, {13, 14}), 4.0, 1e-14);
  EXPECT_EQ(relative_length(h, {1, 1}, {1, 1}), 0.0);
  const ScalarGrid zero(BBox{{0, 0}, {1, 1}}, 2, 2, 0.0);
  EXPECT_TRUE(std::isinf(relative_length(zero, {0, 0}, {1, 1})));
}

TEST(RelativeLengthTest, LinearFieldUsesTheMean) {
  const ScalarGrid g = linear_grid();
  const Vec2 p{2, 1}, q{6, 4}; // |Δp| = 5, h̄ = h(4, 2.5) = 7.75
  EXPECT_NEAR(relative_length(g, p, q), 5.0 / 7.75, 1e-12);
  EXPECT_NEAR(relative_length(g, q, p), 5.0 / 7.75, 1e-12); // symmetric
  EXPECT_NEAR(position_error(g, p, q), 25.0 / (7.75 * 7.75), 1e-12);
}

} // namespace
} // namespace bsgen
