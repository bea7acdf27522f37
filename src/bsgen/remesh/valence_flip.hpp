#pragma once
// Valence-driven edge flips of the remeshing stage (paper §3.2 step 3): an interior edge v1–v2 with opposite
// vertices v3, v4 is flipped to v3–v4 when that lowers e_η = max(|η1−6|,|η2−6|) + max(|η3−6|,|η4−6|), i.e. when
// e'_η = max(|η1−7|,|η2−7|) + max(|η3−5|,|η4−5|) < e_η (η evaluated before the flip). Boundary vertices count the
// triangles their boundary angle leaves out: η_b += floor((2π − α_b)/(π/3)), α_b the interior angle.

#include <cstddef>

#include "bsgen/mesh/halfedge_mesh.hpp"

namespace bsgen {

struct FlipOptions {
  /// Quality guard (our rule; the paper only rejects tangling): a flip is taken only if both new triangles have a
  /// positive mean ratio (no tangling, i.e. the quad v1 v4 v2 v3 is strictly convex) and their minimum mean ratio is
  /// ≥ min(that of the two old triangles, min_quality). So a flip never creates a triangle below min_quality unless
  /// the quad already had a worse one, which it then does not worsen: the mesh minimum never drops below
  /// min(its old value, min_quality). The authors accept any convex flip inside the loop and use 0.1 in the final
  /// pass; valence-only flips that create slivers cost more quality than smoothing recovers on coarse meshes.
  double min_quality = 0.3;
  /// Sweeps over all edges (in index order) until one sweep flips nothing, at most this many.
  int max_sweeps = 10;
};

/// Valence (number of neighbours) of `v`, plus floor((2π − α)/(π/3)) for a boundary vertex with interior angle α
/// (α = π − exterior turn, boundary_turn_angle). A straight boundary vertex (α = π) gets +3.
int corrected_valence(const HalfedgeMesh& hm, OpenMesh::VertexHandle v);

/// e_η of the paper for (corrected) valences η1, η2 (edge ends) and η3, η4 (opposite vertices).
int valence_energy(int n1, int n2, int n3, int n4);
/// e'_η: the same after the flip (ends lose one neighbour, opposite vertices gain one).
int flipped_valence_energy(int n1, int n2, int n3, int n4);

/// Whether flipping live edge `e` satisfies the paper's valence criterion (false for boundary edges).
bool flip_reduces_irregularity(const HalfedgeMesh& hm, OpenMesh::EdgeHandle e);

/// Why flipping `e` is refused (nullptr if allowed): boundary edge, topology (OpenMesh is_flip_ok: the new edge
/// exists already), tangling or the quality guard of FlipOptions::min_quality.
const char* flip_violation(const HalfedgeMesh& hm, OpenMesh::EdgeHandle e, double min_quality);

/// Flips every interior edge that passes flip_reduces_irregularity and flip_violation, sweeping in edge-index order
/// (deterministic) up to options.max_sweeps times. Boundary kinds are unaffected (only interior edges flip).
/// Returns the number of flips. Precondition: a manifold CCW triangle mesh.
std::size_t valence_flip_pass(HalfedgeMesh& hm, const FlipOptions& options = {});

/// Quality repair (our addition for the final pass; not in the paper): flips an interior edge of a triangle with mean
/// ratio < `below` when the flip raises the minimum mean ratio of the two triangles. Valence flips and interior
/// smoothing cannot repair a poor triangle whose vertices all lie on the coast; this can. Sweeps in edge-index order
/// up to `max_sweeps` times; returns the number of flips.
std::size_t quality_flip_pass(HalfedgeMesh& hm, double below = 0.3, int max_sweeps = 5);

} // namespace bsgen
