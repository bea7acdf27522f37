#include "bsgen/output/adcirc_output.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/geometry/predicates.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/geometry/segment_distance.hpp"
#include "bsgen/io/atomic_file.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/mesh/edge_key.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/output/fort17_writer.hpp"
#include "bsgen/output/segment_sources.hpp"

namespace bsgen::output {

// The readers and format primitives of io/ (fort.14/15/17, atomic files, boundary codes).
using namespace bsgen::io;
namespace {

/// The kind written for an edge of kind k on a loop: walls follow the loop, kinds without an IBTYPE of their own
/// become walls.
BoundaryKind segment_kind(BoundaryKind k, bool island_loop) {
  switch (k) {
  case BoundaryKind::OpenSea:
  case BoundaryKind::River:
  case BoundaryKind::Radiation:
  case BoundaryKind::Barrier: return k;
  default: return island_loop ? BoundaryKind::Island : BoundaryKind::Land;
  }
}

/// IBTYPEs of ADCIRC's three no-flow families (external, internal): {0, 1}, {10, 11}, {20, 21}.
bool is_family_wall(int code) { return code == 0 || code == 1 || code == 10 || code == 11 || code == 20 || code == 21; }

/// The external (island = false) or internal member of a family wall code's pair.
int family_member(int code, bool island) { return code - code % 10 + (island ? 1 : 0); }

/// The input's own wall codes: the IBTYPE of most outer-wall edges, and of most island edges (by edge count over the
/// LandList segments). An input without islands gives its mainland code's internal member to islands, and the other
/// way round; an input without land segments (a Gmsh file, or all boundaries unlisted) gives 0 and 1.
struct WallCodes {
  int land = 0;
  int island = 1;
};

WallCodes input_wall_codes(const OceanMesh* input) {
  WallCodes w;
  if (input == nullptr) return w;
  std::map<int, std::size_t> land, island;
  for (const BoundarySegment& s : input->segments) {
    if (s.source != SegmentSource::LandList || s.nodes.size() < 2) continue;
    const std::size_t edges = s.nodes.size() - (s.closed ? 0 : 1);
    if (s.kind == BoundaryKind::Land && kind_from_ibtype(s.code) == BoundaryKind::Land) land[s.code] += edges;
    if (s.kind == BoundaryKind::Island && kind_from_ibtype(s.code) == BoundaryKind::Island) island[s.code] += edges;
  }
  const auto most = [](const std::map<int, std::size_t>& m) {
    int best = -1;
    std::size_t n = 0;
    for (const auto& [code, count] : m)
      if (count > n) best = code, n = count; // ties: the smaller code
    return best;
  };
  const int l = most(land), i = most(island);
  if (l >= 0) w.land = l;
  if (i >= 0) w.island = i;
  if (l >= 0 && i < 0 && is_family_wall(l)) w.island = family_member(l, true);
  if (i >= 0 && l < 0 && is_family_wall(i)) w.land = family_member(i, false);
  return w;
}

/// The IBTYPE of one grid boundary edge of written kind `kind` on an island loop or not, following input segment
/// `src` (−1: none). Walls keep the input segment's code when that segment is a wall of the same side (mainland or
/// island); an edge that changed sides (a hole of the grid cut from the mainland or the sea, an island merged with
/// the coast) takes the input's code for its side. Barriers keep an external-barrier code (3, 13, 23); internal
/// barriers (IBCONN pairs) cannot be paired on a new grid and become walls (`unpaired` counts them). River and
/// radiation keep the input's code of that kind, else kRiverIbtype / 30.
int edge_ibtype(BoundaryKind& kind, bool island_loop, const OceanMesh* input, int src, const WallCodes& walls,
                std::size_t& unpaired) {
  const BoundarySegment* s = (input && src >= 0) ? &input->segments[static_cast<std::size_t>(src)] : nullptr;
  const bool land_list = s && s->source == SegmentSource::LandList;
  const int wall = island_loop ? walls.island : walls.land;
  switch (kind) {
  case BoundaryKind::River:
    return land_list && kind_from_ibtype(s->code) == BoundaryKind::River ? s->code : kRiverIbtype;
  case BoundaryKind::Radiation: return land_list && kind_from_ibtype(s->code) == BoundaryKind::Radiation ? s->code : 30;
  case BoundaryKind::Barrier:
    if (land_list && kind_from_ibtype(s->code) == BoundaryKind::Barrier && !ibtype_has_paired_node(s->code))
      return s->code;
    if (land_list && ibtype_has_paired_node(s->code)) ++unpaired;
    kind = island_loop ? BoundaryKind::Island : BoundaryKind::Land;
    return wall;
  default: break;
  }
  // Walls (Land / Island after segment_kind).
  if (land_list && is_wall(s->kind) && kind_from_ibtype(s->code) == kind) return s->code;
  return wall;
}

} // namespace

OceanMesh active_mesh(const GeneratedGrid& g, const CoordinateSystem& input_crs, std::vector<int>* grid_node_of,
                      const AdcircOptions& options) {
  const std::vector<std::array<int, 3>> tris = g.grid.triangles();
  if (g.adapt.active.size() != tris.size())
    throw std::invalid_argument("active_mesh: adapt.active has " + std::to_string(g.adapt.active.size()) +
                                " flags for " + std::to_string(tris.size()) + " triangles");
  const int np = g.grid.num_nodes();
  if (g.grid.depth.size() != static_cast<std::size_t>(np))
    throw std::invalid_argument("active_mesh: grid depth size differs from the node count");

  // Compact numbering in increasing grid-node order: mark, then prefix-number.
  std::vector<int> new_of(np, -1);
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (g.adapt.active[t])
      for (int v : tris[t]) {
        if (v < 0 || v >= np) throw std::invalid_argument("active_mesh: triangle names a node outside the grid");
        new_of[v] = 0;
      }
  std::vector<int> old_of;
  for (int v = 0; v < np; ++v)
    if (new_of[v] == 0) {
      new_of[v] = static_cast<int>(old_of.size());
      old_of.push_back(v);
    }
  if (old_of.empty()) throw std::invalid_argument("active_mesh: the grid has no active triangle");

  const OceanMesh* input = options.input;
  SegmentSources sources;
  if (input) sources = segment_sources(g, *input);
  const WallCodes walls = input_wall_codes(input);

  OceanMesh m;
  m.title = options.title.empty() ? "bsgen active grid" : options.title;
  m.crs = input_crs;
  m.xy.reserve(old_of.size());
  m.depth.reserve(old_of.size());
  for (int v : old_of) {
    m.xy.push_back(g.grid.xy[v]);
    m.depth.push_back(g.grid.depth[v]);
  }
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (g.adapt.active[t]) m.triangles.push_back({new_of[tris[t][0]], new_of[tris[t][1]], new_of[tris[t][2]]});

  struct EdgeInfo {
    BoundaryKind kind;
    int source; // input segment, −1 none
  };
  std::unordered_map<std::uint64_t, EdgeInfo> info_of;
  info_of.reserve(g.boundary.edges.size() * 2);
  for (std::size_t i = 0; i < g.boundary.edges.size(); ++i) {
    const ActiveBoundaryEdge& e = g.boundary.edges[i];
    if (e.a >= 0 && e.a < np && e.b >= 0 && e.b < np && new_of[e.a] >= 0 && new_of[e.b] >= 0)
      info_of[directed_key(new_of[e.a], new_of[e.b])] = {e.kind, input ? sources.edge_segment[i] : -1};
  }

  // Loops in metres: the CPP inverse preserves orientation, so the loops are the same either way.
  const std::vector<BoundaryLoop> loops = boundary_loops(m);
  std::vector<BoundarySegment> open, outer, island;
  std::size_t unpaired = 0;
  for (const BoundaryLoop& loop : loops) {
    const std::size_t n = loop.nodes.size();
    const bool island_loop = loop.is_island();
    std::vector<BoundaryKind> kinds(n);
    std::vector<int> codes(n, 0), srcs(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      auto it = info_of.find(directed_key(loop.nodes[i], loop.nodes[(i + 1) % n]));
      // An edge the classification missed is a wall, ADCIRC's default.
      kinds[i] = segment_kind(it == info_of.end() ? BoundaryKind::Land : it->second.kind, island_loop);
      srcs[i] = it == info_of.end() ? -1 : it->second.source;
      if (kinds[i] != BoundaryKind::OpenSea)
        codes[i] = edge_ibtype(kinds[i], island_loop, input, srcs[i], walls, unpaired);
    }
    const auto same = [&](std::size_t i, std::size_t j) { return kinds[i] == kinds[j] && codes[i] == codes[j]; };
    auto emit = [&](BoundarySegment seg, int code, int src) {
      if (seg.kind == BoundaryKind::OpenSea) {
        seg.source = SegmentSource::OpenList;
        seg.code = 0;
        open.push_back(std::move(seg));
        return;
      }
      seg.source = SegmentSource::LandList;
      seg.code = code;
      // External barriers: the input's barrier columns at the input node nearest to each grid node (the segment's
      // own row for that node; its first row when the node is not on that segment).
      const int stride = ibtype_extra_columns(code);
      if (stride > 0 && !ibtype_has_paired_node(code) && src >= 0 && input) {
        const BoundarySegment& in = input->segments[static_cast<std::size_t>(src)];
        if (in.extra_stride == stride && in.extra.size() == in.nodes.size() * static_cast<std::size_t>(stride)) {
          seg.extra_stride = stride;
          for (int v : seg.nodes) {
            const int near = sources.node_input_node[old_of[v]];
            const auto at = std::find(in.nodes.begin(), in.nodes.end(), near);
            const std::size_t row = at == in.nodes.end() ? 0 : static_cast<std::size_t>(at - in.nodes.begin());
            seg.extra.insert(seg.extra.end(), in.extra.begin() + row * stride, in.extra.begin() + (row + 1) * stride);
          }
        }
      }
      (island_loop ? island : outer).push_back(std::move(seg));
    };
    std::size_t start = n;
    for (std::size_t i = 0; i < n; ++i)
      if (!same(i, (i + n - 1) % n)) {
        start = i;
        break;
      }
    if (start == n) { // one kind and code around the loop
      BoundarySegment seg;
      seg.kind = kinds[0];
      seg.nodes = loop.nodes;
      // ADCIRC closes internal no-flow boundaries (IBTYPE 1, 11, 21) itself; any other list repeats its first node.
      if (seg.kind == BoundaryKind::Island && is_family_wall(codes[0]))
        seg.closed = true;
      else
        seg.nodes.push_back(loop.nodes[0]);
      emit(std::move(seg), codes[0], srcs[0]);
      continue;
    }
    for (std::size_t k = 0; k < n;) {
      const std::size_t i0 = (start + k) % n;
      BoundarySegment seg;
      seg.kind = kinds[i0];
      seg.nodes.push_back(loop.nodes[i0]);
      while (k < n && same((start + k) % n, i0)) {
        seg.nodes.push_back(loop.nodes[(start + k + 1) % n]);
        ++k;
      }
      emit(std::move(seg), codes[i0], srcs[i0]);
    }
  }
  for (auto* group : {&open, &outer, &island})
    for (auto& s : *group)
      m.segments.push_back(std::move(s));
  if (options.notes && unpaired > 0)
    options.notes->push_back(fmt::format("grid.14: {} boundary edges follow an internal barrier of the input (IBTYPE "
                                         "4/24/5/25/64); their node pairs do not exist on the new grid, so they are "
                                         "written as no-flow walls",
                                         unpaired));

  if (input_crs.kind == CoordinateKind::Geographic || input_crs.kind == CoordinateKind::ProjectedCpp) {
    for (Vec2& p : m.xy)
      p = cpp_inverse(input_crs.projection, p);
    m.crs.kind = CoordinateKind::Geographic;
  }
  if (grid_node_of) *grid_node_of = std::move(old_of);
  return m;
}

void write_grid14(const std::string& path, const OceanMesh& active) { write_fort14(active, path); }

namespace {

/// The data part of a fort.15 line (before '!'), trimmed.
std::string_view data_of(std::string_view line) {
  line = line.substr(0, line.find('!'));
  const auto b = line.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = line.find_last_not_of(" \t\r");
  return line.substr(b, e - b + 1);
}

/// The point of the closed triangle (a, b, c) nearest to p (p itself inside).
Vec2 nearest_in_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c) {
  const int d1 = orient2d_sign(a, b, p), d2 = orient2d_sign(b, c, p), d3 = orient2d_sign(c, a, p);
  const bool ccw = orient2d_sign(a, b, c) > 0;
  if (ccw ? (d1 >= 0 && d2 >= 0 && d3 >= 0) : (d1 <= 0 && d2 <= 0 && d3 <= 0)) return p;
  SegmentProjection best = project_to_segment(p, a, b);
  for (const auto& [u, v] : {std::pair{b, c}, std::pair{c, a}})
    if (const SegmentProjection q = project_to_segment(p, u, v); q.distance2 < best.distance2) best = q;
  return best.point;
}

/// The station lines of one section (its LineRange: the output-control line, the count line, the station lines):
/// the rewritten lines replace [range.begin + 1, range.end). Stations outside the active mesh are moved or dropped.
std::vector<std::string> station_section(const Fort15& f15, const LineRange& range, const char* what,
                                         const OceanMesh& active, const TriangleLocator& locator,
                                         const Grid15Stations& st) {
  std::vector<std::string> lines;
  std::size_t count_line = std::string::npos;
  std::vector<std::size_t> station_lines;
  for (std::size_t i = range.begin + 1; i < range.end && i < f15.lines.size(); ++i) {
    if (data_of(f15.lines[i]).empty()) continue;
    if (count_line == std::string::npos)
      count_line = i;
    else
      station_lines.push_back(i);
  }
  if (count_line == std::string::npos) { // nothing to rewrite
    for (std::size_t i = range.begin + 1; i < range.end && i < f15.lines.size(); ++i)
      lines.push_back(f15.lines[i]);
    return lines;
  }
  const bool lonlat = f15.spherical() && st.input_crs.kind != CoordinateKind::Cartesian;
  const std::vector<Station>& stations =
      std::string_view(what) == "elevation" ? f15.elevation_stations : f15.velocity_stations;
  std::vector<std::string> kept;
  std::size_t dropped = 0;
  for (std::size_t k = 0; k < station_lines.size(); ++k) {
    const std::string& line = f15.lines[station_lines[k]];
    if (k >= stations.size()) {
      kept.push_back(line);
      continue;
    }
    const Station& s = stations[k];
    const Vec2 p = lonlat ? cpp_forward(st.input_crs.projection, {s.x, s.y}) : Vec2{s.x, s.y};
    if (locator.locate(p) >= 0) {
      kept.push_back(line);
      continue;
    }
    // The nearest active triangle (ties: the smaller index) and its point nearest to the station.
    double best = std::numeric_limits<double>::infinity();
    std::size_t tri = 0;
    Vec2 near;
    for (std::size_t t = 0; t < active.triangles.size(); ++t) {
      const auto& tr = active.triangles[t];
      const Vec2 q = nearest_in_triangle(p, st.xy_m[tr[0]], st.xy_m[tr[1]], st.xy_m[tr[2]]);
      if (const double d = distance(p, q); d < best) best = d, tri = t, near = q;
    }
    if (st.drop_outside) {
      ++dropped;
      if (st.notes)
        st.notes->push_back(
            fmt::format("grid.15: {} station {} lies {:.0f} m outside the grid: dropped", what, s.name, best));
      continue;
    }
    // A tenth of the way from that point to the triangle's centroid: inside the triangle, not on its edge.
    const auto& tr = active.triangles[tri];
    const Vec2 centroid = (st.xy_m[tr[0]] + st.xy_m[tr[1]] + st.xy_m[tr[2]]) * (1.0 / 3.0);
    const Vec2 c = near + (centroid - near) * 0.1;
    const Vec2 out = lonlat ? cpp_inverse(st.input_crs.projection, c) : c;
    const auto bang = line.find('!');
    kept.push_back(fmt::format("{} {}{}", out.x, out.y, bang == std::string::npos ? "" : "   " + line.substr(bang)));
    if (st.notes)
      st.notes->push_back(fmt::format("grid.15: {} station {} lies {:.0f} m outside the grid: moved {:.0f} m to the "
                                      "nearest active triangle",
                                      what, s.name, best, distance(p, c)));
  }
  // The count line (reduced by the dropped stations), the station lines right after it; blank and comment lines
  // between them keep their place relative to the count line.
  for (std::size_t i = range.begin + 1; i < range.end && i < f15.lines.size(); ++i) {
    if (i == count_line) {
      const std::string& l = f15.lines[i];
      const auto bang = l.find('!');
      lines.push_back(dropped == 0 ? l
                                   : fmt::format("{}{}", station_lines.size() - dropped,
                                                 bang == std::string::npos ? "" : " " + l.substr(bang)));
      lines.insert(lines.end(), kept.begin(), kept.end());
    } else if (std::find(station_lines.begin(), station_lines.end(), i) == station_lines.end()) {
      lines.push_back(f15.lines[i]);
    }
  }
  return lines;
}

} // namespace

void write_grid15(const std::string& path, const Fort15& input15, const OceanMesh& active, const NodeForcing& forcing,
                  const std::vector<int>& grid_node_of, const Grid15Stations* stations) {
  if (grid_node_of.size() != active.num_nodes())
    throw std::invalid_argument("write_grid15: grid_node_of has " + std::to_string(grid_node_of.size()) +
                                " entries for " + std::to_string(active.num_nodes()) + " nodes");
  if (stations && stations->xy_m.size() != active.num_nodes())
    throw std::invalid_argument("write_grid15: stations->xy_m has not one position per active node");
  // Replacements of line ranges, applied in order: [begin, end) → lines.
  struct Replacement {
    LineRange range;
    std::vector<std::string> lines;
  };
  std::vector<Replacement> repl;
  if (input15.has_forcing_tables) {
    std::vector<int> open_nodes; // NETA order, as write_fort14 writes the OpenList segments
    for (const BoundarySegment& s : active.segments)
      if (s.source == SegmentSource::OpenList) open_nodes.insert(open_nodes.end(), s.nodes.begin(), s.nodes.end());
    Replacement r{input15.forcing_table_lines, {}};
    const std::size_t nc = input15.boundary_forcing.size();
    for (std::size_t c = 0; c < nc; ++c) {
      const std::string& name = input15.boundary_forcing[c].name;
      auto it = std::find(forcing.names.begin(), forcing.names.end(), name);
      std::size_t k = it != forcing.names.end() ? static_cast<std::size_t>(it - forcing.names.begin()) : c;
      if (it == forcing.names.end() && forcing.names.size() != nc)
        throw std::invalid_argument("write_grid15: no forcing values for constituent " + name);
      if (k >= forcing.amplitude.size() || k >= forcing.phase_deg.size())
        throw std::invalid_argument("write_grid15: no forcing values for constituent " + name);
      const auto& amp = forcing.amplitude[k];
      const auto& pha = forcing.phase_deg[k];
      r.lines.push_back(name);
      for (int v : open_nodes) {
        const int gv = grid_node_of[v];
        if (gv < 0 || static_cast<std::size_t>(gv) >= amp.size() || static_cast<std::size_t>(gv) >= pha.size())
          throw std::invalid_argument("write_grid15: grid node " + std::to_string(gv) + " outside the forcing arrays");
        r.lines.push_back(fmt::format("{} {}", amp[gv], pha[gv]));
      }
    }
    repl.push_back(std::move(r));
  }
  if (stations) {
    OceanMesh metric;
    metric.xy = stations->xy_m;
    metric.triangles = active.triangles;
    const TriangleLocator locator(metric);
    for (const auto& [range, what] : {std::pair{input15.elevation_station_lines, "elevation"},
                                      std::pair{input15.velocity_station_lines, "velocity"}}) {
      if (range.end <= range.begin + 1) continue;
      LineRange body{range.begin + 1, range.end};
      repl.push_back({body, station_section(input15, range, what, active, locator, *stations)});
    }
  }
  std::sort(repl.begin(), repl.end(),
            [](const Replacement& a, const Replacement& b) { return a.range.begin < b.range.begin; });
  std::string out;
  std::size_t i = 0;
  for (const Replacement& r : repl) {
    for (; i < r.range.begin && i < input15.lines.size(); ++i)
      out += input15.lines[i] + '\n';
    for (const std::string& l : r.lines)
      out += l + '\n';
    i = std::max(i, r.range.end);
  }
  for (; i < input15.lines.size(); ++i)
    out += input15.lines[i] + '\n';
  write_text_atomically(path, out);
}

void write_grid17(const std::string& path, const OceanMesh& active, const NodeForcing& forcing,
                  const std::vector<int>& grid_node_of) {
  if (grid_node_of.size() != active.num_nodes())
    throw std::invalid_argument("write_grid17: grid_node_of has " + std::to_string(grid_node_of.size()) +
                                " entries for " + std::to_string(active.num_nodes()) + " nodes");
  Fort17 f = fort17_of(active);
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  for (std::size_t c = 0; c < forcing.amplitude.size() && c < forcing.phase_deg.size(); ++c) {
    Fort17Constituent k;
    for (const int e : f.sea) {
      double re = 0.0, im = 0.0;
      for (const int v : f.edges[static_cast<std::size_t>(e)].nodes) {
        const std::size_t gv = static_cast<std::size_t>(grid_node_of[static_cast<std::size_t>(v)]);
        if (gv >= forcing.amplitude[c].size() || gv >= forcing.phase_deg[c].size())
          throw std::invalid_argument("write_grid17: grid node " + std::to_string(gv) + " outside the forcing arrays");
        re += 0.5 * forcing.amplitude[c][gv] * std::cos(forcing.phase_deg[c][gv] * kDeg);
        im += 0.5 * forcing.amplitude[c][gv] * std::sin(forcing.phase_deg[c][gv] * kDeg);
      }
      double phase = std::atan2(im, re) / kDeg;
      if (phase < 0.0) phase += 360.0;
      if (phase >= 360.0) phase -= 360.0;
      k.emo.push_back(std::hypot(re, im));
      k.efa.push_back(phase);
    }
    f.constituents.push_back(std::move(k));
  }
  write_fort17(path, f);
}

} // namespace bsgen::output
