#include "bsgen/geometry/projection.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "bsgen/core/error.hpp"

namespace bsgen {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// R·cos φ0, the x scale of the projection, after checking the projection is invertible.
double x_scale(const CppProjection& p) {
  if (!(std::abs(p.lat0_deg) < 90.0) || !(p.radius > 0.0) || !std::isfinite(p.lon0_deg))
    throw OptionError("CPP projection needs |SFEA0| < 90 degrees, finite SLAM0 and a positive radius (got SLAM0 " +
                      std::to_string(p.lon0_deg) + ", SFEA0 " + std::to_string(p.lat0_deg) + ")");
  return p.radius * std::cos(p.lat0_deg * kDegToRad);
}

BBox bounds(const std::vector<Vec2>& xy) {
  BBox box;
  for (Vec2 p : xy)
    box.add(p);
  return box;
}

} // namespace

Vec2 cpp_forward(const CppProjection& projection, Vec2 lonlat_deg) {
  const double sx = x_scale(projection);
  return {sx * (lonlat_deg.x - projection.lon0_deg) * kDegToRad, projection.radius * lonlat_deg.y * kDegToRad};
}

Vec2 cpp_inverse(const CppProjection& projection, Vec2 xy_m) {
  const double sx = x_scale(projection);
  return {projection.lon0_deg + xy_m.x / sx / kDegToRad, xy_m.y / projection.radius / kDegToRad};
}

bool looks_geographic(const OceanMesh& mesh, std::optional<int> fort15_ics) {
  if (fort15_ics) {
    const int ics = *fort15_ics;
    if (ics == 1) return false;
    if (ics == 2 || (ics >= 20 && ics <= 24)) return true;
    throw OptionError("unsupported fort.15 ICS " + std::to_string(ics) + " (expected 1, 2 or 20-24)");
  }
  if (mesh.xy.empty() || mesh.triangles.empty()) return false;
  const BBox box = bounds(mesh.xy);
  if (!(box.lo.x >= -360.0 && box.hi.x <= 360.0 && box.lo.y >= -90.0 && box.hi.y <= 90.0)) return false;
  const Vec2 span = box.size();
  if (!(span.x > 0.0 && span.y > 0.0 && span.x <= 360.0 && span.y <= 180.0)) return false;
  double sum = 0.0;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      sum += distance(mesh.xy[t[k]], mesh.xy[t[(k + 1) % 3]]);
  return sum / (3.0 * static_cast<double>(mesh.triangles.size())) < 5.0;
}

OceanMesh project_to_metres(const OceanMesh& geo, std::optional<CppProjection> centre) {
  if (geo.crs.kind != CoordinateKind::Geographic) return geo;
  const BBox box = bounds(geo.xy);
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
  x_scale(proj); // validate before touching the nodes
  OceanMesh out = geo;
  for (Vec2& p : out.xy)
    p = cpp_forward(proj, p);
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

std::vector<Vec2> to_input_coordinates(const CoordinateSystem& crs, const std::vector<Vec2>& points) {
  if (crs.kind != CoordinateKind::ProjectedCpp) return points;
  std::vector<Vec2> out;
  out.reserve(points.size());
  for (Vec2 p : points)
    out.push_back(cpp_inverse(crs.projection, p));
  return out;
}

} // namespace bsgen
