#include "bsgen/report/mesh_info.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "bsgen/fields/size_field.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/report/json_values.hpp"
#include "bsgen/report/utf8.hpp"

namespace bsgen {

namespace {

std::string crs_name(CoordinateKind k) {
  switch (k) {
  case CoordinateKind::Cartesian: return "cartesian";
  case CoordinateKind::Geographic: return "geographic";
  case CoordinateKind::ProjectedCpp: return "projected_cpp";
  }
  return "cartesian";
}

BBox bbox_of(const std::vector<Vec2>& pts) {
  BBox b;
  for (auto p : pts)
    b.add(p);
  return b;
}

nlohmann::json bbox_json(const BBox& b) {
  return {{"xmin", b.lo.x}, {"ymin", b.lo.y}, {"xmax", b.hi.x}, {"ymax", b.hi.y}};
}

// JSON has no NaN: an empty statistic is written as null.
using detail::finite_or_null;

} // namespace

MeshInfo compute_mesh_info(const io::LoadedMesh& lm, const Diagnostics& diag) {
  const OceanMesh& in = lm.input;
  const OceanMesh& m = lm.metric;
  MeshInfo info;
  info.file = lm.path;
  info.format = lm.format == io::MeshFormat::Gmsh ? "gmsh" : "fort.14";
  info.title = in.title;
  info.nodes = in.num_nodes();
  info.triangles = in.num_triangles();
  info.crs = in.crs;
  info.bbox_input = bbox_of(in.xy);
  info.bbox_metric = bbox_of(m.xy);
  for (const auto& t : m.triangles)
    info.area_m2 += 0.5 * orient2d(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]]);

  for (int k = 1; k < kBoundaryKindCount; ++k)
    info.boundary[std::string(to_string(static_cast<BoundaryKind>(k)))];
  for (const auto& s : in.segments) {
    if (s.source == SegmentSource::Derived) continue; // fort.17 overrides are not file segments
    ++info.boundary[std::string(to_string(s.kind))].segments;
    if (s.kind == BoundaryKind::OpenSea || s.kind == BoundaryKind::River) {
      ++info.open_segments;
      info.open_nodes += s.nodes.size();
    }
  }
  const auto loops = boundary_loops(m);
  const auto edges = boundary_edges(m, loops);
  info.edges = (3 * m.num_triangles() + edges.size()) / 2; // every interior edge has two half-edges
  info.boundary_edges = edges.size();
  for (const auto& e : edges) {
    auto& b = info.boundary[std::string(to_string(e.kind))];
    ++b.edges;
    b.length_m += distance(m.xy[e.a], m.xy[e.b]);
    info.unlisted_boundary_edges += e.segment < 0;
  }
  info.boundary_loops = loops.size();
  info.islands =
      static_cast<std::size_t>(std::count_if(loops.begin(), loops.end(), [](auto& l) { return l.is_island(); }));
  // Every component of a finite mesh has a boundary loop, so the loops name all components.
  std::vector<int> comps;
  for (const auto& l : loops)
    comps.push_back(l.component);
  std::sort(comps.begin(), comps.end());
  info.components = static_cast<std::size_t>(std::unique(comps.begin(), comps.end()) - comps.begin());

  info.quality = quality_stats(triangle_quality(m));
  info.cfl = cfl_stats(cfl_quotients(m));
  if (!m.depth.empty()) {
    auto [lo, hi] = std::minmax_element(m.depth.begin(), m.depth.end());
    info.depth_min = *lo;
    info.depth_max = *hi;
  }
  info.depth_from_file = lm.depth_from_file;
  info.edge_length_min = INFINITY;
  info.edge_length_max = 0.0;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      double l = distance(m.xy[t[k]], m.xy[t[(k + 1) % 3]]);
      info.edge_length_min = std::min(info.edge_length_min, l);
      info.edge_length_max = std::max(info.edge_length_max, l);
    }
  const auto h = vertex_mean_edge_length(m);
  if (!h.empty()) {
    auto [lo, hi] = std::minmax_element(h.begin(), h.end());
    info.size_min = *lo;
    info.size_max = *hi;
  }
  if (lm.fort15) {
    info.forcing_file = lm.fort15_path;
    for (const auto& c : lm.fort15->boundary_forcing)
      info.constituents.push_back(c.name);
    info.forcing_nodes = lm.fort15->forcing_nodes;
    info.stations = lm.fort15->elevation_stations.size();
  }
  info.fort17_file = lm.fort17_path;
  if (lm.fort17) {
    info.fort17_forcing_groups = lm.fort17->constituents.size();
    info.fort17_sea_edges = lm.fort17->sea.size();
  }
  info.warnings = diag.warnings;
  for (const Finding& f : diag.findings) {
    auto& counts = f.level == Finding::Level::Note ? info.note_counts : info.warning_counts;
    counts[f.code] = diag.finding_counts.count(f.code) ? diag.finding_counts.at(f.code) : 1;
  }
  info.crosses_seam = std::isfinite(in.crs.projection.lon_wrap_min);
  if (lm.format == io::MeshFormat::Gmsh) {
    info.gmsh_groups_from_entities = lm.gmsh.groups_from_entities;
    for (const auto& [tag, kind] : lm.gmsh.group_kinds) {
      MeshInfo::GmshGroup g;
      g.tag = tag;
      g.kind = kind;
      if (auto it = lm.gmsh.line_names.find(tag); it != lm.gmsh.line_names.end() && !lm.gmsh.groups_from_entities)
        g.name = it->second;
      if (auto it = lm.gmsh.group_edges.find(tag); it != lm.gmsh.group_edges.end()) g.edges = it->second;
      info.gmsh_groups.push_back(g);
    }
  }
  return info;
}

nlohmann::json to_json(const MeshInfo& i) {
  nlohmann::json j;
  // Names and messages come from the files, which may hold any bytes: JSON needs UTF-8.
  j["file"] = valid_utf8(i.file);
  j["format"] = i.format;
  j["title"] = valid_utf8(i.title);
  j["nodes"] = i.nodes;
  j["triangles"] = i.triangles;
  j["edges"] = i.edges;
  j["coordinates"] = {{"system", crs_name(i.crs.kind)},
                      {"units", i.crs.kind == CoordinateKind::Geographic ? "degrees" : "metres"},
                      {"metric", i.crs.kind == CoordinateKind::Geographic ? "cpp_projection" : "as_read"}};
  if (i.crs.kind == CoordinateKind::Geographic)
    j["coordinates"]["cpp_centre"] = {{"lon", i.crs.projection.lon0_deg},
                                      {"lat", i.crs.projection.lat0_deg},
                                      {"radius_m", i.crs.projection.radius},
                                      {"from", i.crs.centre_known ? "fort15" : "domain"}};
  j["bbox"] = bbox_json(i.bbox_input);
  j["bbox_m"] = bbox_json(i.bbox_metric);
  j["area_m2"] = i.area_m2;
  nlohmann::json b = nlohmann::json::object();
  for (const auto& [k, s] : i.boundary)
    b[k] = {{"segments", s.segments}, {"edges", s.edges}, {"length_m", s.length_m}};
  j["boundary"] = b;
  j["boundary_edges"] = i.boundary_edges;
  j["unlisted_boundary_edges"] = i.unlisted_boundary_edges;
  j["open_boundaries"] = {{"segments", i.open_segments}, {"nodes", i.open_nodes}};
  j["boundary_loops"] = i.boundary_loops;
  j["islands"] = i.islands;
  j["components"] = i.components;
  nlohmann::json quality = detail::quality_summary_json(i.quality);
  quality["inverted"] = i.quality.inverted;
  quality["histogram_bins"] = "[0,0.1),[0.1,0.2),...,[0.9,1.0]";
  j["quality"] = quality;
  j["cfl_quotient"] = {{"min", finite_or_null(i.cfl.min)},
                       {"max", finite_or_null(i.cfl.max)},
                       {"dry_elements", i.cfl.dry},
                       {"rule", "min over the element's edges of |e| / sqrt(mean depth of its end nodes), metres"}};
  j["depth"] = {{"min", i.depth_min}, {"max", i.depth_max}, {"from_file", i.depth_from_file}};
  j["edge_length_m"] = {{"min", finite_or_null(i.edge_length_min)}, {"max", finite_or_null(i.edge_length_max)}};
  j["size_field_m"] = {{"min", finite_or_null(i.size_min)},
                       {"max", finite_or_null(i.size_max)},
                       {"definition", "mean length of the edges incident to a node"}};
  nlohmann::json constituents = nlohmann::json::array();
  for (const auto& c : i.constituents)
    constituents.push_back(valid_utf8(c));
  if (!i.forcing_file.empty())
    j["forcing"] = {{"file", valid_utf8(i.forcing_file)},
                    {"constituents", constituents},
                    {"nodes", i.forcing_nodes},
                    {"elevation_stations", i.stations}};
  else
    j["forcing"] = nullptr;
  if (i.fort17_file.empty())
    j["fort17"] = nullptr;
  else
    j["fort17"] = {{"file", valid_utf8(i.fort17_file)},
                   {"forcing_groups", i.fort17_forcing_groups},
                   {"sea_edges", i.fort17_sea_edges}};
  nlohmann::json warnings = nlohmann::json::array();
  for (const auto& w : i.warnings)
    warnings.push_back(valid_utf8(w));
  j["warnings"] = warnings;
  j["warning_counts"] = i.warning_counts;
  j["note_counts"] = i.note_counts;
  j["coordinates"]["crosses_seam"] = i.crosses_seam;
  if (!i.gmsh_groups.empty() || i.format == "gmsh") {
    nlohmann::json g = nlohmann::json::array();
    for (const auto& x : i.gmsh_groups)
      g.push_back({{"tag", x.tag}, {"name", valid_utf8(x.name)}, {"kind", to_string(x.kind)}, {"edges", x.edges}});
    j["gmsh_groups"] = {{"by", i.gmsh_groups_from_entities ? "entity" : "physical"}, {"groups", g}};
  }
  return j;
}

std::string to_text(const MeshInfo& i) {
  std::string s;
  auto out = std::back_inserter(s);
  fmt::format_to(out, "{} ({}): {}\n", i.file, i.format, i.title);
  fmt::format_to(out, "  nodes {}  triangles {}  edges {}\n", i.nodes, i.triangles, i.edges);
  if (i.crs.kind == CoordinateKind::Geographic)
    fmt::format_to(out, "  coordinates  lon/lat degrees; metric via CPP centre ({:.4f}, {:.4f}) from {}{}\n",
                   i.crs.projection.lon0_deg, i.crs.projection.lat0_deg, i.crs.centre_known ? "fort.15" : "the domain",
                   i.crosses_seam ? (i.crs.projection.lon_wrap_min < 0 ? "; crosses the 180° meridian"
                                                                       : "; crosses Greenwich (0…360)")
                                  : "");
  else
    fmt::format_to(out, "  coordinates  cartesian metres\n");
  fmt::format_to(out, "  bbox         x [{:.6g}, {:.6g}]  y [{:.6g}, {:.6g}]\n", i.bbox_input.lo.x, i.bbox_input.hi.x,
                 i.bbox_input.lo.y, i.bbox_input.hi.y);
  fmt::format_to(out, "  extent       {:.1f} km x {:.1f} km, water area {:.1f} km²\n", i.bbox_metric.size().x / 1e3,
                 i.bbox_metric.size().y / 1e3, i.area_m2 / 1e6);
  fmt::format_to(out, "  boundary     {} edges in {} loops; {} islands; {} connected component(s)\n", i.boundary_edges,
                 i.boundary_loops, i.islands, i.components);
  fmt::format_to(out, "               open boundaries: {} segment(s), {} nodes\n", i.open_segments, i.open_nodes);
  for (const auto& [k, b] : i.boundary)
    if (b.edges > 0 || b.segments > 0)
      fmt::format_to(out, "    {:<10} {:>4} segment(s) {:>7} edges {:>12.1f} km\n", k, b.segments, b.edges,
                     b.length_m / 1e3);
  if (!i.gmsh_groups.empty()) {
    fmt::format_to(out, "    gmsh {} groups:", i.gmsh_groups_from_entities ? "curve (entity)" : "physical line");
    for (const auto& g : i.gmsh_groups)
      fmt::format_to(out, " {}{} -> {} ({} edges);", g.tag, g.name.empty() ? "" : " \"" + g.name + "\"",
                     to_string(g.kind), g.edges);
    fmt::format_to(out, "\n");
  }
  if (i.unlisted_boundary_edges > 0)
    fmt::format_to(out, "    ({} boundary edges listed in no segment: treated as land/island walls)\n",
                   i.unlisted_boundary_edges);
  fmt::format_to(out, "  quality      mean ratio min {:.4f}  mean {:.4f}  inverted {}\n", i.quality.min, i.quality.mean,
                 i.quality.inverted);
  std::size_t peak = 1;
  for (auto c : i.quality.histogram)
    peak = std::max(peak, c);
  for (int b = 0; b < 10; ++b) {
    std::size_t c = i.quality.histogram[b];
    fmt::format_to(out, "    [{:.1f},{:.1f}{} {:>8} {}\n", b / 10.0, (b + 1) / 10.0, b == 9 ? "]" : ")", c,
                   std::string((c * 40 + peak - 1) / peak, '#'));
  }
  fmt::format_to(out, "  CFL quotient dx/sqrt(H)  min {:.2f}  max {:.2f}{}\n", i.cfl.min, i.cfl.max,
                 i.cfl.dry ? fmt::format("  ({} dry elements excluded)", i.cfl.dry) : "");
  fmt::format_to(out, "  depth        [{:.3f}, {:.3f}] m{}\n", i.depth_min, i.depth_max,
                 i.depth_from_file ? "" : " (absent in the file: default)");
  fmt::format_to(out, "  edge length  [{:.1f}, {:.1f}] m; size field h [{:.1f}, {:.1f}] m\n", i.edge_length_min,
                 i.edge_length_max, i.size_min, i.size_max);
  if (!i.forcing_file.empty()) {
    std::string names;
    for (const auto& c : i.constituents)
      names += (names.empty() ? "" : " ") + c;
    fmt::format_to(out, "  forcing      {}: {} constituent(s) [{}], {}; {} elevation station(s)\n", i.forcing_file,
                   i.constituents.size(), names,
                   i.forcing_nodes ? fmt::format("tables on {} nodes", i.forcing_nodes)
                                   : std::string("no per-node tables"),
                   i.stations);
  }
  if (!i.fort17_file.empty())
    fmt::format_to(out, "  fort.17      {}: {} forcing group(s) on {} sea edges\n", i.fort17_file,
                   i.fort17_forcing_groups, i.fort17_sea_edges);
  auto counts = [](const std::map<std::string, std::size_t>& m) {
    std::string t;
    std::size_t n = 0;
    for (const auto& [code, c] : m) {
      t += fmt::format("{}{} {}", t.empty() ? "" : ", ", code, c);
      n += c;
    }
    return std::pair{n, t};
  };
  const auto [nw, tw] = counts(i.warning_counts);
  const auto [nn, tn] = counts(i.note_counts);
  if (nw + nn > 0)
    fmt::format_to(out, "  read         {} warning(s){}{}; {} note(s){}{} (bsgen check lists them with their lines)\n",
                   nw, nw ? ": " : "", tw, nn, nn ? ": " : "", tn);
  return s;
}

} // namespace bsgen
