#pragma once
// Boundary adaptation of the masked grid (paper §4.3): the vertices on the boundary of the ACTIVE
// triangles are moved onto the true coastline, then spread evenly along it.
//
//  1. Map: each active-boundary vertex moves to its closest contour point (Coastline::nearest) when that keeps its
//     triangles non-degenerate; otherwise the largest of the steps 1/2, 1/4, 1/8 towards it that is acceptable is taken
//     (later rounds try again, after the interior has relaxed).
//  2. Smooth: a vertex on the contour moves to the contour point halfway, in arc length, between the contour
//     positions of its two boundary neighbours when both lie on its own loop and the contour path between them is
//     not much longer than the boundary chain (a masked-away bay would pull the vertex into the bay); otherwise to the
//     closest contour point of the chord midpoint. This is the paper's "midpoint between their neighbours", kept on
//     the coast (the authors walk the contour polyline too, notes §7.4 step 7).
//
// Acceptance rule for every move of vertex v (the paper: "producing non-degenerate triangles is more important than
// placing boundary vertices perfectly"): every triangle of v's FULL fan, masked ones included, keeps a positive
// orientation (so the whole grid stays untangled), and the minimum mean ratio of v's ACTIVE triangles does not fall
// below min(min_quality, its value before the move). No move ends on (within 1e-6 × the shortest incident edge of)
// a point another chain or grid-boundary vertex holds: two vertices on one point pinch the grid into a duplicate node.
//
// Everything is sequential in vertex index order (Gauss–Seidel), so the result is deterministic; the boundary is a
// small part of the grid.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "bsgen/adapt/coast_sides.hpp"
#include "bsgen/dmo/dmo.hpp"
#include "bsgen/fields/coastline.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// The triangle of every fan slot: fan triangle k of vertex v, (v, fan[k], fan[k+1]), is triangle
/// slot_triangle[rings.offsets[v] + k] (the entry at the last ring position of each vertex is −1).
struct FanTriangles {
  std::vector<int> slot_triangle;
};
/// Builds FanTriangles for rings built from `triangles`. Throws std::invalid_argument when a fan triangle is not in
/// the list (rings built from other triangles).
FanTriangles build_fan_triangles(const OneRings& rings, std::span<const std::array<int, 3>> triangles);

/// The boundary of the active triangles as chains: for an active-boundary vertex, next[v] is the vertex after it
/// (interior on the left, like the contour), prev[v] the one before; −1 elsewhere.
struct BoundaryChains {
  std::vector<int> vertices; ///< active-boundary vertices, ascending
  std::vector<int> prev, next;
  int non_manifold = 0; ///< vertices with more than one outgoing boundary edge (not chained; 0 after masking)
};
/// Traces the boundary edges (an edge of an active triangle whose twin is masked or missing).
/// Precondition: `triangles` consistently oriented (CCW). Throws std::invalid_argument when active.size() !=
/// triangles.size() or an active triangle has a node outside [0, num_nodes).
BoundaryChains trace_active_boundary(int num_nodes, std::span<const std::array<int, 3>> triangles,
                                     std::span<const std::uint8_t> active);
/// The same from the triangles' neighbours (`neighbours[t][k]` across edge k, −1 on the grid boundary, as
/// triangle_neighbours gives them) of a mesh whose every edge has at most two triangles: a boundary edge is one whose
/// neighbour is missing or masked. Linear in the triangles and parallel (no sort of every directed edge); the same
/// chains as the call without neighbours. Throws as that one, and when neighbours.size() != triangles.size().
BoundaryChains trace_active_boundary(int num_nodes, std::span<const std::array<int, 3>> triangles,
                                     std::span<const std::uint8_t> active,
                                     std::span<const std::array<int, 3>> neighbours);

struct BoundaryFitOptions {
  /// Moves may not lower the min mean ratio of a vertex's active triangles below this (or below its current value
  /// when that is lower). 0.3 is the authors' floor for mapping and smoothing (notes §7.4).
  double min_quality = 0.3;
  /// A contour path between the two neighbours longer than this × their boundary-chain length (|prev v| + |v next|)
  /// is a bay or a cape the grid does not follow: smoothing then uses the projected chord midpoint.
  double max_path_ratio = 2.0;
  /// A vertex counts as on the contour when closer than this × its shortest incident edge.
  double on_contour_tolerance = 1e-6;
};

/// Per-round result.
struct BoundaryFitResult {
  int boundary_vertices = 0;
  int mapped = 0;          ///< moved fully onto the contour in this call
  int partial = 0;         ///< moved part of the way
  int rejected = 0;        ///< could not move at all
  int smoothed = 0;        ///< moved by smoothing
  int on_contour = 0;      ///< after the call
  double max_distance = 0; ///< largest remaining distance of a boundary vertex to the contour (metres)
  double max_relative = 0; ///< the same, divided by the vertex's mean incident edge length
};

/// Step 1 on every vertex of `chains` (a vertex already on the contour is left alone). `positions` is updated.
/// Preconditions: rings/slots built from the grid's triangles, positions untangled (then they stay so).
/// With `allowance`, a vertex goes to its nearest ALLOWED contour point (adapt/coast_sides.hpp); with `only`
/// (ascending chain vertices), only those are mapped.
BoundaryFitResult map_boundary_to_contour(std::vector<Vec2>& positions, const OneRings& rings, const FanTriangles& slots,
                                         std::span<const std::uint8_t> active, const BoundaryChains& chains,
                                         const Coastline& coast, const BoundaryFitOptions& options = {},
                                         const CoastAllowance* allowance = nullptr, std::span<const int> only = {});

/// Step 2, one pass over the vertices of `chains` that are on the contour. Same preconditions.
/// With `allowance`, a target on a contour segment the vertex may not use is skipped.
BoundaryFitResult smooth_boundary_on_contour(std::vector<Vec2>& positions, const OneRings& rings,
                                            const FanTriangles& slots, std::span<const std::uint8_t> active,
                                            const BoundaryChains& chains, const Coastline& coast,
                                            const BoundaryFitOptions& options = {},
                                            const CoastAllowance* allowance = nullptr);

/// Undoes moves that put two chain vertices on one point. A DMO pass with a projection onto the contour (the slide
/// step) moves vertices of one colour at once, so two non-adjacent vertices either side of a coast spike can both
/// land on its tip: no triangle degenerates, yet the grid has a duplicate node. Among the chain vertices and the
/// grid's boundary vertices (which may sit on the coast too), two closer than 1e-6 × the longer mean incident edge
/// count as coincident; of such a pair, the one that moved (the higher index when both
/// did) returns to its `before` position. A triangle of a returned vertex that is then worse (mean ratio) than in
/// both `before` and `positions` returns its other moved vertices too, until none is; so no triangle ends worse than
/// in the two states, and the worst case is `before` itself. Sequential and in index order: deterministic.
/// Preconditions: `before` and `positions` hold the same vertices, differ only on chain vertices, and neither is
/// tangled; coincidences already in `before` are left (check_block_grid reports them). Returns the vertices returned.
int separate_coincident_vertices(std::vector<Vec2>& positions, std::span<const Vec2> before, const OneRings& rings,
                                 const BoundaryChains& chains);

/// Distances of the chain vertices to the contour (fills on_contour, max_distance, max_relative only).
BoundaryFitResult boundary_distance_stats(std::span<const Vec2> positions, const OneRings& rings,
                                         const BoundaryChains& chains, const Coastline& coast,
                                         const BoundaryFitOptions& options = {});

/// Projection of DMO candidates onto the contour (closest point), for sliding boundary vertices along it.
/// `seed` (optional, per vertex) names a segment near each vertex; the BVH search starts from it, which prunes most of
/// the tree for a candidate within the vertex's ring. The result does not depend on it (Coastline::nearest is exact).
/// With `allowance`, onto the nearest contour point the vertex may use (adapt/coast_sides.hpp).
struct ContourProjection {
  const Coastline* coast = nullptr;
  const int* seed = nullptr;
  const CoastAllowance* allowance = nullptr;
  Vec2 operator()(int v, Vec2 x) const { return nearest_allowed(*coast, allowance, v, x, seed ? seed[v] : -1).point; }
  /// One level's candidates at once (the DMO engine's batch hook), in v's local frame (absolute = origin + scale ·
  /// local): the same points as operator() on each, from one cluster query (Coastline::nearest_cluster).
  template <class T> void project_batch(int v, Vec2 origin, double scale, T* cx, T* cy, int m) const {
    std::array<Vec2, dmo::kMaxCandidates> pts;
    std::array<NearestHit, dmo::kMaxCandidates> hits;
    for (int c = 0; c < m; ++c)
      pts[c] = {origin.x + scale * double(cx[c]), origin.y + scale * double(cy[c])};
    coast->nearest_cluster(std::span<const Vec2>(pts.data(), m), std::span<NearestHit>(hits.data(), m),
                           seed ? seed[v] : -1);
    const bool restricted = allowance && allowance->restricted(v);
    for (int c = 0; c < m; ++c) {
      if (restricted && !allowance->allows(v, hits[c].segment)) hits[c] = nearest_on(*coast, pts[c], allowance->of(v));
      cx[c] = T((hits[c].point.x - origin.x) / scale);
      cy[c] = T((hits[c].point.y - origin.y) / scale);
    }
  }
};

} // namespace bsgen
