#pragma once
// Blossom-Quad (Remacle et al. 2012; paper §3.3): pairs the triangles of a mesh into quads by a minimum-cost perfect
// matching on the dual graph, then merges the leftover triangles (quad/triangle_merging.hpp), giving exactly
// triangles/2 quads.

#include <array>
#include <cstddef>
#include <vector>

#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/metrics/quad_quality.hpp"
#include "bsgen/quad/triangle_merging.hpp"

namespace bsgen {

/// Matching costs. Interior dual edges cost round(interior_scale·(1 − η)) of the quad the two triangles form, plus
/// `nonconvex_penalty` when that quad is not strictly convex. External edges (no shared side) are far dearer, so the
/// matching uses as few as it can; they pair triangles that triangle merging then joins.
struct BlossomCosts {
  long long interior_scale = 1000;
  long long nonconvex_penalty = 1000;
  /// Between triangles sharing a boundary node (Remacle's external edges, and the authors' 10000 vs ≤ 100).
  long long boundary_external = 100000;
  /// Fallback between triangles sharing any node, used only when the first graph has no perfect matching. The
  /// square of a connected graph of even order always has a perfect matching, and this graph contains the square
  /// of the dual graph, so the fallback never fails on an even component.
  long long vertex_external = 10000000;
};

/// The matching of the dual graph.
struct DualMatching {
  std::vector<std::array<int, 2>> pairs; ///< triangle pairs, every triangle exactly once
  std::vector<char> shares_edge;         ///< per pair: 1 if matched through a shared side (a quad), 0 if external
  std::size_t interior_edges = 0;        ///< dual edges through shared sides
  std::size_t external_edges = 0;        ///< external dual edges in the graph that was solved
  int external_pairs = 0;                ///< pairs matched through an external edge (leftover triangles / 2)
  bool used_vertex_fallback = false;     ///< the boundary-node external edges were not enough
  long long total_cost = 0;              ///< sum of the matched edges' costs
};

/// Solves the min-cost perfect matching of the dual graph of `mesh` with LEMON's MaxWeightedPerfectMatching
/// (weight = BIG − cost). Precondition: the OceanMesh invariants (mesh/validate.hpp). Throws QuadConversionError if
/// some edge-connected component has an odd number of triangles (naming it and its count; fix with
/// split_for_even_parity), or, which should not happen, if no perfect matching exists even with the fallback.
DualMatching match_triangles(const OceanMesh& mesh, const BlossomCosts& costs = {});

/// What blossom_quad did.
struct BlossomQuadResult {
  DualMatching matching;
  MergeResult merge;
  int repairs = 0; ///< hexagon re-splits of non-convex quads (improve_nonconvex_quads)
  QuadQualityStats quality;
  double matching_s = 0.0; ///< wall time of graph construction + matching
  double merging_s = 0.0;  ///< wall time of triangle merging + repair
};

/// Converts `mesh` into exactly num_triangles/2 quads on the same nodes: matching, merging of the leftover triangle
/// pairs, then local repair of non-convex quads. The result satisfies every convention of mesh/quad_mesh.hpp (checked
/// before returning); its boundary edges are the boundary edges of `mesh` with the same kinds (boundary_edges), in
/// the same order. Precondition: the OceanMesh invariants. Throws QuadConversionError as match_triangles and
/// merge_triangles do, or if the result fails check_quad_mesh (a bug).
QuadMesh blossom_quad(const OceanMesh& mesh, BlossomQuadResult* report = nullptr, const BlossomCosts& costs = {});

} // namespace bsgen
