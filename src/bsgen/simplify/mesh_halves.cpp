#include "bsgen/simplify/mesh_halves.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "bsgen/core/side_by_side.hpp"

namespace bsgen {

using OpenMesh::FaceHandle;
using OpenMesh::VertexHandle;

namespace {

/// Runs of equal side in v's fan (boundary gaps separate runs): true when one side has more than one run, i.e. the
/// half would be pinched at v.
bool alternates(const TriHalfedge& m, VertexHandle v, const std::vector<signed char>& side) {
  signed char seq[256];
  int n = 0;
  for (auto h : m.voh_range(v)) {
    if (n == 256) return true; // a pathological valence: treated as alternating (its faces are then gathered)
    const FaceHandle f = m.face_handle(h);
    seq[n++] = f.is_valid() ? side[f.idx()] : -1;
  }
  int runs[2] = {0, 0};
  for (int k = 0; k < n; ++k) {
    const signed char s = seq[k];
    if (s >= 0 && seq[(k + n - 1) % n] != s) ++runs[s];
  }
  return runs[0] > 1 || runs[1] > 1;
}

} // namespace

bool split_in_halves(const HalfedgeMesh& hm, MeshHalves& out) {
  const auto& m = hm.mesh;
  std::vector<std::pair<double, int>> cx;
  cx.reserve(m.n_faces());
  for (auto f : m.faces()) {
    if (m.status(f).deleted()) continue;
    double x = 0.0;
    for (auto v : m.fv_range(f))
      x += hm.point(v).x;
    cx.emplace_back(x / 3.0, f.idx());
  }
  if (cx.size() < 4) return false;
  // Equal face counts: the halves' collapse counts then nearly agree; weighting the islands' faces did not balance
  // the times better than the machine's own core-to-core noise.
  const auto mid = cx.begin() + static_cast<std::ptrdiff_t>(cx.size() / 2);
  std::nth_element(cx.begin(), mid, cx.end());
  const std::pair<double, int> pivot = *mid;
  std::vector<signed char> side(m.n_faces(), -1);
  for (const auto& c : cx)
    side[c.second] = c < pivot ? 0 : 1;

  // A half must be manifold: where a vertex's faces alternate between the sides, gather them on the side that holds
  // most of them (ties: side 0). That can make a neighbour alternate, hence the passes.
  bool clean = false;
  for (int pass = 0; pass < 16 && !clean; ++pass) {
    clean = true;
    for (auto v : m.vertices()) {
      if (m.status(v).deleted() || m.is_isolated(v) || !alternates(m, v, side)) continue;
      int count[2] = {0, 0};
      for (auto f : m.vf_range(v))
        ++count[side[f.idx()]];
      const signed char to = count[0] >= count[1] ? 0 : 1;
      for (auto f : m.vf_range(v))
        side[f.idx()] = to;
      clean = false;
    }
  }
  if (!clean) return false;

  std::vector<std::uint8_t> has(m.n_vertices(), 0); // bit p: a face on side p
  for (auto f : m.faces()) {
    if (m.status(f).deleted()) continue;
    ++out.faces[side[f.idx()]];
    for (auto v : m.fv_range(f))
      has[v.idx()] |= std::uint8_t(1u << side[f.idx()]);
  }
  if (out.faces[0] < 2 || out.faces[1] < 2) return false;
  // The halves are built side by side: they only read the source.
  bool ok[2] = {true, true};
  const auto build = [&](int p) {
    HalfedgeMesh& part = out.part[p];
    part.crs = hm.crs;
    part.title = hm.title;
    auto& pm = part.mesh;
    std::vector<int> local(m.n_vertices(), -1);
    for (auto v : m.vertices()) {
      if (m.status(v).deleted() || !(has[v.idx()] & (1u << p))) continue;
      const VertexHandle w = pm.add_vertex(m.point(v));
      pm.property(part.depth, w) = m.property(hm.depth, v);
      pm.property(part.origin, w) = m.property(hm.origin, v);
      local[v.idx()] = w.idx();
      out.source[p].push_back(v.idx());
      out.frozen[p].push_back(has[v.idx()] == 3 ? 1 : 0);
    }
    for (auto f : m.faces()) {
      if (m.status(f).deleted() || side[f.idx()] != p) continue;
      VertexHandle c[3];
      int k = 0;
      for (auto v : m.fv_range(f))
        c[k++] = VertexHandle(local[v.idx()]);
      if (!pm.add_face(c[0], c[1], c[2]).is_valid()) {
        ok[p] = false;
        return;
      }
    }
    // Interior everywhere but on the source's boundary edges (each has its one face in exactly one half); the cut
    // edges are interior in the source.
    for (auto e : pm.edges())
      pm.property(part.kind, e) = BoundaryKind::Interior;
    for (auto h : m.halfedges()) {
      if (m.status(h).deleted() || !m.is_boundary(h)) continue;
      const FaceHandle inside = m.face_handle(m.opposite_halfedge_handle(h));
      if (!inside.is_valid() || side[inside.idx()] != p) continue;
      const auto e = m.edge_handle(h);
      const auto to = pm.find_halfedge(VertexHandle(local[m.to_vertex_handle(h).idx()]),
                                       VertexHandle(local[m.from_vertex_handle(h).idx()]));
      if (to.is_valid()) pm.property(part.kind, pm.edge_handle(to)) = m.property(hm.kind, e);
    }
  };
  run_side_by_side([&] { build(0); }, [&] { build(1); });
  if (!ok[0] || !ok[1]) return false;
  for (const std::uint8_t h : has)
    out.cut_vertices += h == 3;
  return true;
}

HalfedgeMesh stitch_halves(const MeshHalves& halves, std::vector<std::pair<int, int>>& origin_of) {
  HalfedgeMesh out;
  out.crs = halves.part[0].crs;
  out.title = halves.part[0].title;
  auto& om = out.mesh;
  origin_of.clear();
  std::array<std::vector<int>, 2> index;
  std::size_t sources = 0;
  for (int p = 0; p < 2; ++p)
    for (const int s : halves.source[p])
      sources = std::max(sources, static_cast<std::size_t>(s) + 1);
  std::vector<int> cut_index(sources, -1); // source vertex → its vertex in the result, for the cut vertices
  for (int p = 0; p < 2; ++p) {
    const HalfedgeMesh& part = halves.part[p];
    const auto& pm = part.mesh;
    index[p].assign(pm.n_vertices(), -1);
    for (auto v : pm.vertices()) {
      if (pm.status(v).deleted() || pm.is_isolated(v)) continue;
      const bool cut = halves.frozen[p][v.idx()];
      const int s = halves.source[p][v.idx()];
      if (p == 1 && cut) {
        if (cut_index[s] < 0)
          throw std::logic_error("stitch_halves: cut vertex " + std::to_string(s) + " is missing from half 0");
        index[p][v.idx()] = cut_index[s];
        continue;
      }
      const VertexHandle w = om.add_vertex(pm.point(v));
      om.property(out.depth, w) = pm.property(part.depth, v);
      om.property(out.origin, w) = pm.property(part.origin, v);
      index[p][v.idx()] = w.idx();
      if (cut) cut_index[s] = w.idx();
      origin_of.emplace_back(p, v.idx());
    }
  }
  for (int p = 0; p < 2; ++p) {
    const auto& pm = halves.part[p].mesh;
    for (auto f : pm.faces()) {
      if (pm.status(f).deleted()) continue;
      VertexHandle c[3];
      int k = 0;
      for (auto v : pm.fv_range(f))
        c[k++] = VertexHandle(index[p][v.idx()]);
      if (!om.add_face(c[0], c[1], c[2]).is_valid())
        throw std::logic_error("stitch_halves: the halves no longer fit along the cut");
    }
  }
  for (auto e : om.edges())
    om.property(out.kind, e) = BoundaryKind::Interior;
  for (int p = 0; p < 2; ++p) {
    const HalfedgeMesh& part = halves.part[p];
    const auto& pm = part.mesh;
    for (auto e : pm.edges()) {
      if (pm.status(e).deleted() || pm.property(part.kind, e) == BoundaryKind::Interior) continue;
      const auto h = pm.halfedge_handle(e, 0);
      const auto to = om.find_halfedge(VertexHandle(index[p][pm.from_vertex_handle(h).idx()]),
                                       VertexHandle(index[p][pm.to_vertex_handle(h).idx()]));
      if (to.is_valid()) om.property(out.kind, om.edge_handle(to)) = pm.property(part.kind, e);
    }
  }
  return out;
}

} // namespace bsgen
