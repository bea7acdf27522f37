#pragma once
// ADCIRC's Carte Parallelogrammatique Projection (CPP) between longitude/latitude and metres, and the detection of
// geographic input (paper §1; notes §1.3).

#include <optional>
#include <vector>

#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

/// Forward CPP: lon/lat in degrees → metres, x = R(λ−λ0)cos φ0, y = Rφ (angles in radians). No longitude wrapping,
/// so that cpp_inverse(cpp_forward(p)) == p up to rounding. Throws OptionError if |φ0| ≥ 90° or R ≤ 0.
Vec2 cpp_forward(const CppProjection& projection, Vec2 lonlat_deg);

/// Inverse CPP: metres → lon/lat in degrees. Same preconditions and errors as cpp_forward.
Vec2 cpp_inverse(const CppProjection& projection, Vec2 xy_m);

/// Whether the node coordinates of `mesh` are longitude/latitude in degrees.
///
/// When `fort15_ics` is given it is authoritative: ICS 1 → false (Cartesian); 2 (CPP) and 20–24 (ADCIRC's other
/// spherical options) → true; any other value throws OptionError.
/// Otherwise a heuristic (the file does not say): true iff the mesh has nodes and triangles, every x ∈ [−360, 360] and
/// y ∈ [−90, 90], the bounding box has a positive extent in both directions but spans at most 360° × 180°, and the
/// mean triangle edge length (every triangle side counted) is below 5 (degrees). Metric meshes (UTM, CPP, local
/// metres ≥ a few hundred m) fail the range test. A tiny metric mesh whose coordinates all lie below 90 m passes the
/// heuristic, which is why a fort.15 ICS, when available, must be passed and wins.
bool looks_geographic(const OceanMesh& mesh, std::optional<int> fort15_ics = std::nullopt);

/// Projects a Geographic mesh to metres with the CPP; the result has crs.kind = ProjectedCpp and keeps depths,
/// triangles (orientation is preserved: the map is orientation-preserving) and segments.
/// Centre: `centre` if given (fort.15 SLAM0/SFEA0; crs.centre_known = true), else mesh.crs.projection if
/// mesh.crs.centre_known, else the bounding-box centre of the nodes (crs.centre_known = false). λ0 is shifted by a
/// multiple of 360° to lie nearest the mesh's longitudes (so SLAM0 = 265.5 serves a mesh at −98…−80).
/// A mesh that is not Geographic (Cartesian or already ProjectedCpp) is returned unchanged.
/// Throws OptionError if the centre latitude has |φ0| ≥ 90°.
OceanMesh project_to_metres(const OceanMesh& geo, std::optional<CppProjection> centre = std::nullopt);

/// Inverse of project_to_metres: a ProjectedCpp mesh back to Geographic (crs.projection and centre_known kept).
/// Any other mesh is returned unchanged.
OceanMesh unproject(const OceanMesh& metric);

/// Points in metres of the pipeline's working system back to the coordinates of the input file: cpp_inverse for
/// ProjectedCpp, unchanged for Cartesian and Geographic. For writers.
std::vector<Vec2> to_input_coordinates(const CoordinateSystem& crs, const std::vector<Vec2>& points);

} // namespace bsgen
