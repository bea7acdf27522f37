#pragma once
// Parity fix before Blossom-Quad (paper §3.3): every connected component needs an even number of triangles so that
// its triangles can be paired into quads. A component with an odd count gets its relatively longest boundary edge
// split at the midpoint, which adds exactly one triangle.

#include <functional>

#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

/// Relative length of an edge; the paper uses the length relative to the size field (Eq. 5).
using RelativeLength = std::function<double(Vec2, Vec2)>;

/// For every edge-connected component of `mesh` with an odd number of triangles, splits the boundary edge of that
/// component with the largest `rel_len` (ties: the first in boundary_edges order) at its midpoint. The new node is
/// appended; its depth is the mean of the edge's end depths; the triangle on the edge is replaced by two (the first
/// keeps its index, the second is appended), both CCW. Boundary segments that list the edge get the new node inserted
/// between its ends, so both halves keep the edge's boundary kind (edges no segment names keep the loop default,
/// which is the same for both halves); barrier parameter columns get the mean of the two ends.
/// Edges of internal-barrier segments (paired nodes, IBCONN) are never split, since the other side could not follow.
/// Returns the number of splits (0 when every component is already even). `rel_len` defaults to Euclidean length.
/// Precondition: the OceanMesh invariants hold; they hold afterwards. Throws QuadConversionError (from
/// quad/triangle_merging.hpp) if an odd component has no splittable boundary edge.
int split_for_even_parity(OceanMesh& mesh, const RelativeLength& rel_len = {});

} // namespace bsgen
