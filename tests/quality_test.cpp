#include <cmath>

#include <gtest/gtest.h>

#include "bsgen/metrics/quality.hpp"

namespace bsgen {
namespace {

TEST(QualityTest, HandValues) {
  const Vec2 a{0, 0}, b{1, 0}, c{0.5, std::sqrt(3.0) / 2};
  EXPECT_NEAR(mean_ratio(a, b, c), 1.0, 1e-14);
  // Right isosceles, legs 1: A = 1/2, Σl² = 1 + 1 + 2 → 4√3·0.5/4 = √3/2.
  EXPECT_NEAR(mean_ratio({0, 0}, {1, 0}, {0, 1}), std::sqrt(3.0) / 2, 1e-14);
  EXPECT_NEAR(mean_ratio({0, 0}, {0, 1}, {1, 0}), -std::sqrt(3.0) / 2, 1e-14); // clockwise
  EXPECT_EQ(mean_ratio({0, 0}, {1, 1}, {2, 2}), 0.0);                          // collinear
  EXPECT_EQ(mean_ratio({3, 3}, {3, 3}, {3, 3}), 0.0);                          // 0/0
  // Scale invariant.
  EXPECT_NEAR(mean_ratio(a * 1e5, b * 1e5, c * 1e5), 1.0, 1e-12);
}

TEST(QualityTest, PerTriangleAndStats) {
  OceanMesh m;
  m.xy = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0.5, 0.05}};
  m.depth.assign(5, 1.0);
  m.triangles = {{0, 1, 2}, {1, 3, 2}, {0, 1, 4}};
  const auto q = triangle_quality(m);
  ASSERT_EQ(q.size(), 3u);
  EXPECT_NEAR(q[0], std::sqrt(3.0) / 2, 1e-14);
  EXPECT_NEAR(q[1], std::sqrt(3.0) / 2, 1e-14);
  // Flat triangle: A = 0.025, Σl² = 2·(0.25+0.0025) + 1 = 1.505.
  EXPECT_NEAR(q[2], 4 * std::sqrt(3.0) * 0.025 / 1.505, 1e-14);
}

TEST(QualityTest, HistogramBinning) {
  const std::vector<double> q{-0.5, 0.0, 0.05, 0.1, 0.35, 0.3, 0.999, 1.0, 0.9, NAN};
  const QualityStats s = quality_stats(q);
  EXPECT_EQ(s.count, 9u);
  EXPECT_EQ(s.inverted, 1u);
  EXPECT_DOUBLE_EQ(s.min, -0.5);
  EXPECT_NEAR(s.mean, (-0.5 + 0.05 + 0.1 + 0.35 + 0.3 + 0.999 + 1.0 + 0.9) / 9.0, 1e-15);
  const std::array<std::size_t, 10> expect{3, 1, 0, 2, 0, 0, 0, 0, 0, 3};
  EXPECT_EQ(s.histogram, expect);
  const QualityStats e = quality_stats({});
  EXPECT_EQ(e.count, 0u);
  EXPECT_TRUE(std::isnan(e.min));
}

} // namespace
} // namespace bsgen
