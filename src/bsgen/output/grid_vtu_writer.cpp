// grid.vtu of `bsgen generate`: every triangle with its block, rank, mask and measures (output/grid_writer.hpp).
#include "bsgen/core/version.hpp"
#include "bsgen/io/boundary_codes.hpp"
#include "bsgen/output/grid_output.hpp"

namespace bsgen::output {

// The readers and format primitives of io/ (fort.14/15/17, atomic files, boundary codes).
using namespace bsgen::io;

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
  std::vector<std::int32_t> block(nt), mask(nt), rank(nt);
  const int U = grid.triangles_per_fragment();
  for (std::size_t t = 0; t < nt; ++t) {
    block[t] = static_cast<std::int32_t>(t / U);
    mask[t] = g.adapt.active[t] ? 0 : 1;
    rank[t] = g.partition.rank.empty() ? 0 : g.partition.rank[t / U];
  }
  d.add_cell_ints("block", std::move(block));
  d.add_cell_ints("rank", std::move(rank));
  d.add_cell_ints("mask", std::move(mask));
  d.add_cell_scalars("quality", r.quality);
  d.add_cell_scalars("cfl", r.cfl);
  d.add_point_scalars("depth", grid.depth);
  std::vector<std::int32_t> kind(grid.xy.size(), 0);
  for (std::size_t v = 0; v < kind.size() && v < g.boundary.node_kind.size(); ++v)
    kind[v] = static_cast<std::int32_t>(g.boundary.node_kind[v]);
  d.add_point_ints("boundary_kind", std::move(kind));
  for (std::size_t c = 0; c < g.forcing.names.size(); ++c) {
    d.add_point_scalars("tide_amplitude_" + g.forcing.names[c], g.forcing.amplitude[c]);
    d.add_point_scalars("tide_phase_" + g.forcing.names[c], g.forcing.phase_deg[c]);
  }
  d.add_point_ints("on_skeleton", std::vector<std::int32_t>(grid.on_skeleton.begin(), grid.on_skeleton.end()));
  d.comment = "bsgen " + std::string(version()) +
              " block-structured grid, metres; mask: 0 active, 1 masked; boundary_kind: " + boundary_kind_legend();
  return d;
}

WriterResult write_vtu_files(const WriterInput& in) {
  write_vtu((in.dir / "grid.vtu").string(), grid_vtu(in.grid, in.report));
  return {{"grid.vtu"}, {}, nlohmann::json::object()};
}

} // namespace bsgen::output
