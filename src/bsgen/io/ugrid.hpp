#pragma once
// UGRID-1.0 NetCDF file of the final grid (issue 5 item 4), for QGIS (MDAL), xugrid and ParaView.

#include <string>
#include <vector>

#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/pipeline/generate.hpp"

namespace bsgen::io {

/// Writes the whole final grid g.grid, masked triangles included (viewers filter with `mesh2d_mask`), as a UGRID-1.0
/// 2D mesh in a NetCDF classic 64-bit-offset file (no timestamps in it, so equal grids give identical bytes):
///  - dimensions mesh2d_nNodes, mesh2d_nFaces, mesh2d_nMax_face_nodes (= 3);
///  - `mesh2d` (int): cf_role mesh_topology, topology_dimension 2, node_coordinates "mesh2d_node_x mesh2d_node_y",
///    face_node_connectivity mesh2d_face_nodes, face_dimension mesh2d_nFaces;
///  - mesh2d_node_x / _y (double, metres of the working system; standard_name projection_x/y_coordinate, units m);
///    when the input was lon/lat (input_crs kind Geographic or ProjectedCpp) also mesh2d_node_lon / _lat (cpp_inverse
///    with input_crs.projection; standard_name longitude / latitude, units degrees_east / degrees_north);
///  - mesh2d_face_nodes (int, nFaces × 3, counter-clockwise): cf_role face_node_connectivity, start_index 0,
///    _FillValue −1;
///  - node variable mesh2d_node_z (double, depth positive down, units m);
///  - face variables mesh2d_fragment (int), mesh2d_rank (int; only when `rank` is not empty), mesh2d_mask (byte,
///    0 active, 1 masked), mesh2d_quality (double); all with location face / node and mesh mesh2d;
///  - global attributes Conventions "CF-1.8 UGRID-1.0", title, source "bsgen".
/// input_crs: the coordinate system of the input (LoadedMesh::input.crs); null: g.blocks.simplified.crs.
/// Written to "<path>.tmp-<pid>" and renamed, so the file appears whole or not at all.
/// Throws std::invalid_argument when rank is neither empty nor one entry per fragment, or quality or adapt.active
/// has not one entry per triangle; std::runtime_error with nc_strerror's text on any NetCDF error (e.g. the folder
/// does not exist).
void write_ugrid(const std::string& path, const GeneratedGrid& g, const std::vector<int>& rank,
                 const std::vector<double>& quality, const CoordinateSystem* input_crs = nullptr);

} // namespace bsgen::io
