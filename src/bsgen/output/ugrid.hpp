#pragma once
// UGRID-1.0 NetCDF file of the final grid, for QGIS (MDAL), xugrid/xarray and ParaView.

#include <string>
#include <vector>

#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/pipeline/generate.hpp"

namespace bsgen::output {

/// What write_ugrid writes besides the grid.
struct UgridOptions {
  /// The coordinate system of the input (LoadedMesh::input.crs); null: g.blocks.simplified.crs.
  const CoordinateSystem* input_crs = nullptr;
  /// Global `title`; empty: "bsgen block-structured grid".
  std::string title;
};

/// The CF/WKT description of the grid's x/y coordinates (metres): for lon/lat input (kind Geographic or
/// ProjectedCpp) ADCIRC's CPP projection, an equidistant cylindrical projection of a sphere of radius R with
/// standard parallel SFEA0 and central meridian SLAM0 (WKT2 PROJCRS, EPSG method 1029; PROJ "+proj=eqc"); for
/// Cartesian input an engineering CRS in metres (the input's planar system, whose projection the input does not
/// state).
std::string crs_wkt(const CoordinateSystem& crs);
/// The PROJ string of the CPP projection ("+proj=eqc +lat_ts=… +lon_0=… +R=…"); empty for Cartesian input.
std::string crs_proj4(const CoordinateSystem& crs);

/// Writes the whole final grid g.grid, masked triangles included (viewers filter with `mesh2d_mask`), as a UGRID-1.0
/// 2D mesh in a NetCDF classic 64-bit-offset file (no timestamps in it, so equal grids give identical bytes):
///  - dimensions mesh2d_nNodes, mesh2d_nEdges, mesh2d_nFaces, mesh2d_nMax_face_nodes (= 3), Two (= 2);
///  - `mesh2d` (int): cf_role mesh_topology, topology_dimension 2, node_coordinates "mesh2d_node_x mesh2d_node_y",
///    face_coordinates "mesh2d_face_x mesh2d_face_y", face_node_connectivity mesh2d_face_nodes,
///    edge_node_connectivity mesh2d_edge_nodes and the dimension attributes;
///  - `mesh2d_crs` (int): the grid mapping of x/y: crs_wkt (also as `spatial_ref` for GDAL and `wkt` for MDAL);
///    for lon/lat input also grid_mapping_name "equidistant_cylindrical" (CF 1.8 has no name for it; crs_wkt is
///    the definition) with standard_parallel, longitude_of_central_meridian, false_easting, false_northing,
///    earth_radius and `proj4`. Every data variable names it in `grid_mapping`;
///  - mesh2d_node_x / _y, mesh2d_face_x / _y (double, metres; face: the triangle centroid; standard_name
///    projection_x/y_coordinate); for lon/lat input also mesh2d_node_lon / _lat and mesh2d_face_lon / _lat
///    (cpp_inverse; standard_name longitude / latitude), named by the data variables' `coordinates`;
///  - mesh2d_face_nodes (int, nFaces × 3, counter-clockwise): cf_role face_node_connectivity, start_index 0,
///    _FillValue −1; mesh2d_edge_nodes (int, nEdges × 2): every edge once, ordered by (smaller node, larger node),
///    oriented as in its first triangle;
///  - node variables: mesh2d_node_z (bed elevation = −depth, standard_name altitude, positive up: what MDAL/QGIS
///    show as "Bed Elevation"), mesh2d_depth (depth, sea_floor_depth_below_geoid, positive down),
///    mesh2d_node_boundary_kind (byte, as grid.vtu's boundary_kind), and per tidal constituent NAME
///    mesh2d_tide_amplitude_NAME (m) and mesh2d_tide_phase_NAME (degrees) on the open-sea nodes (_FillValue NaN
///    elsewhere; attributes tidal_constituent and frequency in rad/s);
///  - edge variable mesh2d_edge_boundary_kind (byte: the BoundaryKind of active-boundary edges, 0 elsewhere;
///    flag_values / flag_meanings spell the codes out);
///  - face variables mesh2d_fragment (int), mesh2d_rank (int; only when `rank` is not empty), mesh2d_mask (byte,
///    0 active, 1 masked; flag_values / flag_meanings), mesh2d_quality (double); all with location and mesh;
///  - global attributes Conventions "CF-1.8 UGRID-1.0", title, source "bsgen X.Y.Z", bsgen_version, fragments,
///    fragment_nodes_per_side, comment (the coordinates and the boundary-kind codes).
/// Written to "<path>.tmp-<pid>" and renamed, so the file appears whole or not at all.
/// Throws std::invalid_argument when rank is neither empty nor one entry per fragment, or quality or adapt.active
/// has not one entry per triangle; std::runtime_error with nc_strerror's text on any NetCDF error (e.g. the folder
/// does not exist).
void write_ugrid(const std::string& path, const GeneratedGrid& g, const std::vector<int>& rank,
                 const std::vector<double>& quality, const UgridOptions& options);
/// The bytes write_ugrid would write, made in memory (the Python module's Grid.to_xarray reads them without a file).
/// Throws as write_ugrid does.
std::vector<unsigned char> ugrid_bytes(const GeneratedGrid& g, const std::vector<int>& rank,
                                       const std::vector<double>& quality, const UgridOptions& options);
/// Same with only the input's coordinate system (null: g.blocks.simplified.crs).
void write_ugrid(const std::string& path, const GeneratedGrid& g, const std::vector<int>& rank,
                 const std::vector<double>& quality, const CoordinateSystem* input_crs = nullptr);

} // namespace bsgen::output
