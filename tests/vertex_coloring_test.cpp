#include "bsgen/dmo/vertex_coloring.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "bsgen/dmo/dmo.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

using test::lattice_triangles;

TEST(VertexColoring, GreedyIsProperAndDeterministicOnLattice) {
  const int n = 20;
  const OneRings rings = build_one_rings(n * n, lattice_triangles(n));
  std::vector<int> all(n * n);
  for (int v = 0; v < n * n; ++v)
    all[v] = v;
  const VertexColoring c = greedy_vertex_coloring(rings.offsets, rings.ring, all);
  EXPECT_TRUE(is_proper_coloring(c, rings.offsets, rings.ring));
  // A valence-6 lattice is 3-colourable; greedy in index order sees at most 3 coloured neighbours per vertex.
  EXPECT_GE(c.n_colors(), 3);
  EXPECT_LE(c.n_colors(), 4);
  EXPECT_EQ(c.vertices.size(), all.size());
  // Order of the input list does not matter.
  std::vector<int> reversed(all.rbegin(), all.rend());
  const VertexColoring c2 = greedy_vertex_coloring(rings.offsets, rings.ring, reversed);
  EXPECT_EQ(c.color, c2.color);
  EXPECT_EQ(c.vertices, c2.vertices);
  // Classes are ascending.
  for (int k = 0; k < c.n_colors(); ++k) {
    auto cls = c.color_class(k);
    EXPECT_TRUE(std::is_sorted(cls.begin(), cls.end()));
  }
}

TEST(VertexColoring, OnlyFreeVerticesAreColouredAndFixedOnesIgnored) {
  // A path 0-1-2-3 : free {0, 2, 3}: 0 and 2 are not adjacent (1 is fixed), 2-3 adjacent.
  const std::vector<int> off = {0, 1, 3, 5, 6};
  const std::vector<int> adj = {1, 0, 2, 1, 3, 2};
  const std::vector<int> free = {3, 0, 2, 2};
  const VertexColoring c = greedy_vertex_coloring(off, adj, free);
  EXPECT_EQ(c.color, (std::vector<int>{0, -1, 0, 1}));
  EXPECT_EQ(c.vertices, (std::vector<int>{0, 2, 3}));
  EXPECT_TRUE(is_proper_coloring(c, off, adj));
}

TEST(VertexColoring, DetectsImproperLabelsAndBadInput) {
  const std::vector<int> off = {0, 1, 3, 5, 6};
  const std::vector<int> adj = {1, 0, 2, 1, 3, 2};
  EXPECT_FALSE(is_proper_coloring(coloring_from_labels(std::vector<int>{0, 0, 1, 0}), off, adj));
  EXPECT_TRUE(is_proper_coloring(coloring_from_labels(std::vector<int>{0, 1, 0, 2}), off, adj));
  EXPECT_THROW(greedy_vertex_coloring(off, adj, std::vector<int>{4}), std::invalid_argument);
  EXPECT_THROW(coloring_from_labels(std::vector<int>{0, -2}), std::invalid_argument);
  const std::vector<int> bad_adj = {1, 0, 2, 1, 7, 2}; // vertex 2 has neighbour 7
  EXPECT_THROW(greedy_vertex_coloring(off, bad_adj, std::vector<int>{2}), std::invalid_argument);
  EXPECT_THROW(greedy_vertex_coloring(std::vector<int>{0, 1, 3, 5, 7}, adj, std::vector<int>{0}),
               std::invalid_argument);
}

TEST(VertexColoring, LabelsKeepEmptyClasses) {
  const VertexColoring c = coloring_from_labels(std::vector<int>{2, -1, 0, 2});
  ASSERT_EQ(c.n_colors(), 3);
  EXPECT_EQ(c.color_class(0).size(), 1u);
  EXPECT_EQ(c.color_class(1).size(), 0u);
  EXPECT_EQ(c.color_class(2).size(), 2u);
  EXPECT_EQ(c.color_class(2)[0], 0);
  EXPECT_EQ(c.color_class(2)[1], 3);
}

} // namespace
} // namespace bsgen
