// The boundary of a Gmsh mesh: the kinds of its physical line groups, their line elements chained into segments,
// and the segments turned so that the domain lies on their left.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "bsgen/io/gmsh_detail.hpp"
#include "bsgen/mesh/edge_key.hpp"
#include "bsgen/mesh/topology.hpp"

namespace bsgen::io {

namespace {

std::string lower(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct Chain {
  std::vector<int> nodes;
  std::vector<std::size_t> lines;
  bool closed = false;
};

// Chains the edges of one group into maximal polylines that stop at nodes of degree ≠ 2 within the group; what is left
// are cycles. Starts follow the file order, so a Gmsh curve keeps its direction.
std::vector<Chain> chain_edges(const std::vector<detail::GmshLineEdge>& edges) {
  std::unordered_map<int, std::vector<int>> adj;
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(edges.size()); ++i) {
    for (int v : {edges[i].a, edges[i].b}) {
      auto& inc = adj[v];
      if (inc.empty()) order.push_back(v);
      inc.push_back(i);
    }
  }
  std::vector<char> used(edges.size(), 0);
  auto walk = [&](int start, int e) {
    Chain c;
    c.nodes.push_back(start);
    c.lines.push_back(edges[e].line);
    int cur = start;
    while (e >= 0) {
      used[e] = 1;
      cur = edges[e].a == cur ? edges[e].b : edges[e].a;
      c.nodes.push_back(cur);
      c.lines.push_back(edges[e].line);
      e = -1;
      const auto& inc = adj[cur];
      if (inc.size() == 2)
        for (int g : inc)
          if (!used[g]) e = g;
    }
    if (c.nodes.size() > 3 && c.nodes.front() == c.nodes.back()) {
      c.nodes.pop_back();
      c.lines.pop_back();
      c.closed = true;
    }
    return c;
  };
  std::vector<Chain> chains;
  for (int v : order)
    if (adj[v].size() != 2)
      for (int e : adj[v])
        if (!used[e]) chains.push_back(walk(v, e));
  for (int i = 0; i < static_cast<int>(edges.size()); ++i)
    if (!used[i]) chains.push_back(walk(edges[i].a, i));
  return chains;
}

double signed_area(const OceanMesh& mesh, const std::vector<int>& loop) {
  double a = 0.0;
  const Vec2 o = mesh.xy[loop[0]];
  for (std::size_t i = 1; i + 1 < loop.size(); ++i)
    a += orient2d(o, mesh.xy[loop[i]], mesh.xy[loop[i + 1]]);
  return 0.5 * a;
}

BoundaryKind group_kind(int tag, const std::string* name, const std::map<int, BoundaryKind>& kinds,
                        const std::map<int, BoundaryKind>& default_kinds) {
  if (auto it = kinds.find(tag); it != kinds.end()) return it->second;
  if (name) {
    const BoundaryKind k = kind_from_physical_name(*name);
    if (k != BoundaryKind::Interior) return k;
  }
  if (auto it = default_kinds.find(tag); it != default_kinds.end()) return it->second;
  return BoundaryKind::Land;
}

} // namespace

BoundaryKind kind_from_physical_name(const std::string& name) {
  const std::string s = lower(name);
  auto has = [&](const char* w) { return s.find(w) != std::string::npos; };
  // Order matters: "island" contains "land", "seawall" is a wall.
  if (has("island")) return BoundaryKind::Island;
  if (has("river")) return BoundaryKind::River;
  if (has("radiation")) return BoundaryKind::Radiation;
  if (has("barrier") || has("weir")) return BoundaryKind::Barrier;
  if (has("coast") || has("land") || has("wall") || has("shore")) return BoundaryKind::Land;
  if (has("open") || has("ocean") || has("sea")) return BoundaryKind::OpenSea;
  if (s == "other") return BoundaryKind::Other;
  return BoundaryKind::Interior;
}

namespace detail {

std::vector<GmshLineEdge> unique_gmsh_edges(const std::vector<GmshLineEdge>& edges) {
  std::unordered_set<std::uint64_t> seen;
  std::vector<GmshLineEdge> out;
  out.reserve(edges.size());
  for (const auto& e : edges)
    if (seen.insert(edge_key(e.a, e.b)).second) out.push_back(e);
  return out;
}

int resolve_gmsh_group(const std::string& want, const std::map<int, std::vector<GmshLineEdge>>& groups,
                       const std::map<int, std::string>& names, const std::string& file, bool by_entity) {
  int tag = 0;
  const auto [p, ec] = std::from_chars(want.data(), want.data() + want.size(), tag);
  if (ec == std::errc() && p == want.data() + want.size() && groups.count(tag)) return tag;
  if (!by_entity)
    for (const auto& [t, name] : names)
      if (groups.count(t) && lower(name) == lower(want)) return t;
  std::string list;
  for (const auto& [t, edges] : groups) {
    list += (list.empty() ? "" : ", ") + std::to_string(t);
    if (auto it = names.find(t); !by_entity && it != names.end()) list += " \"" + it->second + "\"";
  }
  throw OptionError("--open-boundary " + want + ": " + file + " has no " +
                    (by_entity ? "boundary curve with this entity tag" : "physical line group with this tag or name") +
                    " (it has: " + (list.empty() ? "none" : list) + ")");
}

std::map<int, BoundaryKind> assemble_gmsh_segments(const GmshParsed& p, bool by_entity,
                                                   const std::map<int, BoundaryKind>& user_kinds,
                                                   const std::map<int, BoundaryKind>& default_kinds,
                                                   const std::string& file, OceanMesh& mesh, SourceLines& lines,
                                                   Diagnostics& diag) {
  std::map<int, BoundaryKind> kinds;
  std::string unnamed_walls;
  bool any_open = false;
  const std::map<int, BoundaryKind> no_defaults;
  const std::map<int, BoundaryKind>& defaults = by_entity ? no_defaults : default_kinds;
  for (const auto& [tag, edges] : p.groups) {
    auto nit = by_entity ? p.line_names.end() : p.line_names.find(tag);
    const std::string* name = nit != p.line_names.end() ? &nit->second : nullptr;
    const BoundaryKind kind = group_kind(tag, name, user_kinds, defaults);
    kinds[tag] = kind;
    any_open |= kind == BoundaryKind::OpenSea;
    const bool by_user = user_kinds.count(tag) > 0;
    const bool fallback =
        !by_user && !defaults.count(tag) && !(name && kind_from_physical_name(*name) != BoundaryKind::Interior);
    if (fallback)
      unnamed_walls += (unnamed_walls.empty() ? "" : ", ") + std::to_string(tag) + (name ? " \"" + *name + "\"" : "");
    // Unmarked curves of a file without physical groups name nothing: their edges take the default wall kinds (land
    // outside, island round holes), exactly as when the curves were ignored.
    if (by_entity && !by_user) continue;
    for (auto& c : chain_edges(unique_gmsh_edges(edges))) {
      BoundarySegment s;
      s.source = SegmentSource::PhysicalTag;
      s.kind = kind;
      s.code = tag;
      if (name) s.name = *name;
      s.nodes = std::move(c.nodes);
      s.closed = c.closed;
      mesh.segments.push_back(std::move(s));
      lines.segment.push_back(std::move(c.lines));
    }
  }

  // Several boundary groups that no name, rule or option gives a kind, and no open sea: most likely open-ocean sides
  // and rivers tagged by number (as coastal models' examples do). Read as coast, but say how to mark them.
  if (!any_open && p.groups.size() > 1 && !unnamed_walls.empty())
    diag.warn(file, 0,
              std::string(by_entity ? "boundary curves " : "physical line groups ") + unnamed_walls +
                  " have no recognised name and are read as coast (land/island); no open sea: give the open-ocean "
                  "ones with --open-boundary TAG[,TAG...]");
  return kinds;
}

void orient_gmsh_segments(OceanMesh& mesh, bool islands_from_loops) {
  std::unordered_set<std::uint64_t> directed;
  directed.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      directed.insert(directed_key(t[k], t[(k + 1) % 3]));
  for (auto& s : mesh.segments) {
    if (s.nodes.size() < 2) continue;
    if (!directed.count(directed_key(s.nodes[0], s.nodes[1]))) {
      if (s.closed) {
        std::reverse(s.nodes.begin() + 1, s.nodes.end());
      } else {
        std::reverse(s.nodes.begin(), s.nodes.end());
      }
    }
    if (islands_from_loops && s.closed && s.kind == BoundaryKind::Land && signed_area(mesh, s.nodes) < 0.0)
      s.kind = BoundaryKind::Island;
  }
}

} // namespace detail

} // namespace bsgen::io
