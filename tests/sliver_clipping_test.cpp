// Unit tests of clip_sliver_ears (adapt/sliver_clipping.hpp).

#include <gtest/gtest.h>

#include "bsgen/adapt/masking.hpp"
#include "bsgen/adapt/sliver_clipping.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

/// Triangles with their one-rings and fan slots, the inputs of clip_sliver_ears.
struct Grid : test::RingedTriangles {
  FanTriangles slots;
  Grid(std::vector<Vec2> p, std::vector<std::array<int, 3>> t)
      : RingedTriangles(std::move(p), std::move(t)), slots(build_fan_triangles(rings, tris)) {}
  int clip(std::vector<std::uint8_t>& active, double floor) const {
    return clip_sliver_ears(xy, tris, rings, slots, active, floor);
  }
};

// Two unit squares side by side (4 triangles) and a flat ear (0, 6, 1) hanging below the edge (0, 1).
Grid squares_with_ear(double ear_depth) {
  return Grid({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}, {0.5, -ear_depth}},
              {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}, {0, 6, 1}});
}

TEST(SliverClipping, MasksAFlatEarAndKeepsTheRest) {
  const Grid g = squares_with_ear(0.05);
  std::vector<std::uint8_t> active(g.tris.size(), 1);
  EXPECT_EQ(g.clip(active, 0.35), 1);
  EXPECT_EQ(active, (std::vector<std::uint8_t>{1, 1, 1, 1, 0}));
  EXPECT_EQ(count_non_manifold_vertices(static_cast<int>(g.xy.size()), g.tris, active), 0);
}

TEST(SliverClipping, KeepsEarsAboveTheFloor) {
  const Grid g = squares_with_ear(0.4);
  std::vector<std::uint8_t> active(g.tris.size(), 1);
  EXPECT_EQ(g.clip(active, 0.35), 0);
  EXPECT_EQ(active, std::vector<std::uint8_t>(g.tris.size(), 1));
}

TEST(SliverClipping, NeverLeavesATriangleAlone) {
  // The ear's only neighbour has its two other edges on the boundary (the squares' other triangles are masked).
  const Grid g = squares_with_ear(0.05);
  std::vector<std::uint8_t> active = {1, 0, 0, 0, 1};
  EXPECT_EQ(g.clip(active, 0.35), 0);
  EXPECT_EQ(active, (std::vector<std::uint8_t>{1, 0, 0, 0, 1}));
}

TEST(SliverClipping, ClipsTheEarsItUncovers) {
  // A flat strip of three triangles hanging off the squares: clipping its tip makes the next one an ear.
  const Grid g({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}, {0.6, -0.04}, {0.3, -0.06}},
               {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}, {0, 6, 1}, {0, 7, 6}});
  std::vector<std::uint8_t> active(g.tris.size(), 1);
  EXPECT_EQ(g.clip(active, 0.35), 2);
  EXPECT_EQ(active, (std::vector<std::uint8_t>{1, 1, 1, 1, 0, 0}));
  EXPECT_EQ(count_non_manifold_vertices(static_cast<int>(g.xy.size()), g.tris, active), 0);
}

TEST(SliverClipping, MaskedNeighboursCountAsBoundary) {
  // With (1, 2, 5) masked, (1, 5, 4) is an ear (edges 1-5 and 5-4 on the active boundary), like (0, 4, 3) always.
  const Grid g({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}}, {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}});
  std::vector<std::uint8_t> active = {1, 1, 0, 1};
  // All are right isosceles triangles (q ≈ 0.866): kept at 0.35. At 0.9 the lower index ear (0, 4, 3) goes first;
  // then (1, 5, 4) must stay, or (0, 1, 4) would be left alone.
  EXPECT_EQ(g.clip(active, 0.35), 0);
  EXPECT_EQ(g.clip(active, 0.9), 1);
  EXPECT_EQ(active, (std::vector<std::uint8_t>{1, 0, 0, 1}));
}

} // namespace
} // namespace bsgen
