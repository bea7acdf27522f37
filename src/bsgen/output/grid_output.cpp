#include "bsgen/output/grid_output.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <functional>

#include "bsgen/core/error.hpp"
#include "bsgen/core/side_by_side.hpp"
#include "bsgen/core/version.hpp"
#include "bsgen/io/atomic_file.hpp"

namespace bsgen::output {

std::span<const GridWriter> grid_writers() {
  // Relative costs: the pictures (the overview most of it) take longest, then grid.14, the VTU, the UGRID and
  // ExaStencils files.
  static const std::array<GridWriter, 5> writers{{{"VTU", 3.0, &write_vtu_files},
                                                  {"ADCIRC", 4.0, &write_adcirc_files},
                                                  {"UGRID", 2.0, &write_ugrid_files},
                                                  {"ExaStencils", 1.0, &write_exastencils_files},
                                                  {"pictures", 5.0, &write_picture_files}}};
  return writers;
}

bool same_name(std::string_view a, std::string_view b) {
  return std::ranges::equal(a, b, [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
  });
}

void check_formats(const std::vector<std::string>& formats) {
  std::string known;
  for (const GridWriter& w : grid_writers())
    known += (known.empty() ? "" : ", ") + std::string(w.name);
  for (const std::string& f : formats)
    if (std::ranges::none_of(grid_writers(), [&](const GridWriter& w) { return same_name(f, w.name); }))
      throw OptionError("formats: unknown format '" + f + "' (one of " + known + ")");
}

std::vector<std::string> write_generated_grid(const std::filesystem::path& dir, const GeneratedGrid& g,
                                              const GridReport& r, nlohmann::json report,
                                              const OutputContext& context) {
  check_formats(context.formats);
  std::filesystem::create_directories(dir);
  // The files do not depend on each other: the writers are jobs taken by whichever core is free, the longest first
  // (fixed sections, one per core, left the pictures alone on one core, and one core of these VMs is often slower).
  // Each file is written atomically on its own; files and notes are listed in the writers' order.
  const std::span<const GridWriter> writers = grid_writers();
  std::vector<WriterResult> results(writers.size());
  std::vector<std::size_t> order;
  for (std::size_t w = 0; w < writers.size(); ++w)
    if (context.formats.empty() ||
        std::ranges::any_of(context.formats, [&](const std::string& f) { return same_name(f, writers[w].name); }))
      order.push_back(w);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return writers[a].relative_cost > writers[b].relative_cost; });
  const WriterInput in{dir, g, r, context};
  std::vector<std::function<void()>> jobs;
  for (const std::size_t w : order)
    jobs.push_back([&, w] { results[w] = writers[w].write(in); });
  run_jobs(jobs);
  std::vector<std::string> files, notes;
  for (const WriterResult& res : results) {
    files.insert(files.end(), res.files.begin(), res.files.end());
    notes.insert(notes.end(), res.notes.begin(), res.notes.end());
    for (const auto& [key, value] : res.report_entries.items())
      report[key] = value;
  }
  if (context.notes) context.notes->insert(context.notes->end(), notes.begin(), notes.end());
  report["notes"] = notes;
  report["bsgen_version"] = std::string(version());
  if (!context.config_toml.empty()) {
    io::write_text_atomically(dir / "config.toml", context.config_toml);
    files.push_back("config.toml");
  }
  files.push_back("report.json");
  report["files"] = files;
  const bool lonlat = context.input_crs.kind != CoordinateKind::Cartesian;
  report["coordinates"] = {{"vtu", "metres (CPP projection of lon/lat input, else as the input)"},
                           {"grid.14", lonlat ? "lon/lat degrees (as the input)" : "metres (as the input)"},
                           {"grid.17", "node and element numbers of grid.14"},
                           {"grid.nc", lonlat ? "metres (x, y) and lon/lat degrees" : "metres (x, y)"},
                           {"exastencils", "metres"}};
  io::write_text_atomically(dir / "report.json", report.dump(2) + "\n");
  return files;
}

} // namespace bsgen::output
