#pragma once
// Shorthands of the grid attributes' unit tests and of their end-to-end tests on the shared meshes.

#include <algorithm>
#include <cmath>

#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen::test {

/// The boundary kinds the expectations name most.
inline constexpr BoundaryKind kI = BoundaryKind::Interior;
inline constexpr BoundaryKind kO = BoundaryKind::OpenSea;
inline constexpr BoundaryKind kL = BoundaryKind::Land;

/// |a − b| of two angles in degrees, modulo 360: in [0, 180].
inline double circular_diff(double a, double b) {
  double d = std::fmod(std::fabs(a - b), 360.0);
  return std::min(d, 360.0 - d);
}

} // namespace bsgen::test
