#pragma once
// Masking of the block-structured grid (paper §4.2): which triangles of the refined grid are active
// (part of the simulated domain) and which are masked. Nothing moves; the result is a flag per triangle.
//
// With the input's water (InputWater: the input mesh's triangles) every triangle's water is known exactly as pieces
// (fields/water_pieces.hpp): the connected components of triangle ∩ Ω. Two facts about the input's water near each
// triangle then decide what may be active together (the LOCAL CLOSURE):
//  - a BRIDGE is a triangle whose pieces the input does not connect within `closure_distance` local elements (land
//    narrower than the triangle across it: a barrier island, the neck of a headland, a jetty, the land between two
//    water bodies); it is never active;
//  - a CONFLICT is an edge between two wet triangles whose water does not meet across it and is not connected within
//    that distance either (a barrier lying along the edge); at most one of the two is active.
// Active triangles joined across an edge then never join water that the input keeps apart there, whatever rule made
// them active. Without InputWater the pieces, bridges and conflicts are not known; rule 2 then estimates the fraction
// by samples and rule 0 is skipped (analytic coastlines in tests).
//
// Rules, applied in this order on the whole grid (each rule sees the result of the previous ones):
//  0. Closure: mask every bridge and, of every conflict edge with both sides active, the side with less water (ties:
//     the higher index).
//  1. Outside: mask a triangle whose three vertices AND centroid have sdf > 0. A vertex with 0 < sdf ≤ tol·h (h its
//     shortest incident edge) counts as lying on the coast (round-off), i.e. not outside.
//  2. Major part outside: mask a triangle whose OUTSIDE AREA FRACTION exceeds `major_outside` (85 %, the paper's rule;
//     the authors' code uses an edge-fraction test instead, notes §10). With InputWater the fraction is exact
//     (1 − water area / area); otherwise it is 0 or 1 when the disk around the centroid through the farthest vertex
//     does not meet the coast (|sdf(centroid)| ≥ radius), else the midpoint rule on the 4^k congruent sub-triangles of
//     k uniform subdivisions: each sample's side is the centroid's (exact domain_side) flipped by the parity of
//     crossings of centroid → sample with the contour segments inside that disk. Accuracy of the estimate: the error
//     is at most the area share of the sub-triangles the coast crosses; for a coast that is straight across the
//     triangle that is ≤ 3·2^−k, in practice (k = 4, 256 samples) below 1 % (tested against exact clipping).
//  3. Vertex rule: a vertex on the active boundary with sdf > tol·h whose active neighbours (ends of its active edges)
//     are ALL closer to the coast (|sdf_u| < sdf_v) is masked with its incident triangles: its one-ring approximates
//     the contour better. Jacobi passes until stable (two adjacent vertices can never both qualify). By default only
//     vertices whose nearest coast is an island's (`vertex_rule_islands_only`): that is what opens an island smaller
//     than a block as a hole; on the mainland the boundary fitting maps such a vertex onto the contour instead, and
//     the rule only costs water-side triangles.
//  4. Manifold: a vertex whose active triangles form more than one fan (bow-tie) keeps its largest fan and the other
//     fans are masked; if that would disconnect a water body (rule 6) the smallest masked gap between two fans that
//     the closure allows (no bridge, no conflict with an active triangle, every edge at the vertex that it activates
//     between wet triangles and no conflict) is unmasked instead. After `manifold_passes` passes of this, only such
//     gaps are unmasked, which strictly grows the active set; a vertex without an allowed gap has its smaller fans
//     masked for good (they never return), so the passes terminate. Result: NO non-manifold active vertex.
//  5. Zigzag: an active triangle whose three vertices are on the active boundary and which has ≥ 2 active-boundary
//     edges is masked when its mean ratio after moving its vertices to their nearest coast points is below
//     `zigzag_quality` (0.3, the authors' value; an inverted image counts as negative). Then rule 4 again.
//  6. Straits (applied after every rule): a triangle is WET when water of the input lies in it and belongs to the
//     water body of that water. GUARANTEE: after each rule, wet active triangles of one body that were in one
//     edge-connected component of the active region before the rule are still in one component, unless the closure
//     forbids every way to join them. When a rule splits them, every piece but the largest is joined to the nearest
//     other piece of its body by the cheapest chain (Dijkstra, cost 1 + 4·outside fraction) of triangles that the rule
//     just masked and that the closure allows (with InputWater: each step across an edge without conflict into a wet
//     triangle that is no bridge and conflicts with no active triangle, so the chain follows the input's water); these
//     are unmasked and locked (no later rule masks them). Hence a strait (Bosporus, Fig. 7a) stays open wherever an
//     edge-connected chain of grid triangles can hold its water without bridging land; a strait whose every chain
//     would bridge land closes (and the report lists it). Not guaranteed: water bodies that were already
//     disconnected in the grid (the block structure) are not joined.
//
// Determinism: sequential rules in index order; the parallel parts compute per-element values only.

#include <array>
#include <cstdint>
#include <vector>

#include "bsgen/core/progress.hpp"
#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/input_water.hpp"
#include "bsgen/fields/water_pieces.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

struct MaskOptions {
  double major_outside = 0.85;          ///< rule 2 threshold on the outside area fraction, in (0, 1]
  int area_sample_level = 4;            ///< k of rule 2: 4^k samples per triangle, 0 … 8
  double coast_tolerance = 1e-6;        ///< tol: sdf ≤ tol·(shortest incident edge) counts as on the coast (≥ 0)
  bool vertex_rule = true;              ///< rule 3
  bool vertex_rule_islands_only = true; ///< rule 3 only for vertices nearest an island loop (false: the paper's rule)
  bool zigzag_rule = true;              ///< rule 5
  double zigzag_quality = 0.3;          ///< rule 5 threshold on the mapped mean ratio
  bool keep_straits = true;             ///< rule 6 (and the water test of rule 4)
  int manifold_passes = 20;             ///< rule 4 passes that may mask before only unmasking is allowed (≥ 0)
  bool keep_land_closed = true;         ///< rule 0 and the closure constraints (needs InputWater)
  /// Pieces the input connects within this many local element lengths (the triangle's mean edge, the larger of the
  /// two at an edge) count as one water; farther apart, land between them is a barrier. The audit's shortcut is a grid
  /// path under half the input's path and more than 3 elements shorter; the points it compares lie up to an element
  /// away from where the pieces meet, so 2 keeps a margin below 3.
  double closure_distance = 2.0;

  /// Throws OptionError for the first option out of range (mask_grid checks them too).
  void validate() const;
};

/// Net triangles masked by each rule (after the rule-6 restorations of that step); rule 4 reports masked and
/// unmasked separately.
struct MaskCounts {
  int outside = 0;           ///< rule 1
  int major_outside = 0;     ///< rule 2
  int vertex_rule = 0;       ///< rule 3 (triangles)
  int vertices_masked = 0;   ///< rule 3 (vertices)
  int manifold_masked = 0;   ///< rule 4, masked
  int manifold_unmasked = 0; ///< rule 4, unmasked gaps
  int zigzag = 0;            ///< rule 5
  int strait_restored = 0;   ///< rule 6: triangles unmasked to keep water bodies connected
  int closure = 0;           ///< rule 0
  int bridges = 0;           ///< triangles found to bridge land (all masked)
  int conflict_edges = 0;    ///< edges found to join water the input keeps apart
  int manifold_forced = 0;   ///< rule 4: triangles masked because no allowed gap could join their fans
  int slivers_clipped = 0;   ///< after fitting (adapt_grid's polish): coast ears below the quality floor, masked
  int closure_repaired = 0;  ///< after fitting (adapt_grid's closure repair): bridges, conflicts, land, masked
};

struct MaskResult {
  std::vector<std::uint8_t> active;     ///< per triangle: 1 active, 0 masked
  std::vector<double> sdf;              ///< per node: signed_distance used (< 0 water)
  std::vector<double> outside_fraction; ///< per triangle: outside area fraction (rule 2 estimate)
  std::vector<int> body;                ///< per triangle: water body of a wet triangle, −1 for a dry one
  WaterPieces pieces;                   ///< with InputWater: the water of every triangle at masking time
  /// Per triangle: how far the disk around its centroid through its farthest vertex lies inside the water (−sdf of
  /// the centroid − that radius; ≥ 0: all water, and still so after its vertices move by less than this); −1 else.
  std::vector<double> water_margin;
  std::vector<std::uint8_t> bridge;   ///< with InputWater: per triangle, 1 for a bridge (never active)
  std::vector<std::uint8_t> conflict; ///< with InputWater: per triangle, bit k set when edge k is a conflict
  MaskCounts counts;
  int active_triangles = 0;      ///< |F|
  double masked_fraction = 0.0;  ///< μ = (|T| − |F|) / |T| (paper Eq. 9); 0 for an empty grid
  int non_manifold_vertices = 0; ///< active vertices with > 1 fan in the result (0 by construction)
  double seconds = 0.0;
};

/// Masks `triangles` (counter-clockwise, over `nodes`) against `coast` by the rules above; `water` (optional, the
/// input mesh whose boundary is `coast`) gives exact fractions and the local closure.
/// Preconditions: a conforming triangulation: edge-manifold (an edge in at most two triangles, with opposite
/// orientations) and vertex-manifold, e.g. a BlockGrid's triangles(). Degenerate triangles are allowed.
/// Throws OptionError for options out of range; std::invalid_argument for a node index out of range, a repeated
/// vertex in a triangle or an edge used twice in the same direction or by more than two triangles.
/// `progress` (optional) gets update() calls with the fraction done between the rules (outside its parallel loops).
MaskResult mask_grid(const std::vector<Vec2>& nodes, const std::vector<std::array<int, 3>>& triangles,
                     const Coastline& coast, const MaskOptions& options = {}, const InputWater* water = nullptr,
                     Progress* progress = nullptr);

/// Rule 2's estimate of the area fraction of triangle (a, b, c) outside the water domain (see above), in [0, 1].
/// A degenerate triangle gives the fraction of its samples. Precondition: 0 ≤ level ≤ 8.
double outside_area_fraction(const Coastline& coast, Vec2 a, Vec2 b, Vec2 c, int level = 4);

/// The water body of every coastline loop: outer loops are their own body; an island loop belongs to the smallest
/// outer loop containing it (itself if none does). Two domain points are in the same connected water component
/// iff their nearest loops have the same body.
std::vector<int> water_body_of_loops(const Coastline& coast);

/// Number of vertices whose active triangles (active[t] != 0) form more than one edge-connected fan.
/// Precondition: as mask_grid; active.size() == triangles.size().
int count_non_manifold_vertices(std::size_t num_nodes, const std::vector<std::array<int, 3>>& triangles,
                                const std::vector<std::uint8_t>& active);

/// Edge-connected components of the active triangles: component id per triangle (−1 for masked ones), ids 0, 1, …
/// in order of their smallest triangle. Returns the number of components. Precondition: as mask_grid.
int active_components(std::size_t num_nodes, const std::vector<std::array<int, 3>>& triangles,
                      const std::vector<std::uint8_t>& active, std::vector<int>& component);

} // namespace bsgen
