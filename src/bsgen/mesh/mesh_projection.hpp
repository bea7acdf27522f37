#pragma once
// Geographic meshes: whether a mesh is longitude/latitude, and the mesh projected to metres with ADCIRC's CPP and back
// (geometry/projection.hpp for points).

#include <optional>

#include "bsgen/geometry/projection.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

/// Whether the node coordinates of `mesh` are longitude/latitude in degrees.
///
/// When `fort15_ics` is given it is authoritative: ICS 1 → false (Cartesian); 2 (CPP) and 20–24 (ADCIRC's other
/// spherical options) → true; any other value throws OptionError.
/// Otherwise a heuristic (the file does not say): true iff the mesh has nodes and triangles, every x ∈ [−360, 360] and
/// y ∈ [−90, 90], the bounding box has a positive extent in both directions but spans at most 360° × 180°, and the
/// mean triangle edge length (every triangle side counted) is below 5 (degrees). Metric meshes (UTM, CPP, local
/// metres ≥ a few hundred m) fail the range test. A tiny metric mesh whose coordinates all lie below 90 m passes the
/// heuristic, which is why a fort.15 ICS, when available, must be passed and wins. Longitudes are measured across the
/// seam of their convention (unwrap_longitudes), so a domain that crosses the 180° meridian passes.
bool looks_geographic(const OceanMesh& mesh, std::optional<int> fort15_ics = std::nullopt);

/// Projects a Geographic mesh to metres with the CPP; the result has crs.kind = ProjectedCpp and keeps depths,
/// triangles (orientation is preserved: the map is orientation-preserving) and segments.
/// Centre: `centre` if given (fort.15 SLAM0/SFEA0; crs.centre_known = true), else mesh.crs.projection if
/// mesh.crs.centre_known, else the bounding-box centre of the nodes (crs.centre_known = false). λ0 is shifted by a
/// multiple of 360° to lie nearest the mesh's longitudes (so SLAM0 = 265.5 serves a mesh at −98…−80).
/// A domain that crosses the seam of its longitude convention (unwrap_longitudes) is projected from the continued
/// longitudes (centre: the middle of their range) and its projection gets lon_wrap_min, so that the inverse returns
/// the file's convention.
/// A mesh that is not Geographic (Cartesian or already ProjectedCpp) is returned unchanged.
/// Throws InputError (naming no file) for a mesh that wraps round the globe or has a node at a pole, where the CPP
/// cannot work; OptionError if the centre latitude has |φ0| ≥ 90°.
OceanMesh project_to_metres(const OceanMesh& geo, std::optional<CppProjection> centre = std::nullopt);

/// Inverse of project_to_metres: a ProjectedCpp mesh back to Geographic (crs.projection and centre_known kept).
/// Any other mesh is returned unchanged.
OceanMesh unproject(const OceanMesh& metric);

/// A Geographic mesh whose longitudes the reader continued across its convention's seam (crs.projection.lon_wrap_min
/// set) with them back in [lon_wrap_min, lon_wrap_min + 360), as the file had them; any other mesh unchanged. For
/// writing the input mesh itself (`bsgen convert`).
OceanMesh in_file_longitudes(const OceanMesh& mesh);

} // namespace bsgen
