#pragma once
// Exact geometric predicates. Shewchuk's static error bound decides the sign in plain doubles, inline; only nearly
// degenerate cases go to CGAL's exact filtered kernel. CGAL is included only in predicates.cpp and the example
// mesher, so the rest of the library compiles fast.

#include <cmath>

#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// orient2d_sign's exact path (CGAL): the exact sign whatever the inputs.
int orient2d_sign_exact(Vec2 a, Vec2 b, Vec2 c);

/// The exact sign of orient2d(a, b, c): +1 counter-clockwise, −1 clockwise, 0 collinear. Precondition: finite
/// coordinates.
inline int orient2d_sign(Vec2 a, Vec2 b, Vec2 c) {
  // Shewchuk's ccwerrboundA = (3 + 16ε)ε, ε = 2⁻⁵³: |det − exact| ≤ bound·(|l| + |r|) when nothing underflows, so a
  // determinant beyond the bound has the exact sign. Tiny products (where underflow could break the bound) and
  // near-collinear cases take the exact path. The point location and the masking's crossing tests are hot: CGAL's
  // interval filter behind a call cost a third of their time.
  constexpr double kBound = (3.0 + 16.0 * 0x1p-53) * 0x1p-53;
  const double l = (a.x - c.x) * (b.y - c.y);
  const double r = (a.y - c.y) * (b.x - c.x);
  const double det = l - r;
  const double sum = std::fabs(l) + std::fabs(r);
  const double bound = kBound * sum;
  if (sum > 0x1p-900) {
    if (det > bound) return 1;
    if (-det > bound) return -1;
  }
  return orient2d_sign_exact(a, b, c);
}

} // namespace bsgen
