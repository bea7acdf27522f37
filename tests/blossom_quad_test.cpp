#include "bsgen/quad/blossom_quad.hpp"

#include <map>
#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "blossom_checks.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/mesh/validate.hpp"
#include "bsgen/quad/parity_split.hpp"
#include "test_support.hpp"

using namespace bsgen;
using bsgen::test::expect_valid_conversion;

namespace {

/// An nx×ny grid of spacing 1 with interior nodes moved by up to `jitter` and each cell cut along a random diagonal
/// (the other one where the random one would give a non-positive triangle).
OceanMesh random_grid(int nx, int ny, unsigned seed, double jitter = 0.3, bool hole = false) {
  OceanMesh m = test::grid_mesh(nx, ny, 1.0, hole);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-jitter, jitter);
  std::vector<char> on_boundary(m.xy.size(), 0);
  for (const auto& e : boundary_edges(m))
    on_boundary[e.a] = on_boundary[e.b] = 1;
  for (std::size_t v = 0; v < m.xy.size(); ++v)
    if (!on_boundary[v]) m.xy[v] += Vec2{d(rng), d(rng)};
  // grid_mesh emits cells as (a,b,c),(a,c,d) with a,b,c,d CCW; re-cut along (b,d) at random.
  std::bernoulli_distribution flip(0.5);
  for (std::size_t t = 0; t + 1 < m.triangles.size(); t += 2) {
    const int a = m.triangles[t][0], b = m.triangles[t][1], c = m.triangles[t][2], dd = m.triangles[t + 1][2];
    auto pos = [&](int x, int y, int z) { return orient2d(m.xy[x], m.xy[y], m.xy[z]) > 0.0; };
    const bool ac_ok = pos(a, b, c) && pos(a, c, dd);
    const bool bd_ok = pos(a, b, dd) && pos(b, c, dd);
    if (bd_ok && (flip(rng) || !ac_ok)) {
      m.triangles[t] = {a, b, dd};
      m.triangles[t + 1] = {b, c, dd};
    }
  }
  return m;
}

} // namespace

TEST(BlossomQuad, TwoByTwoGridGivesFourSquares) {
  OceanMesh m = test::grid_mesh(2, 2);
  BlossomQuadResult rep;
  QuadMesh q = blossom_quad(m, &rep);
  ASSERT_EQ(q.quads.size(), 4u);
  expect_valid_conversion(m, q);
  EXPECT_EQ(rep.matching.external_pairs, 0);
  EXPECT_EQ(rep.merge.pairs, 0);
  EXPECT_EQ(rep.matching.total_cost, 0);
  EXPECT_NEAR(rep.quality.min_blossom, 1.0, 1e-12);
  EXPECT_NEAR(rep.quality.mean_condition, 1.0, 1e-12);
  EXPECT_EQ(rep.quality.nonconvex, 0u);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_NEAR(quad_area(q, i), 1.0, 1e-12);
}

TEST(BlossomQuad, StarNeedsExternalEdgeAndMerging) {
  // A central triangle with an ear on each side: the dual graph is a star K1,3, which has no perfect matching.
  OceanMesh m;
  m.xy = {{0, 0}, {2, 0}, {1, 1.7}, {1, -1}, {2.2, 1.3}, {-0.2, 1.3}};
  m.depth = {1, 2, 3, 4, 5, 6};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {2, 1, 4}, {0, 2, 5}};
  BlossomQuadResult rep;
  QuadMesh q = blossom_quad(m, &rep);
  ASSERT_EQ(q.quads.size(), 2u);
  expect_valid_conversion(m, q);
  EXPECT_EQ(rep.matching.external_pairs, 1);
  EXPECT_FALSE(rep.matching.used_vertex_fallback);
  EXPECT_EQ(rep.merge.pairs, 1);
  EXPECT_EQ(rep.merge.steps, 1);
  EXPECT_EQ(q.depth, m.depth);
}

TEST(BlossomQuad, OddComponentIsRefusedUntilSplit) {
  OceanMesh m = test::grid_mesh(2, 2);
  m.triangles.pop_back(); // (4,8,7)… node 8 stays used by (4,5,8)
  try {
    (void)blossom_quad(m);
    FAIL() << "expected QuadConversionError";
  } catch (const QuadConversionError& e) {
    EXPECT_NE(std::string(e.what()).find("odd number of triangles (7)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(split_for_even_parity(m), 1);
  QuadMesh q = blossom_quad(m);
  EXPECT_EQ(q.quads.size(), 4u);
  expect_valid_conversion(m, q);
}

TEST(BlossomQuad, RandomPerturbedGrids) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const bool hole = seed % 2 == 0;
    OceanMesh m = random_grid(20, 20, seed, 0.3, hole);
    BlossomQuadResult rep;
    QuadMesh q = blossom_quad(m, &rep);
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_valid_conversion(m, q);
    EXPECT_GT(rep.quality.mean_blossom, 0.5);
    RecordProperty("mean_eta_seed" + std::to_string(seed), std::to_string(rep.quality.mean_blossom));
  }
}

TEST(BlossomQuad, RandomGridsWithEarsForceExternalEdgesAndMerging) {
  // The corner cell is cut along (1,0)–(0,1) and an ear is glued to both of its boundary sides: two leaves of the
  // dual graph hang off one triangle, so no perfect matching exists without an external edge. A third ear on the
  // right side makes the count odd, which split_for_even_parity fixes.
  const int nx = 9, ny = 7;
  for (unsigned seed = 11; seed <= 16; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    OceanMesh m = random_grid(nx, ny, seed, 0.25);
    auto id = [&](int i, int j) { return j * (nx + 1) + i; };
    const int a = id(0, 0), b = id(1, 0), c = id(1, 1), d = id(0, 1);
    m.triangles[0] = {a, b, d};
    m.triangles[1] = {b, c, d};
    auto add_node = [&](Vec2 p) {
      m.xy.push_back(p);
      m.depth.push_back(5.0);
      return static_cast<int>(m.xy.size()) - 1;
    };
    m.triangles.push_back({a, d, add_node({-0.4, 0.5})});
    m.triangles.push_back({b, a, add_node({0.5, -0.4})});
    m.triangles.push_back({id(nx, 1), id(nx, 0), add_node({nx + 0.4, 0.5})});
    SourceLines lines;
    Diagnostics diag;
    ASSERT_NO_THROW(validate_mesh(m, "ears", lines, diag));
    ASSERT_TRUE(diag.warnings.empty());
    EXPECT_THROW(match_triangles(m), QuadConversionError); // odd
    ASSERT_EQ(split_for_even_parity(m), 1);
    BlossomQuadResult rep;
    QuadMesh q = blossom_quad(m, &rep);
    expect_valid_conversion(m, q);
    EXPECT_GE(rep.matching.external_pairs, 1);
    EXPECT_EQ(rep.merge.pairs, rep.matching.external_pairs);
    EXPECT_FALSE(rep.matching.used_vertex_fallback);
  }
}

TEST(BlossomQuad, ArchipelagoExample) {
  OceanMesh m = make_example({"archipelago", 0.0, 3});
  split_for_even_parity(m);
  BlossomQuadResult rep;
  QuadMesh q = blossom_quad(m, &rep);
  expect_valid_conversion(m, q);
  EXPECT_LE(rep.quality.nonconvex, q.quads.size() / 20);
  std::cout << "archipelago seed 3: " << m.triangles.size() << " triangles -> " << q.quads.size()
            << " quads, external pairs " << rep.matching.external_pairs << ", merge steps " << rep.merge.steps
            << ", nonconvex " << rep.quality.nonconvex << ", mean eta " << rep.quality.mean_blossom << "\n";
}
