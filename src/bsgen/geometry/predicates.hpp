#pragma once
// Exact geometric predicates (CGAL's filtered kernel: plain doubles unless a case is nearly degenerate). CGAL is
// included only in predicates.cpp and the example mesher, so the rest of the library compiles fast.

#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// The exact sign of orient2d(a, b, c): +1 counter-clockwise, −1 clockwise, 0 collinear.
int orient2d_sign(Vec2 a, Vec2 b, Vec2 c);

} // namespace bsgen
