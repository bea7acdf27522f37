#pragma once
// Deterministic greedy vertex colouring: independent sets for parallel (Gauss–Seidel style) vertex updates.
//
// All vertices of one colour are pairwise non-adjacent, so they can be moved in parallel while every one of them sees
// only neighbours of other colours; processing colours in sequence makes the result independent of the thread count.

#include <span>
#include <vector>

namespace bsgen {

/// A partition of some vertices into colour classes.
struct VertexColoring {
  std::vector<int> color;    ///< per vertex of the mesh: its colour, or −1 when not coloured (not free)
  std::vector<int> offsets;  ///< n_colors()+1 entries into `vertices`
  std::vector<int> vertices; ///< coloured vertices grouped by colour, ascending index within a colour

  int n_colors() const { return offsets.empty() ? 0 : static_cast<int>(offsets.size()) - 1; }
  std::span<const int> color_class(int c) const {
    return {vertices.data() + offsets[c], static_cast<std::size_t>(offsets[c + 1] - offsets[c])};
  }
};

/// Greedy colouring of `vertices` (any order, duplicates ignored) in ascending index order: each vertex takes the
/// smallest colour not used by an already coloured neighbour. Only adjacency between coloured vertices matters.
/// The graph is CSR: neighbours of v are adjacency[offsets[v] … offsets[v+1]) (repeats allowed); offsets has
/// n_vertices+1 entries. Deterministic (no threads). Costs O(k log k) plus the rings of the k listed vertices plus
/// O(n_vertices) for the labels. Throws std::invalid_argument for a listed vertex or a neighbour of one out of range.
VertexColoring greedy_vertex_coloring(std::span<const int> offsets, std::span<const int> adjacency,
                                      std::span<const int> vertices);

/// Groups caller-supplied colour labels (one per vertex, −1 = not coloured, e.g. a structured grid's 3-colouring) into
/// a VertexColoring. Empty colours in between are kept as empty classes. Throws std::invalid_argument for labels < −1.
VertexColoring coloring_from_labels(std::span<const int> labels);

/// True when no two adjacent coloured vertices share a colour (self-loops are ignored) and `coloring` is consistent
/// (every listed vertex carries the label of its class). offsets/adjacency as for greedy_vertex_coloring.
bool is_proper_coloring(const VertexColoring& coloring, std::span<const int> offsets, std::span<const int> adjacency);

} // namespace bsgen
