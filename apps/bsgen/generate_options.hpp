// The options of `bsgen generate` in one place: the CLI's subcommand and the Python module (python/) bind the same
// table, so both accept the same names and refuse bad values with the same messages.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bsgen/geometry/vec2.hpp"
#include "bsgen/pipeline/options.hpp"
#include "commands.hpp"

namespace bsgen::cli {

/// What the options of `generate` are bound to.
struct GenerateArgs {
  std::string mesh, out, balance = "fragments", outside_stations = "move", component = "all";
  LoadArgs load;
  // --no-cfl-raise is a plain flag, not CLI11's negated form ("!--no-cfl-raise" on Options::cfl.enabled): config.toml
  // prints a flag's own value, so a negated flag came out inverted and a rerun from it undid the choice.
  bool no_masks = false, no_cfl_raise = false, stages = false, force = false;
  int u = 128;
  std::vector<double> zoom;
  Options options;
};

/// Adds the subcommand `generate` to `app` with every option of `bsgen generate` bound to `args` (names, checks,
/// defaults and help as `bsgen generate --help` shows them) and returns it.
CLI::App* add_generate_options(CLI::App& app, GenerateArgs& args);

/// The pipeline options for parsed `args`: refine.n from U, masks, balance and components set, validated.
/// Throws OptionError as Options::validate does.
Options generate_options(const GenerateArgs& args);

/// The --zoom box (metres), or none when not given. Throws OptionError unless x1 > x0 and y1 > y0.
std::optional<BBox> zoom_box(const std::vector<double>& zoom);

/// The generate section of a parsed `app`, defaults included, in CLI11's TOML dialect (config.toml): the output
/// folder, --force and the main app's options (verbosity, threads) are left out, so the file describes the grid,
/// not where or how it was run.
std::string effective_config(const CLI::App& app, const CLI::App& gen);

/// grid.14's title line (also grid.nc's title): the tool, the input file `mesh` and its title, and the options that
/// shape the grid. ADCIRC reads the first 80 characters as AGRID; longer input titles are shortened to keep the
/// options.
std::string grid_title(const std::string& mesh, std::string input_title, int blocks, int u, int ranks, bool no_masks);

} // namespace bsgen::cli
