// orient2d_sign: the inline static-filter path must give CGAL's exact sign on every input, including the nearly
// collinear ones that the filter hands on and points near a line through large (UTM-sized) coordinates.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bsgen/geometry/predicates.hpp"

namespace bsgen {
namespace {

TEST(Orient2d, HandCases) {
  EXPECT_EQ(orient2d_sign({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orient2d_sign({0, 0}, {0, 1}, {1, 0}), -1);
  EXPECT_EQ(orient2d_sign({0, 0}, {1, 1}, {2, 2}), 0);
  EXPECT_EQ(orient2d_sign({1, 1}, {1, 1}, {5, -3}), 0);
  // Exactly collinear in binary but not after naive rounding of the products.
  EXPECT_EQ(orient2d_sign({0.1, 0.1}, {0.2, 0.2}, {0.3, 0.3}), orient2d_sign_exact({0.1, 0.1}, {0.2, 0.2}, {0.3, 0.3}));
  // Subnormal and tiny coordinates go to the exact path.
  EXPECT_EQ(orient2d_sign({0, 0}, {1e-310, 0}, {0, 1e-310}), 1);
  EXPECT_EQ(orient2d_sign({0, 0}, {0, 1e-200}, {1e-200, 0}), -1);
}

TEST(Orient2d, FilterAgreesWithExactNearLines) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200000; ++i) {
    // Points in metres around a UTM-sized offset; c on the line ab up to a few ulps, or anywhere.
    const double off = 4.5e6;
    const Vec2 a{off + 1e5 * u(rng), off + 1e5 * u(rng)}, b{off + 1e5 * u(rng), off + 1e5 * u(rng)};
    const double t = u(rng);
    Vec2 c = a + (b - a) * t;
    if (i % 3 == 1) c = {std::nextafter(c.x, u(rng) > 0 ? INFINITY : -INFINITY), c.y};
    if (i % 3 == 2) c = {off + 1e5 * u(rng), off + 1e5 * u(rng)};
    const int fast = orient2d_sign(a, b, c), exact = orient2d_sign_exact(a, b, c);
    ASSERT_EQ(fast, exact) << i;
    // The permutations must stay consistent (antisymmetry).
    ASSERT_EQ(orient2d_sign(b, a, c), -exact) << i;
    ASSERT_EQ(orient2d_sign(b, c, a), exact) << i;
  }
}

TEST(Orient2d, ExactlyCollinearLatticePoints) {
  // Integer points at a large offset: a + k·d is exactly representable, so these are truly collinear and every
  // permutation must say 0, and one unit off the line must give the side.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> u(-1000, 1000);
  for (int i = 0; i < 20000; ++i) {
    const Vec2 a{4.0e6 + u(rng), 4.0e6 + u(rng)}, d{double(u(rng)), double(u(rng))};
    if (d.x == 0 && d.y == 0) continue;
    const Vec2 b = a + d * 3.0, c = a + d * -7.0;
    ASSERT_EQ(orient2d_sign(a, b, c), 0);
    ASSERT_EQ(orient2d_sign(c, a, b), 0);
    const Vec2 left{c.x - d.y, c.y + d.x};
    ASSERT_EQ(orient2d_sign(a, b, left), 1);
    ASSERT_EQ(orient2d_sign(b, a, left), -1);
  }
}

} // namespace
} // namespace bsgen
