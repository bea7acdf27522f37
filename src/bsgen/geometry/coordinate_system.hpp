#pragma once
// What the coordinates of a mesh or grid mean: planar metres as read, longitude/latitude, or metres of ADCIRC's CPP
// projection of longitude/latitude (with its centre, so that writers can map back).

#include <cstdint>
#include <limits>

namespace bsgen {

/// What the coordinates of a mesh mean.
enum class CoordinateKind : std::uint8_t {
  Cartesian,   ///< metres in some planar system (UTM, local, …), as read
  Geographic,  ///< longitude/latitude in degrees (x = λ, y = φ)
  ProjectedCpp ///< metres from ADCIRC's CPP projection of geographic input (invertible with `projection`)
};

/// ADCIRC's Carte Parallelogrammatique Projection: x = R(λ−λ0)cos φ0, y = Rφ, angles in radians.
struct CppProjection {
  double lon0_deg = 0.0;     ///< SLAM0
  double lat0_deg = 0.0;     ///< SFEA0
  double radius = 6378206.4; ///< ADCIRC's earth radius in metres
  /// NaN for a domain that its longitude convention does not cut. For one that crosses the convention's seam (the
  /// 180° meridian in −180…180, Greenwich in 0…360): the first longitude of that convention (−180 or 0). Then the
  /// forward projection measures λ − λ0 the short way round and the inverse returns λ in [lon_wrap_min,
  /// lon_wrap_min + 360), the file's own convention.
  double lon_wrap_min = std::numeric_limits<double>::quiet_NaN();
};

struct CoordinateSystem {
  CoordinateKind kind = CoordinateKind::Cartesian;
  CppProjection projection;  ///< meaningful for ProjectedCpp (and the centre to use when projecting Geographic)
  bool centre_known = false; ///< the CPP centre came from a fort.15 (SLAM0/SFEA0) rather than the domain
};

} // namespace bsgen
