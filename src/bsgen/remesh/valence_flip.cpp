#include "bsgen/remesh/valence_flip.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "bsgen/metrics/quality.hpp"
#include "bsgen/simplify/collapse_rules.hpp"

namespace bsgen {

using OpenMesh::EdgeHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The four vertices of the quad around interior edge e: h = v1 → v2 with face (v1, v2, v3); opposite face (v2, v1, v4).
struct Quad {
  VertexHandle v1, v2, v3, v4;
};

Quad quad_of(const TriHalfedge& m, EdgeHandle e) {
  const HalfedgeHandle h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);
  return {m.from_vertex_handle(h), m.to_vertex_handle(h), m.to_vertex_handle(m.next_halfedge_handle(h)),
          m.to_vertex_handle(m.next_halfedge_handle(o))};
}

} // namespace

int corrected_valence(const HalfedgeMesh& hm, VertexHandle v) {
  const auto& m = hm.mesh;
  const int n = static_cast<int>(m.valence(v));
  if (!m.is_boundary(v)) return n;
  const double alpha = kPi - boundary_turn_angle(hm, v); // interior angle in [0, 2π)
  // A relative epsilon so that an exactly straight boundary (α = π up to rounding) gets its +3 reliably.
  return n + static_cast<int>(std::floor((2.0 * kPi - alpha) / (kPi / 3.0) + 1e-9));
}

int valence_energy(int n1, int n2, int n3, int n4) {
  return std::max(std::abs(n1 - 6), std::abs(n2 - 6)) + std::max(std::abs(n3 - 6), std::abs(n4 - 6));
}

int flipped_valence_energy(int n1, int n2, int n3, int n4) {
  return std::max(std::abs(n1 - 7), std::abs(n2 - 7)) + std::max(std::abs(n3 - 5), std::abs(n4 - 5));
}

bool flip_reduces_irregularity(const HalfedgeMesh& hm, EdgeHandle e) {
  const auto& m = hm.mesh;
  if (m.status(e).deleted() || m.is_boundary(e)) return false;
  const Quad q = quad_of(m, e);
  const int n1 = corrected_valence(hm, q.v1), n2 = corrected_valence(hm, q.v2);
  const int n3 = corrected_valence(hm, q.v3), n4 = corrected_valence(hm, q.v4);
  return flipped_valence_energy(n1, n2, n3, n4) < valence_energy(n1, n2, n3, n4);
}

const char* flip_violation(const HalfedgeMesh& hm, EdgeHandle e, double min_quality) {
  const auto& m = hm.mesh;
  if (m.status(e).deleted()) return "edge deleted";
  if (m.is_boundary(e)) return "boundary edge";
  if (!m.is_flip_ok(e)) return "topology";
  const Quad q = quad_of(m, e);
  const Vec2 p1 = hm.point(q.v1), p2 = hm.point(q.v2), p3 = hm.point(q.v3), p4 = hm.point(q.v4);
  const double q_new = std::min(mean_ratio(p1, p4, p3), mean_ratio(p4, p2, p3));
  if (!(q_new > 0.0)) return "tangling";
  const double q_old = std::min(mean_ratio(p1, p2, p3), mean_ratio(p2, p1, p4));
  if (q_new < std::min(q_old, min_quality)) return "quality";
  return nullptr;
}

std::size_t valence_flip_pass(HalfedgeMesh& hm, const FlipOptions& options) {
  auto& m = hm.mesh;
  std::size_t flips = 0;
  if (options.max_sweeps <= 0) return 0;
  // Corrected valences kept up to date across the flips (the same decisions as flip_reduces_irregularity, without
  // circulating four vertices per edge and sweep: that was a third of the remeshing's time). An interior flip moves
  // no point and changes no boundary edge, so only the valence part changes: −1 at the edge's ends, +1 opposite.
  std::vector<int> cv(m.n_vertices(), 0);
  for (auto v : m.vertices())
    if (!m.status(v).deleted()) cv[v.idx()] = corrected_valence(hm, v);
  for (int sweep = 0; sweep < options.max_sweeps; ++sweep) {
    std::size_t now = 0;
    for (auto e : m.edges()) {
      if (m.status(e).deleted() || m.is_boundary(e)) continue;
      const Quad q = quad_of(m, e);
      int& n1 = cv[q.v1.idx()];
      int& n2 = cv[q.v2.idx()];
      int& n3 = cv[q.v3.idx()];
      int& n4 = cv[q.v4.idx()];
      if (!(flipped_valence_energy(n1, n2, n3, n4) < valence_energy(n1, n2, n3, n4))) continue;
      if (flip_violation(hm, e, options.min_quality)) continue;
      m.flip(e); // an interior edge stays interior: its kind (Interior) is still right
      --n1, --n2, ++n3, ++n4;
      ++now;
    }
    flips += now;
    if (now == 0) break;
  }
  return flips;
}

std::size_t quality_flip_pass(HalfedgeMesh& hm, double below, int max_sweeps) {
  auto& m = hm.mesh;
  std::size_t flips = 0;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    std::size_t now = 0;
    for (auto e : m.edges()) {
      if (m.status(e).deleted() || m.is_boundary(e) || !m.is_flip_ok(e)) continue;
      const Quad q = quad_of(m, e);
      const Vec2 p1 = hm.point(q.v1), p2 = hm.point(q.v2), p3 = hm.point(q.v3), p4 = hm.point(q.v4);
      const double q_old = std::min(mean_ratio(p1, p2, p3), mean_ratio(p2, p1, p4));
      if (!(q_old < below)) continue;
      const double q_new = std::min(mean_ratio(p1, p4, p3), mean_ratio(p4, p2, p3));
      // A margin so that rounding cannot make two flips undo each other.
      if (!(q_new > q_old + 1e-9)) continue;
      m.flip(e);
      ++now;
    }
    flips += now;
    if (now == 0) break;
  }
  return flips;
}

} // namespace bsgen
