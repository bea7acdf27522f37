// exastencils/ of `bsgen generate`: the ExaStencils/GHODDESS files when the block size allows them
// (output/grid_writer.hpp).
#include <fmt/format.h>

#include "bsgen/output/exastencils.hpp"
#include "bsgen/output/grid_output.hpp"

namespace bsgen::output {

ExaStencilsData exastencils_data(const GeneratedGrid& g, const std::string& name) {
  ExaStencilsData e;
  e.name = name;
  e.grid = &g.grid;
  e.rank = g.partition.rank;
  e.comm_id = g.partition.comm_id;
  e.ranks = g.partition.ranks;
  e.mask_code = g.mask_codes;
  e.side_kind = g.side_kinds;
  e.emo = g.forcing.amplitude;
  e.efa = g.forcing.phase_deg;
  return e;
}

WriterResult write_exastencils_files(const WriterInput& in) {
  const GeneratedGrid& g = in.grid;
  WriterResult res;
  if (exastencils_compatible(g.grid.n)) {
    const auto written = write_exastencils(in.dir / "exastencils", exastencils_data(g, in.context.name));
    for (const auto& f : written)
      res.files.push_back(std::filesystem::path(f).lexically_relative(in.dir).string());
    res.report_entries["exastencils"] = {{"written", true}, {"folder", "exastencils"}, {"coordinates", "metres"}};
  } else {
    const std::string reason =
        fmt::format("n = {} nodes per block edge (U = {}): ExaStencils needs n − 1 a power of two (U = 32, 128, "
                    "512, 2048, …)",
                    g.grid.n, g.grid.triangles_per_fragment());
    res.report_entries["exastencils"] = {{"written", false}, {"reason", reason}};
    res.notes.push_back("exastencils/ not written: " + reason);
  }
  return res;
}

} // namespace bsgen::output
