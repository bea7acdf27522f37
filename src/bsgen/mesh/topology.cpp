#include "bsgen/mesh/topology.hpp"

#include <algorithm>
#include <numeric>

namespace bsgen {

std::unordered_map<std::uint64_t, int> edge_triangle_counts(const std::vector<std::array<int, 3>>& triangles) {
  std::unordered_map<std::uint64_t, int> count;
  count.reserve(triangles.size() * 2);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k)
      ++count[edge_key(t[k], t[(k + 1) % 3])];
  return count;
}

std::vector<BoundaryLoop> boundary_loops(const OceanMesh& mesh) {
  const auto& tris = mesh.triangles;
  const auto counts = edge_triangle_counts(tris);
  // Directed boundary edges a→b (domain on the left). In a vertex-manifold mesh each boundary vertex starts exactly
  // one boundary edge, so `next` is a function.
  const int n = static_cast<int>(mesh.num_nodes());
  std::vector<int> next(n, -1), next_tri(n, -1);
  for (int t = 0; t < static_cast<int>(tris.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = tris[t][k], b = tris[t][(k + 1) % 3];
      if (counts.at(edge_key(a, b)) == 1) {
        next[a] = b;
        next_tri[a] = t;
      }
    }
  const Components comp = connected_components(mesh);
  std::vector<char> seen(n, 0);
  std::vector<BoundaryLoop> loops;
  for (int s = 0; s < n; ++s) {
    if (next[s] < 0 || seen[s]) continue;
    BoundaryLoop loop;
    int v = s;
    while (!seen[v]) {
      seen[v] = 1;
      loop.nodes.push_back(v);
      loop.triangles.push_back(next_tri[v]);
      v = next[v];
      if (v < 0) break; // cannot happen for valid meshes; avoids a hang on invalid ones
    }
    double area2 = 0.0;
    const Vec2 o = mesh.xy[loop.nodes.front()];
    for (std::size_t i = 0; i < loop.nodes.size(); ++i) {
      Vec2 p = mesh.xy[loop.nodes[i]] - o, q = mesh.xy[loop.nodes[(i + 1) % loop.nodes.size()]] - o;
      area2 += cross(p, q);
    }
    loop.signed_area = 0.5 * area2;
    loop.component = comp.of_triangle[loop.triangles.front()];
    loops.push_back(std::move(loop));
  }
  return loops;
}

Components connected_components(const OceanMesh& mesh) {
  // Union-find over triangles sharing an edge.
  const auto& tris = mesh.triangles;
  const int nt = static_cast<int>(tris.size());
  std::vector<int> parent(nt);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x)
      x = parent[x] = parent[parent[x]];
    return x;
  };
  std::unordered_map<std::uint64_t, int> first;
  first.reserve(tris.size() * 2);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] = first.try_emplace(edge_key(tris[t][k], tris[t][(k + 1) % 3]), t);
      if (!fresh) {
        int a = find(it->second), b = find(t);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  Components c;
  c.of_triangle.assign(nt, -1);
  std::vector<int> id(nt, -1);
  for (int t = 0; t < nt; ++t) {
    int r = find(t);
    if (id[r] < 0) id[r] = c.count++;
    c.of_triangle[t] = id[r];
  }
  return c;
}

} // namespace bsgen
