// The simplification's boundary operations: closing 3-edge holes (islands too small for the block structure) and
// virtual contractions of close boundary vertices (bridges, virtual_contraction.hpp), both queued in the heap of
// simplifier.cpp.
#include "bsgen/simplify/simplifier_detail.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "bsgen/metrics/quality.hpp"
#include "bsgen/simplify/virtual_contraction.hpp"

namespace bsgen::simplify_detail {

using OpenMesh::EdgeHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;

// A hole whose boundary has three edges is filled with one CCW triangle. The outer loop of a component runs
// clockwise in boundary-halfedge order and is never closed.
bool Simplifier::close_hole_at(VertexHandle v, std::vector<VertexHandle>& touched) {
  if (!m_.is_boundary(v)) return false;
  const HalfedgeHandle h0 = boundary_out(m_, v);
  const HalfedgeHandle h1 = m_.next_halfedge_handle(h0);
  const HalfedgeHandle h2 = m_.next_halfedge_handle(h1);
  if (m_.to_vertex_handle(h2) != v) return false;
  const VertexHandle a = v, b = m_.to_vertex_handle(h0), c = m_.to_vertex_handle(h1);
  if (frozen(a) || frozen(b) || frozen(c)) return false;
  if (!(orient2d(hm_.point(a), hm_.point(b), hm_.point(c)) > 0.0)) return false;
  const auto f = m_.add_face(a, b, c);
  if (!f.is_valid()) return false;
  for (auto e : m_.fe_range(f))
    m_.property(hm_.kind, e) = BoundaryKind::Interior;
  ++faces_;
  ++stats_.islands_removed;
  for (VertexHandle u : {a, b, c}) {
    m_.adjust_outgoing_halfedge(u);
    touched.push_back(u);
  }
  grow_edge_arrays();
  if (mean_ratio(hm_.point(a), hm_.point(b), hm_.point(c)) < opt_.min_mean_ratio && !repair_by_flip(f, touched))
    ++stats_.poor_closures;
  return true;
}

// A closing triangle can be a sliver (a thin island). Collapses only check the triangles they create, so it would
// survive; flipping one of its edges (the best one whose two new triangles pass the threshold) removes it without
// changing the face count. Returns false when no flip qualifies.
bool Simplifier::repair_by_flip(OpenMesh::FaceHandle f, std::vector<VertexHandle>& touched) {
  HalfedgeHandle best;
  double best_q = opt_.min_mean_ratio;
  for (auto h : m_.fh_range(f)) {
    const EdgeHandle e = m_.edge_handle(h);
    if (m_.is_boundary(e) || !m_.is_flip_ok(e)) continue;
    const Vec2 p = hm_.point(m_.from_vertex_handle(h)), q = hm_.point(m_.to_vertex_handle(h));
    const Vec2 l = hm_.point(m_.to_vertex_handle(m_.next_halfedge_handle(h)));
    const Vec2 r = hm_.point(m_.to_vertex_handle(m_.next_halfedge_handle(m_.opposite_halfedge_handle(h))));
    const double qual = std::min(mean_ratio(p, r, l), mean_ratio(r, q, l)); // the quad p, r, q, l split by l–r
    if (qual > best_q) best_q = qual, best = h;
  }
  if (!best.is_valid()) return false;
  const EdgeHandle e = m_.edge_handle(best);
  for (auto v :
       {m_.from_vertex_handle(best), m_.to_vertex_handle(best), m_.to_vertex_handle(m_.next_halfedge_handle(best)),
        m_.to_vertex_handle(m_.next_halfedge_handle(m_.opposite_halfedge_handle(best)))})
    touched.push_back(v);
  m_.flip(e);
  return true;
}

void Simplifier::close_initial_holes() {
  std::vector<VertexHandle> touched;
  std::vector<VertexHandle> boundary;
  for (auto v : m_.vertices())
    if (!m_.status(v).deleted() && m_.is_boundary(v)) boundary.push_back(v);
  for (VertexHandle v : boundary)
    close_hole_at(v, touched);
}

void Simplifier::rebuild_index() {
  index_.rebuild(hm_);
  since_rebuild_ = 0;
  ++stats_.index_rebuilds;
}

void Simplifier::evaluate_virtual(VertexHandle v) {
  const std::uint32_t version = ++vversion_[v.idx()];
  vpartner_[v.idx()] = -1;
  if (!m_.is_boundary(v) || frozen(v) || stats_.virtual_contractions >= max_bridges_) return;
  if (index_.stale()) rebuild_index();
  const Vec2 pv = hm_.point(v);
  // A virtual contraction is taken only when it is cheaper than v's best edge collapse (§3.1, after [30]); the
  // cached errors of v's live edge entries give that bound, and it prunes most overlap tests.
  double best = std::numeric_limits<double>::infinity();
  for (auto e : m_.ve_range(v))
    if (live_[e.idx()]) best = std::min(best, cache_[e.idx()].cost);
  int partner = -1;
  for (VertexHandle w : index_.nearest(pv, opt_.virtual_candidates + 1)) {
    if (w == v || m_.status(w).deleted() || !m_.is_boundary(w) || frozen(w) || m_.find_halfedge(v, w).is_valid())
      continue;
    const Vec2 pw = hm_.point(w);
    const double hbar = size_.mean_along(pv, pw, opt_.size_samples);
    if (!(hbar > 0.0) || distance(pv, pw) > opt_.virtual_max_relative_distance * hbar) continue;
    // The paper's virtual edge merges v and w at the midpoint; that is the error this bridge stands for.
    const double cost = cost_at(v, w, midpoint(pv, pw));
    if (!(cost < best)) continue;
    const BridgePlan bp = plan_bridge(hm_, v, w, index_, opt_.min_mean_ratio);
    if (!bp.valid || touches_frozen(bp)) continue;
    best = cost;
    partner = w.idx();
  }
  if (partner < 0) return;
  vpartner_[v.idx()] = partner;
  heap_.push(Entry::bridge(best, v.idx(), version));
}

void Simplifier::pop_virtual(const Entry& top) {
  const std::uint32_t id = top.id();
  const VertexHandle v(static_cast<int>(id));
  if (m_.status(v).deleted() || vversion_[id] != top.version || vpartner_[id] < 0) return;
  const VertexHandle w(vpartner_[id]);
  if (stats_.virtual_contractions >= max_bridges_ || m_.status(w).deleted()) return;
  if (index_.stale()) rebuild_index();
  const double cost = cost_at(v, w, midpoint(hm_.point(v), hm_.point(w)));
  const BridgePlan plan = plan_bridge(hm_, v, w, index_, opt_.min_mean_ratio);
  if (!plan.valid || touches_frozen(plan) || cost > top.cost * (1.0 + 1e-12)) {
    evaluate_virtual(v);
    return;
  }
  if (!apply_bridge(hm_, plan)) {
    vpartner_[id] = -1;
    return;
  }
  faces_ += 2;
  ++stats_.virtual_contractions;
  for (VertexHandle u : plan.quad)
    bgrid_.note_vertex(hm_, u);
  grow_edge_arrays();
  // No rebuild: a bridge moves no vertex and adds none to the boundary; its two new boundary edges only widen the
  // index slack.
  const auto& q = plan.quad;
  index_.note_edge(q[1], q[2], distance(hm_.point(q[1]), hm_.point(q[2])));
  index_.note_edge(q[3], q[0], distance(hm_.point(q[3]), hm_.point(q[0])));
  std::vector<VertexHandle> touched(plan.quad.begin(), plan.quad.end());
  if (opt_.close_small_holes)
    for (VertexHandle u : plan.quad)
      close_hole_at(u, touched);
  for (VertexHandle u : touched)
    update_around(u);
}

} // namespace bsgen::simplify_detail
