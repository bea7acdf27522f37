#include "bsgen/simplify/boundary_crossing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bsgen/geometry/predicates.hpp"

namespace bsgen {

using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;

int BoundaryEdgeGrid::cx(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - origin_.x) / cell_)), 0, nx_ - 1);
}
int BoundaryEdgeGrid::cy(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - origin_.y) / cell_)), 0, ny_ - 1);
}

void BoundaryEdgeGrid::rebuild(const HalfedgeMesh& hm) {
  const auto& m = hm.mesh;
  std::vector<HalfedgeHandle> hs;
  Vec2 lo{0, 0}, hi{0, 0};
  bool first = true;
  double length = 0.0;
  for (auto h : m.halfedges()) {
    if (m.status(m.edge_handle(h)).deleted() || !m.is_boundary(h)) continue;
    hs.push_back(h);
    const Vec2 a = hm.point(m.from_vertex_handle(h)), b = hm.point(m.to_vertex_handle(h));
    length += distance(a, b);
    for (const Vec2 p : {a, b}) {
      if (first) lo = hi = p, first = false;
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
  }
  cells_.clear();
  nx_ = ny_ = 0;
  entries_at_rebuild_ = hs.size();
  inserts_ = 0;
  if (hs.empty()) return;
  // The bounding box grows by a margin: boundary vertices move outward by up to a few edge lengths.
  const double mean = length / static_cast<double>(hs.size());
  const double w = hi.x - lo.x, h = hi.y - lo.y, margin = 0.5 * std::max(w, h) + 4.0 * mean;
  origin_ = {lo.x - margin, lo.y - margin};
  cell_ = std::max(2.0 * mean, (std::max(w, h) + 2 * margin) * 1e-6);
  while (((w + 2 * margin) / cell_ + 1) * ((h + 2 * margin) / cell_ + 1) > 4.0 * static_cast<double>(hs.size()) + 64)
    cell_ *= 1.5;
  nx_ = static_cast<int>((w + 2 * margin) / cell_) + 1;
  ny_ = static_cast<int>((h + 2 * margin) / cell_) + 1;
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  for (const HalfedgeHandle e : hs)
    insert(hm, e);
  inserts_ = 0;
}

void BoundaryEdgeGrid::insert(const HalfedgeMesh& hm, HalfedgeHandle h) {
  const auto& m = hm.mesh;
  const Box2 b = segment_box(hm.point(m.from_vertex_handle(h)), hm.point(m.to_vertex_handle(h)));
  for (int j = cy(b[0].y); j <= cy(b[1].y); ++j)
    for (int i = cx(b[0].x); i <= cx(b[1].x); ++i)
      cells_[static_cast<std::size_t>(j) * nx_ + i].push_back(h.idx());
  ++inserts_;
}

void BoundaryEdgeGrid::note_vertex(const HalfedgeMesh& hm, VertexHandle v) {
  if (nx_ == 0) return;
  const auto& m = hm.mesh;
  if (m.status(v).deleted() || !m.is_boundary(v)) return;
  if (inserts_ > 3 * entries_at_rebuild_ + 256) {
    rebuild(hm);
    return;
  }
  for (auto h : m.voh_range(v))
    if (m.is_boundary(h)) insert(hm, h);
  for (auto h : m.vih_range(v))
    if (m.is_boundary(h)) insert(hm, h);
}

namespace {

double corner_angle(Vec2 at, Vec2 a, Vec2 b) {
  const Vec2 e1 = a - at, e2 = b - at;
  return std::atan2(std::fabs(cross(e1, e2)), dot(e1, e2));
}

/// Sum of the corner angles at u over its faces except f0 and f1, with v0 and v1 placed at x.
double angle_sum_after(const HalfedgeMesh& hm, VertexHandle u, VertexHandle v0, VertexHandle v1, Vec2 x, FaceHandle f0,
                       FaceHandle f1) {
  const auto& m = hm.mesh;
  const auto at = [&](VertexHandle w) { return (w == v0 || w == v1) ? x : hm.point(w); };
  double sum = 0.0;
  for (auto f : m.vf_range(u)) {
    if (f == f0 || f == f1) continue;
    VertexHandle o[2];
    int k = 0;
    for (auto w : m.fv_range(f))
      if (w != u) o[k++] = w;
    sum += corner_angle(at(u), at(o[0]), at(o[1]));
  }
  return sum;
}

bool meets_exact(Vec2 p, Vec2 q, Vec2 r, Vec2 s) {
  const int o1 = orient2d_sign(p, q, r), o2 = orient2d_sign(p, q, s);
  const int o3 = orient2d_sign(r, s, p), o4 = orient2d_sign(r, s, q);
  if (o1 == 0 && o2 == 0) {
    const Vec2 d = q - p;
    const double a = dot(r - p, d), b = dot(s - p, d), l = dot(d, d);
    return std::max(a, b) >= 0.0 && std::min(a, b) <= l;
  }
  return o1 * o2 <= 0 && o3 * o4 <= 0;
}

} // namespace

bool collapse_folds(const HalfedgeMesh& hm, const CollapsePlan& plan, const BoundaryEdgeGrid& grid) {
  const auto& m = hm.mesh;
  const HalfedgeHandle h = plan.halfedge;
  const VertexHandle v0 = m.from_vertex_handle(h), v1 = m.to_vertex_handle(h);
  const Vec2 x = plan.position;
  const bool boundary_edge = m.is_boundary(m.edge_handle(h));
  const bool boundary_survivor = m.is_boundary(v0) || m.is_boundary(v1);
  // An interior collapse, or one into a boundary vertex that stays where it is, re-triangulates the region of the
  // edge's star from the survivor: with every new triangle counter-clockwise (collapse_violation) it covers that region
  // once, and the boundary keeps its shape.
  if (!boundary_survivor || !boundary_edge) return false;
  const FaceHandle f0 = m.face_handle(h), f1 = m.face_handle(m.opposite_halfedge_handle(h));
  constexpr double kFull = 2.0 * std::numbers::pi * (1.0 - 1e-9);
  const double survivor = angle_sum_after(hm, v0, v0, v1, x, f0, f1) + angle_sum_after(hm, v1, v0, v1, x, f0, f1);
  if (survivor >= kFull) return true;
  const HalfedgeHandle hb = m.is_boundary(h) ? h : m.opposite_halfedge_handle(h);
  const VertexHandle a = m.from_vertex_handle(hb), b = m.to_vertex_handle(hb);
  const VertexHandle pa = m.from_vertex_handle(m.prev_halfedge_handle(hb)); // a's other boundary neighbour
  const VertexHandle qb = m.to_vertex_handle(m.next_halfedge_handle(hb));   // b's other boundary neighbour
  for (const VertexHandle u : {pa, qb})
    if (angle_sum_after(hm, u, v0, v1, x, f0, f1) >= kFull) return true;
  const Vec2 pp = hm.point(pa), pq = hm.point(qb);
  // The new boundary edges against the other boundary edges.
  const auto skip = [&](VertexHandle w) { return w == pa || w == qb || w == a || w == b; };
  bool folds = false;
  for (const auto& [s, t] : {std::pair{pp, x}, std::pair{x, pq}}) {
    const Box2 sb = segment_box(s, t);
    grid.visit(hm, sb, [&](HalfedgeHandle e) {
      if (folds) return;
      const VertexHandle c = m.from_vertex_handle(e), d = m.to_vertex_handle(e);
      if (skip(c) || skip(d)) return;
      const Vec2 pc = hm.point(c), pd = hm.point(d);
      // Closed boxes that do not meet: the segments do not either (the exact test only where they may).
      if (!boxes_meet(sb, segment_box(pc, pd))) return;
      folds = meets_exact(s, t, pc, pd);
    });
    if (folds) return true;
  }
  // No other boundary vertex inside the survivor's new triangles (scratch kept per thread: this runs once per
  // boundary collapse tried).
  thread_local std::vector<std::array<Vec2, 3>> fan;
  thread_local std::vector<VertexHandle> own;
  fan.clear();
  own.assign({v0, v1});
  Box2 box{x, x};
  for (const VertexHandle v : {v0, v1})
    for (auto f : m.vf_range(v)) {
      if (f == f0 || f == f1) continue;
      std::array<Vec2, 3> p;
      int k = 0;
      for (auto w : m.fv_range(f)) {
        p[k++] = (w == v0 || w == v1) ? x : hm.point(w);
        own.push_back(w);
      }
      fan.push_back(p);
      for (const Vec2 q : p)
        box = {Vec2{std::min(box[0].x, q.x), std::min(box[0].y, q.y)},
               Vec2{std::max(box[1].x, q.x), std::max(box[1].y, q.y)}};
    }
  grid.visit(hm, box, [&](HalfedgeHandle e) {
    if (folds) return;
    for (const VertexHandle w : {m.from_vertex_handle(e), m.to_vertex_handle(e)}) {
      const Vec2 q = hm.point(w);
      // Strictly inside a triangle is inside the fan's box.
      if (!(q.x > box[0].x && q.x < box[1].x && q.y > box[0].y && q.y < box[1].y)) continue;
      if (std::find(own.begin(), own.end(), w) != own.end()) continue;
      for (const auto& t : fan)
        if (orient2d_sign(t[0], t[1], q) > 0 && orient2d_sign(t[1], t[2], q) > 0 && orient2d_sign(t[2], t[0], q) > 0)
          folds = true;
    }
  });
  return folds;
}

} // namespace bsgen
