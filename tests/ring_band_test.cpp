#include "bsgen/adapt/ring_band.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace bsgen {
namespace {

using test::lattice_triangles;

// Ring steps on this lattice: the diagonal joins (i, j) and (i+1, j+1), so the distance is max(|di|, |dj|) when
// di and dj have the same sign and |di| + |dj| otherwise.
int lattice_steps(int di, int dj) {
  return (di >= 0) == (dj >= 0) ? std::max(std::abs(di), std::abs(dj)) : std::abs(di) + std::abs(dj);
}

TEST(RingBand, MatchesTheRingDistanceOnALattice) {
  const int n = 15;
  const auto tris = lattice_triangles(n);
  const OneRings rings = build_one_rings(n * n, tris);
  std::vector<int> all(n * n);
  for (int v = 0; v < n * n; ++v)
    all[v] = v;
  const int seed = 7 * n + 7;
  for (int radius = 0; radius <= 8; ++radius) {
    const std::vector<int> band = ring_band(rings, std::vector<int>{seed}, all, radius);
    std::vector<int> want;
    for (int v = 0; v < n * n; ++v)
      if (lattice_steps(v % n - 7, v / n - 7) <= radius) want.push_back(v);
    EXPECT_EQ(band, want) << "radius " << radius;
  }
}

TEST(RingBand, KeepsTheCandidatesOrderAndStepsThroughOtherVertices) {
  const int n = 10;
  const OneRings rings = build_one_rings(n * n, lattice_triangles(n));
  // Seeds: the left column. Candidates: every vertex of row 5, right to left, plus a duplicate.
  std::vector<int> seeds, candidates;
  for (int j = 0; j < n; ++j)
    seeds.push_back(j * n);
  for (int i = n - 1; i >= 0; --i)
    candidates.push_back(5 * n + i);
  candidates.push_back(5 * n + 1);
  // Within 3 steps of the left column: columns 0 … 3, reached through vertices that are not candidates.
  EXPECT_EQ(ring_band(rings, seeds, candidates, 3), (std::vector<int>{53, 52, 51, 50, 51}));
  EXPECT_EQ(ring_band(rings, seeds, candidates, -1), candidates);
  EXPECT_TRUE(ring_band(rings, {}, candidates, 5).empty());
}

TEST(RingBand, RejectsIndicesOutsideTheMesh) {
  const OneRings rings = build_one_rings(9, lattice_triangles(3));
  EXPECT_THROW(ring_band(rings, std::vector<int>{9}, std::vector<int>{0}, 1), std::invalid_argument);
  EXPECT_THROW(ring_band(rings, std::vector<int>{0}, std::vector<int>{-1}, 1), std::invalid_argument);
}

} // namespace
} // namespace bsgen
