#pragma once
// Grid adaptation to the domain (paper §4): the refined block grid is moved and masked so
// that element size follows the input mesh and the active triangles follow the true coastline.
//
//  1. Interior repositioning (§4.1): DMO on the interior vertices with the density metric q_d,mrm (relative spoke
//     lengths against the input size field h, mean-ratio floor q̂), then one mean-ratio sweep against wiggles. The
//     density sweeps start from their own result on a coarser level of the grid (density_coarse_levels). Outside the
//     water h is inflated (outside_size_factor), which pulls elements from land into the water. The grid-boundary
//     vertices move with the mean ratio under the constraint "sdf stays ≥ 0 and does not grow" (the authors'
//     SdfConstrainedMeanRatio): they only approach the coast from outside, which straightens block corners of 180°
//     without uncovering water.
//  2. Masking (§4.2, adapt/masking.hpp), skipped with masks = false (all triangles stay active).
//  3. Boundary adaptation (§4.3, adapt/boundary_fitting.hpp), `fit_rounds` times: map the active-boundary vertices
//     to the contour, smooth them along it, relax the active interior with `relax_iterations` mean-ratio sweeps.
//     Then the boundary vertices slide along the contour by DMO (candidates projected onto the coast, metric: mean
//     ratio of the active triangles with the density term above q̂), which lifts the worst boundary triangles and
//     spreads vertices that mapping squeezed together at capes.
//  4. Interior repositioning again (density, then one mean-ratio sweep), restricted to vertices whose triangles are
//     all active; finally the vertices with only masked triangles are smoothed by mean ratio so the full grid (masked
//     part included) stays untangled and reasonable for viewers and for solvers that keep masked cells.
//  5. Polish (not in the paper): around the active triangles below `polish_quality`, a few mean-ratio DMO rounds
//     (interior vertices freely, boundary vertices along the contour). The density metric ignores the mean ratio
//     above q̂, and the final density pass runs after the slide, so without this the worst triangles sit at q̂.
//  6. Sliver ears (not in the paper, with masks): active triangles with two edges on the active boundary and a mean
//     ratio below `clip_quality` are masked (adapt/sliver_clipping.hpp). The boundary vertices of triangles still
//     below `release_quality` then move off the contour by mean ratio, a fraction of an element at most (without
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

struct AdaptOptions {
  /// Mask the triangles outside the domain (§4.2). Without masks every triangle stays active and all grid-boundary
  /// vertices are fitted to the coastline.
  bool masks = true;
  /// q̂_mrm of the density metric (§4.1): below it the metric is the mean ratio itself, so density never trades a
  /// triangle below it. The authors use 0.3 and reach a minimum of 0.30–0.32; 0.35 keeps a margin above 0.3.
  double q_hat = 0.35;
  /// Before masking, the size field is multiplied by up to this factor outside the water (ramping up over one local
  /// size h beyond the coast), so the density DMO makes land triangles larger and water triangles smaller: fewer
  /// triangles are masked (lower μ) and the water gets their resolution. 1 disables it (the paper's behaviour).
  /// (Starting the ramp one h off the coast, to spare small islands, gave back most of the μ gain and no island.)
  /// Mediterranean 8000×32 / 4000×128 / 2000×128, μ: 4 → 8.3 / 11.8 / 14.0 %, 16 → 6.1 / 8.4 / 9.9 % (islands
  /// spared as below), 32 → 5.9 / 8.1 / 9.7 % (25 h² spared) but q_min 0.30 and the smallest elements halved.
  double outside_size_factor = 16.0;
  /// Islands smaller than this many h² (h the input's size there) keep the plain size field: inflated, their
  /// elements would grow past them and the grid would no longer resolve them (Mediterranean, factor 16, islands
  /// visible: 178 / 221 / 112 sparing none, 189 / 237 / – with 4 h², 201 / 252 / 137 with 10 h², 200 / 252 / 145
  /// with 25 h²; 196 / 239 / 140 at factor 4).
  double spared_island_area = 10.0;
  /// Interior repositioning by density (§4.1), before masking and again at the end. The authors run 100 sweeps; 10
  /// reach the same minimum quality and CFL range on the shared meshes (40 gave q_min 0.351 / CFL min 23.6 on Gulf
  /// of Mexico 300×128, 10 gave 0.369 / 25.0) at a quarter of the time. After the coarse level's start (below), 5
  /// on the grid itself do what 10 did from the refinement (Mediterranean: 3 cost q_min, down to 0.350).
  DmoParams density_dmo = {.max_iterations = 5, .tolerance = 2e-2, .compute_stats = false};
  /// Nested iteration (not in the paper, adapt/coarse_level_start.hpp): the first density pass starts from its own
  /// result on up to this many coarser levels of the grid (every second node per fragment edge), coarsest first. 0:
  /// the paper's single level. Two levels raised μ at Mediterranean 8000 × 32 to 5.03 % and lowered the mean quality.
  int density_coarse_levels = 1;
  /// The density sweeps on each coarse level (6 or 8 lost islands at 4000 × 128: 260 → 255–258).
  DmoParams density_coarse_dmo = {.max_iterations = 10, .tolerance = 2e-2, .compute_stats = false};
  /// The final density pass over the active interior (step 4). It starts from the first pass's result, so a vertex
  /// that moves less than 20 % of its spokes stops re-activating its neighbours. Since the coarse-level start, 6
  /// sweeps give what 10 gave. 10 % instead of 5 % saved 40 % of the updates, 20 % another half (final pass 0.29 →
  /// 0.18 s at 4000 × 128), both for the same q_min, μ and coast distances on the Mediterranean and the Gulf of
  /// Mexico (islands visible / resolvable 212/213, 261/262, 152/153 → 212/212, 260/260, 152/153: one island fewer
  /// counts as resolvable and none is missing at 8000 × 32 and 4000 × 128; CFL min 4.7 / 4.6 / 4.2 → 4.8 / 4.6 / 3.9).
  /// 30 % cost q_min (0.3588 → 0.3574 at 4000 × 128), and 4×4 candidates more updates than they saved.
  DmoParams density_final_dmo = {.max_iterations = 6, .tolerance = 2e-1, .compute_stats = false};
  /// The mean-ratio sweeps that remove density wiggles (§4.1: "one iteration").
  DmoParams wiggle_dmo = {.max_iterations = 1, .compute_stats = false};
  /// With masks, before the boundary DMO: rounds of pulling the grid-boundary vertices on land straight towards the
  /// coast (adapt/boundary_pull.hpp), each followed by `pull_relax_dmo` of the interior by density. The coarse
  /// structure covers the domain from outside, and its land margin was most of the masked triangles (Mediterranean
  /// 8000 × 32: μ 5.5 → 4.9 %, 4000 × 128: 7.7 → 7.0 %, with the island-only vertex rule). 0 skips it.
  int pull_rounds = 4;
  BoundaryPullOptions pull;
  DmoParams pull_relax_dmo = {.max_iterations = 1, .tolerance = 2e-2, .compute_stats = false};
  /// The pull's relax sweep covers the interior vertices within this many rings of the grid boundary (ring_band);
  /// −1: the whole interior. Farther in, the pulled boundary is not felt within one sweep, and the sweep was only an
  /// extra density sweep there. Mediterranean 8000 × 32 / 4000 × 128 / 2000 × 128: 40–50 % of the interior.
  int pull_relax_rings = 6;
  /// Grid-boundary vertices before masking: mean ratio, only towards the coast from outside.
  DmoParams boundary_dmo = {.max_iterations = 5, .compute_stats = false};
  /// Masking rules and thresholds.
  MaskOptions mask;
  /// Mapping and smoothing acceptance (floor 0.3, as the authors).
  BoundaryFitOptions fit;
  /// With the input's water: an active-boundary vertex is fitted only to the coast that the water of its active
  /// triangles reaches within this many × its longest incident edge (adapt/coast_sides.hpp).
  double fit_reach = 2.0;
  /// Rounds of (map, smooth, relax interior); the authors do 5, 3 give the same result here.
  int fit_rounds = 3;
  /// Without masks: more rounds while boundary vertices are still off the coast and the last round moved some of
  /// them closer (with masks the extra rounds only squeeze boundary triangles: fit_rounds it is).
  int max_fit_rounds = 20;
  /// Without masks the grid boundary itself must reach the coast, so the mapping floor is lowered to this (the
  /// slide step then lifts the quality again); with masks, `fit.min_quality` applies.
  double unmasked_min_quality = 0.1;
  /// Mean-ratio DMO sweeps of the active interior per round (the authors: 5).
  int relax_iterations = 3;
  /// These sweeps cover the active interior vertices within this many rings of the active boundary (ring_band); −1:
  /// the whole active interior. Farther in, they only traded the density optimum for the mean ratio, which the final
  /// density pass undid. Mediterranean: 75–90 % of the active interior.
  int fit_relax_rings = 6;
  /// q̂ of the slide metric: above it boundary vertices spread by density, below it they only improve the mean ratio.
  /// Higher than q_hat because boundary triangles are the ones mapping has already distorted.
  double slide_q_hat = 0.5;
  /// Sliding of the boundary vertices along the contour (DMO with projection onto the coast).
  /// 4×4 candidates: projected onto the coast they collapse to a curve, where 8×8 buys nothing. 3 sweeps give the
  /// same q_min, μ, islands and coast distances as 5 on the Mediterranean and the Gulf of Mexico (2 lowered q_min at
  /// 4000 × 128 to 0.350), for 0.1–0.2 s less.
  DmoParams slide_dmo = {.grid_size = 4, .max_iterations = 3, .compute_stats = false};
  /// Mean-ratio DMO of the vertices that have only masked triangles.
  DmoParams masked_dmo = {.max_iterations = 10, .compute_stats = false};
  /// Polish (step 5): the vertices of active triangles below this mean ratio, and their ring neighbours, are moved by
  /// the mean ratio alone (no density term), boundary vertices along the contour. 0 skips the step.
  double polish_quality = 0.45;
  /// Polish rounds at most (each: interior sweep, then contour slide, then the worst triangles are collected again).
  /// A round costs about 0.05 s on the Mediterranean; 4 left an interior triangle of the Danube delta at 0.3497 at
  /// 8000 × 32, 10 lift every run's minimum to 0.351.
  int polish_rounds = 10;
  /// The mean-ratio DMO of one polish round; boundary vertices use it with 4×4 candidates.
  DmoParams polish_dmo = {.max_iterations = 5, .compute_stats = false};
  /// After polishing, an active "ear" (a triangle with two edges on the active boundary: a water tip narrower than
  /// the grid resolves, its three vertices pinned on the coast) below this mean ratio is masked, and so on for the
  /// ears that this uncovers. The coast then cuts the tip's corner by one element. An ear whose removal would leave
  /// its neighbour isolated stays. 0 keeps every ear (with masks only).
  double clip_quality = 0.35;
  /// Last resort for active triangles still below this after clipping (a triangle across a channel narrower than an
  /// element, its apex on the far coast): their boundary vertices may leave the contour, by at most a quarter of
  /// their ring, to raise the mean ratio (the paper: non-degenerate triangles matter more than boundary vertices
  /// placed perfectly). A triangle without a boundary vertex frees its own vertices and the boundary vertices of
  /// their rings instead. 0 keeps every boundary vertex on the contour. Without masks, where the grid boundary is the
  /// domain boundary, only triangles below min(this, unmasked_min_quality) free their boundary vertices: a block
  /// corner on a straight stretch of coast makes a triangle with its three vertices on the coast, flat however they
  /// slide (the sweep's worst without masks: 0.0012 → 0.148 at WNAT 1171 × 128, 3 vertices released; the full
  /// threshold released hundreds on fractal coasts).
  double release_quality = 0.35;
  /// A released vertex stays within this many local element sizes (the size field) of the coast, or as far as it
  /// was: the release leaves the coast by a fraction of an element.
  double release_reach = 0.5;
  /// With the input's water, rounds of the closure repair after polishing (adapt/closure_repair.hpp): bridges,
  /// conflicts and land triangles at the fitted positions are masked and the new boundary is fitted. 0 skips it.
  int closure_rounds = 5;
  /// The repair masks active triangles with less than this fraction of their area in the water.
  double closure_land_fraction = 0.15;
  /// The mean-ratio DMO of released boundary vertices (no projection; masked triangles only kept untangled).
  DmoParams release_dmo = {.initial_scale = 0.25, .max_iterations = 3, .compute_stats = false};

  /// Throws OptionError naming the first impossible value.
  void validate() const;
};

struct AdaptReport {
  CoarseStartStats density_coarse; ///< step 1, the coarse levels' start
  DmoStats density_before_mask;    ///< step 1 interior
  DmoStats boundary_before_mask;
  BoundaryPullStats pull; ///< summed over the rounds (candidates and before_m of the first round)
  BoundaryFitStats fit;   ///< after the last round (mapped/partial/rejected/smoothed summed over rounds)
  DmoStats slide;
  int slide_returned = 0; ///< slid vertices put back because they met another on one coast point
  int fold_returned = 0;  ///< moved vertices put back because the grid boundary would fold (adapt/boundary_folds.hpp)
  DmoStats density_final;
  DmoStats masked;
  int polish_rounds = 0;              ///< polish rounds run
  int polish_vertices = 0;            ///< distinct vertices polished (all rounds)
  int released_vertices = 0;          ///< vertices freed by release_quality (boundary ones may leave the contour)
  ClosureRepairStats closure;         ///< the closure repair, summed over its rounds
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
  AdaptReport report;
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
