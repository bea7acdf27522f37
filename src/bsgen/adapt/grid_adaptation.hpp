#pragma once
// Grid adaptation to the domain (paper §4): the refined block grid is moved and masked so
// that element size follows the input mesh and the active triangles follow the true coastline.
//
//  1. Interior repositioning (§4.1): DMO on the interior vertices with the density metric q_d,mrm (relative spoke
//     lengths against the input size field h, mean-ratio floor q̂), then one mean-ratio sweep against wiggles. The
//     density sweeps start from their own result on a coarser level of the grid (density.coarse_levels). Outside the
//     water h is inflated (density.outside_size_factor), which pulls elements from land into the water. The
//     grid-boundary vertices move with the mean ratio under the constraint "sdf stays ≥ 0 and does not grow" (the
//     authors' SdfConstrainedMeanRatio): they only approach the coast from outside, which straightens block corners of
//     180° without uncovering water.
//  2. Masking (§4.2, adapt/masking.hpp), skipped with masks = false (all triangles stay active).
//  3. Boundary adaptation (§4.3, adapt/boundary_fitting.hpp), `fit.rounds` times: map the active-boundary vertices
//     to the contour, smooth them along it, relax the active interior with `fit.relax_iterations` mean-ratio sweeps.
//     Then the boundary vertices slide along the contour by DMO (candidates projected onto the coast, metric: mean
//     ratio of the active triangles with the density term above q̂), which lifts the worst boundary triangles and
//     spreads vertices that mapping squeezed together at capes.
//  4. Interior repositioning again (density, then one mean-ratio sweep), restricted to vertices whose triangles are
//     all active; finally the vertices with only masked triangles are smoothed by mean ratio so the full grid (masked
//     part included) stays untangled and reasonable for viewers and for solvers that keep masked cells.
//  5. Polish (not in the paper): around the active triangles below `polish.quality`, a few mean-ratio DMO rounds
//     (interior vertices freely, boundary vertices along the contour). The density metric ignores the mean ratio
//     above q̂, and the final density pass runs after the slide, so without this the worst triangles sit at q̂.
//  6. Sliver ears (not in the paper, with masks): active triangles with two edges on the active boundary and a mean
//     ratio below `clip.quality` are masked (adapt/sliver_clipping.hpp). The boundary vertices of triangles still
//     below `release.quality` then move off the contour by mean ratio, a fraction of an element at most (without
//     masks only those of near-degenerate triangles; with the input's water only into the water).
//  7. With the input's water, the closure again at the fitted positions (adapt/closure_repair.hpp): bridges, conflicts
//     and land triangles that fitting made are masked, the new boundary is fitted and polished, a few rounds.
//
// Every move is quality-monotone for the moving vertex (DMO accepts only improvements; boundary moves keep the whole
// fan positively oriented), so no triangle of the grid, masked or active, is ever inverted; a move of a vertex on the
// grid boundary that would fold the grid over itself is undone (adapt/boundary_folds.hpp).
// Deterministic for any thread count (DMO colours in sequence, boundary work sequential).

#include <cstdint>
#include <string>
#include <vector>

#include "bsgen/adapt/boundary_fitting.hpp"
#include "bsgen/adapt/boundary_pull.hpp"
#include "bsgen/adapt/closure_repair.hpp"
#include "bsgen/adapt/coarse_level_start.hpp"
#include "bsgen/adapt/masking.hpp"
#include "bsgen/core/progress.hpp"
#include "bsgen/core/stage_clock.hpp"
#include "bsgen/dmo/dmo.hpp"
#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/refine/block_grid.hpp"

namespace bsgen {

/// Steps 1 and 4: interior repositioning by density (§4.1), before masking and again at the end.
struct AdaptDensityOptions {
  /// q̂_mrm of the density metric: below it the metric is the mean ratio itself, so density never trades a triangle
  /// below it. The authors use 0.3 and reach a minimum of 0.30–0.32; 0.35 keeps a margin above 0.3.
  double q_hat = 0.35;
  /// Before masking, the size field is multiplied by up to this factor outside the water (ramping up over one local
  /// size h beyond the coast), so the density DMO makes land triangles larger and water triangles smaller: fewer
  /// triangles are masked (lower μ) and the water gets their resolution. 1 disables it (the paper's behaviour).
  /// Larger factors lower μ further but cost the minimum quality and halve the smallest elements.
  double outside_size_factor = 16.0;
  /// Islands smaller than this many h² (h the input's size there) keep the plain size field: inflated, their
  /// elements would grow past them and the grid would no longer resolve them.
  double spared_island_area = 10.0;
  /// The first pass. The authors run 100 sweeps; after the coarse levels' start (below) a few on the grid itself
  /// reach the same minimum quality and CFL range.
  DmoParams first = {.max_iterations = 5, .tolerance = 2e-2, .compute_stats = false};
  /// Nested iteration (not in the paper, adapt/coarse_level_start.hpp): the first pass starts from its own result on
  /// up to this many coarser levels of the grid (every second node per fragment edge), coarsest first. 0: the
  /// paper's single level. More levels raise μ and lower the mean quality.
  int coarse_levels = 1;
  /// The sweeps on each coarse level (fewer lose islands).
  DmoParams coarse = {.max_iterations = 10, .tolerance = 2e-2, .compute_stats = false};
  /// The final pass over the active interior (step 4). It starts from the first pass's result, so a vertex that moves
  /// less than 20 % of its spokes stops re-activating its neighbours: most of the updates are saved for the same
  /// q_min, μ and coast distances; a larger tolerance costs q_min.
  DmoParams final_pass = {.max_iterations = 6, .tolerance = 2e-1, .compute_stats = false};
  /// The mean-ratio sweeps that remove density wiggles (§4.1: "one iteration").
  DmoParams wiggle = {.max_iterations = 1, .compute_stats = false};
  /// Mean-ratio DMO of the vertices that have only masked triangles (step 4's end).
  DmoParams masked = {.max_iterations = 10, .compute_stats = false};

  /// Throws OptionError naming the first impossible value.
  void validate() const;
};

/// With masks, before masking: the grid-boundary vertices on land move towards the coast.
struct AdaptPullOptions {
  /// Rounds of pulling the grid-boundary vertices on land straight towards the coast (adapt/boundary_pull.hpp), each
  /// followed by `relax` of the interior by density. The coarse structure covers the domain from outside, and its
  /// land margin was most of the masked triangles. 0 skips it.
  int rounds = 4;
  BoundaryPullOptions pull;
  DmoParams relax = {.max_iterations = 1, .tolerance = 2e-2, .compute_stats = false};
  /// The relax sweep covers the interior vertices within this many rings of the grid boundary (ring_band); −1: the
  /// whole interior. Farther in, the pulled boundary is not felt within one sweep, and the sweep was only an extra
  /// density sweep there.
  int relax_rings = 6;
  /// Grid-boundary vertices before masking: mean ratio, only towards the coast from outside.
  DmoParams boundary = {.max_iterations = 5, .compute_stats = false};

  /// Throws OptionError naming the first impossible value.
  void validate() const;
};

/// Step 3: boundary fitting (§4.3).
struct AdaptFitOptions {
  /// Mapping and smoothing acceptance (floor 0.3, as the authors).
  BoundaryFitOptions mapping;
  /// With the input's water: an active-boundary vertex is fitted only to the coast that the water of its active
  /// triangles reaches within this many × its longest incident edge (adapt/coast_sides.hpp).
  double reach = 2.0;
  /// Rounds of (map, smooth, relax interior); the authors do 5, 3 give the same result here.
  int rounds = 3;
  /// Without masks: more rounds while boundary vertices are still off the coast and the last round moved some of
  /// them closer (with masks the extra rounds only squeeze boundary triangles: `rounds` it is).
  int max_rounds = 20;
  /// Without masks the grid boundary itself must reach the coast, so the mapping floor is lowered to this (the
  /// slide step then lifts the quality again); with masks, `mapping.min_quality` applies.
  double unmasked_min_quality = 0.1;
  /// Mean-ratio DMO sweeps of the active interior per round (the authors: 5).
  int relax_iterations = 3;
  /// These sweeps cover the active interior vertices within this many rings of the active boundary (ring_band); −1:
  /// the whole active interior. Farther in, they only traded the density optimum for the mean ratio, which the final
  /// density pass undid.
  int relax_rings = 6;

  /// Throws OptionError naming the first impossible value.
  void validate() const;
};

/// Step 3's end: the boundary vertices slide along the contour.
struct AdaptSlideOptions {
  /// q̂ of the slide metric: above it boundary vertices spread by density, below it they only improve the mean ratio.
  /// Higher than the density q̂ because boundary triangles are the ones mapping has already distorted.
  double q_hat = 0.5;
  /// DMO with projection onto the coast. 4×4 candidates: projected onto the coast they collapse to a curve, where
  /// 8×8 buys nothing; 3 sweeps give what 5 gave.
  DmoParams dmo = {.grid_size = 4, .max_iterations = 3, .compute_stats = false};

  /// Throws OptionError naming the first impossible value.
  void validate() const;
};

/// Step 5: polish around the worst active triangles.
struct AdaptPolishOptions {
  /// The vertices of active triangles below this mean ratio, and their ring neighbours, are moved by the mean ratio
  /// alone (no density term), boundary vertices along the contour. 0 skips the step.
  double quality = 0.45;
  /// Rounds at most (each: interior sweep, then contour slide, then the worst triangles are collected again). Too few
  /// leave single interior triangles just below the density q̂.
  int rounds = 10;
  /// The mean-ratio DMO of one round; boundary vertices use it with 4×4 candidates.
  DmoParams dmo = {.max_iterations = 5, .compute_stats = false};

  /// Throws OptionError naming the first impossible value.
  void validate() const;
};

/// Step 6: sliver ears (with masks).
struct AdaptClipOptions {
  /// After polishing, an active "ear" (a triangle with two edges on the active boundary: a water tip narrower than
  /// the grid resolves, its three vertices pinned on the coast) below this mean ratio is masked, and so on for the
  /// ears that this uncovers. The coast then cuts the tip's corner by one element. An ear whose removal would leave
  /// its neighbour isolated stays. 0 keeps every ear.
  double quality = 0.35;

  /// Throws OptionError naming the first impossible value.
  void validate() const;
};

/// Step 6's end: the last resort for triangles still below the clip quality.
struct AdaptReleaseOptions {
  /// Active triangles still below this after clipping (a triangle across a channel narrower than an element, its apex
  /// on the far coast): their boundary vertices may leave the contour, by at most a quarter of their ring, to raise
  /// the mean ratio (the paper: non-degenerate triangles matter more than boundary vertices placed perfectly). A
  /// triangle without a boundary vertex frees its own vertices and the boundary vertices of their rings instead. 0
  /// keeps every boundary vertex on the contour. Without masks, where the grid boundary is the domain boundary, only
  /// triangles below min(this, fit.unmasked_min_quality) free their boundary vertices: a block corner on a straight
  /// stretch of coast makes a triangle with its three vertices on the coast, flat however they slide, and the full
  /// threshold would release hundreds of vertices on fractal coasts.
  double quality = 0.35;
  /// A released vertex stays within this many local element sizes (the size field) of the coast, or as far as it
  /// was: the release leaves the coast by a fraction of an element.
  double reach = 0.5;
  /// The mean-ratio DMO of released boundary vertices (no projection; masked triangles only kept untangled).
  DmoParams dmo = {.initial_scale = 0.25, .max_iterations = 3, .compute_stats = false};

  /// Throws OptionError naming the first impossible value.
  void validate() const;
};

/// Step 7: with the input's water, the closure again at the fitted positions (adapt/closure_repair.hpp).
struct AdaptClosureOptions {
  /// Rounds of the repair after polishing: bridges, conflicts and land triangles at the fitted positions are masked
  /// and the new boundary is fitted. 0 skips it.
  int rounds = 5;
  /// The repair masks active triangles with less than this fraction of their area in the water.
  double land_fraction = 0.15;

  /// Throws OptionError naming the first impossible value.
  void validate() const;
};

/// The options of adapt_grid, one part per step.
struct AdaptOptions {
  /// Mask the triangles outside the domain (§4.2). Without masks every triangle stays active and all grid-boundary
  /// vertices are fitted to the coastline.
  bool masks = true;
  AdaptDensityOptions density; ///< steps 1 and 4
  AdaptPullOptions pull;       ///< before masking
  MaskOptions mask;            ///< step 2: the masking rules and thresholds (adapt/masking.hpp)
  AdaptFitOptions fit;         ///< step 3
  AdaptSlideOptions slide;     ///< step 3's end
  AdaptPolishOptions polish;   ///< step 5
  AdaptClipOptions clip;       ///< step 6
  AdaptReleaseOptions release; ///< step 6's end
  AdaptClosureOptions closure; ///< step 7

  /// Throws OptionError naming the first impossible value (every part's validate()).
  void validate() const;
};

struct AdaptStepsResult {
  CoarseStartResult density_coarse; ///< step 1, the coarse levels' start
  DmoResult density_before_mask;    ///< step 1 interior
  DmoResult boundary_before_mask;
  BoundaryPullResult pull; ///< summed over the rounds (candidates and before_m of the first round)
  BoundaryFitResult fit;   ///< after the last round (mapped/partial/rejected/smoothed summed over rounds)
  DmoResult slide;
  int slide_returned = 0; ///< slid vertices put back because they met another on one coast point
  int fold_returned = 0;  ///< moved vertices put back because the grid boundary would fold (adapt/boundary_folds.hpp)
  DmoResult density_final;
  DmoResult masked;
  int polish_rounds = 0;              ///< polish rounds run
  int polish_vertices = 0;            ///< distinct vertices polished (all rounds)
  int released_vertices = 0;          ///< vertices freed by release_quality (boundary ones may leave the contour)
  ClosureRepairResult closure;         ///< the closure repair, summed over its rounds
  int closure_rounds = 0;             ///< repair rounds that masked something
  int boundary_vertices = 0;          ///< of the active region
  int boundary_on_contour = 0;        ///< of them, on the coastline at the end
  double boundary_max_distance = 0.0; ///< metres, largest distance of an active-boundary vertex to the coast
  double boundary_max_relative = 0.0; ///< the same over the vertex's mean incident edge length
  std::vector<StageTiming> timings;   ///< per step (density, boundary, mask, fit, slide, density_final, masked)
};

struct AdaptResult {
  std::vector<std::uint8_t> active; ///< per triangle of grid.triangles(): 1 active, 0 masked
  MaskResult mask;                  ///< empty `active` when masks are off
  AdaptStepsResult report;
};

/// Runs steps 1–4 on `grid` (positions updated in place; connectivity unchanged).
/// Inputs: the coastline of the input mesh and its size field h (metres, same coordinates as the grid); optionally
/// the input mesh's water (InputWater, whose boundary is `coast`) for exact masking and the local closure.
/// Preconditions: check_block_grid(grid) is empty (untangled); then the grid stays untangled.
/// Throws OptionError for invalid options; std::invalid_argument if the grid is inconsistent.
/// `progress`: each step (density, boundary, mask, fit, slide, density_final, masked, polish, clip, release; those
/// that run) is a begin/end pair, with update() calls within it from its sweeps, rounds and masking rules.
AdaptResult adapt_grid(BlockGrid& grid, const Coastline& coast, const ScalarGrid& size,
                       const AdaptOptions& options = {}, Progress* progress = nullptr,
                       const InputWater* water = nullptr);

} // namespace bsgen
