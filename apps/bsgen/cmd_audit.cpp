#include <fstream>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/input_water.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/vtu_read.hpp"
#include "bsgen/metrics/topology_audit.hpp"
#include "bsgen/report/grid_report.hpp"
#include "commands.hpp"

namespace bsgen::cli {

namespace fs = std::filesystem;

Action add_audit_command(CLI::App& app, const Common& common) {
  struct State {
    std::string out, input;
    bool json = false;
    int sources = 300;
    LoadArgs load;
  };
  auto s = std::make_shared<State>();
  auto* cmd = app.add_subcommand(
      "audit", "audit a generated grid's water topology against its input mesh: folds, land triangles, shortcuts, "
               "spurious holes, covered islands (exit 1 when one is found)");
  cmd->add_option("output", s->out, "output folder of bsgen generate (its grid.vtu is read)")->required();
  cmd->add_option("input", s->input, "the input mesh (default: the one report.json names)");
  cmd->add_flag("--json", s->json, "print one JSON object instead of text");
  cmd->add_option("--sources", s->sources, "water points the path searches start from")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  add_load_options(cmd, s->load);
  cmd->footer("Give the same --forcing / --geographic / --cartesian as for generate, so that the input is projected "
              "as the grid was.");
  return [s, &common] {
    const fs::path folder(s->out);
    if (!fs::is_directory(folder)) throw OptionError("audit: " + s->out + " is not a folder");
    std::string input = s->input;
    if (input.empty()) {
      std::ifstream in(folder / "report.json");
      if (!in) throw OptionError("audit: give the input mesh (" + (folder / "report.json").string() + " is missing)");
      const nlohmann::json r = nlohmann::json::parse(in, nullptr, false);
      if (r.is_discarded() || !r.contains("input") || !r["input"].contains("file"))
        throw OptionError("audit: give the input mesh (report.json does not name it)");
      input = r["input"]["file"].get<std::string>();
    }
    const io::VtuGrid g = io::read_vtu_grid((folder / "grid.vtu").string());
    const auto mask = g.cell_data.find("mask");
    if (mask == g.cell_data.end())
      throw InputError((folder / "grid.vtu").string(), 0, "no cell array 'mask' (0 = active)");
    std::vector<std::uint8_t> active(g.triangles.size());
    for (std::size_t t = 0; t < active.size(); ++t)
      active[t] = mask->second[t] == 0.0;
    Diagnostics diag;
    const auto lm = io::load_mesh(input, load_options(s->load), diag);
    print_warnings(diag, common);
    // The grid and the input in one frame: their boxes must overlap (another projection centre would not).
    BBox gb, ib;
    for (const Vec2 p : g.xy)
      gb.add(p);
    for (const Vec2 p : lm.metric.xy)
      ib.add(p);
    const double ox = std::min(gb.hi.x, ib.hi.x) - std::max(gb.lo.x, ib.lo.x);
    const double oy = std::min(gb.hi.y, ib.hi.y) - std::max(gb.lo.y, ib.lo.y);
    if (!(ox > 0.5 * (ib.hi.x - ib.lo.x) && oy > 0.5 * (ib.hi.y - ib.lo.y)))
      throw OptionError("audit: " + (folder / "grid.vtu").string() + " and " + input +
                        " do not overlap in metres: give the same --forcing / --geographic / --cartesian as for "
                        "generate");
    const InputWater water(lm.metric);
    const Coastline coast = build_coastline(lm.metric);
    TopologyAuditOptions opt;
    opt.sources = s->sources;
    const TopologyAudit a = audit_topology(g.xy, g.triangles, active, water, coast, opt);
    const auto where = [&](Vec2 p) {
      const nlohmann::json at = place_json(p, lm.metric.crs);
      return at.contains("lon") ? fmt::format("({:.5f}, {:.5f})", at["lon"].get<double>(), at["lat"].get<double>())
                                : fmt::format("({:.1f}, {:.1f})", p.x, p.y);
    };
    const auto list = [&](const std::vector<AuditPlace>& v) {
      std::string s2;
      for (const AuditPlace& p : v) {
        if (!s2.empty()) s2 += ' ';
        s2 += where(p.at);
      }
      return s2;
    };
    if (s->json) {
      nlohmann::json j = {{"overlap_pairs", a.overlapping_pairs},
                          {"overlap_pairs_all", a.overlapping_pairs_all},
                          {"land_triangles", a.land_triangles},
                          {"shortcuts", a.shortcuts},
                          {"shortcut_pairs", a.shortcut_pairs},
                          {"spurious_holes", a.spurious_holes},
                          {"covered_islands", a.covered_islands},
                          {"resolvable_islands", a.resolvable_islands},
                          {"grid_holes", a.grid_holes},
                          {"input_islands", a.input_islands},
                          {"closed_straits", a.closed_straits},
                          {"path_ratio_min", a.path_ratio_min},
                          {"sources", a.sources},
                          {"clean", a.clean()},
                          {"seconds", a.seconds}};
      std::cout << j.dump(1) << "\n";
    } else {
      std::cout << fmt::format("overlap_pairs      {:6d}  {}\n", a.overlapping_pairs, list(a.overlap_examples))
                << fmt::format("overlap_pairs_all  {:6d}\n", a.overlapping_pairs_all)
                << fmt::format("land_triangles     {:6d}  {}\n", a.land_triangles, list(a.land_examples))
                << fmt::format("shortcuts          {:6d}  {}\n", a.shortcuts, list(a.shortcut_examples))
                << fmt::format("spurious_holes     {:6d}  {}\n", a.spurious_holes, list(a.spurious_hole_examples))
                << fmt::format("covered_islands    {:6d}\n", a.covered_islands)
                << fmt::format("resolvable islands {}, grid holes {}, min grid/input path ratio {:.2f}, closed "
                               "straits {}\n",
                               a.resolvable_islands, a.grid_holes, a.path_ratio_min, a.closed_straits);
    }
    return a.clean() ? 0 : 1;
  };
}

} // namespace bsgen::cli
