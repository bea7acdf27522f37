#include "bsgen/io/grid_output.hpp"

#include "bsgen/io/atomic_file.hpp"
#include "bsgen/io/picture.hpp"
#include "bsgen/io/vtu.hpp"

#include <fmt/format.h>

namespace bsgen::io {

VtuData grid_vtu(const GeneratedGrid& g, const GridReport& r) {
  const BlockGrid& grid = g.grid;
  VtuData d;
  d.points = grid.xy;
  const std::size_t nt = grid.num_triangles();
  d.connectivity.reserve(3 * nt);
  d.offsets.reserve(nt);
  d.types.reserve(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto tri = grid.triangle(t);
    for (const int v : tri)
      d.connectivity.push_back(v);
    d.offsets.push_back(static_cast<std::int64_t>(d.connectivity.size()));
    d.types.push_back(static_cast<std::uint8_t>(VtkCell::Triangle));
  }
  std::vector<std::int32_t> block(nt), mask(nt);
  const int U = grid.triangles_per_fragment();
  for (std::size_t t = 0; t < nt; ++t) {
    block[t] = static_cast<std::int32_t>(t / U);
    mask[t] = g.adapt.active[t] ? 0 : 1;
  }
  d.add_cell_ints("block", std::move(block));
  d.add_cell_ints("mask", std::move(mask));
  d.add_cell_scalars("quality", r.quality);
  d.add_cell_scalars("cfl", r.cfl);
  d.add_point_scalars("depth", grid.depth);
  std::vector<std::int32_t> kind(grid.xy.size());
  for (std::size_t v = 0; v < kind.size(); ++v)
    kind[v] = static_cast<std::int32_t>(g.boundary.node_kind[v]);
  d.add_point_ints("boundary_kind", std::move(kind));
  for (std::size_t c = 0; c < g.forcing.names.size(); ++c) {
    d.add_point_scalars("tide_amplitude_" + g.forcing.names[c], g.forcing.amplitude[c]);
    d.add_point_scalars("tide_phase_" + g.forcing.names[c], g.forcing.phase_deg[c]);
  }
  d.add_point_ints("on_skeleton", std::vector<std::int32_t>(grid.on_skeleton.begin(), grid.on_skeleton.end()));
  return d;
}

std::vector<std::string> write_generated_grid(const std::filesystem::path& dir, const GeneratedGrid& g,
                                              const GridReport& r, nlohmann::json report) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> files;
  write_vtu((dir / "grid.vtu").string(), grid_vtu(g, r));
  files.push_back("grid.vtu");
  render_grid_png((dir / "overview.png").string(), g.grid, g.adapt.active, {}, &g.coast, PictureStyle{},
                  fmt::format("{} blocks × {} triangles, {} active (μ {:.1f} %)", r.blocks, r.elements_per_block,
                              r.active_triangles, 100.0 * r.masked_fraction));
  files.push_back("overview.png");
  files.push_back("report.json");
  report["files"] = files;
  report["coordinates"] = {{"vtu", "metres (CPP projection of lon/lat input, else as the input)"}};
  AtomicFile json(dir / "report.json");
  json.write(report.dump(2));
  json.write("\n");
  json.commit();
  return files;
}

} // namespace bsgen::io
