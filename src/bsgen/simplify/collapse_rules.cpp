#include "bsgen/simplify/collapse_rules.hpp"

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "bsgen/metrics/quality.hpp"

namespace bsgen {

using OpenMesh::EdgeHandle;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The outgoing boundary halfedge of a boundary vertex (OpenMesh keeps it as halfedge_handle(v) after its own edits,
// but we search so that the rule does not depend on that).

double turn(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 u = b - a;
  const Vec2 w = c - b;
  return std::atan2(cross(u, w), dot(u, w));
}

} // namespace

bool link_condition_ok(const HalfedgeMesh& hm, HalfedgeHandle h) {
  const auto& m = hm.mesh;
  const VertexHandle v0 = m.from_vertex_handle(h);
  const VertexHandle v1 = m.to_vertex_handle(h);
  // Opposite vertices of the (one or two) faces of the edge: the only allowed common neighbours.
  VertexHandle vl, vr;
  if (!m.is_boundary(h)) vl = m.to_vertex_handle(m.next_halfedge_handle(h));
  const HalfedgeHandle o = m.opposite_halfedge_handle(h);
  if (!m.is_boundary(o)) vr = m.to_vertex_handle(m.next_halfedge_handle(o));
  if (!vl.is_valid() && !vr.is_valid()) return false; // a dangling edge
  if (vl == vr) return false;
  // With the boundary closed by a virtual vertex at infinity, both endpoints on the boundary share it; only a
  // boundary edge has it in its own link.
  if (m.is_boundary(v0) && m.is_boundary(v1) && !m.is_boundary(m.edge_handle(h))) return false;
  // Valences are small (≈ 6): a fixed buffer with a linear scan beats OpenMesh's tagging of both one-rings.
  VertexHandle ring[64];
  int n = 0;
  for (auto u : m.vv_range(v0)) {
    if (n == 64) return const_cast<TriHalfedge&>(m).is_collapse_ok(h); // pathological valence: the slow test
    ring[n++] = u;
  }
  for (auto u : m.vv_range(v1)) {
    if (u == vl || u == vr || u == v0) continue;
    for (int i = 0; i < n; ++i)
      if (ring[i] == u) return false;
  }
  return true;
}

bool same_boundary_class(BoundaryKind a, BoundaryKind b) { return a == b || (is_wall(a) && is_wall(b)); }

bool is_feature_vertex(const HalfedgeMesh& hm, VertexHandle v) {
  const auto& m = hm.mesh;
  const HalfedgeHandle out = boundary_out(m, v);
  if (!out.is_valid()) return false;
  const HalfedgeHandle in = m.prev_halfedge_handle(out);
  return !same_boundary_class(m.property(hm.kind, m.edge_handle(out)), m.property(hm.kind, m.edge_handle(in)));
}

double boundary_turn_angle(const HalfedgeMesh& hm, VertexHandle v) {
  const auto& m = hm.mesh;
  const HalfedgeHandle out = boundary_out(m, v);
  if (!out.is_valid()) return 0.0;
  // Boundary halfedges run against the domain-left direction: out = v → previous, prev(out) = next → v.
  const Vec2 a = hm.point(m.to_vertex_handle(out));
  const Vec2 c = hm.point(m.from_vertex_handle(m.prev_halfedge_handle(out)));
  return turn(a, hm.point(v), c);
}

double collapse_fan_quality(const HalfedgeMesh& hm, HalfedgeHandle h, Vec2 x) {
  const auto& m = hm.mesh;
  const VertexHandle v0 = m.from_vertex_handle(h);
  const VertexHandle v1 = m.to_vertex_handle(h);
  const FaceHandle f0 = m.face_handle(h);
  const FaceHandle f1 = m.face_handle(m.opposite_halfedge_handle(h));
  double worst = std::numeric_limits<double>::infinity();
  bool any = false;
  for (VertexHandle v : {v0, v1}) {
    for (auto f : m.vf_range(v)) {
      if (f == f0 || f == f1) continue;
      Vec2 p[3];
      int k = 0;
      for (auto u : m.fv_range(f))
        p[k++] = (u == v0 || u == v1) ? x : hm.point(u);
      worst = std::fmin(worst, mean_ratio(p[0], p[1], p[2]));
      any = true;
    }
  }
  return any ? worst : -std::numeric_limits<double>::infinity();
}

const char* collapse_violation(const HalfedgeMesh& hm, HalfedgeHandle h, Vec2 x, const CollapseRules& rules) {
  const auto& m = hm.mesh;
  if (!h.is_valid() || m.status(m.edge_handle(h)).deleted()) return "edge deleted";
  if (!is_finite(x)) return "position not finite";
  const VertexHandle v0 = m.from_vertex_handle(h);
  const VertexHandle v1 = m.to_vertex_handle(h);
  const EdgeHandle e = m.edge_handle(h);
  const bool boundary_edge = m.is_boundary(e);
  if (!boundary_edge && m.is_boundary(v0) && m.is_boundary(v1)) return "interior edge joins two boundary vertices";
  const bool f0 = is_feature_vertex(hm, v0);
  const bool f1 = is_feature_vertex(hm, v1);
  if (f0 && f1) return "two features";
  if (f0) return "feature would be removed";
  if (f1 && !(hm.point(v1) == x)) return "feature would move";
  if (boundary_edge) {
    const HalfedgeHandle hb = m.is_boundary(h) ? h : m.opposite_halfedge_handle(h);
    // A loop of three edges cannot lose another one (it is closed or kept, never degenerated to a 2-gon).
    if (m.to_vertex_handle(m.next_halfedge_handle(hb)) == m.from_vertex_handle(m.prev_halfedge_handle(hb)))
      return "boundary loop has three edges";
  }
  if (collapse_fan_quality(hm, h, x) < rules.min_mean_ratio) return "mean ratio below threshold";
  if (!link_condition_ok(hm, h)) return "link condition";
  return nullptr;
}

CollapsePlan plan_collapse(const HalfedgeMesh& hm, EdgeHandle e, const CollapseRules& rules) {
  const auto& m = hm.mesh;
  CollapsePlan plan;
  auto invalid = [&](const char* why) {
    plan.positioning = CollapsePositioning::Invalid;
    plan.reason = why;
    return plan;
  };
  if (!e.is_valid() || m.status(e).deleted()) return invalid("edge deleted");
  const HalfedgeHandle h0 = m.halfedge_handle(e, 0);
  const VertexHandle v0 = m.from_vertex_handle(h0);
  const VertexHandle v1 = m.to_vertex_handle(h0);
  const bool b0 = m.is_boundary(v0);
  const bool b1 = m.is_boundary(v1);
  CollapsePositioning kind = CollapsePositioning::Invalid;

  if (!m.is_boundary(e)) {
    if (b0 && b1) return invalid("interior edge joins two boundary vertices");
    if (!b0 && !b1) {
      plan.halfedge = h0;
      plan.position = midpoint(hm.point(v0), hm.point(v1));
      kind = CollapsePositioning::InteriorMidpoint;
    } else {
      // Towards the boundary: the boundary vertex survives in place, so the domain shape is unchanged.
      plan.halfedge = b1 ? h0 : m.opposite_halfedge_handle(h0);
      plan.position = hm.point(m.to_vertex_handle(plan.halfedge));
      kind = CollapsePositioning::TowardsBoundary;
    }
  } else {
    // Boundary edge b–c with neighbours a, d along the boundary, domain on the left (a → b → c → d).
    const HalfedgeHandle hb = m.is_boundary(h0) ? h0 : m.opposite_halfedge_handle(h0); // c → b
    const VertexHandle vb = m.to_vertex_handle(hb);
    const VertexHandle vc = m.from_vertex_handle(hb);
    const VertexHandle va = m.to_vertex_handle(m.next_halfedge_handle(hb));
    const VertexHandle vd = m.from_vertex_handle(m.prev_halfedge_handle(hb));
    if (va == vd) return invalid("boundary loop has three edges");
    const Vec2 a = hm.point(va), b = hm.point(vb), c = hm.point(vc), d = hm.point(vd);
    const bool fb = is_feature_vertex(hm, vb);
    const bool fc = is_feature_vertex(hm, vc);
    if (fb && fc) return invalid("two features");
    const double alpha_b = turn(a, b, c);
    const double alpha_c = turn(b, c, d);
    const double convex = rules.convex_angle_deg * kDeg;
    const bool cb = alpha_b > convex;
    const bool cc = alpha_c > convex;
    VertexHandle survivor;
    if (fb || fc) {
      // The feature stays. Moving a convex neighbour onto it would cut the triangle (feature, other, next) out of
      // the domain, so that case is refused rather than breaking the covering property.
      if (fb ? cc : cb) return invalid("feature next to a convex vertex");
      survivor = fb ? vb : vc;
      plan.position = fb ? b : c;
      kind = CollapsePositioning::Feature;
    } else if (cb && cc) {
      if (alpha_b + alpha_c > rules.max_turn_sum_deg * kDeg) return invalid("turn angles too large");
      const Vec2 u = b - a; // line a→b, continued beyond b
      const Vec2 w = d - c; // line c→d, continued backwards beyond c
      const double den = cross(u, w);
      if (!(std::fabs(den) > 1e-12 * norm(u) * norm(w))) return invalid("boundary edges parallel");
      const double t = cross(c - b, w) / den;
      const double s = cross(c - b, u) / den;
      if (!(t > 0.0 && s < 0.0)) return invalid("intersection behind the edge");
      survivor = vb;
      plan.position = b + u * t;
      kind = CollapsePositioning::BoundaryIntersection;
    } else if (!cb && !cc) {
      survivor = vb;
      plan.position = midpoint(b, c);
      kind = CollapsePositioning::BoundaryMidpoint;
    } else {
      survivor = cb ? vb : vc;
      plan.position = cb ? b : c;
      kind = CollapsePositioning::BoundaryConvexVertex;
    }
    plan.halfedge = survivor == vb ? hb : m.opposite_halfedge_handle(hb);
  }
  if (const char* why = collapse_violation(hm, plan.halfedge, plan.position, rules)) return invalid(why);
  plan.positioning = kind;
  return plan;
}

VertexHandle apply_collapse(HalfedgeMesh& hm, const CollapsePlan& plan) {
  auto& m = hm.mesh;
  const HalfedgeHandle h = plan.halfedge;
  const VertexHandle v1 = m.to_vertex_handle(h);
  // Each vanishing triangle (v0, v1, l) merges its edges v0–l and v1–l into one; remember the kind the merged edge
  // must carry, whichever of the two OpenMesh keeps.
  std::pair<VertexHandle, BoundaryKind> merged[2];
  int n = 0;
  for (HalfedgeHandle hh : {h, m.opposite_halfedge_handle(h)}) {
    if (m.is_boundary(hh)) continue;
    const HalfedgeHandle hn = m.next_halfedge_handle(hh);
    const HalfedgeHandle hp = m.prev_halfedge_handle(hh);
    const BoundaryKind ka = m.property(hm.kind, m.edge_handle(hn));
    const BoundaryKind kb = m.property(hm.kind, m.edge_handle(hp));
    merged[n++] = {m.to_vertex_handle(hn), ka != BoundaryKind::Interior ? ka : kb};
  }
  hm.set_point(v1, plan.position);
  m.collapse(h);
  for (int i = 0; i < n; ++i) {
    const HalfedgeHandle he = m.find_halfedge(v1, merged[i].first);
    if (he.is_valid()) m.property(hm.kind, m.edge_handle(he)) = merged[i].second;
  }
  return v1;
}

} // namespace bsgen
