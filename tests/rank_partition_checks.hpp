#pragma once
// The rank partition's checks, shared by its unit tests and its end-to-end tests on the shared meshes.

#include <algorithm>
#include <numeric>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "bsgen/partition/rank_partition.hpp"
#include "bsgen/refine/structured_refinement.hpp"

namespace bsgen::test {

/// Shared sides found from the node lists alone (a side of f and a side of g with the same nodes in reverse order),
/// ignoring the stored neighbour relations.
inline int brute_force_shared_sides(const BlockGrid& grid, const std::vector<int>& rank) {
  const int nf = grid.num_fragments();
  std::vector<std::vector<int>> sides; // side 4f+s, reversed
  for (int f = 0; f < nf; ++f)
    for (int s = 0; s < 4; ++s) {
      sides.push_back(grid.side_nodes(f, Side(s)));
      std::reverse(sides.back().begin(), sides.back().end());
    }
  int shared = 0;
  for (int f = 0; f < nf; ++f)
    for (int g = f + 1; g < nf; ++g)
      for (int s = 0; s < 4; ++s)
        for (int t = 0; t < 4; ++t)
          if (rank[f] != rank[g] && sides[4 * f + s] == grid.side_nodes(g, Side(t))) ++shared;
  return shared;
}

/// Every invariant of a RankPartition that does not depend on the method.
inline void expect_consistent(const BlockGrid& grid, std::span<const std::uint8_t> active, const RankPartition& r) {
  const int nf = grid.num_fragments();
  ASSERT_EQ(static_cast<int>(r.rank.size()), nf);
  ASSERT_EQ(static_cast<int>(r.comm_id.size()), nf);
  ASSERT_EQ(static_cast<int>(r.fragments_per_rank.size()), r.ranks);
  ASSERT_EQ(static_cast<int>(r.active_per_rank.size()), r.ranks);
  std::vector<int> next(r.ranks, 0);
  std::vector<long long> act(r.ranks, 0);
  const int U = grid.triangles_per_fragment();
  for (int f = 0; f < nf; ++f) {
    ASSERT_GE(r.rank[f], 0);
    ASSERT_LT(r.rank[f], r.ranks);
    EXPECT_EQ(r.comm_id[f], next[r.rank[f]]++) << "fragment " << f; // index among its rank's, by fragment id
    for (int t = f * U; t < (f + 1) * U; ++t)
      act[r.rank[f]] += active.empty() || active[t];
  }
  EXPECT_EQ(next, r.fragments_per_rank);
  EXPECT_EQ(act, r.active_per_rank);
  for (int c : r.fragments_per_rank)
    EXPECT_GE(c, 1);
  const long long total = std::accumulate(act.begin(), act.end(), 0LL);
  if (total > 0) {
    EXPECT_DOUBLE_EQ(r.active_imbalance, double(*std::max_element(act.begin(), act.end())) * r.ranks / total);
  }
  EXPECT_EQ(r.shared_sides, brute_force_shared_sides(grid, r.rank));
  EXPECT_EQ(r.rank[0], 0); // canonical numbering
}

/// Every rank holds exactly N_B / P fragments.
inline void expect_exact(const BlockGrid& grid, const RankPartition& r) {
  for (int c : r.fragments_per_rank)
    EXPECT_EQ(c, grid.num_fragments() / r.ranks);
}

} // namespace bsgen::test
