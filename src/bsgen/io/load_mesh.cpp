#include "bsgen/io/load_mesh.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unordered_map>

#include <fmt/format.h>

#include "bsgen/io/fort14.hpp"
#include "bsgen/mesh/mesh_projection.hpp"
#include "bsgen/mesh/segment_repair.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/mesh/validate.hpp"

namespace bsgen::io {

namespace fs = std::filesystem;

namespace {

MeshFormat detect_format(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".msh") return MeshFormat::Gmsh;
  if (ext == ".14" || ext == ".grd") return MeshFormat::Fort14;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::string first;
  std::getline(in, first);
  return first.rfind("$MeshFormat", 0) == 0 ? MeshFormat::Gmsh : MeshFormat::Fort14;
}

/// fort.15 beside fort.14, bahamas.15 beside bahamas.14.
fs::path sibling(const std::string& path, const std::string& ext) {
  fs::path p(path);
  fs::path candidate = p;
  candidate.replace_extension(ext);
  return candidate != p ? candidate : fs::path{};
}

std::size_t open_boundary_nodes(const OceanMesh& mesh) {
  std::size_t n = 0;
  for (const auto& s : mesh.segments)
    if (s.source == SegmentSource::OpenList) n += s.nodes.size();
  return n;
}

void apply_fort17(OceanMesh& mesh, const Fort17& f17, const std::string& f17_path, Diagnostics& diag) {
  const std::size_t mesh_edges = group_edges(mesh.triangles, mesh.num_nodes()).groups();
  if (mesh_edges != f17.edges.size()) {
    diag.warn(f17_path + ": ignored: " + std::to_string(f17.edges.size()) + " edges, but the mesh has " +
              std::to_string(mesh_edges));
    return;
  }
  std::unordered_map<std::uint64_t, BoundaryKind> current;
  for (const auto& e : boundary_edges(mesh))
    current[edge_key(e.a, e.b)] = e.kind;
  std::size_t changed = 0;
  for (const auto& [nodes, kind] : fort17_boundary_edges(f17)) {
    auto it = current.find(edge_key(nodes[0], nodes[1]));
    if (it == current.end() || it->second == kind) continue;
    // fort.17 lists island edges in its land section: an island stays an island.
    if (kind == BoundaryKind::Land && it->second == BoundaryKind::Island) continue;
    BoundarySegment seg;
    seg.source = SegmentSource::Derived;
    seg.kind = kind;
    seg.nodes = {nodes[0], nodes[1]};
    mesh.segments.push_back(std::move(seg));
    ++changed;
  }
  if (changed > 0)
    diag.warn(f17_path + ": overrides the fort.14 boundary kind of " + std::to_string(changed) + " edges");
}

/// The fort.15 (options.forcing, else the sibling when options.auto_forcing) and, for a fort.14, the fort.17 beside
/// it, whose boundary kinds override the mesh's.
void read_forcing(LoadedMesh& out, const LoadOptions& options, Diagnostics& diag) {
  const std::string& path = out.path;
  fs::path f15 = options.forcing;
  if (f15.empty() && options.auto_forcing) {
    fs::path s = sibling(path, ".15");
    std::error_code ec;
    if (!s.empty() && fs::is_regular_file(s, ec)) f15 = s;
  } else if (!f15.empty() && !fs::is_regular_file(f15)) {
    throw OptionError("forcing file " + f15.string() + " does not exist");
  }
  if (!f15.empty()) {
    out.fort15 = read_fort15(f15.string(), diag, static_cast<int>(open_boundary_nodes(out.input)));
    out.fort15_path = f15.string();
  }
  if (out.format == MeshFormat::Fort14 && options.auto_forcing) {
    fs::path f17 = sibling(path, ".17");
    std::error_code ec;
    if (!f17.empty() && fs::is_regular_file(f17, ec)) {
      out.fort17 = read_fort17(f17.string(), diag);
      out.fort17_path = f17.string();
      apply_fort17(out.input, *out.fort17, out.fort17_path, diag);
    }
  }
}

/// Lon/lat detection and out.metric: the CPP projection of lon/lat input, else out.input itself.
void project(LoadedMesh& out, const LoadOptions& options) {
  const std::string& path = out.path;
  std::optional<int> ics;
  if (out.fort15) ics = out.fort15->ics;
  bool geographic = false;
  try {
    geographic = options.geographic ? *options.geographic : looks_geographic(out.input, ics);
  } catch (const OptionError& e) {
    // An ICS bsgen cannot interpret is bad input in the fort.15, not an option the user gave.
    throw InputError(out.fort15_path, 0, e.what());
  }
  if (geographic) {
    out.input.crs.kind = CoordinateKind::Geographic;
    std::optional<CppProjection> centre;
    if (out.fort15) {
      CppProjection c;
      c.lon0_deg = out.fort15->slam0;
      c.lat0_deg = out.fort15->sfea0;
      centre = c;
    }
    try {
      out.metric = project_to_metres(out.input, centre);
    } catch (const InputError& e) {
      throw InputError(path, e.line(), e.message());
    } catch (const OptionError& e) {
      // A projection centre at a pole (SFEA0 of the fort.15) is bad input in that file.
      throw InputError(out.fort15 ? out.fort15_path : path, 0, e.what());
    }
    out.input.crs = out.metric.crs;
    out.input.crs.kind = CoordinateKind::Geographic;
  } else {
    if (std::isfinite(out.input.crs.projection.lon_wrap_min))
      throw OptionError(path + ": the coordinates cross the 180° meridian (or Greenwich in 0…360) as longitudes do "
                               "and were checked as such; read them as lon/lat (drop --cartesian, or fix the fort.15 "
                               "ICS)");
    out.metric = out.input;
  }
}

} // namespace

LoadedMesh load_mesh(const std::string& path, const LoadOptions& options, Diagnostics& diag) {
  LoadedMesh out;
  out.path = path;
  out.format = detect_format(path);
  if (out.format == MeshFormat::Gmsh) {
    GmshFileInfo& info = out.gmsh;
    out.input = read_gmsh(path, options.gmsh, diag, &info);
    out.lines = std::move(info.lines);
    out.depth_from_file = info.depth_from_file;
    if (!info.depth_from_file)
      diag.warn(
          fmt::format("{}: no depth in the file; using {} m everywhere (--depth)", path, options.gmsh.default_depth));
  } else {
    if (!options.gmsh.open_boundary.empty())
      throw OptionError("--open-boundary names Gmsh physical groups; " + path +
                        " is a fort.14, whose open boundaries are its NOPE segments");
    out.input = read_fort14(path, diag, &out.lines);
  }

  read_forcing(out, options, diag);
  project(out, options);
  return out;
}

LoadedMesh load_mesh_arrays(OceanMesh mesh, const std::string& name, const LoadOptions& options, Diagnostics& diag) {
  if (!options.gmsh.open_boundary.empty())
    throw OptionError("--open-boundary names Gmsh physical groups; a mesh built from arrays has its open boundaries "
                      "as segments of kind open");
  LoadedMesh out;
  out.path = name;
  out.format = MeshFormat::Fort14;
  const auto n = static_cast<long long>(mesh.num_nodes());
  for (std::size_t k = 0; k < mesh.segments.size(); ++k)
    for (const int v : mesh.segments[k].nodes)
      if (v < 0 || v >= n)
        throw InputError(name, 0, fmt::format("boundary segment {} names node {}, but the mesh has {} nodes", k, v, n));
  SourceLines lines;
  tidy_boundary_lists(mesh, name, lines, diag);
  validate_mesh(mesh, name, lines, diag);
  close_loops_by_geometry(mesh);
  orient_boundary_lists(mesh, name, lines, diag);
  out.input = std::move(mesh);
  LoadOptions forcing_only = options;
  forcing_only.auto_forcing = false; // no file, so nothing beside it
  read_forcing(out, forcing_only, diag);
  project(out, options);
  return out;
}

} // namespace bsgen::io
