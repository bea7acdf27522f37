#pragma once
// Undoing moves that fold the grid over itself at its boundary. A move that keeps every triangle of the moving
// vertex's fan counter-clockwise leaves the grid embedded when the vertex is interior (its link polygon does not move,
// so the vertex stays in its kernel), but not when it lies on the grid boundary: two boundary vertices pulled onto
// the coast from either side of a strip of land can push their boundary edges across each other, and a boundary
// fan can open beyond 2π, while no triangle is inverted (mesh/embedding.hpp explains when a mesh is embedded).
//
// After a step that moved vertices from `before` to `positions`: every grid-boundary edge with a moved end is tested
// against the boundary edges near it (exact orientation signs; touching counts as crossing), and every boundary vertex
// of a moved fan for an angle sum of 2π or more. The moved ends of each violation return to `before`, then, as in
// separate_coincident_vertices, every moved vertex of a triangle that the return left non-positive returns too, and
// so does every moved vertex of a triangle the return left with less than a tenth of the mean ratio it has in both
// states (a vertex returned beside a neighbour that keeps its move can leave a sliver neither state has); the test runs
// again, until nothing is violated (at worst `before` itself, which is assumed embedded).

#include <array>
#include <span>
#include <vector>

#include "bsgen/dmo/dmo.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// The grid's boundary (edges and open fans) indexed once for repeated checks.
class BoundaryFoldGuard {
public:
  explicit BoundaryFoldGuard(const OneRings& rings);
  /// Returns the number of vertices returned to `before`. Preconditions: `before` and `positions` of the same size,
  /// `before` embedded and every triangle positive in `positions`. Sequential in index order (deterministic); the
  /// tests cost a pass over the open fans, and over the boundary edges when one of them moved.
  int revert(std::vector<Vec2>& positions, std::span<const Vec2> before) const;

private:
  const OneRings* rings_;
  std::vector<int> open_;                 ///< grid-boundary vertices, ascending
  std::vector<std::array<int, 2>> edges_; ///< grid-boundary edges (a < b), ascending
};

/// BoundaryFoldGuard(rings).revert(positions, before).
int revert_boundary_folds(std::vector<Vec2>& positions, std::span<const Vec2> before, const OneRings& rings);

} // namespace bsgen
