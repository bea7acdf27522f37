#pragma once
// The even-odd (crossing-number) test of a point against a closed polygon, and its one step.

#include <cstddef>
#include <vector>

#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// Whether the edge a–b crosses the ray from p towards +x: one endpoint strictly above p.y and the other not, the
/// crossing right of p. Not symmetric in a and b to the last bit: a caller that must reproduce earlier results keeps
/// its order of the endpoints.
inline bool crosses_ray_right(Vec2 p, Vec2 a, Vec2 b) {
  return (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
}

/// Whether `p` lies inside the closed polygon `poly` (even-odd rule; points on the boundary may go either way); the
/// edges are taken as (poly[i], poly[i − 1]). Precondition: `poly` has at least one point.
inline bool point_in_polygon(Vec2 p, const std::vector<Vec2>& poly) {
  bool in = false;
  for (std::size_t i = 0, n = poly.size(), j = n - 1; i < n; j = i++)
    if (crosses_ray_right(p, poly[i], poly[j])) in = !in;
  return in;
}

} // namespace bsgen
