#pragma once
// Files of `bsgen generate`: the final grid for ParaView, QGIS, ADCIRC-style solvers and ExaStencils/GHODDESS, a
// picture and the JSON report.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bsgen/io/fort15.hpp"
#include "bsgen/output/exastencils.hpp"
#include "bsgen/output/grid_writer.hpp"
#include "bsgen/output/vtu.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/report/grid_report.hpp"

namespace bsgen::output {

/// The final grid as .vtu data (metres): every triangle, masked ones included, with cell data `block` (fragment
/// index), `rank`, `mask` (0 active, 1 masked), `quality` (mean ratio), `cfl` (CFL quotient, NaN where dry) and point
/// data `depth`, `boundary_kind` (BoundaryKind of active-boundary nodes, 0 elsewhere), `tide_amplitude_<name>` and
/// `tide_phase_<name>` per constituent (open-sea nodes; 0 elsewhere), `on_skeleton` (1 on block sides and corners).
VtuData grid_vtu(const GeneratedGrid& g, const GridReport& r);

/// The ExaStencils writer's input for a generated grid: its blocks, rank partition, mask codes, fragment side kinds
/// and open-sea forcing, under `name` (<name>.bsg). Points into `g`, which must outlive the result.
ExaStencilsData exastencils_data(const GeneratedGrid& g, const std::string& name);

/// Writes into `dir` (created if needed) with every writer of grid_writers(), each file whole or not at all:
///  - grid.vtu (above), overview.png (blocks coloured by rank, masked triangles red, the coastline), quality.png
///    (histogram of the active triangles' mean ratio); with `stages`: stages.png (input, simplified, remeshed, quad
///    blocks, refined and adapted grid, masked grid: the paper's Fig. 1) and cfl.png (CFL quotient, log scale);
///  - grid.14: the active triangles with open-sea and land/island segments in ADCIRC order, input coordinates, the
///    input's IBTYPEs (active_mesh with context.input);
///  - grid.15: the input fort.15 with the open-boundary forcing tables rewritten for the new nodes and its stations
///    checked against the grid (when given);
///  - grid.17: the UTBEST edge file with the open-sea forcing per edge (when the input came with a fort.17);
///  - grid.nc: UGRID-1.0 mesh2d of all triangles with its CRS, depth, fragment, rank, mask, quality, face centres,
///    edges with boundary kinds and the tides on the nodes (output/ugrid.hpp);
///  - exastencils/: the ExaStencils/GHODDESS files (<name>.bsg, b<rank>_<n>.block, bath, masks, emo/efa) when n − 1
///    is a power of two (else skipped, with the reason in report.json `exastencils`); coordinates in metres;
///  - config.toml: `context.config_toml` (when not empty);
///  - report.json: `report` plus `files` and `coordinates`.
/// Returns the paths written (relative to dir). Throws what the writers throw (std::runtime_error on I/O errors).
std::vector<std::string> write_generated_grid(const std::filesystem::path& dir, const GeneratedGrid& g,
                                              const GridReport& r, nlohmann::json report,
                                              const OutputContext& context = {});

} // namespace bsgen::output
