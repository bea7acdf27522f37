#include "bsgen/refine/block_grid.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <omp.h>

#include "bsgen/core/error.hpp"
#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/refine/structured_refinement.hpp"

using namespace bsgen;

namespace {

/// A quad mesh from nodes and CCW quads; unshared sides get `kind` (and OpenSea where y == 0 on both ends).
QuadMesh make_quads(std::vector<Vec2> xy, std::vector<std::array<int, 4>> quads) {
  QuadMesh m;
  m.title = "hand";
  m.xy = std::move(xy);
  for (const Vec2& p : m.xy)
    m.depth.push_back(1.0 + p.x + 10.0 * p.y);
  m.quads = std::move(quads);
  m.boundary = unshared_sides(m, quad_adjacency(m));
  for (auto& e : m.boundary)
    e.kind = (m.xy[e.a].y == 0.0 && m.xy[e.b].y == 0.0) ? BoundaryKind::OpenSea : BoundaryKind::Land;
  return m;
}

/// 2×2 unit squares on a 3×3 node lattice; each quad starts at a different corner so the rotations differ.
QuadMesh two_by_two() {
  std::vector<Vec2> xy;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x)
      xy.push_back({double(x), double(y)});
  auto id = [](int x, int y) { return y * 3 + x; };
  std::vector<std::array<int, 4>> q = {
      {id(0, 0), id(1, 0), id(1, 1), id(0, 1)}, // starts at the cell's SW
      {id(2, 0), id(2, 1), id(1, 1), id(1, 0)}, // SE
      {id(2, 2), id(1, 2), id(1, 1), id(2, 1)}, // NE
      {id(0, 2), id(0, 1), id(1, 1), id(1, 2)}, // NW
  };
  return make_quads(std::move(xy), std::move(q));
}

} // namespace

TEST(BlockGrid, ExastencilsCompatibleSizes) {
  for (int n : {2, 3, 5, 9, 17, 33, 65, 129})
    EXPECT_TRUE(exastencils_compatible(n)) << n;
  for (int n : {-1, 0, 1, 4, 6, 7, 10, 12, 31})
    EXPECT_FALSE(exastencils_compatible(n)) << n;
}

TEST(BlockGrid, BlockElementsGiveNodesPerEdgeOrNameTheNearestValidCounts) {
  for (const auto& [u, n] : std::map<int, int>{{2, 2}, {8, 3}, {32, 5}, {128, 9}, {512, 17}, {2048, 33}, {50, 6}})
    EXPECT_EQ(nodes_for_block_elements(u), n) << u;
  for (const auto& [u, message] :
       std::map<int, std::string>{{100, "nearest: 98 or 128"}, {1, "nearest: 2 or 8"}, {129, "nearest: 128 or 162"}}) {
    try {
      nodes_for_block_elements(u);
      ADD_FAILURE() << u << " accepted";
    } catch (const OptionError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

TEST(BlockGrid, SideLettersAndCells) {
  EXPECT_EQ(side_letter(Side::S), 'S');
  EXPECT_EQ(side_letter(Side::E), 'E');
  EXPECT_EQ(side_letter(Side::N), 'N');
  EXPECT_EQ(side_letter(Side::W), 'W');
  // Sides run counter-clockwise from their start corner.
  EXPECT_EQ(side_cell(5, Side::S, 0), (std::array<int, 2>{0, 0}));
  EXPECT_EQ(side_cell(5, Side::S, 4), (std::array<int, 2>{0, 4}));
  EXPECT_EQ(side_cell(5, Side::E, 1), (std::array<int, 2>{1, 4}));
  EXPECT_EQ(side_cell(5, Side::N, 1), (std::array<int, 2>{4, 3}));
  EXPECT_EQ(side_cell(5, Side::W, 1), (std::array<int, 2>{3, 0}));
  EXPECT_EQ(side_cell(5, Side::W, 4), (std::array<int, 2>{0, 0}));
}

TEST(BlockGrid, SingleSquareCountsPositionsAndTriangles) {
  for (int n : {2, 3, 5, 9}) {
    SCOPED_TRACE(n);
    const QuadMesh m = make_quads({{10, 20}, {12, 20}, {12, 22}, {10, 22}}, {{{0, 1, 2, 3}}});
    RefinementResult rep;
    const BlockGrid g = refine_blocks(m, {.n = n}, &rep);
    ASSERT_EQ(check_block_grid(g), "");
    EXPECT_EQ(g.num_nodes(), n * n);
    EXPECT_EQ(g.triangles_per_fragment(), 2 * (n - 1) * (n - 1));
    EXPECT_EQ(g.num_triangles(), std::size_t(2 * (n - 1) * (n - 1)));
    // A square: both orientations are mirror images, a tie, so rotation 0 (SW = quad corner 0).
    EXPECT_EQ(g.fragments[0].rotation, 0);
    EXPECT_EQ(g.source_node[g.corner(0, Corner::SW)], 0);
    EXPECT_EQ(g.source_node[g.corner(0, Corner::SE)], 1);
    EXPECT_EQ(g.source_node[g.corner(0, Corner::NE)], 2);
    EXPECT_EQ(g.source_node[g.corner(0, Corner::NW)], 3);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const int v = g.node(0, i, j);
        EXPECT_DOUBLE_EQ(g.xy[v].x, 10.0 + 2.0 * j / (n - 1));
        EXPECT_DOUBLE_EQ(g.xy[v].y, 20.0 + 2.0 * i / (n - 1));
        // depth = 1 + x + 10 y is bilinear, so the interpolation reproduces it.
        EXPECT_NEAR(g.depth[v], 1.0 + g.xy[v].x + 10.0 * g.xy[v].y, 1e-12);
        EXPECT_EQ(g.on_skeleton[v] != 0, i == 0 || j == 0 || i == n - 1 || j == n - 1);
        EXPECT_EQ(g.fragments_of(v).size(), 1u);
      }
    // Triangle numbering t = 2·(i·(n−1) + j) + {0 lower, 1 upper} and the SE–NW split.
    const auto tris = g.triangles();
    ASSERT_EQ(tris.size(), g.num_triangles());
    for (int i = 0; i + 1 < n; ++i)
      for (int j = 0; j + 1 < n; ++j) {
        const std::size_t t = 2 * (i * (n - 1) + j);
        EXPECT_EQ(g.triangle(t), (std::array<int, 3>{g.node(0, i, j), g.node(0, i, j + 1), g.node(0, i + 1, j)}));
        EXPECT_EQ(g.triangle(t + 1),
                  (std::array<int, 3>{g.node(0, i + 1, j + 1), g.node(0, i + 1, j), g.node(0, i, j + 1)}));
        EXPECT_EQ(tris[t], g.triangle(t));
        EXPECT_EQ(tris[t + 1], g.triangle(t + 1));
      }
    // Right isosceles triangles: mean ratio √3/2.
    EXPECT_NEAR(rep.quality.min, std::sqrt(3.0) / 2.0, 1e-12);
    EXPECT_NEAR(rep.quality.mean, std::sqrt(3.0) / 2.0, 1e-12);
    // The square lies at y ≥ 20, so every side is a Land boundary.
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(g.fragments[0].sides[k].neighbour, -1);
      EXPECT_EQ(g.fragments[0].sides[k].kind, BoundaryKind::Land);
    }
  }
}

TEST(BlockGrid, TwoByTwoIsConforming) {
  const QuadMesh m = two_by_two();
  ASSERT_EQ(check_quad_mesh(m), "");
  for (int n : {2, 3, 5, 9}) {
    SCOPED_TRACE(n);
    const BlockGrid g = refine_blocks(m, {.n = n});
    ASSERT_EQ(check_block_grid(g), "");
    // Shared sides and corners exist once: the union is a (2n−1)² lattice.
    EXPECT_EQ(g.num_nodes(), (2 * n - 1) * (2 * n - 1));
    std::set<std::pair<double, double>> distinct;
    for (const Vec2& p : g.xy)
      distinct.insert({p.x, p.y});
    EXPECT_EQ(distinct.size(), std::size_t((2 * n - 1) * (2 * n - 1)));
    const int skeleton = static_cast<int>(std::count(g.on_skeleton.begin(), g.on_skeleton.end(), 1));
    EXPECT_EQ(skeleton, (2 * n - 1) * (2 * n - 1) - 4 * (n - 2) * (n - 2));
    // The centre node (1, 1) is in all four fragments; the other corner-lattice nodes in 1 or 2.
    std::map<int, int> by_count;
    for (int v = 0; v < g.num_nodes(); ++v)
      ++by_count[static_cast<int>(g.fragments_of(v).size())];
    EXPECT_EQ(by_count[4], 1);
    EXPECT_EQ(by_count[2], 4 * (n - 2) + 4);
    for (int f = 0; f < 4; ++f) {
      int shared = 0;
      for (int k = 0; k < 4; ++k) {
        const FragmentSide& s = g.fragments[f].sides[k];
        if (s.neighbour < 0) {
          // Sides along y = 0 are OpenSea, the rest Land, whatever the fragment's rotation.
          const auto nodes = g.side_nodes(f, static_cast<Side>(k));
          const bool bottom = g.xy[nodes.front()].y == 0.0 && g.xy[nodes.back()].y == 0.0;
          EXPECT_EQ(s.kind, bottom ? BoundaryKind::OpenSea : BoundaryKind::Land);
          continue;
        }
        ++shared;
        EXPECT_TRUE(s.reversed);
        const FragmentSide& back = g.fragments[s.neighbour].sides[static_cast<int>(s.neighbour_side)];
        EXPECT_EQ(back.neighbour, f);
        EXPECT_EQ(static_cast<int>(back.neighbour_side), k);
        auto theirs = g.side_nodes(s.neighbour, s.neighbour_side);
        std::reverse(theirs.begin(), theirs.end());
        EXPECT_EQ(theirs, g.side_nodes(f, static_cast<Side>(k)));
      }
      EXPECT_EQ(shared, 2);
      // Corner order is a rotation of the quad's vertex order.
      const int r = g.fragments[f].rotation;
      for (int c = 0; c < 4; ++c)
        EXPECT_EQ(g.source_node[g.corner(f, static_cast<Corner>(c))], m.quads[f][(r + c) % 4]);
    }
  }
}

TEST(BlockGrid, OceanMeshViewKeepsNodesTrianglesAndKinds) {
  const QuadMesh m = two_by_two();
  const BlockGrid g = refine_blocks(m, {.n = 5});
  const OceanMesh om = to_ocean_mesh(g);
  EXPECT_EQ(om.xy, g.xy);
  EXPECT_EQ(om.depth, g.depth);
  EXPECT_EQ(om.triangles, g.triangles());
  // One closed loop of 4·2·(n−1) = 32 edges: an open run of 8 edges along y = 0 and a land run of 24.
  ASSERT_EQ(om.segments.size(), 2u);
  std::map<BoundaryKind, std::size_t> len;
  for (const auto& s : om.segments)
    len[s.kind] += s.nodes.size() - 1;
  EXPECT_EQ(len[BoundaryKind::OpenSea], 8u);
  EXPECT_EQ(len[BoundaryKind::Land], 24u);
  // Read back through the segments: every boundary edge gets the kind of its fragment side.
  const auto typed = boundary_edges(om);
  ASSERT_EQ(typed.size(), 32u);
  for (const auto& e : typed) {
    const bool bottom = om.xy[e.a].y == 0.0 && om.xy[e.b].y == 0.0;
    EXPECT_EQ(e.kind, bottom ? BoundaryKind::OpenSea : BoundaryKind::Land);
  }
}

TEST(BlockGrid, CheckDetectsBrokenGrids) {
  const QuadMesh m = two_by_two();
  const BlockGrid good = refine_blocks(m, {.n = 5});
  ASSERT_EQ(check_block_grid(good), "");
  {
    BlockGrid g = good; // a neighbour relation that is not mutual
    for (auto& s : g.fragments[0].sides)
      if (s.neighbour >= 0) {
        s.neighbour_side = static_cast<Side>((static_cast<int>(s.neighbour_side) + 1) % 4);
        break;
      }
    EXPECT_NE(check_block_grid(g), "");
  }
  {
    BlockGrid g = good; // wrong direction flag on both sides
    for (int f = 0; f < 4; ++f)
      for (auto& s : g.fragments[f].sides)
        s.reversed = false;
    EXPECT_NE(check_block_grid(g), "");
  }
  {
    BlockGrid g = good; // a shared side whose nodes differ: duplicate a side node
    const int f = 0;
    int k = 0;
    while (g.fragments[f].sides[k].neighbour < 0)
      ++k;
    const auto ij = side_cell(g.n, static_cast<Side>(k), 2);
    g.xy.push_back(g.xy[g.node(f, ij[0], ij[1])]);
    g.depth.push_back(0.0);
    g.source_node.push_back(-1);
    g.fragment_nodes[(f * g.n + ij[0]) * g.n + ij[1]] = g.num_nodes() - 1;
    index_nodes(g);
    EXPECT_NE(check_block_grid(g), "");
  }
  {
    BlockGrid g = good; // an inverted triangle: push an interior node far out
    g.xy[g.node(0, 1, 1)] = {-5.0, -5.0};
    EXPECT_NE(check_block_grid(g).find("counter-clockwise"), std::string::npos);
  }
  {
    // Two quads meeting only at a corner that each holds as its own node: nothing is tangled, yet the grid has two
    // nodes on one point (a pinched boundary).
    const QuadMesh pinched =
        make_quads({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {1, 1}, {2, 1}, {2, 2}, {1, 2}}, {{0, 1, 2, 3}, {4, 5, 6, 7}});
    EXPECT_NE(check_block_grid(refine_blocks(pinched, {.n = 3})).find("share one position"), std::string::npos);
  }
  {
    BlockGrid g = good; // a boundary side without a kind
    for (auto& s : g.fragments[0].sides)
      if (s.neighbour < 0) s.kind = BoundaryKind::Interior;
    EXPECT_NE(check_block_grid(g), "");
  }
  {
    // Two broken fragments, checked in parallel: the first in index order is named, whatever the thread count.
    BlockGrid g = good;
    for (int f : {3, 1})
      for (auto& s : g.fragments[f].sides)
        if (s.neighbour < 0) s.kind = BoundaryKind::Interior;
    const int saved = omp_get_max_threads();
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      EXPECT_EQ(check_block_grid(g).rfind("fragment 1 side", 0), 0u) << check_block_grid(g);
    }
    omp_set_num_threads(saved);
  }
  {
    BlockGrid g = good; // stale node → fragment index
    std::swap(g.node_fragment_list.front(), g.node_fragment_list.back());
    EXPECT_NE(check_block_grid(g), "");
  }
  {
    BlockGrid g = good; // wrong sizes
    g.fragment_nodes.pop_back();
    EXPECT_NE(check_block_grid(g), "");
    EXPECT_THROW(index_nodes(g), std::invalid_argument);
  }
}
