// LEMON's INVALID constant lives in liblemon unless only templates are used; everything needed here is header-only,
// so no library (and no CMake change) is needed.
#define LEMON_ONLY_TEMPLATES
#include "bsgen/quad/blossom_quad.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>

#include <type_traits>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <lemon/bits/default_map.h>
// LEMON 1.3.1 stores maps of non-arithmetic values in ArrayMap, which calls std::allocator::construct/destroy (removed
// in C++20). Route those values to VectorMap (a std::vector, fine for the trivially copyable handles and enums the
// matching stores). This constrained partial specialization is seen only by this translation unit, the only user of
// LEMON in the project.
namespace lemon {
template <typename G, typename Item, typename Value>
requires(!std::is_arithmetic_v<Value> && !std::is_pointer_v<Value>) struct DefaultMapSelector<G, Item, Value> {
  typedef VectorMap<G, Item, Value> Map;
};
} // namespace lemon
#include <lemon/matching.h>
#include <lemon/smart_graph.h>
#pragma GCC diagnostic pop

#include "bsgen/mesh/edge_key.hpp"
#include "bsgen/mesh/topology.hpp"

namespace bsgen {

namespace {

struct DualEdge {
  int s = -1, t = -1;
  long long cost = 0;
  bool shares_edge = false;
};

/// The quad formed by triangle t and its neighbour across side k (t[k] → t[k+1]).
std::array<int, 4> merged_quad(const std::array<int, 3>& t, int k, const std::array<int, 3>& n) {
  const int a = t[k], b = t[(k + 1) % 3], w = t[(k + 2) % 3];
  int x = -1;
  for (int v : n)
    if (v != a && v != b) x = v;
  return {b, w, a, x};
}

/// Solves one perfect matching; false if the graph has none.
bool solve(int n, const std::vector<DualEdge>& edges, long long big, std::vector<int>& matched_edge) {
  lemon::SmartGraph g;
  g.reserveNode(n);
  g.reserveEdge(static_cast<int>(edges.size()));
  for (int i = 0; i < n; ++i)
    g.addNode();
  for (const auto& e : edges)
    g.addEdge(g.nodeFromId(e.s), g.nodeFromId(e.t));
  lemon::SmartGraph::EdgeMap<long long> weight(g);
  for (lemon::SmartGraph::EdgeIt e(g); e != lemon::INVALID; ++e)
    weight[e] = big - edges[g.id(e)].cost;
  lemon::MaxWeightedPerfectMatching<lemon::SmartGraph, lemon::SmartGraph::EdgeMap<long long>> matching(g, weight);
  if (!matching.run()) return false;
  matched_edge.clear();
  for (lemon::SmartGraph::EdgeIt e(g); e != lemon::INVALID; ++e)
    if (matching.matching(e)) matched_edge.push_back(g.id(e));
  return true;
}

} // namespace

DualMatching match_triangles(const OceanMesh& mesh, const BlossomCosts& costs) {
  const auto& tris = mesh.triangles;
  const int nt = static_cast<int>(tris.size());
  DualMatching out;
  if (nt == 0) return out;

  const auto comps = connected_components(mesh);
  std::vector<int> count(comps.count, 0);
  for (int c : comps.of_triangle)
    ++count[c];
  for (int c = 0; c < comps.count; ++c)
    if (count[c] % 2) {
      int first = 0;
      while (comps.of_triangle[first] != c)
        ++first;
      throw QuadConversionError("Blossom-Quad: connected component " + std::to_string(c) + " (containing triangle " +
                                std::to_string(first) + ") has an odd number of triangles (" +
                                std::to_string(count[c]) + "); split a boundary edge first (split_for_even_parity)");
    }

  std::unordered_map<std::uint64_t, int> owner;
  owner.reserve(static_cast<std::size_t>(nt) * 6);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      owner.emplace(directed_key(tris[t][k], tris[t][(k + 1) % 3]), t);

  std::vector<DualEdge> edges;
  edges.reserve(static_cast<std::size_t>(nt) * 2);
  std::vector<char> boundary_node(mesh.xy.size(), 0);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = tris[t][k], b = tris[t][(k + 1) % 3];
      auto it = owner.find(directed_key(b, a));
      if (it == owner.end()) {
        boundary_node[a] = boundary_node[b] = 1;
        continue;
      }
      const int n = it->second;
      if (n < t) continue;
      const auto q = merged_quad(tris[t], k, tris[n]);
      const std::array<Vec2, 4> c{mesh.xy[q[0]], mesh.xy[q[1]], mesh.xy[q[2]], mesh.xy[q[3]]};
      DualEdge e{t, n, std::llround(static_cast<double>(costs.interior_scale) * (1.0 - blossom_quality(c))), true};
      if (!is_convex(c)) e.cost += costs.nonconvex_penalty;
      edges.push_back(e);
    }
  out.interior_edges = edges.size();

  // Triangles around each node (CSR), for the external edges.
  std::vector<int> start(mesh.xy.size() + 1, 0);
  for (const auto& t : tris)
    for (int v : t)
      ++start[v + 1];
  for (std::size_t i = 0; i + 1 < start.size(); ++i)
    start[i + 1] += start[i];
  std::vector<int> around(start.back());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int t = 0; t < nt; ++t)
      for (int v : tris[t])
        around[fill[v]++] = t;
  }
  auto shares_side = [&](int s, int t) {
    int common = 0;
    for (int a : tris[s])
      for (int b : tris[t])
        common += a == b;
    return common >= 2;
  };
  // Two triangles that share a side share two nodes, so a pair that shares exactly one node is found once.
  auto add_external = [&](bool boundary_only, long long cost) {
    for (std::size_t v = 0; v < mesh.xy.size(); ++v) {
      if (boundary_only && !boundary_node[v]) continue;
      for (int i = start[v]; i < start[v + 1]; ++i)
        for (int j = i + 1; j < start[v + 1]; ++j)
          if (!shares_side(around[i], around[j])) edges.push_back({around[i], around[j], cost, false});
    }
  };

  const long long big = costs.vertex_external + costs.interior_scale + costs.nonconvex_penalty + 1;
  std::vector<int> matched;
  add_external(true, costs.boundary_external);
  bool ok = solve(nt, edges, big, matched);
  if (!ok) {
    // Replace the boundary-node external edges by the any-node ones (a superset).
    edges.resize(out.interior_edges);
    add_external(false, costs.vertex_external);
    out.used_vertex_fallback = true;
    ok = solve(nt, edges, big, matched);
  }
  out.external_edges = edges.size() - out.interior_edges;
  if (!ok || static_cast<int>(matched.size()) * 2 != nt)
    throw QuadConversionError("Blossom-Quad: the dual graph of " + std::to_string(nt) +
                              " triangles has no perfect matching, even with external edges between triangles that "
                              "share a node");
  std::vector<char> seen(nt, 0);
  for (int id : matched) {
    const auto& e = edges[id];
    if (seen[e.s] || seen[e.t]) throw QuadConversionError("Blossom-Quad: the matching is not a matching");
    seen[e.s] = seen[e.t] = 1;
    out.pairs.push_back({e.s, e.t});
    out.shares_edge.push_back(e.shares_edge ? 1 : 0);
    out.external_pairs += e.shares_edge ? 0 : 1;
    out.total_cost += e.cost;
  }
  return out;
}

QuadMesh blossom_quad(const OceanMesh& mesh, BlossomQuadResult* report, const BlossomCosts& costs) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  BlossomQuadResult local;
  BlossomQuadResult& rep = report ? *report : local;
  rep = BlossomQuadResult{};
  rep.matching = match_triangles(mesh, costs);
  const auto t1 = clock::now();

  std::vector<HybridFace> faces;
  faces.reserve(mesh.triangles.size());
  for (std::size_t i = 0; i < rep.matching.pairs.size(); ++i) {
    const auto& s = mesh.triangles[rep.matching.pairs[i][0]];
    const auto& t = mesh.triangles[rep.matching.pairs[i][1]];
    if (rep.matching.shares_edge[i]) {
      for (int k = 0; k < 3; ++k) {
        const int a = s[k], b = s[(k + 1) % 3];
        if (std::find(t.begin(), t.end(), a) != t.end() && std::find(t.begin(), t.end(), b) != t.end()) {
          faces.push_back(merged_quad(s, k, t));
          break;
        }
      }
    } else {
      faces.push_back({s[0], s[1], s[2], -1});
      faces.push_back({t[0], t[1], t[2], -1});
    }
  }
  rep.merge = merge_triangles(mesh.xy, faces);
  rep.repairs = improve_nonconvex_quads(mesh.xy, faces);
  const auto t2 = clock::now();

  QuadMesh q;
  q.title = mesh.title;
  q.crs = mesh.crs;
  q.xy = mesh.xy;
  q.depth = mesh.depth;
  q.quads = std::move(faces);
  std::unordered_map<std::uint64_t, int> side_of;
  side_of.reserve(q.quads.size() * 8);
  for (std::size_t i = 0; i < q.quads.size(); ++i)
    for (int k = 0; k < 4; ++k)
      side_of.emplace(directed_key(q.quads[i][k], q.quads[i][(k + 1) % 4]), static_cast<int>(i * 4 + k));
  for (const auto& e : boundary_edges(mesh)) {
    auto it = side_of.find(directed_key(e.a, e.b));
    if (it == side_of.end())
      throw QuadConversionError("Blossom-Quad: boundary edge (" + std::to_string(e.a) + ", " + std::to_string(e.b) +
                                ") lost");
    q.boundary.push_back({e.a, e.b, e.kind, it->second / 4, it->second % 4});
  }
  if (q.quads.size() * 2 != mesh.triangles.size())
    throw QuadConversionError("Blossom-Quad: " + std::to_string(q.quads.size()) + " quads from " +
                              std::to_string(mesh.triangles.size()) + " triangles");
  if (auto problem = check_quad_mesh(q); !problem.empty())
    throw QuadConversionError("Blossom-Quad produced an invalid quad mesh: " + problem);
  rep.quality = quad_quality_stats(q);
  rep.matching_s = std::chrono::duration<double>(t1 - t0).count();
  rep.merging_s = std::chrono::duration<double>(t2 - t1).count();
  return q;
}

} // namespace bsgen
