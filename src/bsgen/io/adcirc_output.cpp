#include "bsgen/io/adcirc_output.hpp"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/atomic_file.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/mesh/edge_key.hpp"
#include "bsgen/mesh/topology.hpp"

namespace bsgen::io {
namespace {

/// Directed edge key: the active boundary is oriented, and looking up (a, b) rather than {a, b} catches a mismatch.

/// The kind written for an edge of kind k on a loop: walls follow the loop, kinds without an IBTYPE of their own
/// become Land.
BoundaryKind segment_kind(BoundaryKind k, bool island_loop) {
  switch (k) {
  case BoundaryKind::OpenSea:
  case BoundaryKind::River:
  case BoundaryKind::Radiation: return k;
  case BoundaryKind::Land:
  case BoundaryKind::Island: return island_loop ? BoundaryKind::Island : BoundaryKind::Land;
  default: return BoundaryKind::Land;
  }
}

int ibtype_of(BoundaryKind k) {
  switch (k) {
  case BoundaryKind::Island: return 1;
  case BoundaryKind::River: return kRiverIbtype;
  case BoundaryKind::Radiation: return 30;
  default: return 0;
  }
}

} // namespace

OceanMesh active_mesh(const GeneratedGrid& g, const CoordinateSystem& input_crs, std::vector<int>* grid_node_of) {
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

  OceanMesh m;
  m.title = "bsgen active grid";
  m.crs = input_crs;
  m.xy.reserve(old_of.size());
  m.depth.reserve(old_of.size());
  for (int v : old_of) {
    m.xy.push_back(g.grid.xy[v]);
    m.depth.push_back(g.grid.depth[v]);
  }
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (g.adapt.active[t]) m.triangles.push_back({new_of[tris[t][0]], new_of[tris[t][1]], new_of[tris[t][2]]});

  std::unordered_map<std::uint64_t, BoundaryKind> kind_of;
  kind_of.reserve(g.boundary.edges.size() * 2);
  for (const ActiveBoundaryEdge& e : g.boundary.edges)
    if (e.a >= 0 && e.a < np && e.b >= 0 && e.b < np && new_of[e.a] >= 0 && new_of[e.b] >= 0)
      kind_of[directed_key(new_of[e.a], new_of[e.b])] = e.kind;

  // Loops in metres: the CPP inverse preserves orientation, so the loops are the same either way.
  const std::vector<BoundaryLoop> loops = boundary_loops(m);
  std::vector<BoundarySegment> open, outer, island;
  for (const BoundaryLoop& loop : loops) {
    const std::size_t n = loop.nodes.size();
    std::vector<BoundaryKind> kinds(n);
    for (std::size_t i = 0; i < n; ++i) {
      auto it = kind_of.find(directed_key(loop.nodes[i], loop.nodes[(i + 1) % n]));
      // An edge the classification missed is a wall, ADCIRC's default.
      kinds[i] = segment_kind(it == kind_of.end() ? BoundaryKind::Land : it->second, loop.is_island());
    }
    auto emit = [&](BoundarySegment seg) {
      seg.code = ibtype_of(seg.kind);
      if (seg.kind == BoundaryKind::OpenSea) {
        seg.source = SegmentSource::OpenList;
        seg.code = 0;
        open.push_back(std::move(seg));
      } else {
        seg.source = SegmentSource::LandList;
        (loop.is_island() ? island : outer).push_back(std::move(seg));
      }
    };
    std::size_t start = n;
    for (std::size_t i = 0; i < n; ++i)
      if (kinds[i] != kinds[(i + n - 1) % n]) {
        start = i;
        break;
      }
    if (start == n) { // one kind around the loop
      BoundarySegment seg;
      seg.kind = kinds[0];
      seg.nodes = loop.nodes;
      if (seg.kind == BoundaryKind::Island)
        seg.closed = true;
      else
        seg.nodes.push_back(loop.nodes[0]);
      emit(std::move(seg));
      continue;
    }
    for (std::size_t k = 0; k < n;) {
      const std::size_t i0 = (start + k) % n;
      BoundarySegment seg;
      seg.kind = kinds[i0];
      seg.nodes.push_back(loop.nodes[i0]);
      while (k < n && kinds[(start + k) % n] == seg.kind) {
        seg.nodes.push_back(loop.nodes[(start + k + 1) % n]);
        ++k;
      }
      emit(std::move(seg));
    }
  }
  for (auto* group : {&open, &outer, &island})
    for (auto& s : *group)
      m.segments.push_back(std::move(s));

  if (input_crs.kind == CoordinateKind::Geographic || input_crs.kind == CoordinateKind::ProjectedCpp) {
    for (Vec2& p : m.xy)
      p = cpp_inverse(input_crs.projection, p);
    m.crs.kind = CoordinateKind::Geographic;
  }
  if (grid_node_of) *grid_node_of = std::move(old_of);
  return m;
}

void write_grid14(const std::string& path, const OceanMesh& active) { write_fort14(active, path); }

void write_grid15(const std::string& path, const Fort15& input15, const OceanMesh& active, const NodeForcing& forcing,
                  const std::vector<int>& grid_node_of) {
  if (grid_node_of.size() != active.num_nodes())
    throw std::invalid_argument("write_grid15: grid_node_of has " + std::to_string(grid_node_of.size()) +
                                " entries for " + std::to_string(active.num_nodes()) + " nodes");
  std::string out;
  auto add_lines = [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e && i < input15.lines.size(); ++i) {
      out += input15.lines[i];
      out += '\n';
    }
  };
  if (!input15.has_forcing_tables) {
    add_lines(0, input15.lines.size());
  } else {
    std::vector<int> open_nodes; // NETA order, as write_fort14 writes the OpenList segments
    for (const BoundarySegment& s : active.segments)
      if (s.source == SegmentSource::OpenList) open_nodes.insert(open_nodes.end(), s.nodes.begin(), s.nodes.end());
    const LineRange r = input15.forcing_table_lines;
    add_lines(0, r.begin);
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
      out += name;
      out += '\n';
      for (int v : open_nodes) {
        const int gv = grid_node_of[v];
        if (gv < 0 || static_cast<std::size_t>(gv) >= amp.size() || static_cast<std::size_t>(gv) >= pha.size())
          throw std::invalid_argument("write_grid15: grid node " + std::to_string(gv) + " outside the forcing arrays");
        out += fmt::format("{} {}\n", amp[gv], pha[gv]);
      }
    }
    add_lines(r.end, input15.lines.size());
  }
  write_text_atomically(path, out);
}

} // namespace bsgen::io
