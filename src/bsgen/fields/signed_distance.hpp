#pragma once
// Signed distance to the true coastline (paper §4.2–4.3): magnitude = exact distance to the nearest
// contour segment (Coastline::nearest), sign = NEGATIVE INSIDE the water domain, POSITIVE OUTSIDE, 0 on the contour
// (the authors' convention, sdf > 0 = outside, notes §7.3).
//
// The sign comes from a point-in-domain test that does not look at the nearest segment (pseudo-normals fail at sharp
// vertices and where two coasts nearly touch): the parity of the crossings of the segment ref → p with the contour,
// where ref is the reference point of p's bucket cell (its status is precomputed by propagating parities along each
// grid row from the empty margin column, which is outside). Only the segments of p's cell can cross ref → p. All
// predicates are exact (filtered orientation), and vertices lying exactly on ref → p are resolved by a consistent
// symbolic rule (a vertex on the line counts as being on its left), so the parity is exact for every finite p.
// The result is independent of the orientation of the input loops.

#include <cstdint>
#include <span>
#include <vector>

#include "bsgen/fields/coastline.hpp"

namespace bsgen {

/// Where a point lies relative to the water domain.
enum class DomainSide : std::int8_t { Inside = -1, OnContour = 0, Outside = 1 };

/// Exact point-in-domain test (see above). Points outside the grid (hence outside the coastline's bounding box) are
/// Outside; an empty coastline has everything Outside. Cost: one cell's segments.
DomainSide domain_side(const Coastline& coast, Vec2 p);

/// True when p is in the closed water domain (Inside or OnContour).
inline bool inside_domain(const Coastline& coast, Vec2 p) { return domain_side(coast, p) != DomainSide::Outside; }

/// Signed distance of p: −d inside the water, +d outside, exactly 0 for points on the contour, where d is
/// coast.nearest(p).distance. +infinity for an empty coastline; NaN for a non-finite p. `seed` as for
/// Coastline::nearest (a segment near p: speed only).
double signed_distance(const Coastline& coast, Vec2 p, int seed = -1);

/// signed_distance for every point, OpenMP-parallel (static schedule; each point's value does not depend on the
/// thread count or order, so the result is deterministic).
std::vector<double> signed_distance(const Coastline& coast, std::span<const Vec2> points);

/// Both at once: the signed distance and the nearest hit (for boundary fitting: the hit's point is the projection).
struct SignedHit {
  double sdf = 0.0;
  NearestHit hit;
};
SignedHit signed_nearest(const Coastline& coast, Vec2 p, int seed = -1);

/// Exact test: p lies on the closed segment [a, b].
bool on_segment_exact(Vec2 p, Vec2 a, Vec2 b);

namespace detail {
/// Fills grid.ref and grid.ref_inside (the other CoastGrid fields must be set). Called by the Coastline builders.
/// Throws std::logic_error if no reference point off the contour can be found in a cell (cannot happen for finite
/// input with fewer than ~10^9 segments per cell).
void compute_grid_references(const std::vector<CoastSegment>& segments, CoastGrid& grid);
} // namespace detail

} // namespace bsgen
