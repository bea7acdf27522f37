#pragma once
// The block-structured triangle grid (paper §3.3 end, Figure 1d): N_B fragments (the paper's blocks, one per coarse
// quad), each an n×n node grid whose (n−1)² cells are split into two triangles, U = 2·(n−1)² triangles per fragment.
// This is what the adaptation stages move and what the ExaStencils/GHODDESS writer serialises
// (docs/exastencils-format.md), so its conventions are theirs:
//
// - Nodes form one global array; a node on a block side or corner exists once and every fragment that touches it
//   references the same index (the grid is conforming).
// - node(f, i, j): row i runs S→N, column j runs W→E, i, j ∈ [0, n). Corners [0][0] = SW, [0][n−1] = SE,
//   [n−1][n−1] = NE, [n−1][0] = NW. Sides S (SW→SE), E (SE→NE), N (NE→NW), W (NW→SW) run counter-clockwise.
// - Cell (i, j), i, j ∈ [0, n−1), is split along its SE–NW diagonal: lower = (v[i][j], v[i][j+1], v[i+1][j]),
//   upper = (v[i+1][j+1], v[i+1][j], v[i][j+1]), both counter-clockwise. Triangle index
//   t = f·U + 2·(i·(n−1) + j) + {0 lower, 1 upper}.
// - Fragment f comes from coarse quad `fragments[f].quad`; its corner k (SW, SE, NE, NW) is quad corner
//   (rotation + k) mod 4 and its side k is quad side (rotation + k) mod 4. The rotation decides which quad diagonal the
//   cells are split parallel to (rotations r and r+2 give the same triangles, labelled differently).
// - ExaStencils reads fragments with n = 2^level + 1 only (exastencils_compatible); everything here works for n ≥ 2.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/boundary.hpp"
#include "bsgen/mesh/embedding.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

/// A side of a fragment, in counter-clockwise order (the integer value is the side index).
enum class Side : std::uint8_t { S = 0, E = 1, N = 2, W = 3 };
/// A corner of a fragment; corner k starts side k.
enum class Corner : std::uint8_t { SW = 0, SE = 1, NE = 2, NW = 3 };

/// 'S', 'E', 'N' or 'W' (the letters of the ExaStencils .block files).
char side_letter(Side side);

/// True when ExaStencils can read fragments with n nodes per edge: n − 1 a power of two (n = 2^level + 1, n ≥ 2).
bool exastencils_compatible(int n);

/// n for U = 2·(n−1)² triangles per block (the U → n rule of --block-elements). Throws OptionError naming the nearest
/// valid U on either side when `block_elements` is not of that form.
int nodes_for_block_elements(int block_elements);

/// One side of a fragment.
struct FragmentSide {
  int neighbour = -1;            ///< fragment across this side, or −1 on the domain boundary
  Side neighbour_side = Side::S; ///< the neighbour's side that is this edge (meaningful when neighbour ≥ 0)
  bool reversed = true;          ///< the neighbour's side runs opposite to this one (always, for CCW fragments)
  BoundaryKind kind = BoundaryKind::Interior; ///< Interior on shared sides; the quad mesh's boundary kind otherwise
};

struct Fragment {
  int quad = -1;    ///< the coarse quad it refines
  int rotation = 0; ///< corner k is quads[quad][(rotation + k) % 4], side k is quad side (rotation + k) % 4
  std::array<FragmentSide, 4> sides; ///< indexed by Side: S, E, N, W
};

struct BlockGrid {
  std::string title;
  CoordinateSystem crs;
  int n = 0;                             ///< nodes per fragment edge
  std::vector<Fragment> fragments;       ///< N_B entries
  std::vector<int> fragment_nodes;       ///< n·n global node indices per fragment, row-major (i outer, j inner)
  std::vector<Vec2> xy;                  ///< node positions
  std::vector<double> depth;             ///< per node
  std::vector<std::uint8_t> on_skeleton; ///< per node: 1 on a fragment side or corner (shared or boundary), else 0
  std::vector<int> source_node;          ///< per node: the quad-mesh node a fragment corner came from, −1 otherwise
  /// CSR of the fragments containing each node (increasing fragment order): node_fragment_list[offsets[v] ..
  /// offsets[v+1]).
  std::vector<int> node_fragment_offsets;
  std::vector<int> node_fragment_list;

  int num_fragments() const { return static_cast<int>(fragments.size()); }
  int num_nodes() const { return static_cast<int>(xy.size()); }
  /// U = 2·(n−1)².
  int triangles_per_fragment() const { return 2 * (n - 1) * (n - 1); }
  std::size_t num_triangles() const { return fragments.size() * static_cast<std::size_t>(triangles_per_fragment()); }

  /// Global node at row i (S→N), column j (W→E) of fragment f. No range check.
  int node(int f, int i, int j) const { return fragment_nodes[(static_cast<std::size_t>(f) * n + i) * n + j]; }
  int corner(int f, Corner c) const;
  /// The n nodes of side s of fragment f in the side's counter-clockwise direction (S: SW→SE, E: SE→NE, …).
  std::vector<int> side_nodes(int f, Side s) const;
  /// Triangle t (global index as above), counter-clockwise.
  std::array<int, 3> triangle(std::size_t t) const;
  /// All triangles in index order.
  std::vector<std::array<int, 3>> triangles() const;
  /// The fragments containing node v (requires index_nodes to have run).
  std::span<const int> fragments_of(int v) const {
    return {node_fragment_list.data() + node_fragment_offsets[v],
            static_cast<std::size_t>(node_fragment_offsets[v + 1] - node_fragment_offsets[v])};
  }
};

/// The (i, j) position of side s's t-th node (t = 0 … n−1 from the side's start corner).
std::array<int, 2> side_cell(int n, Side s, int t);

/// Recomputes on_skeleton and the node → fragments CSR from n, fragments and fragment_nodes (xy gives the node
/// count). Throws std::invalid_argument when fragment_nodes has the wrong size or names a node outside xy.
void index_nodes(BlockGrid& grid);

/// Checks the grid's invariants: sizes (n ≥ 2, n·n nodes per fragment, per-node arrays), node indices in range, every
/// node used, the four corners of a fragment distinct; neighbour relations mutual (f's side points at g's side and
/// back) with the stored `reversed` flag matching the actual node order, and the shared side's nodes identical on both
/// sides; nodes shared by fragments only along such sides or at corners (a node referenced by two fragments lies on
/// the skeleton of both, an interior node by exactly one); boundary sides with a kind other than Interior; on_skeleton
/// and the node → fragment index consistent; every triangle counter-clockwise with positive area (orient2d > 0); no
/// two nodes at the same position.
/// Returns an empty string when all hold, else a description of the first problem. Never throws. `embedding`, when
/// given, receives the fold check of the triangles (check_embedding) once the checks before it have passed.
std::string check_block_grid(const BlockGrid& grid, EmbeddingCheck* embedding = nullptr);

/// The grid as a plain triangle mesh for the writers and metrics: the same nodes (indices, positions, depths), the
/// triangles in index order, and boundary segments derived from the fragments' boundary-side kinds
/// (segments_from_edges: one segment per run of equal kind along each loop). Precondition: check_block_grid(grid) is
/// empty (then the result satisfies the OceanMesh invariants). Throws std::invalid_argument if a boundary edge of the
/// triangle mesh is not on a fragment boundary side (only possible when the precondition is violated).
OceanMesh to_ocean_mesh(const BlockGrid& grid);

} // namespace bsgen
