#pragma once
// Quality smoothing of the coarse quad block mesh (after Blossom-Quad, paper §3.3): DMO-style vertex repositioning
// that maximises the worst quad corner around each free vertex, plus an optional topological repair (hexagon
// re-split of two adjacent quads) for non-convex quads that no positioning can fix.
//
// Corner measure. For a corner p with neighbours `prev` and `next` (CCW quad), the condition corner value is
// c = 2·(next−p)×(prev−p) / (|next−p|² + |prev−p|²): 1 for a square corner with equal sides, ≤ 0 for a reflex,
// flat or inverted corner (it is the per-corner term of condition_quality). The angle value is
// a = 1 − |π/2 − α|/(π/2) without the clamp at 0 (the corner term of η, negative for α > π). The quad quality is the
// minimum of the chosen corner value over its four corners, so with the Condition metric it equals condition_quality.
//
// Vertex update. Each free vertex v tries NQ×NQ candidates on a box of ± s·(ring extent) around its current position,
// the box shrinking by 2/(NQ−1) and recentring on the best candidate over DEPTH levels (as dmo/dmo.hpp). A candidate
// is admissible when every quad around v stays simple CCW, the number of non-convex quads around v does not grow, the
// minimum over the corners whose value depends on v (its own corners and those of its two quad neighbours in each
// incident quad) does not drop and the sum of the incident quads' qualities does not drop. Among admissible
// candidates the best is the one with fewest non-convex quads, then the highest such minimum, then the highest sum;
// v moves there only if that strictly improves on its current position. Hence, per move and so for the whole run:
// the number of non-convex quads never grows, the minimum quad quality never drops and the mean quad quality never
// drops (each under the chosen metric), and no quad becomes invalid.
//
// Order. Free vertices are swept serially in ascending index order (Gauss–Seidel); a vertex is revisited only when
// it or a vertex sharing a quad with it moved by more than `tolerance` × its mean spoke length. N_B is at most some
// 10^4, so a serial sweep is fast enough (a few ms for 2000 quads) and the result is trivially independent of the
// thread count.
//
// Free vertices are the interior nodes (on no boundary side). Boundary nodes stay fixed: the coarse boundary is the
// simplified coastline that covers the domain (§3.1), and sliding a node along its two sides would cut corners of it
// unless the boundary is exactly straight there, which the remeshed coastline hardly ever is.
//
// Topological repair (option `resplit`). A non-convex quad whose reflex corner sits on a fixed node (typically a
// boundary node in a single quad where the coastline is concave) cannot be fixed by moving vertices. For each quad
// still non-convex after smoothing, each neighbour across an interior side is tried: the hexagon the two quads form
// is re-split along one of its two other long diagonals when both new quads are simple CCW, the new diagonal is not
// an edge already and lies inside the hexagon, no interior node drops below three quads, and the pair improves
// under the same rules as a vertex move (non-convex count, minimum and sum of the two qualities do not get worse;
// fewer non-convex quads or a higher minimum). The quad count and the boundary sides (nodes, kinds, order) are
// unchanged; the boundary's quad/side references are updated. Smoothing then runs again; this alternates up to
// `resplit_rounds` times.

#include <cstdint>

#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/metrics/quad_quality.hpp"

namespace bsgen {

enum class QuadCornerMetric {
  Condition, ///< condition corner value (angle and side-length balance); quad quality = condition_quality
  Angle,     ///< unclamped corner term of the Blossom quality η (angle only)
  Combined,  ///< min(condition, angle) per corner
};

struct QuadSmoothingOptions {
  bool enabled = true;                                   ///< false: the pipeline skips the stage
  QuadCornerMetric metric = QuadCornerMetric::Condition; ///< Combined lifts η more (WNAT N_B=1000: mean 0.60 vs
                                                         ///< 0.58) but costs 4–5× the time (atan2 per corner)
  int grid_size = 7;                                     ///< NQ candidates per axis per level, 3 … 16
  int depth = 3;                                         ///< refinement levels per vertex update, ≥ 1
  double initial_scale = 0.5; ///< half box size at level 0 relative to the largest |Δx|, |Δy| to quad neighbours
  int max_sweeps = 12;        ///< sweeps per smoothing round, ≥ 1
  double tolerance = 1e-2;    ///< a move below tolerance × mean spoke length does not re-activate neighbours
  bool resplit = true;        ///< try hexagon re-splits of quads still non-convex after smoothing
  int resplit_rounds = 3;     ///< alternations of re-split and smoothing, ≥ 0
  /// Evaluate a level's candidates eight at a time with AVX-512 where the CPU has it (Condition metric only). The
  /// result is bit-identical either way; false forces the one-by-one path (the tests' reference).
  bool vectorised = true;

  /// Throws OptionError naming the first value outside its range.
  void validate() const;
};

struct QuadSmoothingResult {
  QuadQualityStats before;                              ///< quad_quality_stats of the input
  QuadQualityStats after;                               ///< and of the result
  double metric_min_before = 0, metric_mean_before = 0; ///< quad quality under the chosen metric
  double metric_min_after = 0, metric_mean_after = 0;
  int free_vertices = 0;
  int sweeps = 0;           ///< vertex sweeps over all rounds
  bool converged = false;   ///< the last smoothing round stopped before max_sweeps
  std::int64_t updates = 0; ///< vertex updates evaluated
  std::int64_t moves = 0;   ///< accepted moves
  int moved_vertices = 0;   ///< distinct vertices moved at least once
  int resplits = 0;         ///< hexagon re-splits performed
  double seconds = 0;
};

/// The quality of the quad with corners `q` (CCW) under `metric`: the minimum corner value described above.
double quad_metric_quality(const std::array<Vec2, 4>& q, QuadCornerMetric metric);

/// Improves `qm` in place as described above: interior nodes move, boundary nodes, the quad count and the boundary
/// sides stay; with `resplit` the quads' node lists may change by hexagon re-splits. Deterministic.
/// Precondition: check_quad_mesh(qm) is empty (throws std::invalid_argument with its message otherwise).
/// Postcondition: check_quad_mesh(qm) is empty; the number of non-convex quads has not grown; the minimum and mean
/// quad quality under options.metric have not dropped. Throws OptionError for invalid options.
QuadSmoothingResult smooth_quad_mesh(QuadMesh& qm, const QuadSmoothingOptions& options = {});

} // namespace bsgen
