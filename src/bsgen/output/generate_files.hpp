#pragma once
// `bsgen generate` as one library call: generate → measure → write.

#include <filesystem>
#include <string>
#include <vector>

#include "bsgen/core/progress.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/output/grid_writer.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/pipeline/options.hpp"
#include "bsgen/report/grid_report.hpp"

namespace bsgen::output {

/// What generate_grid_files produced.
struct GridFilesResult {
  GeneratedGrid grid;             ///< the grid and what each stage did
  GridReport report;              ///< its measures against the input, the topology audit included
  std::vector<std::string> files; ///< the files written, relative to the folder, in report.json's order
  std::vector<std::string> notes; ///< one line per output skipped or changed that the user should hear of
};

/// Runs generate_grid on `mesh.metric` (with its fort.15 and fort.17 as forcing sources), measures the grid against
/// the input (report.json's figures, the coastline fidelity and the topology audit), and writes every file of
/// grid_writers() into `dir` with write_generated_grid. `context` gives the title, pictures and configuration; its
/// name (the mesh file's stem), input_crs, fort15, fort17 and input are taken from `mesh`, and the notes come back in
/// the result. Throws what generate_grid and the writers throw.
GridFilesResult generate_grid_files(const io::LoadedMesh& mesh, const Options& options,
                                    const std::filesystem::path& dir, OutputContext context,
                                    Progress* progress = nullptr);

} // namespace bsgen::output
