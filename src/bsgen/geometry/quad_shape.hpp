#pragma once
// The shape of a quadrilateral given by its four corners in order: which diagonal splits it into two positive
// triangles, whether it is simple and counter-clockwise, whether it is strictly convex. Quality measures of quads are
// in metrics/quad_quality.hpp.

#include <array>

#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// Which diagonal splits `q` into two positive (CCW, non-zero area) triangles: 0 = (0,2), 1 = (1,3), −1 none. When
/// both do, returns 0.
int valid_diagonal(const std::array<Vec2, 4>& q);

/// True when `q` is a simple counter-clockwise quad, i.e. valid_diagonal(q) != −1 (a diagonal with two positive
/// triangles on either side implies simplicity and CCW orientation, and every simple CCW quad has one).
bool is_simple_ccw_quad(const std::array<Vec2, 4>& q);

/// True when every corner turns strictly left (all four corner cross products > 0): a strictly convex CCW quad.
bool is_convex(const std::array<Vec2, 4>& q);

} // namespace bsgen
