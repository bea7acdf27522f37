#include "bsgen/mesh/mesh_projection.hpp"

#include <cmath>
#include <string>

#include "bsgen/core/error.hpp"

namespace bsgen {

bool looks_geographic(const OceanMesh& mesh, std::optional<int> fort15_ics) {
  if (fort15_ics) {
    const int ics = *fort15_ics;
    if (ics == 1) return false;
    if (ics == 2 || (ics >= 20 && ics <= 24)) return true;
    throw OptionError("unsupported fort.15 ICS " + std::to_string(ics) + " (expected 1, 2 or 20-24)");
  }
  if (mesh.xy.empty() || mesh.triangles.empty()) return false;
  const BBox box = BBox::of(mesh.xy);
  if (!(box.lo.x >= -360.0 && box.hi.x <= 360.0 && box.lo.y >= -90.0 && box.hi.y <= 90.0)) return false;
  const Vec2 span = box.size();
  if (!(span.x > 0.0 && span.y > 0.0 && span.x <= 360.0 && span.y <= 180.0)) return false;
  // A domain across the seam of its longitude convention: its edges measured the short way round.
  if (unwrap_longitudes(mesh.xy, mesh.triangles).crosses_seam) return true;
  double sum = 0.0;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      sum += distance(mesh.xy[t[k]], mesh.xy[t[(k + 1) % 3]]);
  return sum / (3.0 * static_cast<double>(mesh.triangles.size())) < 5.0;
}

OceanMesh project_to_metres(const OceanMesh& geo, std::optional<CppProjection> centre) {
  if (geo.crs.kind != CoordinateKind::Geographic) return geo;
  for (std::size_t i = 0; i < geo.xy.size(); ++i)
    if (std::abs(geo.xy[i].y) >= 90.0)
      throw InputError("", 0,
                       "node " + std::to_string(i + 1) + " lies at a pole (latitude " + std::to_string(geo.xy[i].y) +
                           "): domains that contain a pole cannot be projected with ADCIRC's CPP; project the mesh "
                           "(e.g. polar stereographic) and use --cartesian");
  const LongitudeUnwrap unwrap = unwrap_longitudes(geo.xy, geo.triangles);
  if (unwrap.wraps_globe)
    throw InputError("", 0,
                     "the mesh wraps all the way round the globe in longitude (a global or periodic domain, or one "
                     "round a pole): not supported; cut it open or project it and use --cartesian");
  std::vector<Vec2> lonlat;
  if (unwrap.crosses_seam) {
    lonlat = geo.xy;
    for (std::size_t i = 0; i < lonlat.size(); ++i)
      lonlat[i].x = unwrap.lon[i];
  }
  const std::vector<Vec2>& pts = unwrap.crosses_seam ? lonlat : geo.xy;
  const BBox box = BBox::of(pts);
  CppProjection proj;
  bool known = false;
  if (centre) {
    proj = *centre;
    known = true;
  } else if (geo.crs.centre_known) {
    proj = geo.crs.projection;
    known = true;
  } else if (!box.empty()) {
    proj.lon0_deg = 0.5 * (box.lo.x + box.hi.x);
    proj.lat0_deg = 0.5 * (box.lo.y + box.hi.y);
  }
  if (!box.empty() && std::isfinite(proj.lon0_deg)) {
    // SLAM0 may be given in [0, 360) for a mesh in [−180, 180): pick the branch nearest the mesh.
    const double mid = 0.5 * (box.lo.x + box.hi.x);
    proj.lon0_deg += 360.0 * std::round((mid - proj.lon0_deg) / 360.0);
  }
  if (unwrap.crosses_seam)
    proj.lon_wrap_min = unwrap.convention_min;
  else if (std::isfinite(geo.crs.projection.lon_wrap_min))
    proj.lon_wrap_min = geo.crs.projection.lon_wrap_min; // continued by the reader already
  cpp_forward(proj, {0.0, 0.0});                         // validates the projection before touching the nodes
  OceanMesh out = geo;
  for (std::size_t i = 0; i < out.xy.size(); ++i)
    out.xy[i] = cpp_forward(proj, pts[i]);
  out.crs.kind = CoordinateKind::ProjectedCpp;
  out.crs.projection = proj;
  out.crs.centre_known = known;
  return out;
}

OceanMesh unproject(const OceanMesh& metric) {
  if (metric.crs.kind != CoordinateKind::ProjectedCpp) return metric;
  OceanMesh out = metric;
  for (Vec2& p : out.xy)
    p = cpp_inverse(metric.crs.projection, p);
  out.crs.kind = CoordinateKind::Geographic;
  return out;
}

OceanMesh in_file_longitudes(const OceanMesh& mesh) {
  OceanMesh out = mesh;
  const double lo = mesh.crs.projection.lon_wrap_min;
  if (mesh.crs.kind != CoordinateKind::Geographic || !std::isfinite(lo)) return out;
  for (Vec2& p : out.xy) {
    p.x -= 360.0 * std::floor((p.x - lo) / 360.0);
    if (p.x >= lo + 360.0) p.x -= 360.0;
  }
  return out;
}

} // namespace bsgen
