// The hole part of the topology audit: the bounded regions of the plane without active triangles, and which of them
// no input island explains (metrics/topology_audit.hpp).

#include <algorithm>
#include <map>
#include <utility>

#include "bsgen/core/union_find.hpp"
#include "bsgen/metrics/topology_audit_detail.hpp"

namespace bsgen::detail {
namespace {

/// The connected components of the masked triangles (joined across shared edges): `comp` per triangle (−1 where
/// active), numbered in order of their smallest triangle; returns their count.
int masked_components(const AuditGrid& g, std::vector<int>& comp) {
  const int nt = static_cast<int>(g.tris.size());
  comp.assign(static_cast<std::size_t>(nt), -1);
  int nc = 0;
  for (int t = 0; t < nt; ++t) {
    if (g.active[t] || comp[t] >= 0) continue;
    std::vector<int> stack{t};
    comp[t] = nc;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (const int n : g.nbr[u])
        if (n >= 0 && !g.active[n] && comp[n] < 0) comp[n] = nc, stack.push_back(n);
    }
    ++nc;
  }
  return nc;
}

/// The grid's boundary loops: directed edges with the grid (all triangles) on their left.
struct GridBoundaryLoops {
  std::vector<int> next;     ///< per node: the next node along its boundary edge, −1 off the boundary
  std::vector<int> edge_tri; ///< per node: the triangle of that edge
  std::vector<int> loop_of;  ///< per node: its loop, −1 off the boundary
  std::vector<double> area;  ///< per loop: its signed area (positive: an outer loop, negative: a hole of the grid)
};

GridBoundaryLoops grid_boundary_loops(const AuditGrid& g) {
  const int nt = static_cast<int>(g.tris.size()), nv = static_cast<int>(g.nodes.size());
  GridBoundaryLoops b;
  b.next.assign(static_cast<std::size_t>(nv), -1);
  b.edge_tri.assign(static_cast<std::size_t>(nv), -1);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      if (g.nbr[t][k] < 0) b.next[g.tris[t][k]] = g.tris[t][(k + 1) % 3], b.edge_tri[g.tris[t][k]] = t;
  b.loop_of.assign(static_cast<std::size_t>(nv), -1);
  for (int v = 0; v < nv; ++v) {
    if (b.next[v] < 0 || b.loop_of[v] >= 0) continue;
    const int l = static_cast<int>(b.area.size());
    double a = 0.0;
    for (int u = v; u >= 0 && b.loop_of[u] < 0; u = b.next[u]) {
      b.loop_of[u] = l;
      a += cross(g.nodes[u], g.nodes[b.next[u]]);
    }
    b.area.push_back(0.5 * a);
  }
  return b;
}

/// Whether some input island overlaps the masked triangles `ts` (of total area `hole_area`, bounding box `box`) by
/// more than 1 % of the hole's or the island's area.
bool holds_island(const AuditGrid& g, const std::vector<int>& ts, double hole_area, const Box2& box,
                  const std::vector<IslandRing>& islands, const BoxGrid& island_grid) {
  std::vector<int> cand;
  island_grid.query(box, cand);
  for (const int i : cand) {
    const IslandRing& is = islands[i];
    if (!boxes_meet(box, is.box)) continue;
    double overlap = 0.0;
    for (const int t : ts) {
      const Vec2 a = g.nodes[g.tris[t][0]], b = g.nodes[g.tris[t][1]], c = g.nodes[g.tris[t][2]];
      if (boxes_meet(triangle_box(a, b, c), is.box)) overlap += polygon_in_triangle_area(is.ring, a, b, c);
    }
    if (overlap > 0.01 * std::min(hole_area, is.area)) return true;
  }
  return false;
}

} // namespace

void audit_holes(const AuditGrid& g, const std::vector<IslandRing>& islands, const TopologyAuditOptions& opt,
                 TopologyAudit& res) {
  std::vector<Box2> island_boxes;
  for (const IslandRing& is : islands)
    island_boxes.push_back(is.box);
  const BoxGrid island_grid(island_boxes, 2.0 * mean_box_extent(island_boxes) + 1e-9, 4 * islands.size() + 16);

  // Masked components and the grid's own hole loops, joined where they touch; those without an outer loop of the
  // grid are holes of the active region.
  const int nt = static_cast<int>(g.tris.size()), nv = static_cast<int>(g.nodes.size());
  std::vector<int> comp;
  const int nc = masked_components(g, comp);
  const GridBoundaryLoops loops = grid_boundary_loops(g);
  const int nl = static_cast<int>(loops.area.size());
  UnionFind regions(static_cast<std::size_t>(nc + nl));
  for (int v = 0; v < nv; ++v) {
    if (loops.next[v] < 0 || loops.loop_of[v] < 0) continue;
    const int t = loops.edge_tri[v];
    if (comp[t] >= 0) regions.unite(comp[t], nc + loops.loop_of[v]);
  }
  std::vector<std::uint8_t> outer(static_cast<std::size_t>(nc + nl), 0), grid_hole(outer.size(), 0);
  for (int l = 0; l < nl; ++l) {
    const int r = regions.find(nc + l);
    if (loops.area[l] > 0.0)
      outer[r] = 1;
    else
      grid_hole[r] = 1;
  }
  // Per region: its masked triangles.
  std::map<int, std::vector<int>> members;
  for (int t = 0; t < nt; ++t)
    if (comp[t] >= 0) members[regions.find(comp[t])].push_back(t);
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(nc + nl), 0);
  std::vector<std::pair<double, Vec2>> spurious;
  const auto consider = [&](int r) {
    if (seen[r] || outer[r]) return;
    seen[r] = 1;
    ++res.grid_holes;
    if (grid_hole[r]) return; // holds the island the block structure kept as a hole
    const auto it = members.find(r);
    if (it == members.end()) return;
    const std::vector<int>& ts = it->second;
    double hole_area = 0.0;
    Box2 box = g.box(ts[0]);
    for (const int t : ts) {
      hole_area += g.triangle_area(t);
      const Box2 b = g.box(t);
      box = {Vec2{std::min(box[0].x, b[0].x), std::min(box[0].y, b[0].y)},
             Vec2{std::max(box[1].x, b[1].x), std::max(box[1].y, b[1].y)}};
    }
    if (holds_island(g, ts, hole_area, box, islands, island_grid)) return;
    int big = ts[0];
    for (const int t : ts)
      if (g.triangle_area(t) > g.triangle_area(big)) big = t;
    spurious.push_back({hole_area, g.centroid(big)});
  };
  for (int t = 0; t < nt; ++t)
    if (comp[t] >= 0) consider(regions.find(comp[t]));
  for (int l = 0; l < nl; ++l)
    consider(regions.find(nc + l));
  res.spurious_holes = static_cast<int>(spurious.size());
  std::stable_sort(spurious.begin(), spurious.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (int k = 0; k < static_cast<int>(spurious.size()) && k < opt.examples; ++k)
    res.spurious_hole_examples.push_back({spurious[k].second, spurious[k].first, 0});
}

} // namespace bsgen::detail
