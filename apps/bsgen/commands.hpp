// The subcommands of the bsgen command line. Each add_*_command registers one subcommand (its options bound to state
// the returned action owns) and returns the action that runs it once parsed. Actions return the exit code and may
// throw bsgen::InputError / OptionError (exit 2, reported by main) or anything else (exit 1).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bsgen/core/error.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/output/output_folder.hpp"

namespace bsgen::cli {

/// Options every subcommand shares (set on the main app, read when the action runs).
struct Common {
  bool quiet = false;   ///< errors only
  bool verbose = false; ///< every warning
  int threads = 0;      ///< OpenMP threads; 0 = all cores
};

using Action = std::function<int()>;

/// The main app's own options, bound to `common`: -q/--quiet, -v/--verbose, --threads, and --config (every option
/// also settable in a TOML file, unknown keys refused). main.cpp and the config fuzz target build the app with it.
void add_main_options(CLI::App& app, Common& common);

Action add_example_command(CLI::App& app, const Common& common);
Action add_info_command(CLI::App& app, const Common& common);
Action add_convert_command(CLI::App& app, const Common& common);
Action add_blocks_command(CLI::App& app, const Common& common);
Action add_generate_command(CLI::App& app, const Common& common);
Action add_simulate_command(CLI::App& app, const Common& common);
Action add_compare_command(CLI::App& app, const Common& common);
Action add_audit_command(CLI::App& app, const Common& common);
Action add_check_command(CLI::App& app, const Common& common);

// ---- helpers shared by the commands (cli_common.cpp) ----

/// The mesh-loading options of info/convert/blocks/generate.
struct LoadArgs {
  std::string forcing;
  bool geographic = false;
  bool cartesian = false;
  double depth = 0.0;
  std::vector<std::string> open_boundary; ///< Gmsh physical groups (tags or names) to read as open sea
};
/// Registers --forcing, --geographic/--cartesian, --depth and --open-boundary on `cmd`.
void add_load_options(CLI::App* cmd, LoadArgs& args);
/// The library's LoadOptions for the parsed LoadArgs.
io::LoadOptions load_options(const LoadArgs& args);

/// Prints the loader's warnings (at most 20 unless --verbose; none with --quiet) to stderr.
void print_warnings(const Diagnostics& diag, const Common& c);

/// Lower-case extension of `p`, with the dot.
std::string lower_ext(const std::filesystem::path& p);

/// Writes a mesh by the output file's extension: .14/.grd (ADCIRC), .msh (Gmsh 4.1), .vtu (ParaView).
/// Throws OptionError for any other extension.
void write_mesh(const OceanMesh& mesh, const std::filesystem::path& out);

// ---- option checks whose messages state the allowed range in words (CLI11's own print the limits of double) ----

/// Greater than 0: "must be greater than 0 (got -1)".
CLI::Validator positive();
/// At least `lo`: "must be at least 1 (got 0)".
CLI::Validator at_least(double lo);
/// In [lo, hi]: "must be between 0 and 1 (got 1.5)".
CLI::Validator between(double lo, double hi);

/// Throws InputError naming `path` with a one-line reason when it is not a readable file: missing, a folder (or
/// anything else that is not a regular file), or not readable (the system's reason). `what` names its role in the
/// message ("mesh", "forcing file", …).
void check_readable_file(const std::string& path, const std::string& what);

/// What counts as an output folder of bsgen for --force: one of report.json, blocks.json, simulate.json, and only
/// names that generate, blocks or simulate write.
output::OutputFolderRules output_rules();

// ---- parse errors (cli_errors.cpp) ----

/// The one-line message for a CLI11 parse error of `args` (argv as main received it, --config moved to the front),
/// in words: an unknown option or command with the nearest valid one ("did you mean --blocks?"), an unknown key of
/// the --config file with the nearest valid key and its line, a range error as the validator says it.
/// `config`: the --config file given, or empty.
std::string parse_error_message(const CLI::App& app, const CLI::ParseError& e, const std::vector<std::string>& args,
                                const std::string& config);

/// The candidate closest to `word` by edit distance (adjacent transpositions count once), when close enough to be a
/// likely typo (at most a third of the word's length, at least 1, or `word` is a prefix of it); else empty.
std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates);

} // namespace bsgen::cli
