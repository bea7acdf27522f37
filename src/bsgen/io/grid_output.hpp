#pragma once
// Files of `bsgen generate`: the final grid for ParaView and the JSON report.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bsgen/io/vtu.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/report/grid_report.hpp"

namespace bsgen::io {

/// The final grid as .vtu data (metres): every triangle, masked ones included, with cell data `block` (fragment
/// index), `mask` (0 active, 1 masked), `quality` (mean ratio), `cfl` (CFL quotient, NaN where dry) and point data
/// `depth`, `boundary_kind` (BoundaryKind of active-boundary nodes, 0 elsewhere), `tide_amplitude_<name>` and
/// `tide_phase_<name>` per constituent (open-sea nodes; 0 elsewhere), `on_skeleton` (1 on block sides and corners).
VtuData grid_vtu(const GeneratedGrid& g, const GridReport& r);

/// Writes grid.vtu, overview.png (fragments in colour, masked triangles red, the coastline) and report.json (`report`
/// plus `files` and `coordinates`) into `dir` (created if needed); each file whole or not at all. Returns the paths
/// written.
std::vector<std::string> write_generated_grid(const std::filesystem::path& dir, const GeneratedGrid& g,
                                              const GridReport& r, nlohmann::json report);

} // namespace bsgen::io
