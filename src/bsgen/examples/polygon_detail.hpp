#pragma once
// Internal to the example domains (examples/*.cpp): polygon tests shared by the mesher and the domain builders.

#include <cstddef>
#include <vector>

#include "bsgen/geometry/vec2.hpp"

namespace bsgen::detail {

/// Whether `p` lies inside the closed polygon `poly` (even-odd crossing rule; points on the boundary may go either
/// way). Precondition: `poly` has at least one point.
inline bool point_in_polygon(Vec2 p, const std::vector<Vec2>& poly) {
  bool in = false;
  for (std::size_t i = 0, n = poly.size(), j = n - 1; i < n; j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

} // namespace bsgen::detail
