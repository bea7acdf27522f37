#pragma once
// What `bsgen simulate` runs on: an unstructured mesh (fort.14 / .msh with its fort.15 / fort.17), or a grid folder
// written by `bsgen generate`:
//  - grid.14: the active triangles in the input's coordinates with open/land/island segments (geometry, depth,
//    boundary kinds);
//  - grid.nc: mesh2d_mask and mesh2d_rank of every grid triangle. grid.14 lists the active triangles in increasing
//    grid-triangle order and its nodes in increasing grid-node order (output/adcirc_output.hpp), so the k-th grid.14
//    triangle is the k-th face with mask 0 and its rank is read there — no geometric matching needed; the node and
//    triangle counts are checked. Its attributes fragments and fragment_nodes_per_side give the block lattice;
//  - forcing: the fort.15 given (default grid.15). When it has EMO/EFA tables they are used (grid.15 holds them for
//    the grid's open nodes); DG-style files keep their per-node forcing in a fort.17, which generate does not
//    rewrite, so the values come from grid.vtu's point arrays tide_amplitude_<name> / tide_phase_<name> (the
//    interpolation generate made), matched to the fort.15 constituents by name.

#include <string>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/solve/lattice.hpp"
#include "bsgen/solve/tidal_forcing.hpp"

namespace bsgen {

struct SimulationInput {
  io::LoadedMesh mesh;
  bool is_grid = false;
  std::vector<int> ranks;  ///< grid folder: rank per grid.14 triangle (empty when grid.nc has none)
  int grid_ranks = 0;      ///< number of ranks of the grid's partition (0: none)
  LatticeLayout lattice;   ///< grid folder with grid.nc: where its faces are among the mesh's cells; else empty
  NodeTide tide;           ///< per node of mesh.input (same numbering as mesh.metric)
  std::string tide_source; ///< "fort.15 tables", "fort.17", "grid.vtu", or "none"
};

/// The input of a run on a mesh already loaded (the Python module's Mesh): the tide per node from its fort.15 tables
/// or fort.17. Throws InputError for forcing tables that do not match the mesh.
SimulationInput simulation_input(io::LoadedMesh mesh, Diagnostics& diag);

/// Loads `path` (a mesh file or a grid folder) with `forcing` (empty: beside the mesh, or grid.15 in a folder).
/// Throws InputError for unreadable or inconsistent files (grid.nc counts that do not match grid.14, missing tide
/// arrays for a constituent), OptionError for a folder without grid.14.
SimulationInput load_simulation_input(const std::string& path, const std::string& forcing, Diagnostics& diag);

} // namespace bsgen
