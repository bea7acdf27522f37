#pragma once
// The block lattice of a generated grid, for the solver's lattice kernel. Every fragment is an n × n
// node lattice; its cell (i, j) (row i S→N, column j W→E, 0 … n−2) is split into the triangles L = ((i,j), (i,j+1),
// (i+1,j)) and U = ((i+1,j+1), (i+1,j), (i,j+1)), at local indices 2·(i·(n−1)+j) and +1 (BlockGrid::triangle).
//
// Inside a fragment the lattice has three families of edges, each oriented from an L cell to a U cell:
//   H(i, j), i = 0 … n−1: nodes (i,j)–(i,j+1), between L(i,j) and U(i−1,j);
//   V(i, j), j = 0 … n−1: nodes (i,j)–(i+1,j), between L(i,j) and U(i,j−1);
//   D(i, j): the diagonal (i,j+1)–(i+1,j), between L(i,j) and U(i,j).
// So the three edges of L(i,j) are H(i,j), D(i,j), V(i,j) and those of U(i,j) are D(i,j), H(i+1,j), V(i,j+1): no
// neighbour or edge table, only index arithmetic. What arithmetic cannot give is kept in short per-fragment lists:
// the edges on the fragment's sides (their other cell is in another fragment, or the boundary) and the edges next to
// a masked cell (walls or open sea of the active region). Those take their flux from the general kernel's edge.

#include <cstdint>
#include <span>
#include <vector>

#include "bsgen/solve/distribution.hpp"
#include "bsgen/solve/sw_mesh.hpp"

namespace bsgen {

/// Where a grid's faces are in the solver mesh, which holds the active faces only.
struct LatticeLayout {
  int fragments = 0;
  int n = 0;                        ///< nodes per fragment side
  std::vector<int> face_cell;       ///< per grid face (fragment-major, BlockGrid order): its solver cell, −1 masked
  std::vector<int> face_first_node; ///< per grid face: the solver node of its first node (BlockGrid::triangle), −1
  bool empty() const { return fragments == 0; }
};

/// The layout of a grid with `fragments` fragments of n × n nodes, from its faces (3 grid nodes each, fragment-major in
/// BlockGrid order) and their masks (0 active), for the solver mesh that keeps the active faces in order and the
/// nodes they use in increasing grid-node order (output::active_mesh, grid.14). Throws InputError (file "grid") when
/// the counts do not fit (faces ≠ fragments · 2(n−1)², a node index outside [0, num_nodes)).
LatticeLayout lattice_layout(int fragments, int n, std::span<const int> face_nodes, std::span<const int> mask,
                             std::size_t num_nodes);

/// The lattice kernel's geometry and lists for one process (the fragments whose cells it owns).
class LatticeKernel {
public:
  /// Edge families per fragment, in slot order: H (n·(n−1)), V ((n−1)·n), D ((n−1)²).
  struct Special {
    int slot;  ///< local slot in its fragment
    int edge;  ///< solver edge
    bool flip; ///< the solver edge runs from the lattice's U side to its L side
  };

  /// Builds the lattice of `layout` over `mesh` for the cells `dist` owns. Throws InputError (file "grid") when the
  /// layout does not match the mesh (a face's cell lacks its first node, or the two cells of a lattice edge do not
  /// share a solver edge), OptionError when a fragment's active cells belong to more than one process.
  LatticeKernel(const SwMesh& mesh, const LatticeLayout& layout, const Distribution& dist);

  int n() const { return n_; }
  int slots_per_fragment() const { return slots_; }
  const std::vector<int>& fragments() const { return fragments_; } ///< owned, ascending
  const std::vector<int>& face_cell() const { return face_cell_; }
  /// Per slot: unit normal (x, y) from the L side to the U side, and length; zero where neither cell is active.
  const std::vector<double>& geometry() const { return geometry_; }
  /// Per slot: 1 when both cells are active and in the fragment (the flux is computed by arithmetic).
  const std::vector<std::uint8_t>& interior() const { return interior_; }
  /// Per owned fragment (same order as fragments()): the slots whose flux comes from a solver edge.
  const std::vector<std::vector<Special>>& special() const { return special_; }
  /// Per grid face of an owned fragment: r with solver cell side (k + r) mod 3 = the face's side k (BlockGrid
  /// order: L sides H, D, V; U sides H(i+1), D, V(j+1)); 0 elsewhere.
  const std::vector<std::uint8_t>& rotation() const { return rotation_; }

  // Local slot indices.
  int h(int i, int j) const { return i * (n_ - 1) + j; }
  int v(int i, int j) const { return n_ * (n_ - 1) + i * n_ + j; }
  int d(int i, int j) const { return 2 * n_ * (n_ - 1) + i * (n_ - 1) + j; }

private:
  int n_ = 0, slots_ = 0;
  std::vector<int> fragments_, face_cell_;
  std::vector<double> geometry_;
  std::vector<std::uint8_t> interior_, rotation_;
  std::vector<std::vector<Special>> special_;
};

} // namespace bsgen
