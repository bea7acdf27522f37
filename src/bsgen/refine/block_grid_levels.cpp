#include "bsgen/refine/block_grid_levels.hpp"

#include <stdexcept>

namespace bsgen {

bool has_coarse_level(const BlockGrid& grid) { return grid.n >= 3 && (grid.n - 1) % 2 == 0; }

CoarseBlockGrid coarsen_block_grid(const BlockGrid& fine) {
  if (!has_coarse_level(fine)) throw std::invalid_argument("coarsen_block_grid: needs n ≥ 3 with n − 1 even");
  const int n = fine.n, nc = (n + 1) / 2, nv = fine.num_nodes();
  std::vector<int> coarse_of(nv, -1);
  for (int f = 0; f < fine.num_fragments(); ++f)
    for (int i = 0; i < n; i += 2)
      for (int j = 0; j < n; j += 2)
        coarse_of[fine.node(f, i, j)] = 0;
  CoarseBlockGrid c;
  BlockGrid& g = c.grid;
  g.title = fine.title;
  g.crs = fine.crs;
  g.n = nc;
  g.fragments = fine.fragments;
  for (int v = 0; v < nv; ++v)
    if (coarse_of[v] == 0) {
      coarse_of[v] = static_cast<int>(c.fine_node.size());
      c.fine_node.push_back(v);
    }
  const std::size_t m = c.fine_node.size();
  g.xy.resize(m);
  g.depth.resize(m);
  g.source_node.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const int v = c.fine_node[k];
    g.xy[k] = fine.xy[v];
    g.depth[k] = fine.depth[v];
    g.source_node[k] = fine.source_node[v];
  }
  g.fragment_nodes.resize(fine.fragments.size() * static_cast<std::size_t>(nc) * nc);
  for (int f = 0; f < fine.num_fragments(); ++f)
    for (int i = 0; i < nc; ++i)
      for (int j = 0; j < nc; ++j)
        g.fragment_nodes[(static_cast<std::size_t>(f) * nc + i) * nc + j] = coarse_of[fine.node(f, 2 * i, 2 * j)];
  index_nodes(g);
  return c;
}

void prolongate_block_grid(const CoarseBlockGrid& coarse, std::span<const std::uint8_t> movable, BlockGrid& fine) {
  const BlockGrid& g = coarse.grid;
  if (!has_coarse_level(fine) || g.n != (fine.n + 1) / 2 || g.num_fragments() != fine.num_fragments() ||
      coarse.fine_node.size() != g.xy.size() || movable.size() != fine.xy.size())
    throw std::invalid_argument("prolongate_block_grid: coarse and fine grids do not match");
  const auto at = [&g](int f, int i, int j) { return g.xy[g.node(f, i, j)]; };
  // Sequential: a shared node is met once per fragment and gets the same value each time (the midpoint of the same
  // two coarse nodes, commutative in floating point); in parallel those would be racing writes.
  for (int f = 0; f < fine.num_fragments(); ++f)
    for (int i = 0; i < fine.n; ++i)
      for (int j = 0; j < fine.n; ++j) {
        const int v = fine.node(f, i, j);
        if (!movable[v]) continue;
        const int I = i / 2, J = j / 2;
        if (i % 2 == 0 && j % 2 == 0)
          fine.xy[v] = at(f, I, J);
        else if (i % 2 == 0)
          fine.xy[v] = 0.5 * (at(f, I, J) + at(f, I, J + 1));
        else if (j % 2 == 0)
          fine.xy[v] = 0.5 * (at(f, I, J) + at(f, I + 1, J));
        else // on the coarse cell's SE–NW diagonal
          fine.xy[v] = 0.5 * (at(f, I, J + 1) + at(f, I + 1, J));
      }
}

} // namespace bsgen
