#pragma once
// Triangle merging (paper §3.3; Tarini et al. 2010, Bommes et al. 2011, Zint & Grosso 2021): turns a hybrid tri/quad
// mesh with an even number of triangles into an all-quad mesh with the same nodes by walking one triangle towards
// another through the quads between them, then merging the two into a quad.
//
// One step of the walk: the triangle and the next quad on the dual path form a pentagon, which is re-split by one
// diagonal into a quad and a triangle; of the two splits whose triangle keeps the side shared with the following
// face (so the triangle moves one face along the path) the one with the better quad quality is taken. The authors'
// "RatRace" code does the same on a dual half-edge structure; here the faces are edited in place.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// The quad conversion cannot produce the requested all-quad mesh (odd component, unreachable partner, …).
class QuadConversionError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A face of a hybrid mesh: four CCW node indices, or three with v[3] == −1 for a triangle.
using HybridFace = std::array<int, 4>;

struct MergeResult {
  int pairs = 0;    ///< triangle pairs merged
  int steps = 0;    ///< pentagon re-splits performed (one per quad the triangles walked through)
  int retries = 0;  ///< paths abandoned because a step had no valid split (then another path was searched)
  int reversed = 0; ///< pairs where walking the second triangle towards the first gave the better quads
};

/// Merges all triangles of `faces` into quads.
///
/// Input: `xy` node positions; `faces` a hybrid mesh whose faces are CCW with positive area, edge-manifold (each
/// directed side used once) and vertex-manifold, with an even number of triangles in every edge-connected component.
/// Output: `faces` holds only quads (the triangles' count halves into new quads; quads the walks went through are
/// replaced in place; order otherwise kept). Every face that the walks create is a simple CCW quad and no node pair
/// gets a second edge; quads not touched are left as they were.
/// Throws QuadConversionError when a triangle has no reachable partner or every path to one fails, and
/// std::invalid_argument for faces with out-of-range indices or a side used twice in the same direction.
MergeResult merge_triangles(const std::vector<Vec2>& xy, std::vector<HybridFace>& faces);

/// Local repair of non-convex quads: for each quad that is not strictly convex, each neighbouring quad is tried; the
/// hexagon they form is re-split along one of its other two long diagonals when that makes both quads simple CCW and
/// strictly improves (number of convex quads, then the smaller Blossom quality η) without creating a duplicate edge.
/// Repeats up to `max_passes` sweeps. Precondition: `faces` all quads, as produced by merge_triangles.
/// Returns the number of re-splits.
int improve_nonconvex_quads(const std::vector<Vec2>& xy, std::vector<HybridFace>& faces, int max_passes = 3);

} // namespace bsgen
