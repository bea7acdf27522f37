#pragma once
// Exact closest point of a segment to a point (the building block of the coastline distance queries).

#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// The closest point of segment [a, b] to a query point.
struct SegmentProjection {
  Vec2 point;             ///< closest point; exactly a when t == 0 and exactly b when t == 1
  double t = 0.0;         ///< its parameter in [0, 1] (point = a + t·(b − a))
  double t_raw = 0.0;     ///< the unclamped parameter of the projection onto the line ab (0 for a degenerate segment)
  double distance2 = 0.0; ///< squared distance from the query point to `point`
};

/// Projects `p` onto segment [a, b]. A degenerate segment (a == b) projects to a with t = t_raw = 0.
/// The clamped ends return the endpoints themselves, so two segments sharing a vertex give bit-identical distances
/// for points whose projection clamps to that vertex. Inputs must be finite.
/// Inline: the coastline queries call it for every leaf segment they visit (a call each was a tenth of their time).
/// Callers that must agree bit for bit (the BVH against brute force) compile it without FMA contraction, as every
/// translation unit of the library does outside the DMO kernels.
inline SegmentProjection project_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  SegmentProjection r;
  const Vec2 d = b - a;
  const double len2 = norm2(d);
  if (len2 > 0.0) r.t_raw = dot(p - a, d) / len2;
  if (r.t_raw <= 0.0) {
    r.t = 0.0;
    r.point = a;
  } else if (r.t_raw >= 1.0) {
    r.t = 1.0;
    r.point = b;
  } else {
    r.t = r.t_raw;
    r.point = a + d * r.t;
  }
  r.distance2 = norm2(p - r.point);
  return r;
}

/// Squared distance from `p` to segment [a, b] (same value as project_to_segment(p, a, b).distance2).
inline double segment_distance2(Vec2 p, Vec2 a, Vec2 b) { return project_to_segment(p, a, b).distance2; }

/// Distance from `p` to segment [a, b].
double segment_distance(Vec2 p, Vec2 a, Vec2 b);

/// Squared distance from `p` to the closed axis-aligned box [lo, hi] (0 inside).
inline double box_distance2(Vec2 p, Vec2 lo, Vec2 hi) {
  const double dx = p.x < lo.x ? lo.x - p.x : (p.x > hi.x ? p.x - hi.x : 0.0);
  const double dy = p.y < lo.y ? lo.y - p.y : (p.y > hi.y ? p.y - hi.y : 0.0);
  return dx * dx + dy * dy;
}

} // namespace bsgen
