// Reading Gmsh .msh files: the driver over the section parser (gmsh_parse.cpp, gmsh_elements.cpp) and the boundary
// assembly (gmsh_boundary.cpp). The writer is gmsh_write.cpp.
#include "bsgen/io/gmsh.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "bsgen/io/gmsh_detail.hpp"
#include "bsgen/io/text_reader.hpp"
#include "bsgen/mesh/validate.hpp"

namespace bsgen::io {

namespace {

/// Without any physical line group (Gmsh then saves every element), the curves are told apart by their elementary
/// entity tags, which --open-boundary can name: moves `p.entity_lines` into `p.groups` (with a note) and returns true.
/// Otherwise warns about line elements outside every physical group and returns false.
bool group_curves_by_entity(detail::GmshParsed& p, const std::string& file, Diagnostics& diag) {
  const bool by_entity = p.groups.empty() && !p.entity_lines.empty();
  if (by_entity) {
    p.groups = std::move(p.entity_lines);
    std::string tags;
    for (const auto& [tag, edges] : p.groups)
      tags += (tags.empty() ? "" : ", ") + std::to_string(tag);
    diag.record({Finding::Level::Note, "gmsh.no_physical_groups", file, 0,
                 "no physical line groups: the boundary curves are identified by their entity tags (" + tags + ")",
                 "--open-boundary may name them"});
  } else if (p.unphysical_lines > 0) {
    diag.warn(file, 0,
              std::to_string(p.unphysical_lines) +
                  " line elements belong to no physical group and were ignored (their boundary kinds "
                  "default to land/island)");
  }
  return by_entity;
}

/// The kinds the user gives: `opt.kinds`, and OpenSea for every group `opt.open_boundary` names (OptionError for a
/// name or tag the file does not have).
std::map<int, BoundaryKind> user_group_kinds(const GmshReadOptions& opt, const detail::GmshParsed& p,
                                             const std::string& file, bool by_entity) {
  std::map<int, BoundaryKind> user_kinds = opt.kinds;
  for (const std::string& want : opt.open_boundary) {
    const int tag = detail::resolve_gmsh_group(want, p.groups, p.line_names, file, by_entity);
    user_kinds[tag] = BoundaryKind::OpenSea;
  }
  return user_kinds;
}

/// Whether some node z is nonzero, and whether the depths were taken from z.
struct ZDepths {
  bool z_nonzero = false;
  bool depth_from_z = false;
};

/// Gives every node of `mesh` its depth: z_depth_scale · z when `opt.use_z_as_depth` and some z is nonzero, else
/// `opt.default_depth` (with a warning when nonzero z are ignored).
ZDepths assign_depths(OceanMesh& mesh, const std::vector<double>& z, const GmshReadOptions& opt,
                      const std::string& file, Diagnostics& diag) {
  ZDepths d;
  d.z_nonzero = std::any_of(z.begin(), z.end(), [](double zi) { return zi != 0.0; });
  d.depth_from_z = opt.use_z_as_depth && d.z_nonzero;
  mesh.depth.resize(mesh.xy.size(), opt.default_depth);
  if (d.depth_from_z) {
    for (std::size_t i = 0; i < z.size(); ++i)
      mesh.depth[i] = opt.z_depth_scale * z[i];
  } else if (d.z_nonzero) {
    diag.warn(file, 0,
              "node z coordinates are nonzero but ignored (depth is the default; use z as depth to keep them)");
  }
  return d;
}

OceanMesh read_impl(TextReader& r, const GmshReadOptions& opt, Diagnostics& diag, GmshFileInfo* info) {
  if (!std::isfinite(opt.default_depth)) throw OptionError("gmsh default depth must be a finite number");
  if (!std::isfinite(opt.z_depth_scale)) throw OptionError("gmsh z depth scale must be a finite number");
  detail::GmshParsed p = detail::parse_gmsh_sections(r, diag);
  const std::string& file = r.file();
  if (p.tris.empty()) throw InputError(file, r.line_number(), "the file contains no triangles");
  if (p.repeated_tris > 0)
    diag.warn(file, 0, std::to_string(p.repeated_tris) + " repeated triangles (same nodes) kept once");
  const bool by_entity = group_curves_by_entity(p, file, diag);
  const std::map<int, BoundaryKind> user_kinds = user_group_kinds(opt, p, file, by_entity);

  OceanMesh mesh;
  mesh.title = std::filesystem::path(file).filename().string();
  mesh.xy = std::move(p.xy);
  mesh.triangles = std::move(p.tris);
  const ZDepths depths = assign_depths(mesh, p.z, opt, file, diag);

  SourceLines lines;
  lines.node = std::move(p.node_line);
  lines.element = std::move(p.tri_line);
  std::map<int, BoundaryKind> kinds =
      detail::assemble_gmsh_segments(p, by_entity, user_kinds, opt.default_kinds, file, mesh, lines, diag);

  validate_mesh(mesh, file, lines, diag);
  detail::orient_gmsh_segments(mesh, opt.islands_from_loops);

  if (info) {
    info->version = p.version;
    info->depth_from_file = depths.depth_from_z;
    info->z_nonzero = depths.z_nonzero;
    info->line_names = p.line_names;
    info->group_kinds = kinds;
    info->groups_from_entities = by_entity;
    info->lines = std::move(lines);
    for (const auto& [tag, edges] : p.groups)
      info->group_edges[tag] = detail::unique_gmsh_edges(edges).size();
    info->skipped_elements = p.skipped;
  }
  return mesh;
}

} // namespace

OceanMesh read_gmsh(const std::string& path, const GmshReadOptions& opt, Diagnostics& diag, GmshFileInfo* info) {
  TextReader r(path, '\0');
  return read_impl(r, opt, diag, info);
}

OceanMesh read_gmsh(const std::string& name, const std::string& text, const GmshReadOptions& opt, Diagnostics& diag,
                    GmshFileInfo* info) {
  TextReader r(name, text, '\0');
  return read_impl(r, opt, diag, info);
}

} // namespace bsgen::io
