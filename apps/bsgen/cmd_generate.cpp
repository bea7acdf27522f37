#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include <fmt/format.h>

#include <spdlog/spdlog.h>

#include "bsgen/core/resource_limits.hpp"
#include "bsgen/core/version.hpp"
#include "bsgen/output/generate_files.hpp"
#include "bsgen/output/output_folder.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/report/grid_report.hpp"
#include "commands.hpp"
#include "progress_bar.hpp"

namespace bsgen::cli {

namespace fs = std::filesystem;

namespace {

/// The files written, top-level only ("exastencils/" once for the folder).
std::string file_list(const std::vector<std::string>& files) {
  std::string s;
  std::string last_dir;
  for (const std::string& f : files) {
    const auto slash = f.find('/');
    const std::string item = slash == std::string::npos ? f : f.substr(0, slash + 1);
    if (item == last_dir) continue;
    if (slash != std::string::npos) last_dir = item;
    s += (s.empty() ? "" : ", ") + item;
  }
  return s;
}

/// The summary's words on the CFL target: met, or missed by how many triangles and where the smallest one is.
std::string cfl_target_text(const GeneratedGrid& g, const GridReport& r) {
  if (!(g.cfl.target > 0.0)) return "";
  if (!(r.active_cfl.min < g.cfl.target)) return fmt::format(", target {:.1f} met", g.cfl.target);
  std::string where;
  if (r.active_cfl_argmin >= 0) {
    const nlohmann::json at = place_json(r.active_cfl_min_at, g);
    where = at.contains("lon")
                ? fmt::format(" (smallest at lon {:.4f}, lat {:.4f})", at["lon"].get<double>(), at["lat"].get<double>())
                : fmt::format(" (smallest at x {:.0f}, y {:.0f})", at["x"].get<double>(), at["y"].get<double>());
  }
  return fmt::format(", target {:.1f} MISSED by {} triangles{}", g.cfl.target, r.below_cfl_target, where);
}

void print_summary(const std::string& out, const std::vector<std::string>& files, const GeneratedGrid& g,
                   const GridReport& r) {
  const auto& f = r.fidelity;
  const auto& t = r.topology;
  const auto barriers = unrepresentable_json(t, g)["barriers"].get<int>();
  std::cout << fmt::format(
      "\nwrote {}/ ({})\n"
      "  blocks       {} x {} triangles (n = {}) = {}, {} active, masked {:.1f} %\n"
      "  quality      mean ratio min {:.3f} mean {:.3f} (input {:.3f} / {:.3f}), inverted {} of {}\n"
      "  CFL          {:.1f} - {:.1f}, 0.1 % quantile {:.1f} (input {:.1f} - {:.1f}){}\n"
      "  coastline    grid->coast p95 {:.2f} h, coast->grid p95 {:.2f} h\n"
      "  topology     {} (audited against the input): folds {}, land triangles {}, shortcuts {}, spurious holes "
      "{}, resolvable islands covered {} of {} ({} in the input)\n"
      "  too small    {} barriers kept closed by masking, {} straits closed, {} islands (report.json: "
      "unrepresentable)\n"
      "  ranks        {} x {} blocks, {} shared block sides (index order {}), active imbalance {:.3f}\n"
      "  time         {:.2f} s\n",
      out, file_list(files), r.blocks, r.elements_per_block, r.nodes_per_block_edge, r.triangles, r.active_triangles,
      100 * r.masked_fraction, r.active_quality.min, r.active_quality.mean, r.input_quality.min, r.input_quality.mean,
      r.all_quality.inverted, r.triangles, r.active_cfl.min, r.active_cfl.max, r.active_cfl_p001, r.input_cfl.min,
      r.input_cfl.max, cfl_target_text(g, r), f.grid_to_coast.p95_relative, f.coast_to_grid.p95_relative,
      t.clean() ? "clean" : "NOT CLEAN", t.overlapping_pairs_all, t.land_triangles, t.shortcuts, t.spurious_holes,
      t.covered_islands, t.resolvable_islands, t.input_islands, barriers, t.closed_straits, t.unresolvable_islands,
      g.partition.ranks, g.partition.fragments_per_rank.empty() ? 0 : g.partition.fragments_per_rank[0],
      g.partition.shared_sides, g.index_partition.shared_sides, g.partition.active_imbalance, g.total_seconds);
}

/// The generate section, defaults included, in CLI11's TOML dialect; the output folder, --force and the main app's
/// options (verbosity, threads) are left out so the file describes the grid, not where or how it was run: the output
/// is byte-identical whatever the thread count, and so is this file.
std::string effective_config(const CLI::App& app, const CLI::App& gen) {
  std::string text = "# bsgen effective configuration; rerun: bsgen --config config.toml generate -o OUT\n";
  std::istringstream in(app.config_to_str(true, false));
  const std::string section = gen.get_name() + ".";
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    // Unset options without a default, and flags not given (a false flag in the file still counts as given, which
    // trips exclusions such as --geographic/--cartesian), repeat nothing.
    if (eq == std::string::npos || line.substr(eq + 1) == "\"\"" || line.substr(eq + 1) == "false") continue;
    const std::string key = line.substr(0, eq);
    const bool top = key.find('.') == std::string::npos;
    if (top ? (key == "quiet" || key == "verbose" || key == "config" || key == "threads") : key.rfind(section, 0) != 0)
      continue;
    if (key == section + "output" || key == section + "force") continue;
    text += line + "\n";
  }
  return text;
}

/// grid.14's title line (also grid.nc's title): the tool, the input file and its title, and the options that shape
/// the grid. ADCIRC reads the first 80 characters as AGRID; longer input titles are shortened to keep the options.
std::string grid_title(const std::string& mesh, std::string input_title, int blocks, int u, int ranks, bool no_masks) {
  const std::string options =
      fmt::format("generate -b {} -U {} -P {}{}", blocks, u, ranks, no_masks ? " --no-masks" : "");
  input_title = input_title.substr(0, input_title.find('!')); // a trailing "! ALPHANUMERIC DESCRIPTOR …" comment
  while (!input_title.empty() &&
         (input_title.back() == ' ' || input_title.back() == '\t' || input_title.back() == '\r'))
    input_title.pop_back();
  input_title.erase(0, std::min(input_title.size(), input_title.find_first_not_of(" \t")));
  const std::string name = fs::path(mesh).filename().string();
  std::string head = fmt::format("bsgen {} {}", version(), options);
  std::string from = " from " + name;
  if (!input_title.empty()) {
    constexpr std::size_t kMax = 40;
    if (input_title.size() > kMax) input_title = input_title.substr(0, kMax - 3) + "...";
    from += " (" + input_title + ")";
  }
  return head + from;
}

} // namespace

Action add_generate_command(CLI::App& app, const Common& common) {
  struct State {
    std::string mesh, out, balance = "fragments", outside_stations = "move", component = "all";
    LoadArgs load;
    bool no_masks = false, stages = false, force = false;
    int u = 128;
    std::vector<double> zoom;
    Options options;
  };
  auto s = std::make_shared<State>();
  auto* gen = app.add_subcommand("generate", "the whole pipeline: N_B blocks of U triangles each, masked and fitted to "
                                             "the coastline (paper §3–4)");
  gen->add_option("mesh", s->mesh, "fort.14 or Gmsh .msh")->required();
  gen->add_option("-b,--blocks", s->options.blocks, "N_B, the exact number of blocks")->required()->check(at_least(1));
  gen->add_option("-U,--block-elements", s->u,
                  "U, triangles per block: 2·(n−1)² for n nodes per block edge (32, 128, 512, …; default 128)")
      ->check(at_least(2));
  gen->add_flag("--no-masks", s->no_masks, "keep every triangle active and fit the grid boundary to the coast");
  gen->add_option("-P,--ranks", s->options.partition.ranks,
                  "MPI ranks: blocks are split into P spatially compact sets (N_B/P each)")
      ->capture_default_str()
      ->check(at_least(1));
  gen->add_option("--balance", s->balance,
                  "what the rank partition balances: fragments (exactly N_B/P blocks per rank) or active (unmasked "
                  "triangles, for solvers that skip masked cells)")
      ->capture_default_str()
      ->check(CLI::IsMember({"fragments", "active"}));
  gen->add_option("--component", s->component,
                  "a mesh of several separate water bodies: all (the blocks shared among them by area, each at least "
                  "one) or largest (only the largest body)")
      ->capture_default_str()
      ->check(CLI::IsMember({"all", "largest"}));
  gen->add_flag("--stages", s->stages, "also draw stages.png (the six steps of the paper's Fig. 1) and cfl.png");
  gen->add_option("--zoom", s->zoom, "pictures show only x0,y0,x1,y1 (metres, the coordinates of grid.vtu)")
      ->delimiter(',')
      ->expected(4);
  gen->add_flag("--force", s->force,
                "replace an earlier bsgen output folder as a whole (a folder bsgen did not write is never replaced)");
  gen->add_option("-o,--output", s->out,
                  "output folder (grid.vtu, grid.14, grid.15, grid.17, grid.nc, exastencils/, overview.png, "
                  "report.json)")
      ->required();
  gen->add_option("--outside-stations", s->outside_stations,
                  "fort.15 stations outside the new grid: move (to the nearest active triangle, default) or drop; "
                  "either is said on the console")
      ->capture_default_str()
      ->check(CLI::IsMember({"move", "drop"}));
  add_load_options(gen, s->load);
  gen->footer("Examples:\n"
              "  bsgen generate bahamas.14 -b 84 -U 2048 -P 4 -o bahamas_grid      (ExaStencils Bahamas setting)\n"
              "  bsgen generate gulf_of_mexico.14 -b 300 -U 128 -P 12 --stages -o gom   (paper §5.1, Fig. 1)\n"
              "  bsgen generate mediterranean.14 -b 2000 -U 128 --zoom 3.0e6,4.4e6,3.3e6,4.7e6 -o med\n"
              "  bsgen generate north_sea.msh --depth 30 -b 250 --no-masks -o ns   (Gmsh input without depth)\n"
              "  bsgen --config med/config.toml generate -o med2     (repeat a run; config keys: generate.blocks, …)");

  // Algorithm parameters (paper defaults, documented in the options structs). Shown by --help under their groups;
  // settable on the command line and in a --config file ([generate] section).
  const char* adv = "Advanced (paper defaults)";
  Options& o = s->options;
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
  gen->add_flag("!--no-cfl-raise", o.cfl.enabled,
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

  return [s, gen, &app, &common] {
    check_readable_file(s->mesh, "mesh");
    check_generate_resources(s->options.blocks, s->u, s->mesh); // memory and index limits, before any work
    Options& opt = s->options;
    opt.refine.n = nodes_for_block_elements(s->u);
    opt.adapt.masks = !s->no_masks;
    opt.partition.balance = s->balance == "active" ? BalanceMode::Active : BalanceMode::Fragments;
    opt.components = s->component == "largest" ? ComponentMode::Largest : ComponentMode::All;
    opt.validate();
    const auto& z = s->zoom;
    if (!z.empty() && !(z[2] > z[0] && z[3] > z[1])) throw OptionError("--zoom x0,y0,x1,y1 needs x1 > x0 and y1 > y0");
    output::OutputFolder folder(s->out, s->force, output_rules()); // before any work: refused folders cost nothing
    Diagnostics diag;
    const auto lm = io::load_mesh(s->mesh, load_options(s->load), diag);
    print_warnings(diag, common);
    ProgressBar bar(common.quiet);
    output::OutputContext ctx;
    ctx.title = grid_title(s->mesh, lm.input.title, s->options.blocks, s->u, s->options.partition.ranks, s->no_masks);
    ctx.drop_outside_stations = s->outside_stations == "drop";
    ctx.stages = s->stages;
    if (!z.empty()) {
      BBox box;
      box.add({z[0], z[1]});
      box.add({z[2], z[3]});
      ctx.zoom = box;
    }
    // The effective configuration (every option, defaults included): `bsgen --config OUT/config.toml generate`
    // repeats the run.
    ctx.config_toml = effective_config(app, *gen);
    const output::GridFilesResult run = output::generate_grid_files(lm, opt, folder.staging(), ctx, &bar);
    folder.commit();
    if (!common.quiet) {
      for (const std::string& n : run.notes)
        spdlog::warn("{}", n);
      print_summary(s->out, run.files, run.grid, run.report);
    }
    return 0;
  };
}

} // namespace bsgen::cli
