#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include <spdlog/spdlog.h>

#include "bsgen/core/version.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/io/gmsh.hpp"
#include "bsgen/output/vtu.hpp"
#include "commands.hpp"

namespace bsgen::cli {

namespace fs = std::filesystem;

void add_main_options(CLI::App& app, Common& common) {
  app.require_subcommand(1);
  // -q, -v, --threads (and --config) are accepted after the command too: a subcommand passes options it does not
  // know to the main app. Set before the subcommands are added, which inherit it.
  app.fallthrough();
  app.set_version_flag("--version", "bsgen " + std::string(version()), "print the version and exit");
  app.add_flag("-q,--quiet", common.quiet, "print errors only");
  app.add_flag("-v,--verbose", common.verbose, "print every warning and more detail");
  app.add_option("--threads", common.threads, "worker threads (default: all cores)")->check(at_least(1));
  // Main options at the top of the file, a command's under [generate] etc. Unknown keys are errors, not silently
  // ignored. `generate` writes the effective file to OUT/config.toml.
  app.set_config("--config", "", "read options from a TOML file (see OUT/config.toml of a generate run)");
  app.allow_config_extras(CLI::config_extras_mode::error);
}

void add_load_options(CLI::App* cmd, LoadArgs& args) {
  cmd->add_option("--forcing", args.forcing, "fort.15 to use (default: the .15 beside the mesh with the same stem)");
  auto* g = cmd->add_flag("--geographic", args.geographic,
                          "coordinates are lon/lat degrees (default: fort.15 ICS, else detected)");
  cmd->add_flag("--cartesian", args.cartesian, "coordinates are metres")->excludes(g);
  cmd->add_option("--depth", args.depth, "depth (m) for .msh input without depth")->check(positive());
  cmd->add_option("--open-boundary", args.open_boundary,
                  "Gmsh physical line groups (tags or names; curve entity tags in a file without physical groups) to "
                  "read as open sea, e.g. --open-boundary 1,3 or --open-boundary ocean")
      ->delimiter(',');
}

io::LoadOptions load_options(const LoadArgs& args) {
  if (!args.forcing.empty()) check_readable_file(args.forcing, "forcing");
  io::LoadOptions opt;
  opt.forcing = args.forcing;
  if (args.geographic) opt.geographic = true;
  if (args.cartesian) opt.geographic = false;
  if (args.depth > 0) opt.gmsh.default_depth = args.depth;
  opt.gmsh.open_boundary = args.open_boundary;
  return opt;
}

void print_warnings(const Diagnostics& diag, const Common& c) {
  if (c.quiet) return;
  const std::size_t shown = c.verbose ? diag.warnings.size() : std::min<std::size_t>(diag.warnings.size(), 20);
  std::cout.flush();
  for (std::size_t i = 0; i < shown; ++i)
    spdlog::warn("{}", diag.warnings[i]);
  if (shown < diag.warnings.size()) spdlog::warn("... {} more warnings (use --verbose)", diag.warnings.size() - shown);
}

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& c : e)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

void write_mesh(const OceanMesh& mesh, const fs::path& out) {
  const std::string e = lower_ext(out);
  if (e != ".14" && e != ".grd" && e != ".msh" && e != ".vtu")
    throw OptionError("output " + out.string() + ": unknown extension (use .14, .msh or .vtu)");
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  if (e == ".14" || e == ".grd")
    io::write_fort14(mesh, out.string());
  else if (e == ".msh")
    io::write_gmsh41(out.string(), mesh);
  else
    output::write_vtu(out.string(), output::vtu_from_mesh(mesh));
}

namespace {

/// The number in `s`, or NaN when it is not one (the conversion then reports it).
double number_of(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' ? v : std::nan("");
}

} // namespace

CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const double v = number_of(s);
        if (std::isnan(v) || v > 0) return {};
        return fmt::format("must be greater than 0 (got {})", s);
      },
      "> 0");
}

CLI::Validator at_least(double lo) {
  return CLI::Validator(
      [lo](std::string& s) -> std::string {
        const double v = number_of(s);
        if (std::isnan(v) || v >= lo) return {};
        return fmt::format("must be at least {} (got {})", lo, s);
      },
      fmt::format(">= {}", lo));
}

CLI::Validator between(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        const double v = number_of(s);
        if (std::isnan(v) || (v >= lo && v <= hi)) return {};
        return fmt::format("must be between {} and {} (got {})", lo, hi, s);
      },
      fmt::format("{} … {}", lo, hi));
}

output::OutputFolderRules output_rules() {
  output::OutputFolderRules r;
  r.markers = {"report.json", "blocks.json", "simulate.json"};
  r.names = {// generate
             "grid.vtu", "grid.14", "grid.15", "grid.17", "grid.nc", "exastencils", "overview.png", "quality.png",
             "stages.png", "cfl.png", "config.toml",
             // blocks
             "simplified.vtu", "remeshed.vtu", "quads.vtu", "quads.msh",
             // simulate
             "stations.csv"};
  return r;
}

void check_readable_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw InputError(path, 0, what + " not found (no such file)");
  if (fs::is_directory(st)) throw InputError(path, 0, "is a folder, not a " + what + " file");
  if (!fs::is_regular_file(st)) throw InputError(path, 0, "is not a regular file (expected a " + what + " file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot be read: " + std::string(std::strerror(errno)));
}

} // namespace bsgen::cli
