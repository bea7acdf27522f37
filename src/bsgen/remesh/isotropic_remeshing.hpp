#pragma once
// Remeshing of the simplified mesh (paper §3.2): with r̄ the mean relative edge length (Eq. 4–5), iterate
// (1) split edges with r_e > 4/3·r̄, (2) collapse edges with r_e < 3/4·r̄ by the §3.1 rules, (3) valence-driven
// flips, (4) DMO smoothing of the interior vertices with q_iso; stop when the face count has not changed for two
// iterations or after 100, then force exactly the target count (exact_count.hpp) and finish with one more flip and
// smoothing pass that keeps the count.

#include <cstddef>
#include <vector>

#include "bsgen/dmo/dmo.hpp"
#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/mesh/halfedge_mesh.hpp"
#include "bsgen/remesh/valence_flip.hpp"

namespace bsgen {

struct RemeshOptions {
  double split_factor = 4.0 / 3.0;    ///< split edges with r_e > split_factor·r̄ (paper)
  double collapse_factor = 3.0 / 4.0; ///< collapse edges with r_e < collapse_factor·r̄ (paper)
  /// Stop after this many consecutive iterations without a change of the face count. Paper: 2; the authors' code
  /// stops after 1.
  int stable_iterations = 2;
  int max_iterations = 100; ///< paper: 100
  /// Also stop after this many consecutive iterations inside the steering dead band whose split + collapse count,
  /// above 5 % of the faces, did not fall below 90 % of the lowest so far (0: never). On fractal coasts the loop
  /// otherwise churns splits and collapses in equal numbers for every iteration without the count settling, and the
  /// churn lowers the quality it was meant to raise.
  int stagnation_iterations = 3;
  /// Minimum mean ratio of the triangles a collapse creates (paper 0.1; CollapseRules). Also bounds the exact-count
  /// collapses.
  double min_mean_ratio = 0.1;
  /// Convexity threshold (degrees) of the §3.1 boundary positioning. The authors' remeshing uses 0.1°, their
  /// simplification 3°; we keep the simplification's 3° so a nearly straight coast is handled the same in both stages.
  double convex_angle_deg = 3.0;
  double max_turn_sum_deg = 170.0; ///< both-convex collapses beyond this turn sum are invalid (CollapseRules)
  /// r̄ is the mean over the input mesh scaled by sqrt(F/target) (F the input face count), so the split/collapse band
  /// aims at the target: faces ∝ 1/r². With F ≈ target (the simplifier's output) the factor is ≈ 1, as in the paper;
  /// when the target exceeds what the input mesh can be simplified to (N_B larger than the input), the loop refines
  /// towards it instead of leaving it all to the forced splits. False: the paper's plain mean.
  bool scale_mean_to_target = true;
  /// Before each further iteration r̄ *= sqrt(F/target) (F the current count). Splits and collapses with a fixed r̄
  /// drift the count far from the target, which the paper's final pass then has to force with splits of the longest
  /// edges; steering r̄ keeps the loop's count near the target so the forced pass does only a few operations.
  bool steer_to_target = true;
  /// No steering while |F − target| ≤ this fraction of the target: inside that dead band r̄ stays fixed, so the
  /// count can settle and the paper's stop rule applies (steering on every deviation kept the count oscillating by
  /// a few triangles and the loop ran all 100 iterations).
  double steer_tolerance = 0.02;
  /// Refuse loop collapses whose survivor would get an edge longer than split_factor·r̄ (Botsch & Kobbelt's rule; the
  /// paper does not state it, the authors' code lacks it). Without it the split and collapse passes undo each other
  /// and the count never settles: on the Gulf of Mexico (N_B = 300) the loop ran 94 of 100 iterations.
  bool guard_collapse_length = true;
  /// DMO sweeps (q_iso, interior vertices) per iteration and in the final pass. The authors run 100 per call; the
  /// engine stops earlier when nothing moves more than its tolerance.
  int smoothing_iterations = 10;
  int final_smoothing_iterations = 100;
  double iso_threshold = 0.5; ///< q_iso switches from mean ratio to mean ratio + Laplace at this value (paper 0.5)
  /// Final pass only: quality_flip_pass for triangles below this mean ratio (0 = off; our addition).
  double repair_quality_below = 0.3;
  FlipOptions flips;       ///< valence flips in the loop and in the final pass
  int size_samples = 10;   ///< size-field samples per edge for h̄ (Eq. 5; the authors' 10)
  bool exact_count = true; ///< force exactly target_faces triangles at the end
};

/// Fractions of edges below / inside / above [collapse_factor·r̄, split_factor·r̄], r̄ the mesh's own mean.
struct LengthBands {
  double mean = 0.0; ///< r̄
  double below = 0.0, inside = 0.0, above = 0.0;
};

struct RemeshIteration {
  std::size_t splits = 0, collapses = 0, flips = 0;
  std::size_t faces = 0; ///< after the iteration
};

struct RemeshResult {
  std::size_t input_faces = 0;
  std::size_t faces = 0;
  int iterations = 0;       ///< loop iterations run (without the exact-count pass)
  bool converged = false;   ///< the loop stopped on the stable face count (false: max_iterations or stagnated)
  bool stagnated = false;   ///< the loop stopped because splits and collapses stopped decreasing (stagnation rule)
  double target_mean = 0.0; ///< r̄ of the last loop iteration (after scaling and steering)
  std::vector<RemeshIteration> per_iteration;
  std::size_t exact_splits = 0, exact_collapses = 0, final_flips = 0;
  int parity_fallbacks = 0;
  LengthBands bands_before, bands_after;
  double min_quality_before = 0.0, mean_quality_before = 0.0; ///< mean ratio of the triangles
  double min_quality_after = 0.0, mean_quality_after = 0.0;
  // Wall-clock seconds per step, summed over iterations.
  double split_s = 0.0, collapse_s = 0.0, flip_s = 0.0, smooth_s = 0.0, exact_s = 0.0, total_s = 0.0;
};

/// Mean-ratio min and mean over the live triangles (0, 0 for none).
void triangle_quality_summary(const HalfedgeMesh& hm, double& min_q, double& mean_q);

/// Band fractions of the live edges (see LengthBands).
LengthBands length_bands(const HalfedgeMesh& hm, const ScalarGrid& size, double collapse_factor, double split_factor,
                         int samples = 10);

/// DMO with the q_iso metric (dmo_metrics.hpp Iso, threshold `iso_threshold`) on the interior vertices; boundary
/// vertices stay fixed. Garbage-collects first. Quality under the metric never decreases per vertex, so the minimum
/// mean ratio of the mesh does not drop below min(its old value, iso_threshold). Returns the DMO statistics.
DmoResult smooth_interior(HalfedgeMesh& hm, int iterations, double iso_threshold = 0.5);

/// Remeshes `hm` in place to exactly `target_faces` triangles (see the file comment; with exact_count = false the
/// count is whatever the loop reached). `size` is the size field in the mesh's units. Result: garbage-collected,
/// manifold, CCW, every collapse-created triangle ≥ min_mean_ratio; boundary kinds kept (split halves inherit them),
/// features fixed. Throws OptionError for target_faces < 1, an empty field, options out of range (factors not
/// 0 < collapse < 1 < split, iterations < 1, min_mean_ratio outside [0, 1), size_samples < 1) or an unreachable
/// count (force_face_count). Precondition: a manifold mesh with CCW triangles (the simplifier's output).
RemeshResult remesh_to_faces(HalfedgeMesh& hm, const ScalarGrid& size, int target_faces, const RemeshOptions& options);

} // namespace bsgen
