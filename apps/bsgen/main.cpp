// bsgen command line: parses options, reports progress and errors, calls library functions. No algorithm lives here.
//
// Exit codes: 0 success; 2 bad input or impossible options (message "bsgen: error: file:line: problem"); 1 internal
// failure.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <omp.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "bsgen/core/error.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/io/blocks_output.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/io/gmsh.hpp"
#include "bsgen/io/grid_output.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/io/vtu.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/report/grid_report.hpp"
#include "bsgen/report/mesh_info.hpp"
#include "progress_bar.hpp"

namespace fs = std::filesystem;

namespace {

struct Common {
  bool quiet = false;
  bool verbose = false;
  int threads = 0;
};

void print_warnings(const bsgen::Diagnostics& diag, const Common& c) {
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

/// Writes a mesh by the output file's extension: .14/.grd (ADCIRC), .msh (Gmsh 4.1), .vtu (ParaView).
void write_mesh(const bsgen::OceanMesh& mesh, const fs::path& out) {
  const std::string e = lower_ext(out);
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  if (e == ".14" || e == ".grd")
    bsgen::io::write_fort14(mesh, out.string());
  else if (e == ".msh")
    bsgen::io::write_gmsh41(out.string(), mesh);
  else if (e == ".vtu")
    bsgen::io::write_vtu(out.string(), bsgen::io::vtu_from_mesh(mesh));
  else
    throw bsgen::OptionError("output " + out.string() + ": unknown extension (use .14, .msh or .vtu)");
}

void add_load_options(CLI::App* cmd, std::string& forcing, bsgen::io::LoadOptions& opt, bool& geo, bool& cart,
                      double& depth) {
  cmd->add_option("--forcing", forcing, "fort.15 to use (default: the .15 beside the mesh with the same stem)");
  auto* g = cmd->add_flag("--geographic", geo, "coordinates are lon/lat degrees (default: fort.15 ICS, else detected)");
  cmd->add_flag("--cartesian", cart, "coordinates are metres")->excludes(g);
  cmd->add_option("--depth", depth, "depth (m) for .msh input without depth")->check(CLI::PositiveNumber);
  (void)opt;
}

void apply_load_options(const std::string& forcing, bool geo, bool cart, double depth, bsgen::io::LoadOptions& opt) {
  opt.forcing = forcing;
  if (geo) opt.geographic = true;
  if (cart) opt.geographic = false;
  if (depth > 0) opt.gmsh.default_depth = depth;
}

/// n for U = 2·(n−1)² elements per block; OptionError naming the nearest valid U otherwise.
int nodes_for_block_elements(int u) {
  const int m = static_cast<int>(std::lround(std::sqrt(std::max(u, 2) / 2.0)));
  if (u >= 2 && 2 * m * m == u) return m + 1;
  const int lo = std::max(1, m - (2 * m * m > u ? 1 : 0)), hi = lo + 1;
  throw bsgen::OptionError(fmt::format("--block-elements {} is not of the form 2·(n−1)² (nearest: {} or {}; "
                                       "ExaStencils needs n−1 a power of two: 32, 128, 512, 2048)",
                                       u, 2 * lo * lo, 2 * hi * hi));
}

} // namespace

int main(int argc, char** argv) {
  auto logger = spdlog::stderr_color_st("bsgen");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%^%l%$: %v");

  CLI::App app{"bsgen: load-balancing-aware block-structured grids for ocean domains (Zint et al., IMR 2022)"};
  app.require_subcommand(1);
  Common common;
  app.add_flag("-q,--quiet", common.quiet, "print errors only");
  app.add_flag("-v,--verbose", common.verbose, "print every warning and more detail");
  app.add_option("--threads", common.threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);

  // bsgen example
  auto* ex = app.add_subcommand("example", "write a built-in example domain (a real quality mesh made by code)");
  bsgen::ExampleOptions ex_opt;
  std::string ex_out;
  ex->add_option("name", ex_opt.name, "example name")->required()->check(CLI::IsMember(bsgen::example_names()));
  ex->add_option("-o,--output", ex_out, "output mesh (.14, .msh or .vtu)")->required();
  ex->add_option("--size", ex_opt.size_m, "target element size in metres (default: the example's own)")
      ->check(CLI::PositiveNumber);
  ex->add_option("--seed", ex_opt.seed, "random seed of the synthetic shapes");

  // bsgen info
  auto* info = app.add_subcommand("info", "describe a mesh: sizes, coordinates, boundaries, islands, quality, CFL");
  std::string info_mesh, info_forcing;
  bool info_json = false, info_geo = false, info_cart = false;
  double info_depth = 0.0;
  bsgen::io::LoadOptions info_opt;
  info->add_option("mesh", info_mesh, "fort.14 or Gmsh .msh")->required();
  info->add_flag("--json", info_json, "print one JSON object instead of text");
  add_load_options(info, info_forcing, info_opt, info_geo, info_cart, info_depth);

  // bsgen convert
  auto* conv = app.add_subcommand("convert", "read a mesh and write it as .14, .msh or .vtu");
  std::string conv_in, conv_out, conv_forcing;
  bool conv_geo = false, conv_cart = false;
  double conv_depth = 0.0;
  bsgen::io::LoadOptions conv_opt;
  conv->add_option("mesh", conv_in, "input mesh")->required();
  conv->add_option("-o,--output", conv_out, "output mesh (.14, .msh or .vtu; .vtu is written in metres)")->required();
  add_load_options(conv, conv_forcing, conv_opt, conv_geo, conv_cart, conv_depth);

  // bsgen blocks
  auto* blk = app.add_subcommand("blocks", "build the coarse block structure: exactly N_B quad blocks (paper §3)");
  std::string blk_mesh, blk_out = "out", blk_forcing;
  bool blk_geo = false, blk_cart = false;
  double blk_depth = 0.0;
  bsgen::io::LoadOptions blk_opt;
  bsgen::Options options;
  blk->add_option("mesh", blk_mesh, "fort.14 or Gmsh .msh")->required();
  blk->add_option("-b,--blocks", options.blocks, "N_B, the exact number of quad blocks")
      ->required()
      ->check(CLI::PositiveNumber);
  blk->add_option("-o,--output", blk_out,
                  "output folder (simplified.vtu, remeshed.vtu, quads.vtu, quads.msh, "
                  "blocks.json)");
  add_load_options(blk, blk_forcing, blk_opt, blk_geo, blk_cart, blk_depth);

  // bsgen generate
  auto* gen = app.add_subcommand("generate", "the whole pipeline: N_B blocks of U triangles each, masked and fitted to "
                                             "the coastline (paper §3–4)");
  std::string gen_mesh, gen_out = "out", gen_forcing;
  bool gen_geo = false, gen_cart = false, gen_no_masks = false;
  double gen_depth = 0.0;
  int gen_u = 128;
  bsgen::io::LoadOptions gen_opt;
  bsgen::Options gen_options;
  gen->add_option("mesh", gen_mesh, "fort.14 or Gmsh .msh")->required();
  gen->add_option("-b,--blocks", gen_options.blocks, "N_B, the exact number of blocks")
      ->required()
      ->check(CLI::PositiveNumber);
  gen->add_option("-U,--block-elements", gen_u,
                  "U, triangles per block: 2·(n−1)² for n nodes per block edge (32, 128, 512, …; default 128)")
      ->check(CLI::PositiveNumber);
  gen->add_flag("--no-masks", gen_no_masks, "keep every triangle active and fit the grid boundary to the coast");
  gen->add_option("-P,--ranks", gen_options.partition.ranks,
                  "MPI ranks: blocks are split into P spatially compact sets (N_B/P each)")
      ->check(CLI::PositiveNumber);
  std::string gen_balance = "fragments";
  gen->add_option("--balance", gen_balance,
                  "what the rank partition balances: fragments (exactly N_B/P blocks per rank) or active (unmasked "
                  "triangles, for solvers that skip masked cells)")
      ->check(CLI::IsMember({"fragments", "active"}));
  bool gen_stages = false, gen_force = false;
  std::vector<double> gen_zoom;
  gen->add_flag("--stages", gen_stages, "also draw stages.png (the six steps of the paper's Fig. 1) and cfl.png");
  gen->add_option("--zoom", gen_zoom, "pictures show only x0,y0,x1,y1 (metres, the coordinates of grid.vtu)")
      ->delimiter(',')
      ->expected(4);
  gen->add_flag("--force", gen_force, "write into a non-empty output folder");
  gen->add_option("-o,--output", gen_out,
                  "output folder (grid.vtu, grid.14, grid.15, grid.nc, exastencils/, overview.png, report.json)");
  add_load_options(gen, gen_forcing, gen_opt, gen_geo, gen_cart, gen_depth);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (common.quiet) spdlog::set_level(spdlog::level::err);
  if (common.threads > 0) omp_set_num_threads(common.threads);

  bsgen::Diagnostics diag;
  try {
    if (ex->parsed()) {
      bsgen::OceanMesh mesh = bsgen::make_example(ex_opt);
      write_mesh(mesh, ex_out);
      if (!common.quiet)
        std::cout << "wrote " << ex_out << ": example '" << ex_opt.name << "', " << mesh.num_nodes() << " nodes, "
                  << mesh.num_triangles() << " triangles\n";
    } else if (info->parsed()) {
      apply_load_options(info_forcing, info_geo, info_cart, info_depth, info_opt);
      auto lm = bsgen::io::load_mesh(info_mesh, info_opt, diag);
      auto mi = bsgen::compute_mesh_info(lm, diag);
      if (info_json) {
        std::cout << bsgen::to_json(mi).dump(2) << "\n";
      } else {
        print_warnings(diag, common);
        std::cout << bsgen::to_text(mi);
      }
    } else if (blk->parsed()) {
      apply_load_options(blk_forcing, blk_geo, blk_cart, blk_depth, blk_opt);
      options.validate();
      auto lm = bsgen::io::load_mesh(blk_mesh, blk_opt, diag);
      print_warnings(diag, common);
      bsgen::cli::ProgressBar bar(common.quiet);
      const bsgen::BlockStructure bs = bsgen::build_block_structure(lm.metric, options, &bar);
      nlohmann::json summary = bsgen::io::block_structure_json(bs);
      summary["input"] = {{"file", blk_mesh}, {"triangles", lm.input.num_triangles()}, {"nodes", lm.input.num_nodes()}};
      summary["blocks"] = options.blocks;
      bsgen::io::write_block_structure(blk_out, bs, lm.metric.crs, summary);
      if (!common.quiet) {
        const auto& q = bs.quad_smoothing.after;
        std::cout << fmt::format("wrote {}/: {} quad blocks, quality eta min {:.3f} mean {:.3f}, {} non-convex\n",
                                 blk_out, bs.quads.quads.size(), q.min_blossom, q.mean_blossom, q.nonconvex);
      }
    } else if (gen->parsed()) {
      apply_load_options(gen_forcing, gen_geo, gen_cart, gen_depth, gen_opt);
      gen_options.refine.n = nodes_for_block_elements(gen_u);
      gen_options.adapt.masks = !gen_no_masks;
      gen_options.partition.balance =
          gen_balance == "active" ? bsgen::BalanceMode::Active : bsgen::BalanceMode::Fragments;
      gen_options.validate();
      if (!gen_zoom.empty() && !(gen_zoom[2] > gen_zoom[0] && gen_zoom[3] > gen_zoom[1]))
        throw bsgen::OptionError("--zoom x0,y0,x1,y1 needs x1 > x0 and y1 > y0");
      if (fs::exists(gen_out) && !(fs::is_directory(gen_out) && fs::is_empty(gen_out)) && !gen_force)
        throw bsgen::OptionError("output folder " + gen_out +
                                 " exists and is not empty (use --force to write into it)");
      auto lm = bsgen::io::load_mesh(gen_mesh, gen_opt, diag);
      print_warnings(diag, common);
      bsgen::cli::ProgressBar bar(common.quiet);
      const bsgen::GeneratedGrid g = bsgen::generate_grid(
          lm.metric, gen_options, &bar, {lm.fort15 ? &*lm.fort15 : nullptr, lm.fort17 ? &*lm.fort17 : nullptr});
      const bsgen::GridReport r = bsgen::measure_grid(g, lm.metric);
      nlohmann::json report = bsgen::report_json(r, g);
      report["input"]["file"] = gen_mesh;
      bsgen::io::OutputContext ctx;
      ctx.name = fs::path(gen_mesh).stem().string();
      ctx.input_crs = lm.input.crs;
      ctx.fort15 = lm.fort15 ? &*lm.fort15 : nullptr;
      ctx.input = &lm.metric;
      ctx.stages = gen_stages;
      if (!gen_zoom.empty()) {
        bsgen::BBox box;
        box.add({gen_zoom[0], gen_zoom[1]});
        box.add({gen_zoom[2], gen_zoom[3]});
        ctx.zoom = box;
      }
      bsgen::io::write_generated_grid(gen_out, g, r, report, ctx);
      if (!common.quiet) {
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
            gen_out, bsgen::exastencils_compatible(r.nodes_per_block_edge) ? "exastencils/, " : "", r.blocks,
            r.elements_per_block, r.nodes_per_block_edge, r.triangles, r.active_triangles, 100 * r.masked_fraction,
            r.active_quality.min, r.active_quality.mean, r.input_quality.min, r.input_quality.mean,
            r.all_quality.inverted, r.triangles, r.active_cfl.min, r.active_cfl.max, r.input_cfl.min, r.input_cfl.max,
            f.grid_to_coast.p95_relative, f.coast_to_grid.p95_relative, f.islands.visible, f.islands.resolvable,
            f.islands.islands, g.partition.ranks,
            g.partition.fragments_per_rank.empty() ? 0 : g.partition.fragments_per_rank[0], g.partition.shared_sides,
            g.index_partition.shared_sides, g.partition.active_imbalance, g.total_seconds);
      }
    } else if (conv->parsed()) {
      apply_load_options(conv_forcing, conv_geo, conv_cart, conv_depth, conv_opt);
      auto lm = bsgen::io::load_mesh(conv_in, conv_opt, diag);
      print_warnings(diag, common);
      const bool vtu = lower_ext(conv_out) == ".vtu";
      write_mesh(vtu ? lm.metric : lm.input, conv_out);
      if (!common.quiet) std::cout << "wrote " << conv_out << "\n";
    }
  } catch (const bsgen::InputError& e) {
    print_warnings(diag, common);
    spdlog::error("{}", e.what());
    return 2;
  } catch (const bsgen::OptionError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return 1;
  }
  return 0;
}
