// grid.14, grid.15 and grid.17 of `bsgen generate` (output/grid_writer.hpp).
#include "bsgen/output/adcirc_output.hpp"
#include "bsgen/output/grid_output.hpp"

namespace bsgen::output {

using namespace bsgen::io;

WriterResult write_adcirc_files(const WriterInput& in) {
  const GeneratedGrid& g = in.grid;
  const OutputContext& context = in.context;
  WriterResult res;
  std::vector<int> grid_node_of;
  AdcircOptions ao;
  ao.input = context.input;
  ao.title = context.title;
  ao.notes = &res.notes;
  const OceanMesh active = active_mesh(g, context.input_crs, &grid_node_of, ao);
  write_grid14((in.dir / "grid.14").string(), active);
  res.files.push_back("grid.14");
  if (context.fort15) {
    Grid15Stations st;
    st.xy_m.reserve(grid_node_of.size());
    for (const int v : grid_node_of)
      st.xy_m.push_back(g.grid.xy[v]);
    st.input_crs = context.input_crs;
    st.drop_outside = context.drop_outside_stations;
    st.notes = &res.notes;
    write_grid15((in.dir / "grid.15").string(), *context.fort15, active, g.forcing, grid_node_of, &st);
    res.files.push_back("grid.15");
  }
  if (context.fort17) {
    write_grid17((in.dir / "grid.17").string(), active, g.forcing, grid_node_of);
    res.files.push_back("grid.17");
  }
  return res;
}

} // namespace bsgen::output
