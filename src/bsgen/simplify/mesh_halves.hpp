#pragma once
// A mesh cut into two halves along a vertical line, and the two (edited) halves joined again, for the partitioned
// simplification (edge_collapse_simplification.hpp): each half is simplified on its own core while the vertices on
// the cut stay frozen, so that the joined halves still fit along it.

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "bsgen/mesh/halfedge_mesh.hpp"

namespace bsgen {

/// Two halves of a mesh. Every live face of the source is in exactly one half. A vertex whose faces lie in both
/// halves is a cut vertex: it is in both, at the same position, and frozen in both. Cut edges (faces on both sides)
/// are boundary edges of each half with kind Interior; every other edge keeps its source kind, and every vertex its
/// depth and origin.
struct MeshHalves {
  std::array<HalfedgeMesh, 2> part;
  std::array<std::vector<int>, 2> source;          ///< per part vertex: the source vertex index
  std::array<std::vector<std::uint8_t>, 2> frozen; ///< per part vertex: 1 on the cut
  std::array<std::size_t, 2> faces{};              ///< faces per part
  std::size_t cut_vertices = 0;
};

/// Splits `hm` (live elements only; deleted ones may be present) into `out` (default-constructed) at the median x
/// of the face centroids (ties by face index). Where a vertex's faces would alternate between the halves (each half
/// must stay manifold), all of them go to the side holding most of them, until no vertex alternates. Deterministic;
/// the two halves are built side by side. Returns false (out unusable) when there is nothing to split (fewer than
/// two faces per side) or the halves cannot be made manifold within a few passes. Precondition: `hm` is manifold.
bool split_in_halves(const HalfedgeMesh& hm, MeshHalves& out);

/// Joins the live parts of two halves made by split_in_halves and edited since without touching their frozen
/// vertices or the cut edges: part 0's live vertices in index order, then part 1's that are not on the cut; then
/// part 0's live faces, then part 1's. Edge kinds, depth and origin come from the halves; the cut edges become
/// interior again. `origin_of` receives, per vertex of the result, its (part, vertex index). Throws
/// std::logic_error when the halves no longer fit (a frozen vertex was edited).
HalfedgeMesh stitch_halves(const MeshHalves& halves, std::vector<std::pair<int, int>>& origin_of);

} // namespace bsgen
