#pragma once
// Coarser levels of a block grid, for nested iteration (not in the paper). A fragment of n nodes per edge with n − 1
// even contains the fragment of (n + 1)/2 nodes made of its even rows and columns: the same corners and sides, cells
// of 2 × 2 fine cells split along the same SE–NW diagonal. Every fine triangle lies in one coarse triangle, and the
// fine nodes between coarse ones sit at midpoints of coarse edges in the regular 4-split. So a smoother run first on
// the coarse level (a quarter of the nodes, spokes twice as long: each sweep moves nodes twice as far) and prolongated
// gives the fine level a start whose large-scale distribution is already right; the fine sweeps only correct the
// small scale. Node parity survives the reversal of a shared side (n − 1 is even), so the coarse grid is conforming.

#include <cstdint>
#include <span>
#include <vector>

#include "bsgen/refine/block_grid.hpp"

namespace bsgen {

/// A coarse level and where its nodes are in the fine grid.
struct CoarseBlockGrid {
  BlockGrid grid;             ///< n = (fine n + 1)/2; same fragments (quads, rotations, sides), title and crs
  std::vector<int> fine_node; ///< per coarse node: its index in the fine grid
};

/// True when `grid` has a coarser level: n ≥ 3 and n − 1 even.
bool has_coarse_level(const BlockGrid& grid);

/// The grid of every fragment's even rows and columns. Coarse nodes are numbered in increasing fine index order;
/// positions, depths and source_node are those of the fine nodes; on_skeleton and the node → fragment index are
/// recomputed (index_nodes). Precondition: check_block_grid(fine) is empty. Throws std::invalid_argument unless
/// has_coarse_level(fine). The coarse grid may hold inverted triangles where the fine one is curved (a bilinear map
/// folds its sub-lattice only at reflex corners, which the refinement repairs at the fine level).
CoarseBlockGrid coarsen_block_grid(const BlockGrid& fine);

/// Prolongation: every fine node with movable[v] != 0 is placed by linear interpolation of the coarse positions over
/// the coarse triangle it lies in (a coarse node: its position; a node on a coarse edge: the edge's midpoint). Other
/// fine nodes keep their positions. When the coarse triangles are positively oriented and the fixed fine nodes lie
/// where the interpolation would put them, every fine triangle is a positive quarter of a coarse one; the caller checks
/// orientation where that may not hold. Throws std::invalid_argument when the sizes do not match (`coarse` not made by
/// coarsen_block_grid(fine) from a grid with fine's layout, or movable not one entry per fine node).
void prolongate_block_grid(const CoarseBlockGrid& coarse, std::span<const std::uint8_t> movable, BlockGrid& fine);

} // namespace bsgen
