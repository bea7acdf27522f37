#pragma once
// Relative length and position error against a size field (paper Eq. 4–6).

#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// Relative length d̃(p, q) = |q−p| / h̄ with h̄ = h.mean_along(p, q) (10 samples), i.e. |q−p|²/∫h (Eq. 4–5):
/// 1 for an edge exactly as long as the target size. 0 when p == q; +inf when h̄ ≤ 0 (not a size field).
double relative_length(const ScalarGrid& h, Vec2 p, Vec2 q);

/// Position error ρ = d̃(p0, x)² of moving an original point p0 to x (Eq. 6), the term summed by the decimation metric.
double position_error(const ScalarGrid& h, Vec2 p0, Vec2 x);

} // namespace bsgen
