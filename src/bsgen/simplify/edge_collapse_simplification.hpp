#pragma once
// Simplification of the input mesh to about 2·N_B triangles by prioritised edge collapses (paper §3.1): error metric
// of the relative position error against the size field (Eq. 4–8), the validity and positioning rules of
// collapse_rules.hpp, removal of islands that shrink to three edges, and virtual contractions of close boundary
// vertices (virtual_contraction.hpp). The result is manifold and covers the input domain.

#include <cstddef>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/mesh/halfedge_mesh.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

struct SimplifyOptions {
  /// Stop as soon as the mesh has ≤ this many triangles (the caller passes 2·N_B). Must be ≥ 1. An interior collapse
  /// removes two triangles, so the result has target or target − 1 triangles (the remeshing stage fixes the count).
  std::size_t target_faces = 0;
  /// Minimum mean ratio of every triangle a collapse creates. Paper: 0.1 (used here); the authors' masked mode uses
  /// 0.01, which admits slivers that the quad conversion would have to live with.
  double min_mean_ratio = 0.1;
  /// Exterior turn angle (degrees) above which a boundary vertex counts as convex (authors' 3°; CollapseRules).
  double convex_angle_deg = 3.0;
  /// Both-convex boundary collapses with turn angles summing to more than this (degrees) are invalid (authors' 170°).
  double max_turn_sum_deg = 170.0;
  /// Samples of the size field along p→x for h̄ in every position-error term. The authors use 10; the error sums
  /// run over all original points collapsed into a vertex, so this is the inner loop; h varies slowly along one coarse
  /// edge, so a few samples give the same collapses and bridges as 10 for less time (bench/simplify_bench.cpp).
  int size_samples = 4;
  /// Close 3-edge holes with a triangle (islands too small for the block structure disappear), also those present
  /// in the input.
  bool close_small_holes = true;
  /// Virtual contractions (bridges) between close boundary vertices that share no edge.
  bool virtual_contractions = true;
  /// A virtual contraction is considered only when the relative distance d̃(v, w) (Eq. 4) is ≤ this, i.e. the two
  /// vertices are closer than this many local sizes h. The paper gives no threshold (the authors take the nearest
  /// boundary vertex at any distance and let the cost decide); the bound keeps the overlap tests local.
  double virtual_max_relative_distance = 1.0;
  /// Boundary neighbours queried from the kd-tree per vertex for virtual contractions.
  int virtual_candidates = 6;
  /// Dead-end channels narrower than this many block-grid elements are removed before simplifying
  /// (channel_closing.hpp; not in the paper): a canal much narrower than a block would otherwise become a chain of
  /// sliver blocks. 0 disables. Needs block_edge_elements.
  double close_channels_elements = 1.0;
  /// Inputs with at least this many faces, at least 4 · target_faces, and a cut of at most target_faces / 8 vertices
  /// are simplified in two halves side by side (not in the paper): the mesh is cut at the median x of its faces
  /// (simplify/mesh_halves.hpp), each half is simplified on its own core with the cut vertices frozen, and the joined
  /// halves are then simplified to the target as one mesh, which also coarsens the band along the cut. The split
  /// depends only on the mesh, never on the thread count. The heap is sequential and memory-bound, so this is the way
  /// to give it the second core (the grids differ from one piece's, their quality does not). 0 disables.
  std::size_t split_min_faces = 20000;
  /// Each half stops at split_slack × its share of target_faces (shares by Σ area / h², the number of faces each half
  /// would get), so that the run on the joined mesh still has a tenth or more of the collapses to even out the cut.
  /// Must be ≥ 1.
  double split_slack = 1.25;
  /// Set by the pipeline: elements per block edge (n − 1 for n nodes). With target_faces = 2·N_B it gives the local
  /// element size c·h(x)/(n − 1), c chosen so that 2·N_B equilateral triangles of edge c·h cover the domain.
  /// 0 (unknown) disables channel closing.
  int block_edge_elements = 0;
};

struct SimplifyStats {
  std::size_t input_faces = 0;
  std::size_t faces = 0;
  std::size_t vertices = 0;
  std::size_t collapses = 0;            ///< edge collapses executed (all kinds)
  std::size_t boundary_collapses = 0;   ///< of which along the boundary
  std::size_t virtual_contractions = 0; ///< bridges executed
  std::size_t islands_removed = 0;      ///< 3-edge holes closed with a triangle
  std::size_t channel_triangles = 0;    ///< input triangles of dead-end channels removed before simplifying
  double channel_area = 0.0;            ///< their area (square metres)
  std::size_t index_rebuilds = 0;       ///< kd-tree rebuilds
  std::size_t cut_vertices = 0;         ///< frozen vertices on the cut of a two-half run (0: simplified in one piece)
  std::size_t poor_closures = 0;        ///< closing triangles below min_mean_ratio that no edge flip could repair
  std::size_t fold_refused = 0;         ///< collapses refused because they would fold the mesh (boundary_crossing.hpp)
  std::size_t below_quality = 0;        ///< triangles of the result below min_mean_ratio
  bool reached_target = false;          ///< faces ≤ target_faces (false: no valid collapse was left)
  double min_quality = 0.0;             ///< min mean ratio of the result
  double seconds = 0.0;                 ///< wall time of the simplification (without conversions)
};

struct SimplifyResult {
  HalfedgeMesh mesh; ///< garbage-collected; vertex origin = the input node that survived (−1 never occurs here)
  SimplifyStats stats;
};

/// Simplifies `hm` in place (see the file comment); each vertex starts with V_c = {its current position}. Elements
/// are garbage-collected at the end. `size` is the size field h in the units of the mesh coordinates.
/// Large inputs are simplified in two halves side by side (split_min_faces); the result depends only on the input
/// and the options. Throws OptionError for target_faces == 0, size_samples < 1, min_mean_ratio outside [0, 1),
/// split_slack < 1, or an empty field.
/// Precondition: a manifold mesh with CCW triangles (the OceanMesh invariants).
SimplifyStats simplify_mesh(HalfedgeMesh& hm, const ScalarGrid& size, const SimplifyOptions& options);

/// Converts `metric_mesh` (metric coordinates; project lon/lat first) to half-edge form, closes its sub-element
/// dead-end channels (close_channels_elements, block_edge_elements) and simplifies it. Channel widths are measured
/// against `coast`, the mesh's coastline, built here when not given. Same errors as simplify_mesh, plus OptionError
/// for a Geographic mesh.
SimplifyResult simplify_to_faces(const OceanMesh& metric_mesh, const ScalarGrid& size, const SimplifyOptions& options,
                                 const Coastline* coast = nullptr);

/// simplify_to_faces on `hm`, which must be to_halfedge(metric_mesh) unedited (so that a caller can build it beside
/// other work); `hm` becomes the result's mesh and the stats are returned. Same errors.
SimplifyStats simplify_to_faces(HalfedgeMesh& hm, const OceanMesh& metric_mesh, const ScalarGrid& size,
                                const SimplifyOptions& options, const Coastline* coast = nullptr);

/// Sanity figures of a (garbage-collected or not) half-edge mesh, for tests and the CLI.
struct MeshCheck {
  std::size_t faces = 0;
  std::size_t nonmanifold_vertices = 0; ///< vertices with more than one boundary gap, or no face
  std::size_t inverted = 0;             ///< triangles with mean ratio ≤ 0 (clockwise or degenerate)
  std::size_t below_quality = 0;        ///< triangles with mean ratio < the threshold given
  double min_quality = 0.0;
  std::size_t boundary_loops = 0;
  std::size_t holes = 0; ///< loops that bound a hole (islands)
};
MeshCheck check_mesh(const HalfedgeMesh& hm, double min_mean_ratio);

} // namespace bsgen
