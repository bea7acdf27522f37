#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "bsgen/output/blocks_output.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "commands.hpp"
#include "progress_bar.hpp"

namespace bsgen::cli {

Action add_blocks_command(CLI::App& app, const Common& common) {
  struct State {
    std::string mesh, out, component = "all";
    LoadArgs load;
    Options options;
    bool force = false;
  };
  auto s = std::make_shared<State>();
  auto* blk = app.add_subcommand("blocks", "build the coarse block structure: exactly N_B quad blocks (paper §3)");
  blk->add_option("mesh", s->mesh, "fort.14 or Gmsh .msh")->required();
  blk->add_option("-b,--blocks", s->options.blocks, "N_B, the exact number of quad blocks")
      ->required()
      ->check(at_least(1));
  blk->add_option("-o,--output", s->out,
                  "output folder (simplified.vtu, remeshed.vtu, quads.vtu, quads.msh, "
                  "blocks.json)")
      ->required();
  blk->add_flag("--force", s->force,
                "replace an earlier bsgen output folder as a whole (a folder bsgen did not write is never replaced)");
  blk->add_option("--close-channels", s->options.simplify.close_channels_elements,
                  "close dead-end channels narrower than this many elements of the default block grid (U = 128) "
                  "before simplifying (0 = keep them, as the paper)")
      ->capture_default_str()
      ->check(between(0.0, 100.0));
  blk->add_option("--component", s->component,
                  "a mesh of several separate water bodies: all (the blocks shared among them by area) or largest")
      ->capture_default_str()
      ->check(CLI::IsMember({"all", "largest"}));
  add_load_options(blk, s->load);
  return [s, &common] {
    s->options.components = s->component == "largest" ? ComponentMode::Largest : ComponentMode::All;
    s->options.validate();
    check_readable_file(s->mesh, "mesh");
    output::OutputFolder folder(s->out, s->force, output_rules());
    Diagnostics diag;
    const auto lm = io::load_mesh(s->mesh, load_options(s->load), diag);
    print_warnings(diag, common);
    ProgressBar bar(common.quiet);
    const BlockStructure bs = build_block_structure(lm.metric, s->options, &bar);
    nlohmann::json summary = output::block_structure_json(bs);
    summary["input"] = {{"file", s->mesh}, {"triangles", lm.input.num_triangles()}, {"nodes", lm.input.num_nodes()}};
    summary["blocks"] = s->options.blocks;
    output::write_block_structure(folder.staging(), bs, lm.metric.crs, summary, &lm.metric);
    folder.commit();
    if (!common.quiet) {
      const auto& q = bs.quad_smoothing.after;
      std::cout << fmt::format("wrote {}/: {} quad blocks, quality eta min {:.3f} mean {:.3f}, {} non-convex\n", s->out,
                               bs.quads.quads.size(), q.min_blossom, q.mean_blossom, q.nonconvex);
    }
    return 0;
  };
}

} // namespace bsgen::cli
