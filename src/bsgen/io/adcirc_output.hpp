#pragma once
// ADCIRC files of the final grid (issue 5 item 3): grid.14 with the active triangles and their boundary segments in
// ADCIRC order, in the input's coordinate system, and grid.15: the input fort.15 with the open-boundary forcing
// tables rewritten for the new open-boundary nodes.

#include <string>
#include <vector>

#include "bsgen/adapt/grid_attributes.hpp"
#include "bsgen/io/fort15.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/pipeline/generate.hpp"

namespace bsgen::io {

/// The land-boundary IBTYPE active_mesh gives a River run: 22, the essential specified-flux boundary ADCIRC
/// recommends for river inflow (its flux comes from fort.20, which bsgen does not write).
inline constexpr int kRiverIbtype = 22;

/// The active part of the final grid as an ADCIRC mesh.
///  - Triangles: the active ones (g.adapt.active) in increasing grid-triangle order, counter-clockwise.
///  - Nodes: those used by an active triangle, numbered compactly in increasing grid-node order; depth from g.grid.
///  - Coordinates: back in the input's system: cpp_inverse with input_crs.projection when input_crs.kind is
///    Geographic (as io::load_mesh marks lon/lat input; LoadedMesh::input.crs) or ProjectedCpp, giving crs.kind
///    Geographic; unchanged (metres) for Cartesian. crs keeps input_crs.projection and centre_known.
///  - Segments (source OpenList / LandList), following boundary_loops of the active mesh (domain on the left, as
///    ADCIRC wants: counter-clockwise around the mainland, clockwise around islands). Each edge takes its kind from
///    g.boundary; wall kinds follow the loop: Land and Island become Island on a hole (BoundaryLoop::is_island) and
///    Land on an outer loop. One segment per maximal run of equal kind along each loop. Order: open-sea segments
///    (NOPE, code 0), then the land segments of outer loops, then those of island loops, each group in loop order.
///    IBTYPE: Land 0, Island 1, River kRiverIbtype, Radiation 30; Barrier and Other become Land with IBTYPE 0 (the
///    barrier heights are not known). A loop of one kind: an Island loop is a `closed` segment (ADCIRC closes
///    IBTYPE 1 itself); any other kind lists its first node again at the end (closed = false), so the chain is
///    complete in the file.
/// grid_node_of (if not null) receives, per node of the result, its node index in g.grid.
/// Preconditions: g from generate_grid (adapt.active and boundary.edges match grid.triangles()); the active set is
/// manifold (masking guarantees it). Throws std::invalid_argument on size mismatches or no active triangle,
/// OptionError from cpp_inverse for an invalid projection centre.
OceanMesh active_mesh(const GeneratedGrid& g, const CoordinateSystem& input_crs,
                      std::vector<int>* grid_node_of = nullptr);

/// grid.14: write_fort14 (io/fort14.hpp) of an active_mesh result; named for symmetry with write_grid15.
void write_grid14(const std::string& path, const OceanMesh& active);

/// grid.15: the lines of `input15` verbatim (stations, controls and tail kept as they are), except that with per-node
/// EMO/EFA tables (input15.has_forcing_tables) the tables (forcing_table_lines) are replaced: per NBFR constituent
/// its name line, then one "EMO EFA" line per open-boundary node of `active`, in NETA order (the nodes of the
/// OpenList segments concatenated, as write_fort14 writes them; a repeated node gets its row again). The values are
/// forcing.amplitude / phase_deg of the constituent with the same name (else, when the counts agree, the same
/// index) at grid node grid_node_of[node]. Without tables (DG files keep the forcing in a fort.17) the file is
/// copied unchanged; the new open boundary then needs a new fort.17, which this does not write. A plain flux-boundary
/// section (NFFR) is kept verbatim and no longer matches new river nodes. Written atomically.
/// Throws std::invalid_argument when grid_node_of.size() != active node count, a constituent has no values in
/// `forcing`, or a grid node lies outside the forcing arrays; std::runtime_error if the file cannot be written.
void write_grid15(const std::string& path, const Fort15& input15, const OceanMesh& active, const NodeForcing& forcing,
                  const std::vector<int>& grid_node_of);

} // namespace bsgen::io
