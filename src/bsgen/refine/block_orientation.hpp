#pragma once
// Which diagonal the structured triangulation of a quad block is split along (paper §3.3, end): the cells of a
// fragment are always split along their SE–NW diagonal (block_grid.hpp), so rotating the fragment's corner assignment
// by one quad corner switches every cell to the other diagonal. Rotations r and r+2 give the same triangles; only
// r mod 2 is a real choice.
//
// The paper chooses, per block, the orientation whose triangles have the higher quality; we compare the minimum mean
// ratio and break ties by the mean. The authors' code uses a max-angle test instead (docs/reference-implementation.md:
// rotate when max(∠SE, ∠NW) < max(∠SW, ∠NE), i.e. put the larger angles on the split diagonal); it is offered
// as OrientationRule::MaxAngle for comparison.
//
// Grids passed here are in the *canonical frame* of the quad: an n×n row-major array g with g[0][0] = quad corner 0,
// g[0][n−1] = corner 1, g[n−1][n−1] = corner 2, g[n−1][0] = corner 3 (rotation 0 of block_grid.hpp).

#include <array>
#include <cmath>
#include <span>

#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// Mean-ratio summary of one block's triangles.
struct TriangulationQuality {
  double min = NAN;  ///< minimum mean ratio (negative when a triangle is inverted)
  double mean = NAN; ///< mean over the block's triangles
};

/// The paper's order: higher minimum, then higher mean. False when both are equal (or either is NaN).
bool better_quality(const TriangulationQuality& a, const TriangulationQuality& b);

enum class OrientationRule {
  MeanRatio, ///< the paper: the rotation (0 or 1) with the better TriangulationQuality; rotation 0 on a tie
  MaxAngle,  ///< the authors' code: rotation 1 when max(α1, α3) < max(α0, α2) (quad corner angles)
  First      ///< always rotation 0 (the quad's own corner order)
};

/// Position in the canonical grid of node (i, j) of a fragment with the given rotation (any integer; taken mod 4):
/// fragment corner k is quad corner (rotation + k) mod 4. Precondition: 0 ≤ i, j < n.
std::array<int, 2> canonical_cell(int n, int rotation, int i, int j);

/// Mean-ratio quality of the structured triangulation of canonical grid `g` (n·n points, n ≥ 2) for a fragment of
/// the given rotation: even rotations split each cell along g[i][j+1]–g[i+1][j], odd ones along g[i][j]–g[i+1][j+1].
/// Triangles are taken counter-clockwise in the fragment's own order, so an inverted triangle has a negative value.
/// Precondition: g.size() == n·n (not checked).
TriangulationQuality structured_quality(std::span<const Vec2> g, int n, int rotation);

/// The authors' rule on the quad's corners (in quad order): 1 when max(α1, α3) < max(α0, α2), else 0, with α_k the
/// interior corner angles of quad_corner_angle (a reflex corner counts as > π, unlike the authors' unsigned angles,
/// which see a reflex corner as acute).
int max_angle_rotation(const std::array<Vec2, 4>& quad);

} // namespace bsgen
