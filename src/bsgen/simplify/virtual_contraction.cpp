#include "bsgen/simplify/virtual_contraction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <nanoflann.hpp>

#include "bsgen/metrics/quality.hpp"

namespace bsgen {

using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;

// Named, not anonymous: BoundaryIndex::Impl holds these, and a unity build (BSGEN_UNITY) would see a class with
// members of internal-linkage types.
namespace virtual_contraction_detail {

struct Cloud {
  std::vector<Vec2> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return dim == 0 ? pts[i].x : pts[i].y; }
  template <class B> bool kdtree_get_bbox(B&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 2, std::uint32_t>;

} // namespace virtual_contraction_detail

namespace {

using virtual_contraction_detail::Cloud;
using virtual_contraction_detail::Tree;

// Closed segment test (touching counts): conservative for the "quad lies outside" check.
bool segments_meet(Vec2 p1, Vec2 p2, Vec2 q1, Vec2 q2) {
  const double o1 = orient2d(p1, p2, q1), o2 = orient2d(p1, p2, q2);
  const double o3 = orient2d(q1, q2, p1), o4 = orient2d(q1, q2, p2);
  if (o1 == 0.0 && o2 == 0.0) { // collinear: overlap of the projections
    const Vec2 d = p2 - p1;
    const double a = dot(q1 - p1, d), b = dot(q2 - p1, d), l = dot(d, d);
    return std::max(a, b) >= 0.0 && std::min(a, b) <= l;
  }
  return ((o1 <= 0.0 && o2 >= 0.0) || (o1 >= 0.0 && o2 <= 0.0)) &&
         ((o3 <= 0.0 && o4 >= 0.0) || (o3 >= 0.0 && o4 <= 0.0));
}

bool in_closed_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c) {
  return orient2d(a, b, p) >= 0.0 && orient2d(b, c, p) >= 0.0 && orient2d(c, a, p) >= 0.0;
}

} // namespace

struct BoundaryIndex::Impl {
  Cloud cloud;
  std::vector<VertexHandle> handles;
  std::vector<int> slot; // per vertex index, −1 if not indexed
  std::unique_ptr<Tree> tree;
};

BoundaryIndex::BoundaryIndex() : impl_(std::make_unique<Impl>()) {}
BoundaryIndex::~BoundaryIndex() = default;

std::size_t BoundaryIndex::size() const { return impl_->handles.size(); }

void BoundaryIndex::rebuild(const HalfedgeMesh& hm) {
  const auto& m = hm.mesh;
  auto& I = *impl_;
  I.cloud.pts.clear();
  I.handles.clear();
  I.slot.assign(m.n_vertices(), -1);
  // Each boundary edge once, as the outgoing boundary halfedge of its tail.
  struct Edge {
    double length;
    VertexHandle a, b;
  };
  std::vector<Edge> edges;
  for (auto v : m.vertices()) {
    if (m.status(v).deleted() || !m.is_boundary(v)) continue;
    I.slot[v.idx()] = static_cast<int>(I.handles.size());
    I.handles.push_back(v);
    I.cloud.pts.push_back(hm.point(v));
    if (auto h = boundary_out(m, v); h.is_valid()) {
      const VertexHandle b = m.to_vertex_handle(h);
      edges.push_back({distance(hm.point(v), hm.point(b)), v, b});
    }
  }
  long_.clear();
  edge_bound_ = 0.0;
  if (!edges.empty()) {
    // The kLongEdges longest (ties by handle) are long; the next length bounds the rest.
    const auto longer = [](const Edge& x, const Edge& y) {
      return x.length != y.length ? x.length > y.length : x.a.idx() < y.a.idx();
    };
    const std::size_t k = std::min(kLongEdges, edges.size() - 1);
    std::nth_element(edges.begin(), edges.begin() + static_cast<std::ptrdiff_t>(k), edges.end(), longer);
    edge_bound_ = edges[k].length;
    for (std::size_t i = 0; i < k; ++i)
      if (edges[i].length > edge_bound_) long_.push_back({edges[i].a, edges[i].b});
  }
  max_displacement_ = 0.0;
  I.tree.reset();
  if (!I.handles.empty()) I.tree = std::make_unique<Tree>(2, I.cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  stale_ = false;
}

std::vector<VertexHandle> BoundaryIndex::nearest(Vec2 p, int k) const {
  std::vector<VertexHandle> out;
  const auto& I = *impl_;
  if (!I.tree || k <= 0) return out;
  std::vector<std::uint32_t> idx(static_cast<std::size_t>(k));
  std::vector<double> d2(static_cast<std::size_t>(k));
  const double q[2] = {p.x, p.y};
  const std::size_t n = I.tree->knnSearch(q, static_cast<std::size_t>(k), idx.data(), d2.data());
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(I.handles[idx[i]]);
  return out;
}

std::vector<VertexHandle> BoundaryIndex::within(Vec2 p, double r) const {
  std::vector<VertexHandle> out;
  const auto& I = *impl_;
  if (!I.tree) return out;
  const double rr = r + slack();
  std::vector<std::pair<std::uint32_t, double>> found;
  const double q[2] = {p.x, p.y};
  nanoflann::SearchParams params;
  params.sorted = false;
  I.tree->radiusSearch(q, rr * rr * (1.0 + 1e-9), found, params);
  for (const auto& f : found)
    out.push_back(I.handles[f.first]);
  return out;
}

void BoundaryIndex::note_moved(VertexHandle v, Vec2 now) {
  const auto& I = *impl_;
  if (v.idx() < 0 || static_cast<std::size_t>(v.idx()) >= I.slot.size() || I.slot[v.idx()] < 0) {
    stale_ = true;
    return;
  }
  max_displacement_ = std::max(max_displacement_, distance(I.cloud.pts[I.slot[v.idx()]], now));
}

void BoundaryIndex::note_edge(VertexHandle a, VertexHandle b, double length) {
  if (length > edge_bound_) long_.push_back({a, b});
}

namespace {

/// The quad of boundary halfedges hv (at v) and hw (at w): hv's tail and head, then hw's.
std::array<VertexHandle, 4> bridge_corners(const TriHalfedge& m, HalfedgeHandle hv, HalfedgeHandle hw) {
  return std::array<VertexHandle, 4>{m.from_vertex_handle(hv), m.to_vertex_handle(hv), m.from_vertex_handle(hw),
                                     m.to_vertex_handle(hw)};
}

/// A candidate quad's disc: centred at its corners' mean, through the farthest corner (it holds the quad).
std::pair<Vec2, double> bridge_disc(const HalfedgeMesh& hm, const std::array<VertexHandle, 4>& q) {
  const Vec2 centre = (hm.point(q[0]) + hm.point(q[1]) + hm.point(q[2]) + hm.point(q[3])) * 0.25;
  double radius = 0.0;
  for (const VertexHandle c : q)
    radius = std::max(radius, distance(centre, hm.point(c)));
  return std::pair{centre, radius};
}

/// A live boundary vertex near the candidates, with its two boundary edges.
struct NearVertex {
  VertexHandle z;
  Vec2 p;
  VertexHandle a[2], b[2]; ///< z's boundary edges a[k] → b[k]
  Vec2 pa[2], pb[2];
  BBox box; ///< of z and its edges: a quad whose box misses it can neither hold z nor meet its edges
};

/// What the clearance test of a bridge's candidates checks against.
struct BridgeSurroundings {
  std::vector<NearVertex> near;
  std::vector<std::array<VertexHandle, 2>> long_edges; ///< the long boundary edges that still exist
};

/// The boundary vertices near the candidates, with their two boundary edges, from one index query whose disc
/// covers every candidate's disc. The clearance test of a candidate gives the same answer over this superset as
/// over its own disc's query: a vertex beyond its disc by more than the index slack (the edge bound plus the
/// largest displacement) is not in the quad, and neither are its edges: they reach at most the edge bound from it,
/// or are long and tested on their own.
BridgeSurroundings bridge_surroundings(const HalfedgeMesh& hm, const BoundaryIndex& index,
                                       const HalfedgeHandle (&at_v)[2], const HalfedgeHandle (&at_w)[2]) {
  const auto& m = hm.mesh;
  BridgeSurroundings out;
  std::pair<Vec2, double> d[4];
  Vec2 centre{0.0, 0.0};
  int k = 0;
  for (HalfedgeHandle hv : at_v)
    for (HalfedgeHandle hw : at_w) {
      d[k] = bridge_disc(hm, bridge_corners(m, hv, hw));
      centre = centre + d[k].first;
      ++k;
    }
  centre = centre * 0.25;
  double radius = 0.0;
  for (const auto& [c, r] : d)
    radius = std::max(radius, distance(centre, c) + r);
  // Any order: the test's answer is whether some vertex fails it.
  for (VertexHandle z : index.within(centre, radius)) {
    if (m.status(z).deleted() || !m.is_boundary(z)) continue;
    const HalfedgeHandle oz = boundary_out(m, z), iz = m.prev_halfedge_handle(oz);
    NearVertex n{z,
                 hm.point(z),
                 {m.from_vertex_handle(oz), m.from_vertex_handle(iz)},
                 {m.to_vertex_handle(oz), m.to_vertex_handle(iz)},
                 {},
                 {},
                 {}};
    n.box.add(n.p);
    for (int e = 0; e < 2; ++e) {
      n.pa[e] = hm.point(n.a[e]);
      n.pb[e] = hm.point(n.b[e]);
      n.box.add(n.pa[e]);
      n.box.add(n.pb[e]);
    }
    out.near.push_back(n);
  }
  // The long boundary edges that still exist (the slack does not cover them).
  for (const auto& e : index.long_edges()) {
    if (m.status(e[0]).deleted() || m.status(e[1]).deleted()) continue;
    const HalfedgeHandle h = m.find_halfedge(e[0], e[1]);
    if (h.is_valid() && m.is_boundary(m.edge_handle(h))) out.long_edges.push_back(e);
  }
  return out;
}

/// Whether the candidate quad q (points p, split into triangles t1 and t2 along 0–2 when d02, else 1–3) lies outside
/// the domain: no foreign boundary vertex in it, no boundary edge meeting a new edge.
bool bridge_is_clear(const HalfedgeMesh& hm, const BridgeSurroundings& around, const std::array<VertexHandle, 4>& q,
                     const Vec2 (&p)[4], const int (&t1)[3], const int (&t2)[3], bool d02) {
  BBox quad_box;
  for (const Vec2& c : p)
    quad_box.add(c);
  const std::array<std::pair<int, int>, 3> fresh = {std::pair{1, 2}, std::pair{3, 0},
                                                    d02 ? std::pair{0, 2} : std::pair{1, 3}};
  // A boundary edge za–zb crossing one of the new edges (one that shares a corner with it does not count).
  const auto crosses = [&](VertexHandle za, VertexHandle zb, Vec2 pa, Vec2 pb) {
    for (auto [i, j] : fresh)
      if (za != q[i] && za != q[j] && zb != q[i] && zb != q[j] && segments_meet(pa, pb, p[i], p[j])) return true;
    return false;
  };
  bool clear = true;
  for (const NearVertex& n : around.near) {
    if (n.box.hi.x < quad_box.lo.x || n.box.lo.x > quad_box.hi.x || n.box.hi.y < quad_box.lo.y ||
        n.box.lo.y > quad_box.hi.y)
      continue;
    const bool corner = n.z == q[0] || n.z == q[1] || n.z == q[2] || n.z == q[3];
    if (!corner && (in_closed_triangle(n.p, p[t1[0]], p[t1[1]], p[t1[2]]) ||
                    in_closed_triangle(n.p, p[t2[0]], p[t2[1]], p[t2[2]]))) {
      clear = false;
      break;
    }
    if (crosses(n.a[0], n.b[0], n.pa[0], n.pb[0]) || crosses(n.a[1], n.b[1], n.pa[1], n.pb[1])) {
      clear = false;
      break;
    }
  }
  const auto& long_edges = around.long_edges;
  for (std::size_t l = 0; l < long_edges.size() && clear; ++l)
    clear = !crosses(long_edges[l][0], long_edges[l][1], hm.point(long_edges[l][0]), hm.point(long_edges[l][1]));
  return clear;
}

} // namespace

BridgePlan plan_bridge(const HalfedgeMesh& hm, VertexHandle v, VertexHandle w, const BoundaryIndex& index,
                       double min_mean_ratio) {
  const auto& m = hm.mesh;
  BridgePlan best;
  if (v == w || !m.is_boundary(v) || !m.is_boundary(w) || m.find_halfedge(v, w).is_valid()) return best;
  const HalfedgeHandle ov = boundary_out(m, v), ow = boundary_out(m, w);
  if (!ov.is_valid() || !ow.is_valid()) return best;
  const HalfedgeHandle at_v[2] = {ov, m.prev_halfedge_handle(ov)};
  const HalfedgeHandle at_w[2] = {ow, m.prev_halfedge_handle(ow)};
  // Gathered once, for the first candidate that passes the cheaper tests.
  std::optional<BridgeSurroundings> around;
  for (HalfedgeHandle hv : at_v) {
    for (HalfedgeHandle hw : at_w) {
      if (!is_wall(m.property(hm.kind, m.edge_handle(hv))) || !is_wall(m.property(hm.kind, m.edge_handle(hw))))
        continue;
      const std::array<VertexHandle, 4> q = bridge_corners(m, hv, hw);
      if (q[0] == q[2] || q[0] == q[3] || q[1] == q[2] || q[1] == q[3]) continue;
      if (m.find_halfedge(q[1], q[2]).is_valid() || m.find_halfedge(q[3], q[0]).is_valid()) continue;
      const Vec2 p[4] = {hm.point(q[0]), hm.point(q[1]), hm.point(q[2]), hm.point(q[3])};
      for (bool d02 : {true, false}) {
        if (d02 ? m.find_halfedge(q[0], q[2]).is_valid() : m.find_halfedge(q[1], q[3]).is_valid()) continue;
        const int t1[3] = {d02 ? 0 : 1, d02 ? 1 : 2, d02 ? 2 : 3};
        const int t2[3] = {d02 ? 0 : 1, d02 ? 2 : 3, d02 ? 3 : 0};
        const double qual =
            std::min(mean_ratio(p[t1[0]], p[t1[1]], p[t1[2]]), mean_ratio(p[t2[0]], p[t2[1]], p[t2[2]]));
        if (!(qual >= min_mean_ratio) || (best.valid && qual <= best.quality)) continue;
        // The quad must lie outside the domain: no foreign boundary vertex in it, no boundary edge meeting a new edge.
        if (!around) around = bridge_surroundings(hm, index, at_v, at_w);
        if (!bridge_is_clear(hm, *around, q, p, t1, t2, d02)) continue;
        best.quad = q;
        best.diagonal02 = d02;
        best.quality = qual;
        best.valid = true;
      }
    }
  }
  return best;
}

bool apply_bridge(HalfedgeMesh& hm, const BridgePlan& plan) {
  auto& m = hm.mesh;
  const auto& q = plan.quad;
  const HalfedgeHandle h01 = m.find_halfedge(q[0], q[1]);
  const HalfedgeHandle h23 = m.find_halfedge(q[2], q[3]);
  if (!plan.valid || !h01.is_valid() || !h23.is_valid() || !m.is_boundary(h01) || !m.is_boundary(h23)) return false;
  const BoundaryKind k01 = m.property(hm.kind, m.edge_handle(h01));
  const BoundaryKind k23 = m.property(hm.kind, m.edge_handle(h23));
  const BoundaryKind fresh = merged_wall_kind(k01, k23);
  OpenMesh::FaceHandle f1, f2;
  if (plan.diagonal02) {
    f1 = m.add_face(q[0], q[1], q[2]);
    f2 = f1.is_valid() ? m.add_face(q[0], q[2], q[3]) : OpenMesh::FaceHandle();
  } else {
    f1 = m.add_face(q[1], q[2], q[3]);
    f2 = f1.is_valid() ? m.add_face(q[1], q[3], q[0]) : OpenMesh::FaceHandle();
  }
  if (!f2.is_valid()) {
    // OpenMesh refused a face (a configuration the plan did not foresee): undo, leaving the mesh as it was.
    if (f1.is_valid()) m.delete_face(f1, false);
    for (int i = 0; i < 4; ++i)
      m.adjust_outgoing_halfedge(q[i]);
    return false;
  }
  for (int i = 0; i < 4; ++i) {
    const HalfedgeHandle h = m.find_halfedge(q[i], q[(i + 1) % 4]);
    m.property(hm.kind, m.edge_handle(h)) = (i == 0 || i == 2) ? BoundaryKind::Interior : fresh;
  }
  const HalfedgeHandle diag = plan.diagonal02 ? m.find_halfedge(q[0], q[2]) : m.find_halfedge(q[1], q[3]);
  m.property(hm.kind, m.edge_handle(diag)) = BoundaryKind::Interior;
  for (int i = 0; i < 4; ++i)
    m.adjust_outgoing_halfedge(q[i]);
  return true;
}

} // namespace bsgen
