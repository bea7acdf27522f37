// bsgen.generate and bsgen.Grid (docs/python.md).
#include <fmt/format.h>

#include <cstring>

#include <pybind11/stl/filesystem.h>

#include "bsgen/core/heap_tuning.hpp"
#include "bsgen/core/resource_limits.hpp"
#include "bsgen/core/version.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/output/output_folder.hpp"
#include "bsgen/output/ugrid.hpp"
#include "commands.hpp"
#include "python_support.hpp"

namespace bsgen::python {

namespace {

constexpr const char* kLoadOptions[] = {"forcing", "geographic", "cartesian", "depth", "open_boundary"};

/// The mesh to grid: a Mesh, or a path read with the load options among `kwargs`.
std::shared_ptr<const MeshObject> mesh_of(const py::object& mesh_or_path, const cli::GenerateArgs& args,
                                          bool load_options_given) {
  if (py::isinstance<MeshObject>(mesh_or_path)) {
    if (load_options_given)
      throw OptionError("forcing, geographic, cartesian, depth and open_boundary are options of reading: give them "
                        "to bsgen.read_mesh (the mesh is read already)");
    return mesh_or_path.cast<std::shared_ptr<MeshObject>>();
  }
  return read_mesh_object(args.mesh, args.load, 2); // bsgen.generate → _generate
}

/// The path of a str or os.PathLike argument, or "" for anything else.
std::string path_of(const py::object& o) {
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::hasattr(o, "__fspath__")) return py::str(o.attr("__fspath__")());
  return {};
}

std::shared_ptr<GridObject> generate(const py::object& mesh_or_path, const py::object& progress, py::kwargs kwargs) {
  for (const auto& [k, v] : kwargs)
    if (const std::string key = py::str(k); key == "output" || key == "force" || is_write_option(key))
      throw py::type_error(fmt::format("generate() does not take '{}': it is an option of Grid.write", key));
  if (kwargs.contains("config")) throw py::type_error("generate() does not take 'config': give the options by keyword");
  bool load_given = false;
  for (const char* k : kLoadOptions)
    load_given = load_given || (kwargs.contains(k) && !kwargs[k].is_none());
  const bool is_mesh = py::isinstance<MeshObject>(mesh_or_path);
  const std::string path = is_mesh ? mesh_or_path.cast<const MeshObject&>().mesh.path : path_of(mesh_or_path);
  if (!is_mesh && path.empty()) throw py::type_error("generate(): expected a bsgen.Mesh or a path to a mesh file");

  auto g = std::make_shared<GridObject>();
  CLI::App app;
  cli::Common common;
  cli::add_main_options(app, common);
  CLI::App* gen = cli::add_generate_options(app, g->args);
  g->arguments = cli_arguments(kwargs, *gen);
  std::vector<std::string> argv{"generate", path, "--output=-"};
  argv.insert(argv.end(), g->arguments.begin(), g->arguments.end());
  parse_arguments(app, argv);
  const Options options = cli::generate_options(g->args);
  check_generate_resources(options.blocks, g->args.u, is_mesh ? std::filesystem::path() : std::filesystem::path(path));
  g->mesh = mesh_of(mesh_or_path, g->args, load_given);
  ThreadCount threads(common.threads);
  PythonProgress report(progress);
  g->measured = report.run([&] { return output::generate_measured_grid(g->mesh->mesh, options, &report); });
  g->measured.report_json["bsgen_version"] = std::string(version());
  g->triangles = g->measured.grid.grid.triangles();
  return g;
}

/// Grid.write: the files of `bsgen generate` with the same options, into `folder` (replaced as a whole with force).
/// `record`: remember the folder in Grid.folder (not for the temporary folders of bsgen.simulate).
std::vector<std::string> write(GridObject& g, const std::filesystem::path& folder_path,
                               const std::optional<std::vector<std::string>>& formats, bool force, bool stages,
                               const py::object& zoom, const std::string& outside_stations, int threads, bool record) {
  const std::string folder = folder_path.string();
  // The same arguments as the generate call plus those of writing: config.toml and the checks as the CLI's.
  cli::GenerateArgs args;
  CLI::App app;
  cli::Common common;
  cli::add_main_options(app, common);
  CLI::App* gen = cli::add_generate_options(app, args);
  py::dict extra;
  extra["stages"] = stages;
  extra["zoom"] = zoom;
  extra["outside_stations"] = outside_stations;
  std::vector<std::string> argv{"generate", g.mesh->mesh.path, "--output=" + folder};
  argv.insert(argv.end(), g.arguments.begin(), g.arguments.end());
  for (const std::string& a : cli_arguments(extra, *gen))
    argv.push_back(a);
  parse_arguments(app, argv);
  output::OutputContext ctx;
  ctx.zoom = cli::zoom_box(args.zoom);
  if (formats) {
    if (formats->empty()) throw OptionError("formats: name at least one (None writes them all)");
    output::check_formats(*formats);
    ctx.formats = *formats;
  }
  output::OutputFolder out(folder, force, cli::output_rules());
  const io::LoadedMesh& lm = g.mesh->mesh;
  ctx.title = cli::grid_title(lm.path, lm.input.title, args.options.blocks, args.u, args.options.partition.ranks,
                              args.no_masks);
  ctx.drop_outside_stations = args.outside_stations == "drop";
  ctx.stages = args.stages;
  ctx.config_toml = cli::effective_config(app, *gen);
  std::vector<std::string> notes, files;
  {
    ThreadCount count(threads);
    py::gil_scoped_release release;
    FreedMemoryKept heap;
    files = output::write_measured_grid(lm, g.measured, out.staging(), ctx, &notes);
    out.commit();
  }
  const py::object warn = py::module_::import("warnings").attr("warn");
  for (const std::string& n : notes)
    warn(n, py::module_::import("bsgen._bsgen").attr("OutputWarning"), 1);
  if (record) g.folder = folder;
  return files;
}

py::bytes ugrid(const GridObject& g) {
  const io::LoadedMesh& lm = g.mesh->mesh;
  output::UgridOptions uo;
  uo.input_crs = &lm.input.crs;
  uo.title = cli::grid_title(lm.path, lm.input.title, g.args.options.blocks, g.args.u, g.args.options.partition.ranks,
                             g.args.no_masks);
  std::vector<unsigned char> bytes;
  {
    py::gil_scoped_release release;
    bytes = output::ugrid_bytes(g.measured.grid, g.measured.grid.partition.rank, g.measured.report.quality, uo);
  }
  return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

template <class T, class F> py::array per_triangle(const GridObject& g, F value) {
  const std::size_t nt = g.triangles.size();
  py::array_t<T> a(static_cast<py::ssize_t>(nt));
  T* p = a.mutable_data();
  const int u = g.measured.grid.grid.triangles_per_fragment();
  for (std::size_t t = 0; t < nt; ++t)
    p[t] = value(t, static_cast<int>(t / static_cast<std::size_t>(u)));
  a.attr("flags").attr("writeable") = false;
  return a;
}

const GridObject& grid_of(const py::object& self) { return self.cast<const GridObject&>(); }

} // namespace

void bind_grid(py::module_& m) {
  py::class_<GridObject, std::shared_ptr<GridObject>>(m, "Grid", R"(A block-structured grid made by bsgen.generate:
every triangle of every block (masked ones included, as in grid.vtu and grid.nc), its measures and the mesh it came
from. Arrays are read-only; coordinates are metres (ADCIRC's CPP projection of lon/lat input, see `lonlat`).)")
      .def_property_readonly(
          "nodes",
          [](py::object self) {
            const auto& xy = grid_of(self).measured.grid.grid.xy;
            return view(&xy.data()->x, xy.size(), 2, self);
          },
          "(n, 2) float64: node coordinates in metres")
      .def_property_readonly(
          "lonlat",
          [](py::object self) -> py::object {
            const GridObject& g = grid_of(self);
            const CoordinateSystem& crs = g.mesh->mesh.input.crs;
            if (crs.kind == CoordinateKind::Cartesian) return py::none();
            CoordinateSystem projected = crs;
            projected.kind = CoordinateKind::ProjectedCpp;
            const std::vector<Vec2> ll = to_input_coordinates(projected, g.measured.grid.grid.xy);
            py::array_t<double> a({static_cast<py::ssize_t>(ll.size()), py::ssize_t{2}});
            std::memcpy(a.mutable_data(), ll.data(), ll.size() * sizeof(Vec2));
            return a;
          },
          "(n, 2) float64: lon/lat degrees of the nodes for lon/lat input, else None")
      .def_property_readonly(
          "triangles",
          [](py::object self) {
            const auto& t = grid_of(self).triangles;
            return view(t.data()->data(), t.size(), 3, self);
          },
          "(t, 3) int32: node indices of every triangle, block after block (U per block), counter-clockwise")
      .def_property_readonly(
          "mask",
          [](const GridObject& g) {
            return per_triangle<std::uint8_t>(
                g, [&](std::size_t t, int) { return g.measured.grid.adapt.active[t] ? 0 : 1; });
          },
          "(t,) uint8: 1 masked, 0 active")
      .def_property_readonly(
          "block",
          [](const GridObject& g) { return per_triangle<std::int32_t>(g, [](std::size_t, int b) { return b; }); },
          "(t,) int32: the block (fragment) of each triangle")
      .def_property_readonly(
          "rank",
          [](const GridObject& g) {
            const auto& r = g.measured.grid.partition.rank;
            return per_triangle<std::int32_t>(g, [&](std::size_t, int b) { return r.empty() ? 0 : r[b]; });
          },
          "(t,) int32: the process rank of each triangle's block")
      .def_property_readonly(
          "quality",
          [](py::object self) {
            const auto& q = grid_of(self).measured.report.quality;
            return view(q.data(), q.size(), 1, self);
          },
          "(t,) float64: mean-ratio quality of each triangle")
      .def_property_readonly(
          "cfl",
          [](py::object self) {
            const auto& c = grid_of(self).measured.report.cfl;
            return view(c.data(), c.size(), 1, self);
          },
          "(t,) float64: CFL quotient (smallest edge over sqrt of depth; NaN where dry)")
      .def_property_readonly(
          "depth",
          [](py::object self) {
            const auto& d = grid_of(self).measured.grid.grid.depth;
            return view(d.data(), d.size(), 1, self);
          },
          "(n,) float64: depth in metres at the nodes, positive below the datum")
      .def_property_readonly(
          "boundary_kind",
          [](const GridObject& g) {
            const auto& k = g.measured.grid.boundary.node_kind;
            const std::size_t n = g.measured.grid.grid.xy.size();
            py::array_t<std::uint8_t> a(static_cast<py::ssize_t>(n));
            for (std::size_t v = 0; v < n; ++v)
              a.mutable_data()[v] = v < k.size() ? static_cast<std::uint8_t>(k[v]) : 0;
            a.attr("flags").attr("writeable") = false;
            return a;
          },
          "(n,) uint8: boundary kind of active-boundary nodes (1 open sea, 2 land, 3 island, 4 river, 5 radiation, "
          "6 barrier, 7 other), 0 elsewhere")
      .def_property_readonly(
          "tides",
          [](const GridObject& g) {
            py::dict d;
            const NodeForcing& f = g.measured.grid.forcing;
            for (std::size_t c = 0; c < f.names.size(); ++c)
              d[py::str(f.names[c])] = py::make_tuple(
                  py::array_t<double>(static_cast<py::ssize_t>(f.amplitude[c].size()), f.amplitude[c].data()),
                  py::array_t<double>(static_cast<py::ssize_t>(f.phase_deg[c].size()), f.phase_deg[c].data()));
            return d;
          },
          "{constituent: (amplitude m, phase degrees)} per node, on the open-sea nodes (0 elsewhere)")
      .def_property_readonly(
          "blocks", [](const GridObject& g) { return g.measured.grid.grid.num_fragments(); }, "N_B")
      .def_property_readonly(
          "block_elements", [](const GridObject& g) { return g.measured.grid.grid.triangles_per_fragment(); }, "U")
      .def_property_readonly(
          "ranks", [](const GridObject& g) { return g.measured.grid.partition.ranks; }, "P")
      .def_property_readonly(
          "mesh", [](const GridObject& g) { return std::const_pointer_cast<MeshObject>(g.mesh); }, "the input Mesh")
      .def_property_readonly(
          "folder",
          [](const GridObject& g) -> py::object {
            if (g.folder.empty()) return py::none();
            return py::str(g.folder);
          },
          "where write() last wrote the grid, or None")
      .def_property_readonly(
          "_report_text", [](const GridObject& g) { return g.measured.report_json.dump(); }, "report.json's measures")
      .def("_ugrid_bytes", &ugrid, "grid.nc's bytes, made in memory")
      .def(
          "_write_unrecorded",
          [](GridObject& g, const std::filesystem::path& folder, const std::vector<std::string>& formats) {
            return write(g, folder, formats, false, false, py::none(), "move", 0, false);
          },
          py::arg("folder"), py::arg("formats"))
      .def(
          "write",
          [](GridObject& g, const std::filesystem::path& folder, const std::optional<std::vector<std::string>>& formats,
             bool force, bool stages, const py::object& zoom, const std::string& outside_stations,
             int threads) { return write(g, folder, formats, force, stages, zoom, outside_stations, threads, true); },
          py::arg("folder"), py::arg("formats") = py::none(), py::arg("force") = false, py::arg("stages") = false,
          py::arg("zoom") = py::none(), py::arg("outside_stations") = "move", py::arg("threads") = 0,
          R"(Writes the files of `bsgen generate` with the same options into `folder`: grid.vtu, grid.14 (and
grid.15/.17 with forcing), grid.nc, exastencils/, the pictures, config.toml and report.json; `formats` picks writers
(vtu, adcirc, ugrid, exastencils, pictures). The folder appears whole or not at all; an earlier bsgen folder is
replaced only with force=True. Returns the files written. Notes (stations moved, files skipped) are issued as
bsgen.OutputWarning.)")
      .def("__len__", [](const GridObject& g) { return g.triangles.size(); })
      .def("__repr__", [](const GridObject& g) {
        const GridReport& r = g.measured.report;
        return fmt::format("<bsgen.Grid {} x {} triangles, {} active ({:.1f} % masked), {} ranks, from {}>", r.blocks,
                           r.elements_per_block, r.active_triangles, 100 * r.masked_fraction,
                           g.measured.grid.partition.ranks, g.mesh->mesh.path);
      });

  m.def("_generate", &generate, py::arg("mesh"), py::arg("progress") = py::none());
}

} // namespace bsgen::python
