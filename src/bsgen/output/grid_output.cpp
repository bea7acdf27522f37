#include "bsgen/output/grid_output.hpp"

#include <fmt/format.h>

#include "bsgen/core/side_by_side.hpp"
#include "bsgen/core/version.hpp"
#include "bsgen/draw/picture.hpp"
#include "bsgen/io/atomic_file.hpp"
#include "bsgen/io/boundary_codes.hpp"
#include "bsgen/output/adcirc_output.hpp"
#include "bsgen/output/exastencils.hpp"
#include "bsgen/output/ugrid.hpp"

namespace bsgen::output {

// The readers and format primitives of io/ (fort.14/15/17, atomic files, boundary codes).
using namespace bsgen::io;
using namespace bsgen::draw; // the pictures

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

std::vector<std::string> write_generated_grid(const std::filesystem::path& dir, const GeneratedGrid& g,
                                              const GridReport& r, nlohmann::json report,
                                              const OutputContext& context) {
  std::filesystem::create_directories(dir);
  // The files do not depend on each other: jobs taken by whichever core is free, longest first (at 4000 × 128: the
  // pictures 0.2 s, the overview most of it; grid.14 0.12 s; the VTU 0.08 s; the UGRID and ExaStencils files 0.06 s
  // each). Two fixed sections, one per core, left the overview alone on one core for 0.2 s, and one core of these VMs
  // is often slower. Each file is written atomically on its own; the list keeps the sequential order.
  std::vector<std::string> vtu_files, adcirc_files, ugrid_files, exastencils_files, picture_files;
  std::vector<std::string> adcirc_notes, exastencils_notes; // one list per job: the jobs run side by side
  std::vector<std::function<void()>> jobs{
      [&] {
        PictureStyle style;
        style.zoom = context.zoom;
        render_grid_png((dir / "overview.png").string(), g.grid, g.adapt.active, g.partition.rank, &g.coast, style,
                        fmt::format("{}: {} blocks × {} triangles on {} rank{}, {} active (μ {:.1f} %)", context.name,
                                    r.blocks, r.elements_per_block, g.partition.ranks,
                                    g.partition.ranks == 1 ? "" : "s", r.active_triangles, 100.0 * r.masked_fraction));
        render_histogram_png((dir / "quality.png").string(), r.active_quality.histogram,
                             fmt::format("{}: mean ratio of the {} active triangles (min {:.3f})", context.name,
                                         r.active_triangles, r.active_quality.min));
        picture_files.push_back("quality.png");
        if (context.stages) {
          std::vector<StagePanel> panels;
          if (context.input) panels.push_back({"input", MeshPanel{context.input, nullptr}});
          panels.push_back({"simplified", MeshPanel{&g.blocks.simplified, nullptr}});
          panels.push_back({"remeshed", MeshPanel{&g.blocks.remeshed, nullptr}});
          panels.push_back({"quad blocks", QuadPanel{&g.blocks.quads}});
          panels.push_back({"refined and adapted", GridPanel{&g.grid, {}, {}}});
          panels.push_back({"masked", GridPanel{&g.grid, g.adapt.active, {}}});
          PictureStyle wide = style;
          wide.width = 2400;
          render_stages_png((dir / "stages.png").string(), panels, &g.coast, wide, context.name);
          picture_files.push_back("stages.png");
          const OceanMesh mesh = to_ocean_mesh(g.grid);
          PictureStyle cfl = style;
          cfl.log_scale = true;
          cfl.value_label = "CFL quotient";
          render_mesh_png(
              (dir / "cfl.png").string(), mesh, &r.cfl, &g.coast, cfl,
              fmt::format("{}: CFL quotient Δx/√H, {:.1f} – {:.1f}", context.name, r.active_cfl.min, r.active_cfl.max));
          picture_files.push_back("cfl.png");
        }
        picture_files.push_back("overview.png");
      },
      [&] {
        std::vector<int> grid_node_of;
        AdcircOptions ao;
        ao.input = context.input;
        ao.title = context.title;
        ao.notes = &adcirc_notes;
        const OceanMesh active = active_mesh(g, context.input_crs, &grid_node_of, ao);
        write_grid14((dir / "grid.14").string(), active);
        adcirc_files.push_back("grid.14");
        if (context.fort15) {
          Grid15Stations st;
          st.xy_m.reserve(grid_node_of.size());
          for (const int v : grid_node_of)
            st.xy_m.push_back(g.grid.xy[v]);
          st.input_crs = context.input_crs;
          st.drop_outside = context.drop_outside_stations;
          st.notes = &adcirc_notes;
          write_grid15((dir / "grid.15").string(), *context.fort15, active, g.forcing, grid_node_of, &st);
          adcirc_files.push_back("grid.15");
        }
        if (context.fort17) {
          write_grid17((dir / "grid.17").string(), active, g.forcing, grid_node_of);
          adcirc_files.push_back("grid.17");
        }
      },
      [&] {
        write_vtu((dir / "grid.vtu").string(), grid_vtu(g, r));
        vtu_files.push_back("grid.vtu");
      },
      [&] {
        UgridOptions uo;
        uo.input_crs = &context.input_crs;
        uo.title = context.title;
        write_ugrid((dir / "grid.nc").string(), g, g.partition.rank, r.quality, uo);
        ugrid_files.push_back("grid.nc");
      },
      [&] {
        if (exastencils_compatible(g.grid.n)) {
          const auto written = write_exastencils(dir / "exastencils", exastencils_data(g, context.name));
          for (const auto& f : written)
            exastencils_files.push_back(std::filesystem::path(f).lexically_relative(dir).string());
          report["exastencils"] = {{"written", true}, {"folder", "exastencils"}, {"coordinates", "metres"}};
        } else {
          const std::string reason =
              fmt::format("n = {} nodes per block edge (U = {}): ExaStencils needs n − 1 a power of two (U = 32, 128, "
                          "512, 2048, …)",
                          g.grid.n, g.grid.triangles_per_fragment());
          report["exastencils"] = {{"written", false}, {"reason", reason}};
          exastencils_notes.push_back("exastencils/ not written: " + reason);
        }
      }};
  run_jobs(jobs);
  if (context.notes) {
    context.notes->insert(context.notes->end(), adcirc_notes.begin(), adcirc_notes.end());
    context.notes->insert(context.notes->end(), exastencils_notes.begin(), exastencils_notes.end());
  }
  report["notes"] = adcirc_notes;
  for (const std::string& n : exastencils_notes)
    report["notes"].push_back(n);
  report["bsgen_version"] = std::string(version());
  std::vector<std::string> files = vtu_files;
  for (const auto* part : {&adcirc_files, &ugrid_files, &exastencils_files, &picture_files})
    files.insert(files.end(), part->begin(), part->end());
  if (!context.config_toml.empty()) {
    write_text_atomically(dir / "config.toml", context.config_toml);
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
  write_text_atomically(dir / "report.json", report.dump(2) + "\n");
  return files;
}

} // namespace bsgen::output
