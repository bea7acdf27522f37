#include "bsgen/remesh/edge_split.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "bsgen/core/error.hpp"

namespace bsgen {

using OpenMesh::EdgeHandle;
using OpenMesh::VertexHandle;

double relative_edge_length(const HalfedgeMesh& hm, const ScalarGrid& size, EdgeHandle e, int samples) {
  const auto& m = hm.mesh;
  const auto h = m.halfedge_handle(e, 0);
  const Vec2 p = hm.point(m.from_vertex_handle(h)), q = hm.point(m.to_vertex_handle(h));
  const double len = distance(p, q);
  if (len == 0.0) return 0.0;
  const double hbar = size.mean_along(p, q, samples);
  return hbar > 0.0 ? len / hbar : INFINITY;
}

double mean_relative_edge_length(const HalfedgeMesh& hm, const ScalarGrid& size, int samples) {
  double sum = 0.0;
  std::size_t n = 0;
  for (auto e : hm.mesh.edges()) {
    if (hm.mesh.status(e).deleted()) continue;
    sum += relative_edge_length(hm, size, e, samples);
    ++n;
  }
  return n ? sum / double(n) : 0.0;
}

bool can_split_edge(const HalfedgeMesh& hm, EdgeHandle e) {
  return e.is_valid() && !hm.mesh.status(e).deleted() && hm.mesh.property(hm.kind, e) != BoundaryKind::Barrier;
}

VertexHandle split_edge_midpoint(HalfedgeMesh& hm, EdgeHandle e) {
  auto& m = hm.mesh;
  const auto h = m.halfedge_handle(e, 0);
  const VertexHandle a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
  const BoundaryKind kind = m.property(hm.kind, e);
  const Vec2 x = midpoint(hm.point(a), hm.point(b));
  const double depth = 0.5 * (m.property(hm.depth, a) + m.property(hm.depth, b));
  const VertexHandle v = m.add_vertex({x.x, x.y, 0.0});
  m.split_edge(e, v);
  m.property(hm.depth, v) = depth;
  m.property(hm.origin, v) = -1;
  // New edge properties are undefined after OpenMesh's split: set every spoke. Only the two halves of a boundary
  // edge are boundary edges now.
  for (auto hh : m.voh_range(v)) {
    const EdgeHandle s = m.edge_handle(hh);
    m.property(hm.kind, s) = m.is_boundary(s) ? kind : BoundaryKind::Interior;
  }
  return v;
}

std::size_t split_long_edges(HalfedgeMesh& hm, const ScalarGrid& size, double threshold, int samples) {
  std::vector<std::pair<double, int>> todo;
  for (auto e : hm.mesh.edges()) {
    if (!can_split_edge(hm, e)) continue;
    const double r = relative_edge_length(hm, size, e, samples);
    if (r > threshold && std::isfinite(r)) todo.emplace_back(r, e.idx());
  }
  std::sort(todo.begin(), todo.end(),
            [](const auto& x, const auto& y) { return x.first != y.first ? x.first > y.first : x.second < y.second; });
  // Splitting never deletes or re-indexes an existing edge, so the listed handles stay valid.
  for (const auto& [r, idx] : todo)
    split_edge_midpoint(hm, EdgeHandle(idx));
  return todo.size();
}

} // namespace bsgen
