// The heap of the simplification and its edge collapses (paper §3.1): costs (Eq. 4–8), lazy re-evaluation of the
// 2-ring after each collapse, and the run from the first evaluation to the target.
#include "bsgen/simplify/simplifier_detail.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "bsgen/simplify/boundary_crossing.hpp"
#include "bsgen/simplify/collapse_rules.hpp"
#include "bsgen/simplify/virtual_contraction.hpp"

namespace bsgen::simplify_detail {

using OpenMesh::EdgeHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;

SimplifyStats Simplifier::run() {
  const auto t0 = std::chrono::steady_clock::now();
  for (auto f : m_.faces())
    if (!m_.status(f).deleted()) ++faces_;
  stats_.input_faces = faces_;
  vc_ = std::move(role_.vc);
  vc_.resize(m_.n_vertices());
  for (auto v : m_.vertices())
    if (!m_.status(v).deleted() && vc_[v.idx()].empty()) vc_[v.idx()] = {hm_.point(v)};
  vversion_.assign(m_.n_vertices(), 0);
  vcversion_.assign(m_.n_vertices(), 0);
  vpartner_.assign(m_.n_vertices(), -1);
  eversion_.assign(m_.n_edges(), 0);
  estamp_.assign(m_.n_edges(), 0);
  live_.assign(m_.n_edges(), 0);
  cache_.assign(m_.n_edges(), {});

  if (opt_.close_small_holes) close_initial_holes();
  bgrid_.rebuild(hm_);
  // The first evaluation of every edge reads the mesh only and writes per-edge state, so it runs in parallel; the
  // entries then enter the heap in index order. The heap's order is total (cost, kind, id), so the run is the same
  // as a sequential one.
  {
    const int ne = static_cast<int>(m_.n_edges());
    std::vector<Entry> first(ne);
    std::vector<char> has(ne, 0);
#pragma omp parallel for schedule(dynamic, 256)
    for (int i = 0; i < ne; ++i) {
      const EdgeHandle e(i);
      if (!m_.status(e).deleted()) has[i] = prepare_edge(e, first[i]);
    }
    for (int i = 0; i < ne; ++i)
      if (has[i]) heap_.push(first[i]);
  }
  if (opt_.virtual_contractions) {
    rebuild_index();
    // max_bridges_ is still 0 here, so no bridge is queued before the first collapse: bridges enter through
    // update_around. A run that continues earlier ones queues them now.
    if (role_.bridges_from_start) max_bridges_ = index_.size();
    for (auto v : m_.vertices())
      if (!m_.status(v).deleted() && m_.is_boundary(v)) evaluate_virtual(v);
  }
  // Bridges add faces; the cap (one per initial boundary vertex) rules out endless bridge/collapse cycles.
  max_bridges_ = index_.size();

  while (faces_ > opt_.target_faces && !heap_.empty()) {
    const Entry top = heap_.top();
    heap_.pop();
    if (top.is_virtual())
      pop_virtual(top);
    else
      pop_edge(top);
  }

  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!role_.finish) {
    stats_.faces = faces_;
    return stats_;
  }
  m_.garbage_collection();
  stats_.faces = m_.n_faces();
  stats_.vertices = m_.n_vertices();
  stats_.reached_target = faces_ <= opt_.target_faces;
  const MeshCheck check = check_mesh(hm_, opt_.min_mean_ratio);
  stats_.min_quality = check.min_quality;
  stats_.below_quality = check.below_quality;
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats_;
}

// ρ summed over V_c(a) ∪ V_c(b) at x (Eq. 6–8), h̄ the mean of `size_samples` field values along p→x (Eq. 4).
double Simplifier::cost_at(VertexHandle a, VertexHandle b, Vec2 x) const {
  double sum = 0.0;
  for (VertexHandle v : {a, b}) {
    for (const Vec2& p : vc_[v.idx()]) {
      const double d2 = norm2(x - p);
      if (d2 == 0.0) continue;
      const double hbar = size_.mean_along(p, x, opt_.size_samples);
      if (!(hbar > 0.0)) return std::numeric_limits<double>::infinity();
      sum += d2 / (hbar * hbar);
    }
  }
  return sum;
}

// Cost of a planned collapse. Most edges re-evaluated after a collapse only changed in validity: when the
// position and both V_c are as at the last evaluation the cached sum is reused (this halves the run time).
double Simplifier::plan_cost(EdgeHandle e, const CollapsePlan& plan) {
  const VertexHandle a = m_.from_vertex_handle(plan.halfedge), b = m_.to_vertex_handle(plan.halfedge);
  CostCache& c = cache_[e.idx()];
  if (c.halfedge == plan.halfedge.idx() && c.x == plan.position && c.vc_a == vcversion_[a.idx()] &&
      c.vc_b == vcversion_[b.idx()])
    return c.cost;
  c = {cost_at(a, b, plan.position), plan.position, plan.halfedge.idx(), vcversion_[a.idx()], vcversion_[b.idx()]};
  return c.cost;
}

// evaluate_edge without the heap: true with `entry` filled when e needs a new heap entry (it has a valid collapse
// and no live entry of the same cost). Touches only e's own state (and reads the mesh), so distinct edges may be
// prepared concurrently.
bool Simplifier::prepare_edge(EdgeHandle e, Entry& entry) {
  // While an edge is live, its one valid heap entry has the cost cached in cache_ (pop_edge re-pushes with the
  // re-planned cost). A re-evaluation that gives the same cost leaves that entry standing: a new one would have the
  // same key, so the heap would pop the same sequence, with one more stale entry in it. Most 2-ring
  // re-evaluations are of that kind.
  const bool was_live = live_[e.idx()];
  const double live_cost = cache_[e.idx()].cost;
  live_[e.idx()] = 0;
  if (role_.frozen) {
    const HalfedgeHandle h = m_.halfedge_handle(e, 0);
    if (frozen(m_.from_vertex_handle(h)) || frozen(m_.to_vertex_handle(h))) {
      ++eversion_[e.idx()];
      return false;
    }
  }
  const CollapsePlan plan = plan_collapse(hm_, e, rules_);
  const double cost = plan.valid() ? plan_cost(e, plan) : std::numeric_limits<double>::infinity();
  if (!std::isfinite(cost)) {
    ++eversion_[e.idx()];
    return false;
  }
  live_[e.idx()] = 1;
  if (was_live && cost == live_cost) return false;
  entry = Entry::collapse(cost, e.idx(), ++eversion_[e.idx()]);
  return true;
}

void Simplifier::pop_edge(const Entry& top) {
  const std::uint32_t id = top.id();
  const EdgeHandle e(static_cast<int>(id));
  if (m_.status(e).deleted() || eversion_[id] != top.version) return;
  // Re-plan: entries of 2-ring edges are kept without re-evaluation (update_around), so validity and error are
  // checked here; a higher error goes back into the heap.
  live_[id] = 0;
  const CollapsePlan plan = plan_collapse(hm_, e, rules_);
  if (!plan.valid()) return;
  live_[id] = 1;
  const VertexHandle v0 = m_.from_vertex_handle(plan.halfedge);
  const VertexHandle v1 = m_.to_vertex_handle(plan.halfedge);
  const double cost = plan_cost(e, plan);
  if (cost > top.cost * (1.0 + 1e-12)) {
    heap_.push(Entry::collapse(cost, e.idx(), top.version));
    return;
  }
  if (collapse_folds(hm_, plan, bgrid_)) { // it would fold the mesh over a strip of land: never taken
    live_[id] = 0;
    ++eversion_[id];
    ++stats_.fold_refused;
    return;
  }
  const bool boundary_edge = m_.is_boundary(e);
  apply_collapse(hm_, plan);
  bgrid_.note_vertex(hm_, v1);
  ++stats_.collapses;
  faces_ -= boundary_edge ? 1 : 2;
  if (boundary_edge) ++stats_.boundary_collapses;
  // V_c(v1) ∪= V_c(v0); the larger list is kept so that appends stay O(n log n) overall.
  auto& keep = vc_[v1.idx()];
  auto& gone = vc_[v0.idx()];
  if (keep.size() < gone.size()) keep.swap(gone);
  keep.insert(keep.end(), gone.begin(), gone.end());
  std::vector<Vec2>().swap(gone);
  ++vcversion_[v1.idx()];
  if (opt_.virtual_contractions && m_.is_boundary(v1)) {
    index_.note_moved(v1, plan.position);
    const HalfedgeHandle out = boundary_out(m_, v1);
    const VertexHandle next = m_.to_vertex_handle(out), prev = m_.from_vertex_handle(m_.prev_halfedge_handle(out));
    index_.note_edge(v1, next, distance(hm_.point(v1), hm_.point(next)));
    index_.note_edge(prev, v1, distance(hm_.point(prev), hm_.point(v1)));
    if (++since_rebuild_ > std::max<std::size_t>(256, index_.size() / 4)) rebuild_index();
  }
  std::vector<VertexHandle> touched = {v1};
  if (opt_.close_small_holes) close_hole_at(v1, touched);
  for (VertexHandle v : touched)
    update_around(v);
}

// After v changed: the edges incident to v change position and error, and every edge of v's 2-ring (incident to
// a neighbour of v) may change validity, because its fan or its boundary neighbours contain v. Interior edges of
// the 2-ring that are not incident to v keep their position (midpoint, or the boundary vertex) and their error, so
// a live heap entry of theirs stays correct and is only re-planned when popped; they are evaluated here only when
// they had no entry (they may have become valid). Boundary edges are re-evaluated, since the intersection
// position depends on the neighbours. This skips ~3/4 of the evaluations.
void Simplifier::update_around(VertexHandle v) {
  if (m_.status(v).deleted()) return;
  ++stamp_;
  for (auto e : m_.ve_range(v)) {
    estamp_[e.idx()] = stamp_;
    evaluate_edge(e);
  }
  for (auto u : m_.vv_range(v)) {
    for (auto e : m_.ve_range(u)) {
      if (estamp_[e.idx()] == stamp_) continue;
      estamp_[e.idx()] = stamp_;
      if (!live_[e.idx()] || m_.is_boundary(e)) evaluate_edge(e);
    }
  }
  if (opt_.virtual_contractions) {
    if (m_.is_boundary(v)) evaluate_virtual(v);
    for (auto u : m_.vv_range(v))
      if (m_.is_boundary(u)) evaluate_virtual(u);
  }
}

void Simplifier::grow_edge_arrays() {
  if (eversion_.size() < m_.n_edges()) {
    eversion_.resize(m_.n_edges(), 0);
    estamp_.resize(m_.n_edges(), 0);
    live_.resize(m_.n_edges(), 0);
    cache_.resize(m_.n_edges(), {});
  }
}

} // namespace bsgen::simplify_detail
