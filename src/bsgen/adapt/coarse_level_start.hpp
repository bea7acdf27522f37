#pragma once
// Nested iteration for a DMO pass over a block grid's interior (not in the paper; refine/block_grid_levels.hpp).
//
// The first density pass (§4.1) moves every interior vertex from the uniform block refinement towards the size
// field's distribution. DMO is a Gauss–Seidel-like smoother: a sweep moves a vertex within its one-ring, so the
// large-scale redistribution takes many sweeps (after ten, nearly every vertex still moves). On a coarser level
// (every second node per fragment edge) the same sweeps cost a quarter and move vertices twice as far; its result,
// interpolated back, leaves the fine sweeps only the small scale.

#include <deque>
#include <span>
#include <vector>

#include "bsgen/dmo/dmo.hpp"
#include "bsgen/geometry/vec2.hpp"
#include "bsgen/refine/block_grid_levels.hpp"

namespace bsgen {

struct CoarseStartResult {
  int levels = 0;      ///< coarser levels built (≤ the requested number; fewer when n − 1 runs out of factors 2)
  int prolongated = 0; ///< levels whose result reached the next finer level (levels when nothing was undone)
  std::int64_t updates = 0; ///< DMO vertex updates on the coarse levels
};

/// Runs `params` sweeps of `metric` on up to `levels` coarser levels of `grid`, coarsest first, and prolongates each
/// result onto the interior vertices (OneRings::Closed) of the next finer level, finally of `grid` itself (grid.xy
/// updated in place; its boundary vertices never move). A prolongation that would leave a triangle of the finer level
/// without positive orientation (possible where a block is curved: its sub-lattice may fold where the fine grid does
/// not) is undone, and that level and the finer ones keep their positions. So the grid stays untangled if it was.
/// `rings`: the one-rings of grid.triangles(). Deterministic for any thread count (DmoSolver; the rest sequential).
/// Throws what DmoSolver::optimize throws (OptionError for invalid params); levels ≤ 0 or a grid without a coarser
/// level (has_coarse_level) does nothing.
template <class Metric>
CoarseStartResult start_from_coarse_levels(BlockGrid& grid, const OneRings& rings, int levels, const DmoParams& params,
                                          const Metric& metric) {
  CoarseStartResult stats;
  std::deque<CoarseBlockGrid> chain; // a deque keeps the references to earlier levels valid
  for (const BlockGrid* g = &grid; static_cast<int>(chain.size()) < levels && has_coarse_level(*g);
       g = &chain.back().grid)
    chain.push_back(coarsen_block_grid(*g));
  stats.levels = static_cast<int>(chain.size());
  std::deque<OneRings> level_rings;
  for (const CoarseBlockGrid& c : chain)
    level_rings.push_back(build_one_rings(c.grid.num_nodes(), c.grid.triangles()));
  for (std::size_t k = chain.size(); k-- > 0;) {
    BlockGrid& g = chain[k].grid;
    std::vector<int> free;
    for (int v = 0; v < g.num_nodes(); ++v)
      if (level_rings[k].kind[v] == OneRings::Closed) free.push_back(v);
    stats.updates += DmoSolver(level_rings[k], free).optimize(std::span<Vec2>(g.xy), metric, params).updates;
    BlockGrid& finer = k == 0 ? grid : chain[k - 1].grid;
    const OneRings& finer_rings = k == 0 ? rings : level_rings[k - 1];
    std::vector<std::uint8_t> movable(finer.num_nodes(), 0);
    for (int v = 0; v < finer.num_nodes(); ++v)
      movable[v] = finer_rings.kind[v] == OneRings::Closed;
    const std::vector<Vec2> before = finer.xy;
    prolongate_block_grid(chain[k], movable, finer);
    for (std::size_t t = 0; t < finer.num_triangles(); ++t) {
      const auto tri = finer.triangle(t);
      if (!(orient2d(finer.xy[tri[0]], finer.xy[tri[1]], finer.xy[tri[2]]) > 0.0)) {
        finer.xy = before;
        return stats;
      }
    }
    ++stats.prolongated;
  }
  return stats;
}

} // namespace bsgen
