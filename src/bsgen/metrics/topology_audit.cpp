#include "bsgen/metrics/topology_audit.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

#include "bsgen/fields/water_pieces.hpp"
#include "bsgen/geometry/predicates.hpp"
#include "bsgen/mesh/embedding.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/metrics/topology_audit_detail.hpp"

namespace bsgen {
namespace {

using detail::AuditGrid;
using detail::Tri;

/// Folds: the overlapping pairs of `embedding` (check_embedding's, made here when null), among all triangles and
/// among the active ones, the first `opt.examples` of these as places.
void audit_folds(std::span<const Vec2> nodes, std::span<const Tri> tris, std::span<const std::uint8_t> active,
                 const EmbeddingCheck* embedding, const TopologyAuditOptions& opt, TopologyAudit& res) {
  const auto centroid = [&](int t) { return (nodes[tris[t][0]] + nodes[tris[t][1]] + nodes[tris[t][2]]) / 3.0; };
  EmbeddingCheck own;
  if (!embedding) own = check_embedding(nodes, tris);
  const EmbeddingCheck& ec = embedding ? *embedding : own;
  res.overlapping_pairs_all = static_cast<int>(ec.overlapping.size());
  for (const auto& [i, j] : ec.overlapping)
    if (active[i] && active[j]) {
      ++res.overlapping_pairs;
      if (static_cast<int>(res.overlap_examples.size()) < opt.examples)
        res.overlap_examples.push_back({0.5 * (centroid(i) + centroid(j)), 0.0, 1});
    }
}

/// The active triangles with their centroids, sizes and areas, the neighbours of all triangles, and the water hints
/// of the active ones.
AuditGrid make_audit_grid(std::span<const Vec2> nodes, std::span<const Tri> tris, std::span<const std::uint8_t> active,
                          const Coastline& coast) {
  AuditGrid g;
  g.nodes = nodes;
  g.tris = tris;
  g.active = active;
  const int nt = static_cast<int>(tris.size());
  g.slot.assign(static_cast<std::size_t>(nt), -1);
  for (int t = 0; t < nt; ++t)
    if (active[t]) g.slot[t] = static_cast<int>(g.act.size()), g.act.push_back(t);
  const int na = g.size();
  g.centre.resize(static_cast<std::size_t>(na));
  g.h.resize(static_cast<std::size_t>(na));
  g.area.resize(static_cast<std::size_t>(na));
  for (int i = 0; i < na; ++i) {
    const Tri& v = tris[g.act[i]];
    g.centre[i] = g.centroid(g.act[i]);
    g.h[i] =
        (distance(nodes[v[0]], nodes[v[1]]) + distance(nodes[v[1]], nodes[v[2]]) + distance(nodes[v[2]], nodes[v[0]])) /
        3.0;
    g.area[i] = g.triangle_area(g.act[i]);
  }
  g.nbr = triangle_neighbours(static_cast<int>(nodes.size()), tris);
  g.hint = water_hints(nodes, tris, coast, active, g.nbr);
  return g;
}

/// Land triangles: active triangles with less than `opt.land_fraction` of their area in the input's water; the
/// largest `opt.examples` of them as places.
void audit_land_triangles(const AuditGrid& g, const InputWater& water, const TopologyAuditOptions& opt,
                          TopologyAudit& res) {
  const std::vector<double> wet = water_areas(g.nodes, g.tris, water, g.hint);
  std::vector<std::pair<double, int>> land;
  for (int i = 0; i < g.size(); ++i)
    if (wet[g.act[i]] < opt.land_fraction * g.area[i]) land.push_back({-g.area[i], i});
  res.land_triangles = static_cast<int>(land.size());
  std::sort(land.begin(), land.end());
  for (int k = 0; k < static_cast<int>(land.size()) && k < opt.examples; ++k)
    res.land_examples.push_back({g.centre[land[k].second], -land[k].first, 1});
}

} // namespace

TopologyAudit audit_topology(std::span<const Vec2> nodes, std::span<const Tri> tris,
                             std::span<const std::uint8_t> active, const InputWater& water, const Coastline& coast,
                             const TopologyAuditOptions& opt, const EmbeddingCheck* embedding) {
  const auto t0 = std::chrono::steady_clock::now();
  TopologyAudit res;
  audit_folds(nodes, tris, active, embedding, opt, res);
  const AuditGrid grid = make_audit_grid(nodes, tris, active, coast);
  audit_land_triangles(grid, water, opt, res);
  if (opt.shortcuts && grid.size() > 0 && !water.empty()) detail::audit_paths(grid, water, coast, opt, res);
  const std::vector<detail::IslandRing> islands = detail::island_rings(coast);
  res.input_islands = static_cast<int>(islands.size());
  detail::audit_holes(grid, islands, opt, res);
  if (grid.size() > 0 && !islands.empty()) detail::audit_islands(grid, islands, opt, res);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

} // namespace bsgen
