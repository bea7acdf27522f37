#pragma once
// The writer interface of `bsgen generate`: one format, one function from the grid and its measures to files. A new
// format is one file with such a function, a line in grid_writers() and a test.

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "bsgen/geometry/coordinate_system.hpp"
#include "bsgen/geometry/vec2.hpp"
#include "bsgen/io/fort15.hpp"
#include "bsgen/io/fort17.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/report/grid_report.hpp"

namespace bsgen::output {

/// What the writers need besides the grid.
struct OutputContext {
  std::string name = "grid";          ///< ExaStencils name (<name>.bsg) and picture title prefix
  CoordinateSystem input_crs;         ///< the input's coordinates: grid.14 and grid.nc lon/lat go back to them
  const io::Fort15* fort15 = nullptr; ///< rewritten as grid.15 when given
  const io::Fort17* fort17 = nullptr; ///< the input's fort.17: grid.17 is written when given
  /// The input mesh (metres, the one g.coast was built from): the stage figure, and grid.14 keeps its segments'
  /// IBTYPEs (output/adcirc_output.hpp).
  const OceanMesh* input = nullptr;
  std::string title;                  ///< grid.14 title and grid.nc `title` (empty: a generic one)
  bool drop_outside_stations = false; ///< grid.15: drop fort.15 stations outside the grid instead of moving them
  /// Receives one line per output skipped or changed in a way the user should hear of (ExaStencils files skipped,
  /// stations moved or dropped, boundary types that could not be kept); the CLI prints them.
  std::vector<std::string>* notes = nullptr;
  bool stages = false;      ///< also write stages.png (Fig. 1) and cfl.png
  std::optional<BBox> zoom; ///< detail box (metres, grid.vtu coordinates) for every picture
  std::string config_toml;  ///< the effective configuration, written as config.toml when not empty
  /// The writers to run, by GridWriter::name in any case ("vtu", "adcirc", …); empty: all. report.json (and
  /// config.toml) are written either way.
  std::vector<std::string> formats;
};

/// A writer's input: the folder (exists), the grid, its measures and the context. Writers run side by side: each
/// reads these and writes only its own files.
struct WriterInput {
  const std::filesystem::path& dir;
  const GeneratedGrid& grid;
  const GridReport& report;
  const OutputContext& context;
};

/// What a writer did.
struct WriterResult {
  std::vector<std::string> files;                           ///< written, relative to dir, in listing order
  std::vector<std::string> notes;                           ///< lines the user should read (skipped, changed)
  nlohmann::json report_entries = nlohmann::json::object(); ///< top-level entries it adds to report.json
};

/// One output format.
struct GridWriter {
  std::string_view name;                     ///< the format, for messages
  double relative_cost;                      ///< its usual share of the writing time: the longest start first
  WriterResult (*write)(const WriterInput&); ///< writes each file atomically; throws std::runtime_error on I/O errors
};

/// grid.vtu (see grid_vtu).
WriterResult write_vtu_files(const WriterInput& in);
/// grid.14, and grid.15 / grid.17 when the input came with a fort.15 / fort.17 (output/adcirc_output.hpp).
WriterResult write_adcirc_files(const WriterInput& in);
/// grid.nc, UGRID-1.0 (output/ugrid.hpp).
WriterResult write_ugrid_files(const WriterInput& in);
/// exastencils/ when n − 1 is a power of two, else a note and report.json `exastencils` with the reason.
WriterResult write_exastencils_files(const WriterInput& in);
/// overview.png and quality.png; with context.stages also stages.png and cfl.png.
WriterResult write_picture_files(const WriterInput& in);

/// The writers of `bsgen generate`, in the order report.json lists their files.
std::span<const GridWriter> grid_writers();

/// Whether two writer names are equal ignoring case.
bool same_name(std::string_view a, std::string_view b);

/// Throws OptionError naming the first entry of `formats` that names no writer of grid_writers(), with the names.
void check_formats(const std::vector<std::string>& formats);

} // namespace bsgen::output
