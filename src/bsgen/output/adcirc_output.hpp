#pragma once
// ADCIRC / UTBEST files of the final grid: grid.14 with the active triangles and their boundary segments in ADCIRC
// order, in the input's coordinate system, with the input's boundary types; grid.15: the input fort.15 with the
// open-boundary forcing tables rewritten for the new open-boundary nodes and its stations checked against the grid;
// grid.17: the UTBEST/DG edge file with the forcing per open-sea edge, when the input's forcing was a fort.17.

#include <string>
#include <vector>

#include "bsgen/attributes/grid_attributes.hpp"
#include "bsgen/io/fort15.hpp"
#include "bsgen/io/fort17.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/pipeline/generate.hpp"

namespace bsgen::output {

/// The land-boundary IBTYPE active_mesh gives a River run: 22, the essential specified-flux boundary ADCIRC
/// recommends for river inflow (its flux comes from fort.20, which bsgen does not write).
inline constexpr int kRiverIbtype = 22;

/// What active_mesh takes from the input besides the grid.
struct AdcircOptions {
  /// The input mesh in metres (the one g.coast was built from): its segments' IBTYPEs and barrier columns are kept
  /// (output/segment_sources.hpp). Null: codes from the kinds alone (Land 0, Island 1, River kRiverIbtype, Radiation
  /// 30).
  const OceanMesh* input = nullptr;
  /// The grid.14 title line; empty: "bsgen active grid".
  std::string title;
  /// Receives a sentence for each thing the input had that the grid cannot keep (e.g. internal barrier pairs).
  std::vector<std::string>* notes = nullptr;
};

/// The active part of the final grid as an ADCIRC mesh.
///  - Triangles: the active ones (g.adapt.active) in increasing grid-triangle order, counter-clockwise.
///  - Nodes: those used by an active triangle, numbered compactly in increasing grid-node order; depth from g.grid.
///  - Coordinates: back in the input's system: cpp_inverse with input_crs.projection when input_crs.kind is
///    Geographic (as io::load_mesh marks lon/lat input; LoadedMesh::input.crs) or ProjectedCpp, giving crs.kind
///    Geographic; unchanged (metres) for Cartesian. crs keeps input_crs.projection and centre_known.
///  - Segments (source OpenList / LandList), following boundary_loops of the active mesh (domain on the left, as
///    ADCIRC wants: counter-clockwise around the mainland, clockwise around islands). Each edge takes its kind from
///    g.boundary; wall kinds follow the loop: Land, Island and Other become Island on a hole
///    (BoundaryLoop::is_island) and Land on an outer loop.
///  - IBTYPE per edge, from the input segment the edge follows (options.input; segment_sources): a wall keeps that
///    segment's IBTYPE when the segment is a wall of the same side (mainland or island); a wall that changed sides
///    (a hole cut from the mainland or from the sea, an island merged with the coast) and a wall following no land
///    segment take the input's IBTYPE of its side: the code of most of the input's mainland (island) edges; an input
///    without islands gives islands its mainland code's internal member (0 → 1, 10 → 11, 20 → 21) and the other way
///    round; without land segments 0 and 1. External barriers (3, 13, 23) keep their code and per node the barrier
///    columns of the input node nearest along the contour; internal barriers (4, 24, 5, 25, 64) become walls of
///    the loop's side (their IBCONN pairs do not exist on the new grid; a note says so). River and radiation edges
///    keep an input code of their kind, else kRiverIbtype and 30. Without options.input: Land 0, Island 1.
///  - One segment per maximal run of equal kind and IBTYPE along each loop. Order: open-sea segments (NOPE, code 0),
///    then the land segments of outer loops, then those of island loops, each group in loop order. A loop of one kind
///    and IBTYPE: an internal wall (1, 11, 21) is a `closed` segment (ADCIRC closes it itself); any other lists its
///    first node again at the end (closed = false), so the chain is complete in the file.
/// grid_node_of (if not null) receives, per node of the result, its node index in g.grid.
/// Preconditions: g from generate_grid (adapt.active and boundary.edges match grid.triangles()); the active set is
/// manifold (masking guarantees it); options.input, when given, is the mesh g.coast was built from. Throws
/// std::invalid_argument on size mismatches or no active triangle, OptionError from cpp_inverse for an invalid
/// projection centre.
OceanMesh active_mesh(const GeneratedGrid& g, const CoordinateSystem& input_crs,
                      std::vector<int>* grid_node_of = nullptr, const AdcircOptions& options = {});

/// grid.14: write_fort14 (io/fort14.hpp) of an active_mesh result; named for symmetry with write_grid15.
void write_grid14(const std::string& path, const OceanMesh& active);

/// What write_grid15 does with the input's elevation and velocity stations.
struct Grid15Stations {
  /// Per node of `active`: its position in metres (the grid's coordinates; g.grid.xy[grid_node_of[v]]).
  std::vector<Vec2> xy_m;
  /// The input's coordinate system: stations in lon/lat (ICS 2 on lon/lat input) are projected with its CPP
  /// projection, as `bsgen simulate` does.
  CoordinateSystem input_crs;
  /// A station outside every active triangle: false: moved into the nearest active triangle (to its point nearest
  /// to the station, a tenth of the way towards its centroid; the line keeps its comment, so its name); true: dropped
  /// (its line removed, NSTAE / NSTAV reduced).
  bool drop_outside = false;
  /// Receives one sentence per station moved or dropped.
  std::vector<std::string>* notes = nullptr;
};

/// grid.15: the lines of `input15` verbatim (controls and tail kept as they are), except:
///  - with per-node EMO/EFA tables (input15.has_forcing_tables) the tables (forcing_table_lines) are replaced: per NBFR
///    constituent its name line, then one "EMO EFA" line per open-boundary node of `active`, in NETA order (the nodes
///    of the OpenList segments concatenated, as write_fort14 writes them; a repeated node gets its row again). The
///    values are forcing.amplitude / phase_deg of the constituent with the same name (else, when the counts agree,
///    the same index) at grid node grid_node_of[node]. Without tables (DG files keep the forcing in a fort.17: see
///    write_grid17) the forcing section is kept;
///  - with `stations`: every elevation and velocity station that lies in no active triangle is moved or dropped
///    (Grid15Stations); a moved station's coordinates are written in the file's units (lon/lat for ICS 2 on lon/lat
///    input), the rest of its line kept.
/// A plain flux-boundary section (NFFR) is kept verbatim and no longer matches new river nodes. Written atomically.
/// Throws std::invalid_argument when grid_node_of.size() != active node count, a constituent has no values in
/// `forcing`, a grid node lies outside the forcing arrays, or stations->xy_m has not one entry per active node;
/// std::runtime_error if the file cannot be written.
void write_grid15(const std::string& path, const io::Fort15& input15, const OceanMesh& active,
                  const NodeForcing& forcing, const std::vector<int>& grid_node_of,
                  const Grid15Stations* stations = nullptr);

/// grid.17: fort17_of(active) (output/fort17_writer.hpp) with, per constituent of `forcing` (in its order, which
/// follows the fort.15's), the value of each open-sea edge: the mean of the complex values A·e^{iφ} of its two end
/// nodes (grid_node_of maps them to grid nodes), written as |z| and arg z in [0, 360) degrees, so that a solver that
/// assigns edge values to nodes and back reproduces the grid's node values up to the averaging. Written atomically.
/// Throws std::invalid_argument when grid_node_of.size() != active node count or a node lies outside the forcing
/// arrays; std::runtime_error on I/O failure.
void write_grid17(const std::string& path, const OceanMesh& active, const NodeForcing& forcing,
                  const std::vector<int>& grid_node_of);

} // namespace bsgen::output
