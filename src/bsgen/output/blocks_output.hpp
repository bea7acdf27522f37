#pragma once
// Files of `bsgen blocks`: the coarse stages for ParaView and Gmsh, and a JSON summary.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bsgen/pipeline/block_structure.hpp"

namespace bsgen::output {

/// The block-structure summary written as blocks.json: `blocks`, `quads`, `quad_quality` {min, mean} (Blossom-Quad
/// η), `quad_condition` {min, mean}, `nonconvex_quads`, `invalid_quads` (all of the final, smoothed quads),
/// `before_smoothing` (the same of the raw Blossom-Quad result), `simplified` / `remeshed` triangle counts and
/// mean-ratio quality {min, mean}, remeshing iterations, matching figures, `timings_s` per stage.
nlohmann::json block_structure_json(const BlockStructure& bs);

/// Writes into `dir` (created if needed): simplified.vtu, remeshed.vtu (metres; cell data mean_ratio and
/// boundary_kind), quads.vtu (metres; cell data blossom_quality, condition_quality, convex), quads.msh (Gmsh 4.1
/// quadrangles in the input's coordinates: lon/lat when `metric_crs` is ProjectedCpp; boundary lines in the input's
/// physical groups when `input`, the metric input mesh, is given, else in groups per kind; node data "depth":
/// output/gmsh_blocks.hpp) and blocks.json (`summary` plus `files`, `coordinates` and `bsgen_version`). Every file is
/// written whole or not at all. Returns the paths written.
std::vector<std::string> write_block_structure(const std::filesystem::path& dir, const BlockStructure& bs,
                                               const CoordinateSystem& metric_crs, nlohmann::json summary,
                                               const OceanMesh* input = nullptr);

} // namespace bsgen::output
