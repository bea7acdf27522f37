// grid.nc of `bsgen generate` (output/grid_writer.hpp).
#include "bsgen/output/grid_output.hpp"
#include "bsgen/output/ugrid.hpp"

namespace bsgen::output {

WriterResult write_ugrid_files(const WriterInput& in) {
  UgridOptions uo;
  uo.input_crs = &in.context.input_crs;
  uo.title = in.context.title;
  write_ugrid((in.dir / "grid.nc").string(), in.grid, in.grid.partition.rank, in.report.quality, uo);
  return {{"grid.nc"}, {}, nlohmann::json::object()};
}

} // namespace bsgen::output
