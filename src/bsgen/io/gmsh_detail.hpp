#pragma once
// Internal to the Gmsh reader (io/gmsh*.cpp): what the section parser collects from a .msh file, and the steps that
// turn it into an OceanMesh's boundary segments.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/geometry/vec2.hpp"
#include "bsgen/io/gmsh.hpp"
#include "bsgen/io/text_reader.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/mesh/validate.hpp"

namespace bsgen::io::detail {

/// One line element (its two corner nodes, 0-based) and the file line it stands on.
struct GmshLineEdge {
  int a = 0;
  int b = 0;
  std::size_t line = 0;
};

/// Hash of a sorted node triple, to drop repeated triangles.
struct GmshTripleHash {
  std::size_t operator()(const std::array<int, 3>& t) const {
    std::uint64_t h = static_cast<std::uint32_t>(t[0]);
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint32_t>(t[1]);
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint32_t>(t[2]);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

/// Everything the section parser read from a .msh file, nodes numbered 0.. in file order.
struct GmshParsed {
  std::string version;
  int major = 0;
  std::vector<Vec2> xy;
  std::vector<double> z;
  std::vector<std::size_t> node_line;
  std::unordered_map<long long, int> node_index;
  std::vector<std::array<int, 3>> tris;
  std::vector<std::size_t> tri_line;
  std::unordered_set<std::array<int, 3>, GmshTripleHash> tri_seen; // sorted triples, to drop repeated elements
  std::map<int, std::vector<GmshLineEdge>> groups;
  std::map<int, std::string> line_names;
  std::map<std::pair<int, int>, std::vector<int>> entity_physicals; // (dim, tag) → physical tags (4.1)
  std::set<long long> warned_types;
  std::size_t skipped = 0;
  std::size_t repeated_tris = 0;
  std::size_t unphysical_lines = 0;
  std::map<int, std::vector<GmshLineEdge>> entity_lines; // line elements in no physical group, by elementary entity tag
  bool have_format = false, have_nodes = false, have_elements = false;
};

/// Reads every section of the .msh text behind `r` (formats 2.x and 4.1) into a GmshParsed. Throws InputError through
/// `r` for malformed, binary, partitioned or unsupported files; warns once per skipped element type into `diag`.
GmshParsed parse_gmsh_sections(TextReader& r, Diagnostics& diag);

/// Adds one element of Gmsh type `type` whose node tags are `f[first ..]`, in the physical groups `phys` (empty: none)
/// of the elementary entity `entity`, to `p`: triangles (repeats counted, not kept) and line edges (by group, or by
/// entity when ungrouped); points and volumes are checked and skipped, higher orders reduced to their corners, with one
/// warning per type. Throws through `r` for quadrangles, a wrong node count or an unknown node tag.
void add_gmsh_element(TextReader& r, GmshParsed& p, Diagnostics& diag, long long type,
                      const std::vector<std::string_view>& f, std::size_t first, const std::vector<int>& phys,
                      int entity);

/// `edges` without repeats of the same undirected edge (first occurrence kept, order kept).
std::vector<GmshLineEdge> unique_gmsh_edges(const std::vector<GmshLineEdge>& edges);

/// The group tag that `want` (a tag number, or a physical name compared case-insensitively unless `by_entity`) names
/// among `groups`; OptionError listing the groups of `file` when none does.
int resolve_gmsh_group(const std::string& want, const std::map<int, std::vector<GmshLineEdge>>& groups,
                       const std::map<int, std::string>& names, const std::string& file, bool by_entity);

/// Appends to `mesh.segments` (and their node lines to `lines.segment`) one PhysicalTag segment per chain of the
/// edges of each group of `p`, with the group's kind by the precedence of read_gmsh (`user_kinds`, the physical name,
/// `default_kinds`, else Land). With `by_entity` the groups are curve entities: no names, no `default_kinds`, and only
/// those in `user_kinds` make segments. Warns into `diag` when several groups fall back to Land and none is open sea.
/// Returns the kind of every group.
std::map<int, BoundaryKind> assemble_gmsh_segments(const GmshParsed& p, bool by_entity,
                                                   const std::map<int, BoundaryKind>& user_kinds,
                                                   const std::map<int, BoundaryKind>& default_kinds,
                                                   const std::string& file, OceanMesh& mesh, SourceLines& lines,
                                                   Diagnostics& diag);

/// Turns every segment of `mesh` so that the domain lies on its left; with `islands_from_loops`, closed Land segments
/// round a hole become Island.
void orient_gmsh_segments(OceanMesh& mesh, bool islands_from_loops);

} // namespace bsgen::io::detail
