#include <cmath>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "bsgen/core/resource_limits.hpp"
#include "bsgen/io/grid_output.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/report/grid_report.hpp"
#include "commands.hpp"
#include "progress_bar.hpp"

namespace bsgen::cli {

namespace fs = std::filesystem;

namespace {

/// n for U = 2·(n−1)² elements per block; OptionError naming the nearest valid U otherwise.
int nodes_for_block_elements(int u) {
  const int m = static_cast<int>(std::lround(std::sqrt(std::max(u, 2) / 2.0)));
  if (u >= 2 && 2 * m * m == u) return m + 1;
  const int lo = std::max(1, m - (2 * m * m > u ? 1 : 0)), hi = lo + 1;
  throw OptionError(fmt::format("--block-elements {} is not of the form 2·(n−1)² (nearest: {} or {}; "
                                "ExaStencils needs n−1 a power of two: 32, 128, 512, 2048)",
                                u, 2 * lo * lo, 2 * hi * hi));
}

void print_summary(const std::string& out, const GeneratedGrid& g, const GridReport& r) {
  const auto& f = r.fidelity;
  std::cout << fmt::format(
      "\nwrote {}/ (grid.vtu, grid.14, grid.nc, {}overview.png, quality.png, report.json)\n"
      "  blocks       {} x {} triangles (n = {}) = {}, {} active, masked {:.1f} %\n"
      "  quality      mean ratio min {:.3f} mean {:.3f} (input {:.3f} / {:.3f}), inverted {} of {}\n"
      "  CFL          {:.1f} - {:.1f} (input {:.1f} - {:.1f})\n"
      "  coastline    grid->coast p95 {:.2f} h, coast->grid p95 {:.2f} h, islands visible {} of {} "
      "resolvable ({} in the input)\n"
      "  ranks        {} x {} blocks, {} shared block sides (index order {}), active imbalance {:.3f}\n"
      "  time         {:.2f} s\n",
      out, exastencils_compatible(r.nodes_per_block_edge) ? "exastencils/, " : "", r.blocks, r.elements_per_block,
      r.nodes_per_block_edge, r.triangles, r.active_triangles, 100 * r.masked_fraction, r.active_quality.min,
      r.active_quality.mean, r.input_quality.min, r.input_quality.mean, r.all_quality.inverted, r.triangles,
      r.active_cfl.min, r.active_cfl.max, r.input_cfl.min, r.input_cfl.max, f.grid_to_coast.p95_relative,
      f.coast_to_grid.p95_relative, f.islands.visible, f.islands.resolvable, f.islands.islands, g.partition.ranks,
      g.partition.fragments_per_rank.empty() ? 0 : g.partition.fragments_per_rank[0], g.partition.shared_sides,
      g.index_partition.shared_sides, g.partition.active_imbalance, g.total_seconds);
}

} // namespace

Action add_generate_command(CLI::App& app, const Common& common) {
  struct State {
    std::string mesh, out = "out", balance = "fragments";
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
  gen->add_option("-b,--blocks", s->options.blocks, "N_B, the exact number of blocks")
      ->required()
      ->check(CLI::PositiveNumber);
  gen->add_option("-U,--block-elements", s->u,
                  "U, triangles per block: 2·(n−1)² for n nodes per block edge (32, 128, 512, …; default 128)")
      ->check(CLI::PositiveNumber);
  gen->add_flag("--no-masks", s->no_masks, "keep every triangle active and fit the grid boundary to the coast");
  gen->add_option("-P,--ranks", s->options.partition.ranks,
                  "MPI ranks: blocks are split into P spatially compact sets (N_B/P each)")
      ->check(CLI::PositiveNumber);
  gen->add_option("--balance", s->balance,
                  "what the rank partition balances: fragments (exactly N_B/P blocks per rank) or active (unmasked "
                  "triangles, for solvers that skip masked cells)")
      ->check(CLI::IsMember({"fragments", "active"}));
  gen->add_flag("--stages", s->stages, "also draw stages.png (the six steps of the paper's Fig. 1) and cfl.png");
  gen->add_option("--zoom", s->zoom, "pictures show only x0,y0,x1,y1 (metres, the coordinates of grid.vtu)")
      ->delimiter(',')
      ->expected(4);
  gen->add_flag("--force", s->force, "write into a non-empty output folder");
  gen->add_option("-o,--output", s->out,
                  "output folder (grid.vtu, grid.14, grid.15, grid.nc, exastencils/, overview.png, report.json)");
  add_load_options(gen, s->load);

  return [s, gen, &common] {
    check_generate_resources(s->options.blocks, s->u, s->mesh); // memory and index limits, before any work
    Options& opt = s->options;
    opt.refine.n = nodes_for_block_elements(s->u);
    opt.adapt.masks = !s->no_masks;
    opt.partition.balance = s->balance == "active" ? BalanceMode::Active : BalanceMode::Fragments;
    opt.validate();
    const auto& z = s->zoom;
    if (!z.empty() && !(z[2] > z[0] && z[3] > z[1])) throw OptionError("--zoom x0,y0,x1,y1 needs x1 > x0 and y1 > y0");
    if (fs::exists(s->out) && !(fs::is_directory(s->out) && fs::is_empty(s->out)) && !s->force)
      throw OptionError("output folder " + s->out + " exists and is not empty (use --force to write into it)");
    Diagnostics diag;
    const auto lm = io::load_mesh(s->mesh, load_options(s->load), diag);
    print_warnings(diag, common);
    ProgressBar bar(common.quiet);
    const GeneratedGrid g =
        generate_grid(lm.metric, opt, &bar, {lm.fort15 ? &*lm.fort15 : nullptr, lm.fort17 ? &*lm.fort17 : nullptr});
    const GridReport r = measure_grid(g, lm.metric);
    nlohmann::json report = report_json(r, g);
    report["input"]["file"] = s->mesh;
    io::OutputContext ctx;
    ctx.name = fs::path(s->mesh).stem().string();
    ctx.input_crs = lm.input.crs;
    ctx.fort15 = lm.fort15 ? &*lm.fort15 : nullptr;
    ctx.input = &lm.metric;
    ctx.stages = s->stages;
    if (!z.empty()) {
      BBox box;
      box.add({z[0], z[1]});
      box.add({z[2], z[3]});
      ctx.zoom = box;
    }
    (void)gen;
    io::write_generated_grid(s->out, g, r, report, ctx);
    if (!common.quiet) print_summary(s->out, g, r);
    return 0;
  };
}

} // namespace bsgen::cli
