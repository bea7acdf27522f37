// libFuzzer target: the fort.15 reader (both dialects), from memory, with the table length inferred (neta = −1).
// Any input must throw bsgen::InputError or give a Fort15 whose line ranges and tables are consistent.

#include <cstddef>
#include <cstdint>
#include <string>

#include "bsgen/io/fort15.hpp"
#include "fuzz_support.hpp"

namespace {
void check_range(const bsgen::io::LineRange& r, std::size_t lines) {
  bsgen::fuzz::require(r.begin <= r.end && r.end <= lines, "line range inside the file");
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  bsgen::Diagnostics diag;
  try {
    const bsgen::io::Fort15 f = bsgen::io::read_fort15_text("fuzz.15", text, diag, -1);
    const std::size_t n = f.lines.size();
    for (const auto* r : {&f.tidal_potential_lines, &f.boundary_forcing_lines, &f.forcing_table_lines, &f.flux_lines,
                          &f.elevation_station_lines, &f.velocity_station_lines, &f.meteorological_station_lines})
      check_range(*r, n);
    bsgen::fuzz::require(f.tail_begin <= n, "tail inside the file");
    for (const auto& c : f.boundary_forcing) {
      bsgen::fuzz::require(c.amplitude.size() == c.phase_deg.size(), "EMO and EFA of equal length");
      if (f.has_forcing_tables)
        bsgen::fuzz::require(c.amplitude.size() == f.forcing_nodes, "tables of forcing_nodes lines");
    }
  } catch (const bsgen::InputError& e) {
    bsgen::fuzz::rejected(e);
  }
  return 0;
}
