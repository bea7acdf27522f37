#pragma once
// ADCIRC's Carte Parallelogrammatique Projection (CPP) between longitude/latitude and metres, and longitudes continued
// across the seam of their convention (paper §1; notes §1.3). The same for whole meshes: mesh/mesh_projection.hpp.

#include <array>
#include <vector>

#include "bsgen/geometry/coordinate_system.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// Forward CPP: lon/lat in degrees → metres, x = R(λ−λ0)cos φ0, y = Rφ (angles in radians). No longitude wrapping
/// unless projection.lon_wrap_min is set (then λ−λ0 is taken in [−180, 180)), so that cpp_inverse(cpp_forward(p)) ==
/// p up to rounding. Throws OptionError if |φ0| ≥ 90° or R ≤ 0.
Vec2 cpp_forward(const CppProjection& projection, Vec2 lonlat_deg);

/// Inverse CPP: metres → lon/lat in degrees (λ in [lon_wrap_min, lon_wrap_min + 360) when that is set). Same
/// preconditions and errors as cpp_forward.
Vec2 cpp_inverse(const CppProjection& projection, Vec2 xy_m);

/// Longitudes continued across the seam of their convention, for a lon/lat mesh that crosses it: a Bering Sea mesh in
/// −180…180 has triangles with nodes at 179.9 and −179.9, a North Sea mesh in 0…360 nodes at 359.9 and 0.1.
struct LongitudeUnwrap {
  /// The coordinates look like lon/lat (x in [−180, 180] or [0, 360], y in [−90, 90], mean edge below 5 degrees
  /// measured the short way round) and the domain crosses the seam: some edge spans more than 180 degrees of x, or
  /// the connected parts of the mesh lie on both sides of it.
  bool crosses_seam = false;
  /// No continuation exists: going round some loop of edges adds up to a full turn, i.e. the mesh wraps all the way
  /// round the globe (a global or periodic domain, or one round a pole). `lon` is empty then.
  bool wraps_globe = false;
  double convention_min = -180.0; ///< −180 when some x < 0, else 0
  /// When crosses_seam && !wraps_globe: x + 360·k per node, continuous along every edge (the short way round); each
  /// connected part keeps most of its nodes unshifted and the parts lie within less than 360 degrees of each other.
  std::vector<double> lon;
};

/// Detects and undoes a seam crossing of `xy` (x = longitude) over the mesh `triangles`. Deterministic; O(n) when
/// nothing crosses. Nodes no triangle uses keep their x.
LongitudeUnwrap unwrap_longitudes(const std::vector<Vec2>& xy, const std::vector<std::array<int, 3>>& triangles);

/// Points in metres of the pipeline's working system back to the coordinates of the input file: cpp_inverse for
/// ProjectedCpp, unchanged for Cartesian and Geographic. For writers.
std::vector<Vec2> to_input_coordinates(const CoordinateSystem& crs, const std::vector<Vec2>& points);

} // namespace bsgen
