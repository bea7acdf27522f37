// Exact point–segment distance and projection (geometry/segment_distance.hpp), checked against hand values.
#include <gtest/gtest.h>

#include "bsgen/geometry/segment_distance.hpp"

namespace bsgen {
namespace {

TEST(SegmentDistance, InteriorProjection) {
  const auto r = project_to_segment({3, 4}, {0, 0}, {10, 0});
  EXPECT_DOUBLE_EQ(r.t, 0.3);
  EXPECT_DOUBLE_EQ(r.t_raw, 0.3);
  EXPECT_DOUBLE_EQ(r.point.x, 3.0);
  EXPECT_DOUBLE_EQ(r.point.y, 0.0);
  EXPECT_DOUBLE_EQ(r.distance2, 16.0);
  EXPECT_DOUBLE_EQ(segment_distance({3, 4}, {0, 0}, {10, 0}), 4.0);
  // A slanted segment: the foot of (0, 2) on y = x is (1, 1), distance √2.
  const auto s = project_to_segment({0, 2}, {-1, -1}, {3, 3});
  EXPECT_DOUBLE_EQ(s.t, 0.5);
  EXPECT_NEAR(s.point.x, 1.0, 1e-15);
  EXPECT_NEAR(s.point.y, 1.0, 1e-15);
  EXPECT_NEAR(s.distance2, 2.0, 1e-14);
}

TEST(SegmentDistance, BeforeStartClampsToA) {
  const auto r = project_to_segment({-3, 4}, {0, 0}, {10, 0});
  EXPECT_EQ(r.t, 0.0);
  EXPECT_DOUBLE_EQ(r.t_raw, -0.3);
  EXPECT_EQ(r.point, (Vec2{0, 0}));
  EXPECT_DOUBLE_EQ(r.distance2, 25.0);
}

TEST(SegmentDistance, PastEndClampsToBExactly) {
  const Vec2 a{0.1, 0.7}, b{1.3, 2.9};
  const auto r = project_to_segment({5, 9}, a, b);
  EXPECT_EQ(r.t, 1.0);
  EXPECT_GT(r.t_raw, 1.0);
  EXPECT_EQ(r.point, b); // bit-identical endpoint, not a + 1·(b − a)
  EXPECT_DOUBLE_EQ(r.distance2, norm2(Vec2{5, 9} - b));
}

TEST(SegmentDistance, SharedVertexGivesIdenticalDistances) {
  // Two segments meeting at v: a point whose projection clamps to v on both gets bit-identical distances.
  const Vec2 u{0.0, 0.0}, v{1.0, 0.3}, w{2.0, 5.0};
  const Vec2 p{1.7, -0.9};
  const auto r1 = project_to_segment(p, u, v), r2 = project_to_segment(p, v, w);
  ASSERT_EQ(r1.t, 1.0);
  ASSERT_EQ(r2.t, 0.0);
  EXPECT_EQ(r1.distance2, r2.distance2);
}

TEST(SegmentDistance, DegenerateSegment) {
  const auto r = project_to_segment({4, 5}, {1, 1}, {1, 1});
  EXPECT_EQ(r.t, 0.0);
  EXPECT_EQ(r.t_raw, 0.0);
  EXPECT_EQ(r.point, (Vec2{1, 1}));
  EXPECT_DOUBLE_EQ(r.distance2, 25.0);
  EXPECT_DOUBLE_EQ(segment_distance({4, 5}, {1, 1}, {1, 1}), 5.0);
}

TEST(SegmentDistance, PointOnSegment) {
  EXPECT_EQ(segment_distance2({2, 0}, {0, 0}, {4, 0}), 0.0);
  EXPECT_EQ(segment_distance2({0, 0}, {0, 0}, {4, 0}), 0.0);
  EXPECT_EQ(segment_distance2({4, 0}, {0, 0}, {4, 0}), 0.0);
}

TEST(SegmentDistance, BoxDistance) {
  EXPECT_EQ(box_distance2({1, 1}, {0, 0}, {2, 2}), 0.0);
  EXPECT_EQ(box_distance2({2, 2}, {0, 0}, {2, 2}), 0.0);
  EXPECT_DOUBLE_EQ(box_distance2({5, 6}, {0, 0}, {2, 2}), 9.0 + 16.0);
  EXPECT_DOUBLE_EQ(box_distance2({-1, 1}, {0, 0}, {2, 2}), 1.0);
}

} // namespace
} // namespace bsgen
