#pragma once
// Pulling the grid boundary onto the coast before masking (adapt_grid step 1).
//
// The coarse block structure covers the domain from outside, so its boundary runs over land, a margin of up to
// several elements off the coast. Every triangle of that margin is masked later, and on fractal coasts they
// are most of the masked triangles. The density DMO does not close the margin
// (it moves a boundary vertex only to improve the mean ratio), so this step moves each boundary vertex on land
// straight towards its nearest coast point, as far as the fan's quality allows.
//
// The path is safe: the disk around a land point x through its nearest coast point p holds no coast, so the segment
// x → p lies on land and a vertex on it never enters the water. Its two boundary edges are checked against the coast
// too (a boundary edge across a bay would put water outside the grid).

#include <span>
#include <vector>

#include "bsgen/dmo/dmo.hpp"
#include "bsgen/fields/coastline.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

struct BoundaryPullOptions {
  /// A pull never takes the fan's minimum mean ratio below min(this, its value before the pull).
  double min_quality = 0.4;
};

struct BoundaryPullResult {
  int candidates = 0;  ///< boundary vertices on land (sdf > 0) that were tried
  int pulled = 0;      ///< moved some way towards the coast
  int reached = 0;     ///< moved onto the coast
  double before_m = 0; ///< sum of the tried vertices' distances to the coast before the sweep, metres
  double after_m = 0;  ///< the same after it
};

/// One Gauss–Seidel sweep, in the order of `boundary`: each vertex v with an Open fan that lies on land moves to
/// x + t (p − x), p its nearest coast point, for the largest t of 1, 3/4, 1/2, 1/4 such that
///  (a) no triangle of its fan inverts and the fan's minimum mean ratio stays ≥ min(options.min_quality, its value
///      before the move);
///  (b) neither of its two boundary edges properly crosses a coast segment;
///  (c) the direction p − x points into the fan's sector (the grid lies ahead, towards that water);
///  (d) no other vertex of `boundary` sits at the new position (within kCoincident × v's shortest edge).
/// Inputs: positions (updated in place), the grid's one-rings (build_one_rings on its CCW triangles), the vertices
/// to try (others are ignored), the coastline. Vertices with a Closed, Isolated or NonManifold fan, in the water or on
/// the coast are skipped. Deterministic (sequential). Throws nothing beyond std::bad_alloc.
BoundaryPullResult pull_boundary_to_coast(std::vector<Vec2>& xy, const OneRings& rings, std::span<const int> boundary,
                                          const Coastline& coast, const BoundaryPullOptions& options = {});

/// True when segment a → b properly crosses (interior points on both sides) a segment of `coast`; touching at an end
/// point or running along the coast does not count. Exact (orient2d_sign).
bool crosses_coast(const Coastline& coast, Vec2 a, Vec2 b);

} // namespace bsgen
