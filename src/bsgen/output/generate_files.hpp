#pragma once
// `bsgen generate` as library calls: generate → measure → write, in one call (generate_grid_files, the CLI) or in two
// (generate_measured_grid, then write_measured_grid: the Python module, which hands the grid over in between).

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bsgen/core/progress.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/output/grid_writer.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/pipeline/options.hpp"
#include "bsgen/report/grid_report.hpp"

namespace bsgen::output {

/// A generated grid and its measures against the input.
struct MeasuredGrid {
  GeneratedGrid grid; ///< the grid and what each stage did
  GridReport report;  ///< its measures against the input, the topology audit included
  /// report.json as far as it is known before writing: every measure, the topology, what cannot be represented and
  /// the input file; the writers add their entries, `notes`, `files`, `coordinates` and `bsgen_version`.
  nlohmann::json report_json;
};

/// Runs generate_grid on `mesh.metric` (with its fort.15 and fort.17 as forcing sources) and measures the grid
/// against the input: report.json's figures, the coastline fidelity and the topology audit. Throws what
/// generate_grid throws, and what `progress` throws (e.g. Cancelled), which ends the run.
MeasuredGrid generate_measured_grid(const io::LoadedMesh& mesh, const Options& options, Progress* progress = nullptr);

/// Writes `m` into `dir` with write_generated_grid: every file of grid_writers() (or of context.formats), config.toml
/// when context.config_toml is set, report.json. The context's name (the mesh file's stem), input_crs, fort15, fort17
/// and input are taken from `mesh`, which must be the one `m` was generated from; `notes` (optional) receives one
/// line per output skipped or changed. Returns the files written, relative to `dir`, in report.json's order. Throws
/// what the writers throw, and OptionError for an unknown format.
std::vector<std::string> write_measured_grid(const io::LoadedMesh& mesh, const MeasuredGrid& m,
                                             const std::filesystem::path& dir, OutputContext context,
                                             std::vector<std::string>* notes = nullptr);

/// What generate_grid_files produced.
struct GridFilesResult {
  GeneratedGrid grid;             ///< the grid and what each stage did
  GridReport report;              ///< its measures against the input, the topology audit included
  std::vector<std::string> files; ///< the files written, relative to the folder, in report.json's order
  std::vector<std::string> notes; ///< one line per output skipped or changed that the user should hear of
};

/// generate_measured_grid, then write_measured_grid into `dir` with `context`. Throws what either throws.
GridFilesResult generate_grid_files(const io::LoadedMesh& mesh, const Options& options,
                                    const std::filesystem::path& dir, OutputContext context,
                                    Progress* progress = nullptr);

} // namespace bsgen::output
