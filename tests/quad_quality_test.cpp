#include "bsgen/metrics/quad_quality.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "bsgen/mesh/quad_mesh.hpp"

using namespace bsgen;

namespace {
using Q = std::array<Vec2, 4>;
constexpr double kPi = std::numbers::pi;
} // namespace

TEST(QuadQuality, UnitSquareIsPerfect) {
  const Q q{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(quad_corner_angle(q, k), kPi / 2, 1e-14);
  EXPECT_NEAR(blossom_quality(q), 1.0, 1e-14);
  EXPECT_NEAR(condition_quality(q), 1.0, 1e-14);
  EXPECT_TRUE(is_convex(q));
  EXPECT_TRUE(is_simple_ccw_quad(q));
  EXPECT_EQ(valid_diagonal(q), 0);
}

TEST(QuadQuality, RectangleAndRhombusHandComputed) {
  const Q rect{{{0, 0}, {2, 0}, {2, 1}, {0, 1}}};
  EXPECT_NEAR(blossom_quality(rect), 1.0, 1e-14);   // right angles only
  EXPECT_NEAR(condition_quality(rect), 0.8, 1e-14); // 2·(2·1)/(4+1)
  // Rhombus of side 1 with 60° and 120° corners: η = 1 − (2/π)(π/6) = 2/3; condition = 2·sin60°/2.
  const double c = std::cos(kPi / 3), s = std::sin(kPi / 3);
  const Q rh{{{0, 0}, {1, 0}, {1 + c, s}, {c, s}}};
  EXPECT_NEAR(quad_corner_angle(rh, 0), kPi / 3, 1e-14);
  EXPECT_NEAR(quad_corner_angle(rh, 1), 2 * kPi / 3, 1e-14);
  EXPECT_NEAR(blossom_quality(rh), 2.0 / 3.0, 1e-14);
  EXPECT_NEAR(condition_quality(rh), s, 1e-14);
  EXPECT_TRUE(is_convex(rh));
}

TEST(QuadQuality, ReflexCornerGivesZeroButOneValidDiagonal) {
  // Dart: the corner at (0.5, 1) is reflex.
  const Q dart{{{0, 0}, {2, 1}, {0, 2}, {0.5, 1}}};
  EXPECT_GT(quad_corner_angle(dart, 3), kPi);
  EXPECT_EQ(blossom_quality(dart), 0.0);
  EXPECT_LT(condition_quality(dart), 0.0);
  EXPECT_FALSE(is_convex(dart));
  EXPECT_EQ(valid_diagonal(dart), 1); // (0,2) runs outside; (1,3) splits into two CCW triangles
  EXPECT_TRUE(is_simple_ccw_quad(dart));
}

TEST(QuadQuality, InvertedBowtieAndDegenerateAreInvalid) {
  const Q cw{{{0, 0}, {0, 1}, {1, 1}, {1, 0}}};
  EXPECT_EQ(blossom_quality(cw), 0.0);
  EXPECT_NEAR(condition_quality(cw), -1.0, 1e-14);
  EXPECT_EQ(valid_diagonal(cw), -1);
  EXPECT_FALSE(is_convex(cw));
  const Q bowtie{{{0, 0}, {1, 1}, {1, 0}, {0, 1}}};
  EXPECT_EQ(valid_diagonal(bowtie), -1);
  EXPECT_FALSE(is_simple_ccw_quad(bowtie));
  EXPECT_EQ(blossom_quality(bowtie), 0.0);
  const Q flat{{{0, 0}, {1, 0}, {2, 0}, {1, 1}}}; // corner 1 is 180°
  EXPECT_EQ(blossom_quality(flat), 0.0);
  EXPECT_FALSE(is_convex(flat));
  EXPECT_EQ(valid_diagonal(flat), 1); // (0,1,2) has zero area
  const Q repeated{{{0, 0}, {1, 0}, {1, 0}, {0, 1}}};
  EXPECT_EQ(condition_quality(repeated), 0.0);
  EXPECT_EQ(blossom_quality(repeated), 0.0);
}

namespace {
/// Two unit squares side by side: nodes 0..5 = (0,0),(1,0),(2,0),(0,1),(1,1),(2,1).
QuadMesh two_squares() {
  QuadMesh m;
  m.xy = {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}};
  m.depth.assign(6, 1.0);
  m.quads = {{0, 1, 4, 3}, {1, 2, 5, 4}};
  const auto adj = quad_adjacency(m);
  m.boundary = unshared_sides(m, adj);
  return m;
}
} // namespace

TEST(QuadMesh, AdjacencyAndBoundarySides) {
  QuadMesh m = two_squares();
  const auto adj = quad_adjacency(m);
  EXPECT_EQ(adj.neighbour[0][1], 1); // side (1,4) of quad 0
  EXPECT_EQ(adj.neighbour_side[0][1], 3);
  EXPECT_EQ(adj.neighbour[1][3], 0); // side (4,1) of quad 1
  EXPECT_EQ(adj.neighbour_side[1][3], 1);
  int boundary = 0;
  for (const auto& n : adj.neighbour)
    for (int x : n)
      boundary += x < 0;
  EXPECT_EQ(boundary, 6);
  EXPECT_EQ(m.boundary.size(), 6u);
  EXPECT_EQ(check_quad_mesh(m), "");
  EXPECT_NEAR(quad_area(m, 0) + quad_area(m, 1), 2.0, 1e-14);
  EXPECT_TRUE(non_manifold_nodes(m).empty());
}

TEST(QuadMesh, DetectsBowtieNodeSameDirectionSidesAndBadBoundary) {
  // Two squares touching only at node 2 (a bow-tie).
  QuadMesh m;
  m.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 1}, {2, 2}, {1, 2}};
  m.depth.assign(7, 0.0);
  m.quads = {{0, 1, 2, 3}, {2, 4, 5, 6}};
  m.boundary = unshared_sides(m, quad_adjacency(m));
  EXPECT_EQ(non_manifold_nodes(m), std::vector<int>{2});
  EXPECT_NE(check_quad_mesh(m).find("non-manifold"), std::string::npos);

  QuadMesh dup = two_squares();
  dup.quads[1] = {0, 1, 4, 3}; // the same quad twice: sides in the same direction
  EXPECT_THROW(quad_adjacency(dup), std::invalid_argument);
  EXPECT_FALSE(check_quad_mesh(dup).empty());

  QuadMesh missing = two_squares();
  missing.boundary.pop_back();
  EXPECT_FALSE(check_quad_mesh(missing).empty());

  QuadMesh cw = two_squares();
  cw.xy[4] = {1.0, -1.0}; // quad 0 becomes a bow-tie, quad 1 too
  EXPECT_NE(check_quad_mesh(cw).find("not simple"), std::string::npos);
}

TEST(QuadMesh, StatsCountNonconvexQuads) {
  QuadMesh m = two_squares();
  m.xy[4] = {0.4, 0.4}; // inside triangle (0,0),(1,0),(0,1): reflex in quad 0, quad 1 stays convex
  const auto s = quad_quality_stats(m);
  EXPECT_EQ(s.count, 2u);
  EXPECT_EQ(s.invalid, 0u);
  EXPECT_EQ(s.nonconvex, 1u);
  EXPECT_EQ(s.min_blossom, 0.0);
}
