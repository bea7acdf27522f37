// The pictures of `bsgen generate`: overview.png, quality.png, and with --stages stages.png and cfl.png
// (output/grid_writer.hpp).
#include <fmt/format.h>

#include "bsgen/draw/picture.hpp"
#include "bsgen/output/grid_output.hpp"

namespace bsgen::output {

using namespace bsgen::draw;

namespace {

/// stages.png (input, simplified, remeshed, quad blocks, refined and adapted, masked: the paper's Fig. 1) and cfl.png.
void write_stage_pictures(const WriterInput& in, const PictureStyle& style, WriterResult& res) {
  const GeneratedGrid& g = in.grid;
  const GridReport& r = in.report;
  const OutputContext& context = in.context;
  std::vector<StagePanel> panels;
  if (context.input) panels.push_back({"input", MeshPanel{context.input, nullptr}});
  panels.push_back({"simplified", MeshPanel{&g.blocks.simplified, nullptr}});
  panels.push_back({"remeshed", MeshPanel{&g.blocks.remeshed, nullptr}});
  panels.push_back({"quad blocks", QuadPanel{&g.blocks.quads}});
  panels.push_back({"refined and adapted", GridPanel{&g.grid, {}, {}}});
  panels.push_back({"masked", GridPanel{&g.grid, g.adapt.active, {}}});
  PictureStyle wide = style;
  wide.width = 2400;
  render_stages_png((in.dir / "stages.png").string(), panels, &g.coast, wide, context.name);
  res.files.push_back("stages.png");
  const OceanMesh mesh = to_ocean_mesh(g.grid);
  PictureStyle cfl = style;
  cfl.log_scale = true;
  cfl.value_label = "CFL quotient";
  render_mesh_png(
      (in.dir / "cfl.png").string(), mesh, &r.cfl, &g.coast, cfl,
      fmt::format("{}: CFL quotient Δx/√H, {:.1f} – {:.1f}", context.name, r.active_cfl.min, r.active_cfl.max));
  res.files.push_back("cfl.png");
}

} // namespace

WriterResult write_picture_files(const WriterInput& in) {
  const GeneratedGrid& g = in.grid;
  const GridReport& r = in.report;
  const OutputContext& context = in.context;
  WriterResult res;
  PictureStyle style;
  style.zoom = context.zoom;
  render_grid_png((in.dir / "overview.png").string(), g.grid, g.adapt.active, g.partition.rank, &g.coast, style,
                  fmt::format("{}: {} blocks × {} triangles on {} rank{}, {} active (μ {:.1f} %)", context.name,
                              r.blocks, r.elements_per_block, g.partition.ranks, g.partition.ranks == 1 ? "" : "s",
                              r.active_triangles, 100.0 * r.masked_fraction));
  render_histogram_png((in.dir / "quality.png").string(), r.active_quality.histogram,
                       fmt::format("{}: mean ratio of the {} active triangles (min {:.3f})", context.name,
                                   r.active_triangles, r.active_quality.min));
  res.files.push_back("quality.png");
  if (context.stages) write_stage_pictures(in, style, res);
  res.files.push_back("overview.png");
  return res;
}

} // namespace bsgen::output
