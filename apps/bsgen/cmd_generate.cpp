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
#include "generate_options.hpp"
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

} // namespace

Action add_generate_command(CLI::App& app, const Common& common) {
  auto s = std::make_shared<GenerateArgs>();
  CLI::App* gen = add_generate_options(app, *s);
  return [s, gen, &app, &common] {
    check_readable_file(s->mesh, "mesh");
    check_generate_resources(s->options.blocks, s->u, s->mesh); // memory and index limits, before any work
    const Options opt = generate_options(*s);
    const std::optional<BBox> zoom = zoom_box(s->zoom);
    output::OutputFolder folder(s->out, s->force, output_rules()); // before any work: refused folders cost nothing
    Diagnostics diag;
    const auto lm = io::load_mesh(s->mesh, load_options(s->load), diag);
    print_warnings(diag, common);
    ProgressBar bar(common.quiet);
    output::OutputContext ctx;
    ctx.title = grid_title(s->mesh, lm.input.title, s->options.blocks, s->u, s->options.partition.ranks, s->no_masks);
    ctx.drop_outside_stations = s->outside_stations == "drop";
    ctx.stages = s->stages;
    ctx.zoom = zoom;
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
