#pragma once
// Edge splits of the remeshing stage (paper §3.2 step 1) and the relative edge length they are decided by.

#include <cstddef>

#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/mesh/halfedge_mesh.hpp"

namespace bsgen {

/// Relative length r_e = |e| / h̄(e) of a live edge (Eq. 4–5; h̄ the mean of `samples` values of `size` along e).
/// +inf when h̄ ≤ 0. Throws OptionError if samples < 1.
double relative_edge_length(const HalfedgeMesh& hm, const ScalarGrid& size, OpenMesh::EdgeHandle e, int samples = 10);

/// Mean of relative_edge_length over all live edges (r̄ of §3.2); 0 for a mesh without edges.
double mean_relative_edge_length(const HalfedgeMesh& hm, const ScalarGrid& size, int samples = 10);

/// Whether `e` may be split: live, and not a Barrier edge (internal barriers pair their nodes with the other side,
/// which a split could not follow; same rule as the parity split).
bool can_split_edge(const HalfedgeMesh& hm, OpenMesh::EdgeHandle e);

/// Splits live edge `e` at its midpoint (an interior edge gives 2 more triangles, a boundary edge 1). The new vertex
/// has the mean depth of the ends and origin −1; both halves of a boundary edge keep its kind (the new vertex is no
/// feature), the new spokes are Interior. Midpoints of boundary edges lie on the old boundary, so the covered domain
/// is unchanged. Returns the new vertex. Precondition: can_split_edge(hm, e). Elements are appended (handles of
/// existing elements stay valid).
OpenMesh::VertexHandle split_edge_midpoint(HalfedgeMesh& hm, OpenMesh::EdgeHandle e);

/// One split pass: every edge with r_e > threshold (at the start of the pass) is split at its midpoint, in order of
/// decreasing r_e (ties: edge index), so the result is deterministic. Edges created by the pass are not split again.
/// Returns the number of splits.
std::size_t split_long_edges(HalfedgeMesh& hm, const ScalarGrid& size, double threshold, int samples = 10);

} // namespace bsgen
