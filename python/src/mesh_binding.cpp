// bsgen.read_mesh and bsgen.Mesh (docs/python.md).
#include <fmt/format.h>

#include <pybind11/stl/filesystem.h>

#include "bsgen/mesh/boundary.hpp"
#include "commands.hpp"
#include "python_support.hpp"

namespace bsgen::python {

namespace {

static_assert(sizeof(Vec2) == 2 * sizeof(double) && sizeof(std::array<int, 3>) == 3 * sizeof(int),
              "numpy views need plain layouts");

/// The segment source and kind for a Python boundary kind name.
std::pair<SegmentSource, BoundaryKind> segment_kind(const std::string& name) {
  if (name == "open" || name == "open_sea") return {SegmentSource::OpenList, BoundaryKind::OpenSea};
  if (name == "land") return {SegmentSource::LandList, BoundaryKind::Land};
  if (name == "island") return {SegmentSource::LandList, BoundaryKind::Island};
  if (name == "river") return {SegmentSource::LandList, BoundaryKind::River};
  if (name == "radiation") return {SegmentSource::LandList, BoundaryKind::Radiation};
  throw OptionError("boundaries: unknown kind '" + name + "' (open, land, island, river or radiation)");
}

/// The IBTYPE bsgen writes for a land-list kind (fort.14's natural codes).
int natural_ibtype(BoundaryKind kind) {
  switch (kind) {
  case BoundaryKind::Island: return 1;
  case BoundaryKind::River: return 2;
  case BoundaryKind::Radiation: return 30;
  default: return 0;
  }
}

/// An (n, k) C-contiguous array of T from `a`, converted when needed; OptionError naming `what` for another shape.
/// Node indices must be integers: a float index (1.7) would be cut without a word.
template <class T>
py::array_t<T, py::array::c_style | py::array::forcecast> table(const py::handle& a, long k, const char* what) {
  if constexpr (std::is_integral_v<T>) {
    const py::array raw = py::array::ensure(a);
    if (raw && raw.size() > 0 && raw.dtype().kind() != 'i' && raw.dtype().kind() != 'u')
      throw OptionError(
          fmt::format("{}: expected integer node indices, got {}", what, py::str(raw.dtype()).cast<std::string>()));
  }
  auto t = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!t) throw OptionError(fmt::format("{}: expected a numeric array", what));
  const bool ok = k == 0 ? t.ndim() == 1 : (t.ndim() == 2 && t.shape(1) == k);
  if (!ok) {
    std::string shape;
    for (py::ssize_t d = 0; d < t.ndim(); ++d)
      shape += (d ? ", " : "") + std::to_string(t.shape(d));
    throw OptionError(
        fmt::format("{}: expected shape {}, got ({})", what, k == 0 ? "(n,)" : fmt::format("(n, {})", k), shape));
  }
  return t;
}

/// The segments of a `boundaries` argument: a list of (kind, nodes) pairs or dicts {"kind", "nodes"}.
std::vector<BoundarySegment> segments_from(const py::object& boundaries) {
  std::vector<BoundarySegment> out;
  if (boundaries.is_none()) return out;
  for (const py::handle& item : boundaries) {
    py::object kind, nodes;
    if (py::isinstance<py::dict>(item)) {
      const py::dict d = py::reinterpret_borrow<py::dict>(item);
      if (!d.contains("kind") || !d.contains("nodes"))
        throw OptionError("boundaries: a dict entry needs 'kind' and 'nodes'");
      kind = d["kind"];
      nodes = d["nodes"];
    } else {
      if (!py::isinstance<py::tuple>(item) && !py::isinstance<py::list>(item))
        throw OptionError("boundaries: expected a list of (kind, nodes) pairs or {'kind', 'nodes'} dicts, found " +
                          py::str(item.get_type().attr("__name__")).cast<std::string>());
      const py::tuple t = py::tuple(py::reinterpret_borrow<py::object>(item));
      if (t.size() != 2) throw OptionError("boundaries: expected (kind, nodes) pairs");
      kind = t[0];
      nodes = t[1];
    }
    BoundarySegment s;
    const auto [source, k] = segment_kind(py::str(kind));
    s.source = source;
    s.kind = k;
    s.code = source == SegmentSource::LandList ? natural_ibtype(k) : 0;
    const auto n = table<long long>(nodes, 0, "boundaries nodes");
    for (py::ssize_t i = 0; i < n.shape(0); ++i) {
      const long long v = n.at(i);
      if (v < 0 || v > std::numeric_limits<int>::max())
        throw OptionError(fmt::format("boundaries: node {} is not a valid index", v));
      s.nodes.push_back(static_cast<int>(v));
    }
    out.push_back(std::move(s));
  }
  return out;
}

py::dict coordinates_dict(const CoordinateSystem& crs) {
  py::dict d;
  const bool lonlat = crs.kind != CoordinateKind::Cartesian;
  d["kind"] = lonlat ? "geographic" : "cartesian";
  if (lonlat) {
    d["lon0"] = crs.projection.lon0_deg;
    d["lat0"] = crs.projection.lat0_deg;
    d["radius"] = crs.projection.radius;
    d["projection"] = "ADCIRC CPP (equidistant cylindrical), metres in Mesh.xy and Grid.nodes";
  }
  return d;
}

std::shared_ptr<MeshObject> read(const std::filesystem::path& file, const py::kwargs& kwargs) {
  const std::string path = file.string();
  CLI::App app;
  cli::Common common;
  cli::add_main_options(app, common);
  cli::LoadArgs args;
  std::string mesh;
  CLI::App* info = add_read_options(app, mesh, args);
  std::vector<std::string> argv = cli_arguments(kwargs, *info);
  argv.insert(argv.begin(), {"info", path});
  parse_arguments(app, argv);
  return read_mesh_object(path, args, 1);
}

std::shared_ptr<MeshObject> from_arrays(const py::handle& nodes, const py::handle& triangles, const py::handle& depth,
                                        const py::object& boundaries, std::optional<bool> geographic,
                                        const std::string& title, const std::string& name,
                                        const std::optional<std::filesystem::path>& forcing) {
  OceanMesh m;
  m.title = title;
  const auto xy = table<double>(nodes, 2, "nodes");
  const auto tri = table<long long>(triangles, 3, "triangles");
  const auto z = table<double>(depth, 0, "depth");
  if (z.shape(0) != xy.shape(0))
    throw OptionError(fmt::format("depth: {} values for {} nodes", z.shape(0), xy.shape(0)));
  m.xy.resize(static_cast<std::size_t>(xy.shape(0)));
  m.depth.assign(z.data(), z.data() + z.shape(0));
  for (py::ssize_t i = 0; i < xy.shape(0); ++i)
    m.xy[static_cast<std::size_t>(i)] = {xy.at(i, 0), xy.at(i, 1)};
  m.triangles.resize(static_cast<std::size_t>(tri.shape(0)));
  for (py::ssize_t t = 0; t < tri.shape(0); ++t)
    for (int k = 0; k < 3; ++k) {
      const long long v = tri.at(t, k);
      if (v < 0 || v >= xy.shape(0))
        throw InputError(name, 0,
                         fmt::format("triangle {} names node {}, but the mesh has {} nodes", t, v, xy.shape(0)));
      m.triangles[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)] = static_cast<int>(v);
    }
  m.segments = segments_from(boundaries);
  io::LoadOptions options;
  options.geographic = geographic;
  if (forcing) {
    cli::check_readable_file(forcing->string(), "forcing");
    options.forcing = forcing->string();
  }
  auto out = std::make_shared<MeshObject>();
  Diagnostics diag;
  out->mesh = io::load_mesh_arrays(std::move(m), name, options, diag);
  out->warnings = diag.warnings;
  warn_all(out->warnings, 1);
  return out;
}

} // namespace

void bind_mesh(py::module_& m) {
  py::class_<MeshObject, std::shared_ptr<MeshObject>>(m, "Mesh",
                                                      R"(An unstructured ocean mesh as read (fort.14, Gmsh .msh)
or built from arrays, with its fort.15 forcing when one came with it. Arrays are read-only views of the mesh.)")
      .def_property_readonly(
          "path", [](const MeshObject& o) { return o.mesh.path; }, "the file read (or the name given to from_arrays)")
      .def_property_readonly(
          "title", [](const MeshObject& o) { return o.mesh.input.title; }, "the mesh's title line")
      .def_property_readonly(
          "nodes",
          [](py::object self) {
            const auto& xy = self.cast<const MeshObject&>().mesh.input.xy;
            return view(&xy.data()->x, xy.size(), 2, self);
          },
          "(n, 2) float64: node coordinates as in the file (lon/lat degrees or metres)")
      .def_property_readonly(
          "xy",
          [](py::object self) {
            const auto& xy = self.cast<const MeshObject&>().mesh.metric.xy;
            return view(&xy.data()->x, xy.size(), 2, self);
          },
          "(n, 2) float64: node coordinates in metres (ADCIRC's CPP projection of lon/lat input)")
      .def_property_readonly(
          "depth",
          [](py::object self) {
            const auto& d = self.cast<const MeshObject&>().mesh.input.depth;
            return view(d.data(), d.size(), 1, self);
          },
          "(n,) float64: depth in metres, positive below the datum")
      .def_property_readonly(
          "triangles",
          [](py::object self) {
            const auto& t = self.cast<const MeshObject&>().mesh.input.triangles;
            return view(t.data()->data(), t.size(), 3, self);
          },
          "(m, 3) int32: node indices (0-based) of each triangle, counter-clockwise")
      .def_property_readonly(
          "boundaries",
          [](const MeshObject& o) {
            py::list out;
            for (const BoundarySegment& s : o.mesh.input.segments) {
              py::dict d;
              d["kind"] = std::string(to_string(s.kind));
              d["nodes"] = py::array_t<int>(static_cast<py::ssize_t>(s.nodes.size()), s.nodes.data());
              d["closed"] = s.closed;
              d["code"] = s.code;
              d["name"] = s.name;
              out.append(d);
            }
            return out;
          },
          "boundary segments in file order: dicts with kind (open_sea, land, island, river, radiation, barrier, "
          "other), nodes (int32, 0-based), closed, code (IBTYPE or Gmsh tag) and name")
      .def_property_readonly(
          "coordinates", [](const MeshObject& o) { return coordinates_dict(o.mesh.input.crs); },
          "kind (geographic or cartesian) and, for lon/lat, the CPP projection's centre lon0/lat0 and radius")
      .def_property_readonly(
          "forcing",
          [](const MeshObject& o) -> py::object {
            return o.mesh.fort15 ? py::object(py::str(o.mesh.fort15_path)) : py::none();
          },
          "the fort.15 read with the mesh, or None")
      .def_property_readonly(
          "warnings", [](const MeshObject& o) { return o.warnings; }, "every warning of the reading, in order")
      .def("__len__", [](const MeshObject& o) { return o.mesh.input.num_triangles(); })
      .def("__repr__",
           [](const MeshObject& o) {
             return fmt::format("<bsgen.Mesh {}: {} nodes, {} triangles, {} boundary segments, {}>", o.mesh.path,
                                o.mesh.input.num_nodes(), o.mesh.input.num_triangles(), o.mesh.input.segments.size(),
                                o.mesh.input.crs.kind == CoordinateKind::Cartesian ? "metres" : "lon/lat");
           })
      .def_static("from_arrays", &from_arrays, py::arg("nodes"), py::arg("triangles"), py::arg("depth"),
                  py::arg("boundaries") = py::none(), py::arg("geographic") = py::none(), py::arg("title") = "",
                  py::arg("name") = "arrays", py::arg("forcing") = py::none(),
                  R"(A mesh from numpy arrays (e.g. an oceanmesh result): nodes (n, 2), triangles (m, 3) 0-based, depth
(n,) positive below the datum, boundaries a list of (kind, nodes) with kind open, land, island, river or radiation
(an island ring may repeat its first node at the end or not), geographic None to detect lon/lat as for files. Checked and
repaired as a fort.14 would be (clockwise triangles turned, unused nodes dropped, with warnings); errors raise
bsgen.InputError naming `name`.)");

  m.def("read_mesh", &read, py::arg("path"),
        R"(Reads a fort.14 or Gmsh .msh (with the .15/.17 beside it) as `bsgen generate` does. Keyword options as the
CLI's: forcing, geographic, cartesian, depth (for .msh without depth), open_boundary (Gmsh groups). Warnings are
issued as bsgen.MeshWarning and kept in Mesh.warnings; bad files raise bsgen.InputError "file:line: problem".)");
}

} // namespace bsgen::python
