#include "generate_options.hpp"

#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "bsgen/core/version.hpp"
#include "bsgen/refine/block_grid.hpp"

namespace bsgen::cli {

CLI::App* add_generate_options(CLI::App& app, GenerateArgs& s) {
  auto* gen = app.add_subcommand("generate", "the whole pipeline: N_B blocks of U triangles each, masked and fitted to "
                                             "the coastline (paper §3–4)");
  gen->add_option("mesh", s.mesh, "fort.14 or Gmsh .msh")->required();
  gen->add_option("-b,--blocks", s.options.blocks, "N_B, the exact number of blocks")->required()->check(at_least(1));
  gen->add_option("-U,--block-elements", s.u,
                  "U, triangles per block: 2·(n−1)² for n nodes per block edge (32, 128, 512, …; default 128)")
      ->check(at_least(2));
  gen->add_flag("--no-masks", s.no_masks, "keep every triangle active and fit the grid boundary to the coast");
  gen->add_option("-P,--ranks", s.options.partition.ranks,
                  "MPI ranks: blocks are split into P spatially compact sets (N_B/P each)")
      ->capture_default_str()
      ->check(at_least(1));
  gen->add_option("--balance", s.balance,
                  "what the rank partition balances: fragments (exactly N_B/P blocks per rank) or active (unmasked "
                  "triangles, for solvers that skip masked cells)")
      ->capture_default_str()
      ->check(CLI::IsMember({"fragments", "active"}));
  gen->add_option("--component", s.component,
                  "a mesh of several separate water bodies: all (the blocks shared among them by area, each at least "
                  "one) or largest (only the largest body)")
      ->capture_default_str()
      ->check(CLI::IsMember({"all", "largest"}));
  gen->add_flag("--stages", s.stages, "also draw stages.png (the six steps of the paper's Fig. 1) and cfl.png");
  gen->add_option("--zoom", s.zoom, "pictures show only x0,y0,x1,y1 (metres, the coordinates of grid.vtu)")
      ->delimiter(',')
      ->expected(4);
  gen->add_flag("--force", s.force,
                "replace an earlier bsgen output folder as a whole (a folder bsgen did not write is never replaced)");
  gen->add_option("-o,--output", s.out,
                  "output folder (grid.vtu, grid.14, grid.15, grid.17, grid.nc, exastencils/, overview.png, "
                  "report.json)")
      ->required();
  gen->add_option("--outside-stations", s.outside_stations,
                  "fort.15 stations outside the new grid: move (to the nearest active triangle, default) or drop; "
                  "either is said on the console")
      ->capture_default_str()
      ->check(CLI::IsMember({"move", "drop"}));
  add_load_options(gen, s.load);
  gen->footer("Examples:\n"
              "  bsgen generate bahamas.14 -b 84 -U 2048 -P 4 -o bahamas_grid      (ExaStencils Bahamas setting)\n"
              "  bsgen generate gulf_of_mexico.14 -b 300 -U 128 -P 12 --stages -o gom   (paper §5.1, Fig. 1)\n"
              "  bsgen generate mediterranean.14 -b 2000 -U 128 --zoom 3.0e6,4.4e6,3.3e6,4.7e6 -o med\n"
              "  bsgen generate north_sea.msh --depth 30 -b 250 --no-masks -o ns   (Gmsh input without depth)\n"
              "  bsgen --config med/config.toml generate -o med2     (repeat a run; config keys: generate.blocks, …)");

  // Algorithm parameters (paper defaults, documented in the options structs). Shown by --help under their groups;
  // settable on the command line and in a --config file ([generate] section).
  const char* adv = "Advanced (paper defaults)";
  Options& o = s.options;
  gen->add_option("--simplify-min-quality", o.simplify.min_mean_ratio,
                  "minimum mean ratio of triangles a simplification collapse creates")
      ->capture_default_str()
      ->check(between(0.0, 1.0))
      ->group(adv);
  gen->add_option("--close-channels", o.simplify.close_channels_elements,
                  "close dead-end channels narrower than this many block-grid elements before simplifying (0 = keep "
                  "them, as the paper)")
      ->capture_default_str()
      ->check(between(0.0, 100.0))
      ->group(adv);
  gen->add_option("--remesh-max-iterations", o.remesh.max_iterations, "isotropic remeshing iterations at most")
      ->capture_default_str()
      ->check(at_least(1))
      ->group(adv);
  gen->add_option("--q-hat", o.adapt.density.q_hat, "mean-ratio floor of the density metric q_d,mrm (paper §4.1: 0.35)")
      ->capture_default_str()
      ->check(between(0.0, 1.0))
      ->group(adv);
  gen->add_option("--outside-size-factor", o.adapt.density.outside_size_factor,
                  "size field multiplier on land before masking (1 = the paper's plain field)")
      ->capture_default_str()
      ->check(between(1.0, 100.0))
      ->group(adv);
  gen->add_option("--density-iterations", o.adapt.density.first.max_iterations,
                  "DMO sweeps with the density metric on the grid before masking, at most")
      ->capture_default_str()
      ->check(at_least(0))
      ->group(adv);
  gen->add_option("--coarse-levels", o.adapt.density.coarse_levels,
                  "coarser grid levels (every second node per block edge) whose density sweeps start the first "
                  "pass (0 = the paper's single level)")
      ->capture_default_str()
      ->check(between(0, 8))
      ->group(adv);
  gen->add_option("--final-density-iterations", o.adapt.density.final_pass.max_iterations,
                  "DMO sweeps with the density metric over the active interior after fitting, at most")
      ->capture_default_str()
      ->check(at_least(0))
      ->group(adv);
  gen->add_option("--fit-rounds", o.adapt.fit.rounds, "boundary-fitting rounds (map, smooth, relax)")
      ->capture_default_str()
      ->check(at_least(0))
      ->group(adv);
  gen->add_option("--slide-q-hat", o.adapt.slide.q_hat, "mean-ratio floor while sliding boundary vertices")
      ->capture_default_str()
      ->check(between(0.0, 1.0))
      ->group(adv);
  gen->add_option("--pull-rounds", o.adapt.pull.rounds,
                  "rounds of pulling the grid boundary from land onto the coast before masking (0 = off)")
      ->capture_default_str()
      ->check(between(0, 100))
      ->group(adv);
  gen->add_option("--vertex-rule-islands-only", o.adapt.mask.vertex_rule_islands_only,
                  "mask a boundary vertex farther from the coast than all its neighbours only near islands "
                  "(false: on every coast, as the paper)")
      ->capture_default_str()
      ->group(adv);
  gen->add_option("--keep-land-closed", o.adapt.mask.keep_land_closed,
                  "never let active triangles join water that the input keeps apart nearby (barriers, jetties, "
                  "necks of land; false: the paper's masking)")
      ->capture_default_str()
      ->group(adv);
  gen->add_option("--closure-distance", o.adapt.mask.closure_distance,
                  "water the input connects within this many local elements counts as one water; farther apart, "
                  "the land between is a barrier that stays closed")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 100.0))
      ->group(adv);
  gen->add_option("--closure-rounds", o.adapt.closure.rounds,
                  "rounds of checking the closure again after fitting (bridges, conflicts, land triangles; 0 = off)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100))
      ->group(adv);
  gen->add_flag("--no-cfl-raise", s.no_cfl_raise,
                "leave the smallest CFL quotients as adaptation left them (no moves towards the CFL target)")
      ->group(adv);
  gen->add_option("--cfl-target-factor", o.cfl.target_factor,
                  "CFL target = this x the input's smallest quotient x min(1, sqrt(3 x input triangles / (N_B*U))); "
                  "interior vertices near active triangles below it move to raise them (0 = no target)")
      ->capture_default_str()
      ->check(between(0.0, 10.0))
      ->group(adv);
  gen->add_option("--polish-quality", o.adapt.polish.quality,
                  "mean-ratio DMO around active triangles below this after fitting (0 = off)")
      ->capture_default_str()
      ->check(between(0.0, 0.99))
      ->group(adv);
  gen->add_option("--clip-quality", o.adapt.clip.quality,
                  "mask coast ears (two edges on the active boundary) below this mean ratio (0 = keep them)")
      ->capture_default_str()
      ->check(between(0.0, 0.99))
      ->group(adv);
  gen->add_option("--release-quality", o.adapt.release.quality,
                  "boundary vertices of active triangles still below this may leave the coast a little (0 = never)")
      ->capture_default_str()
      ->check(between(0.0, 0.99))
      ->group(adv);
  gen->add_option("--partition-passes", o.partition.refinement_passes, "swap passes after the METIS rank partition")
      ->capture_default_str()
      ->check(at_least(0))
      ->group(adv);
  return gen;
}

Options generate_options(const GenerateArgs& s) {
  Options opt = s.options;
  opt.refine.n = nodes_for_block_elements(s.u);
  opt.adapt.masks = !s.no_masks;
  opt.cfl.enabled = !s.no_cfl_raise;
  opt.partition.balance = s.balance == "active" ? BalanceMode::Active : BalanceMode::Fragments;
  opt.components = s.component == "largest" ? ComponentMode::Largest : ComponentMode::All;
  opt.validate();
  return opt;
}

std::optional<BBox> zoom_box(const std::vector<double>& z) {
  if (z.empty()) return std::nullopt;
  if (!(z[2] > z[0] && z[3] > z[1])) throw OptionError("--zoom x0,y0,x1,y1 needs x1 > x0 and y1 > y0");
  BBox box;
  box.add({z[0], z[1]});
  box.add({z[2], z[3]});
  return box;
}

// The output is byte-identical whatever the thread count, and so is this file.
std::string effective_config(const CLI::App& app, const CLI::App& gen) {
  std::string text = "# bsgen effective configuration; rerun: bsgen --config config.toml generate -o OUT\n";
  std::istringstream in(app.config_to_str(true, false));
  const std::string section = gen.get_name() + ".";
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos || line.substr(eq + 1) == "\"\"") continue; // unset, without a default
    const std::string key = line.substr(0, eq);
    const bool top = key.find('.') == std::string::npos;
    if (top ? (key == "quiet" || key == "verbose" || key == "config" || key == "threads") : key.rfind(section, 0) != 0)
      continue;
    if (key == section + "output" || key == section + "force") continue;
    // Flags not given repeat nothing (a false flag in the file still counts as given, which trips exclusions such as
    // --geographic/--cartesian); an option whose value is false (--keep-land-closed false) is repeated.
    const CLI::Option* option = top ? nullptr : gen.get_option_no_throw("--" + key.substr(section.size()));
    const bool flag = option && option->get_expected_max() == 0;
    if (flag && line.substr(eq + 1) == "false") continue;
    text += line + "\n";
  }
  return text;
}

std::string grid_title(const std::string& mesh, std::string input_title, int blocks, int u, int ranks, bool no_masks) {
  const std::string options =
      fmt::format("generate -b {} -U {} -P {}{}", blocks, u, ranks, no_masks ? " --no-masks" : "");
  input_title = input_title.substr(0, input_title.find('!')); // a trailing "! ALPHANUMERIC DESCRIPTOR …" comment
  while (!input_title.empty() &&
         (input_title.back() == ' ' || input_title.back() == '\t' || input_title.back() == '\r'))
    input_title.pop_back();
  input_title.erase(0, std::min(input_title.size(), input_title.find_first_not_of(" \t")));
  const std::string name = std::filesystem::path(mesh).filename().string();
  std::string head = fmt::format("bsgen {} {}", version(), options);
  std::string from = " from " + name;
  if (!input_title.empty()) {
    constexpr std::size_t kMax = 40;
    if (input_title.size() > kMax) input_title = input_title.substr(0, kMax - 3) + "...";
    from += " (" + input_title + ")";
  }
  return head + from;
}

} // namespace bsgen::cli
