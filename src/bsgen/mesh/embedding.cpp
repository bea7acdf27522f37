#include "bsgen/mesh/embedding.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "bsgen/geometry/box_grid.hpp"
#include "bsgen/geometry/predicates.hpp"
#include "bsgen/mesh/topology.hpp"

namespace bsgen {
namespace {

using Tri = std::array<int, 3>;

Box2 tri_box(std::span<const Vec2> xy, const Tri& t) { return triangle_box(xy[t[0]], xy[t[1]], xy[t[2]]); }

/// Whether triangles i and j (both counter-clockwise) overlap by more than 1e-9 of the smaller area.
bool pair_overlaps(std::span<const Vec2> xy, std::span<const Tri> tris, int i, int j) {
  const Tri& a = tris[i];
  const Tri& b = tris[j];
  const std::array<Vec2, 3> p{xy[a[0]], xy[a[1]], xy[a[2]]}, q{xy[b[0]], xy[b[1]], xy[b[2]]};
  const double ai = 0.5 * orient2d(p[0], p[1], p[2]), aj = 0.5 * orient2d(q[0], q[1], q[2]);
  const double area = triangle_intersection_area(p, q);
  return area > 1e-9 * std::min(ai, aj);
}

} // namespace

double triangle_intersection_area(const std::array<Vec2, 3>& p, const std::array<Vec2, 3>& q) {
  // Sutherland–Hodgman: p clipped by the three half-planes left of q's edges, relative to p[0] for precision.
  const Vec2 o = p[0];
  std::array<Vec2, 9> poly{}, next{};
  int n = 3;
  for (int k = 0; k < 3; ++k)
    poly[k] = p[k] - o;
  for (int e = 0; e < 3 && n > 0; ++e) {
    const Vec2 a = q[e] - o, b = q[(e + 1) % 3] - o;
    const Vec2 d = b - a;
    const auto side = [&](Vec2 v) { return d.x * (v.y - a.y) - d.y * (v.x - a.x); };
    int m = 0;
    for (int k = 0; k < n; ++k) {
      const Vec2 u = poly[k], w = poly[(k + 1) % n];
      const double su = side(u), sw = side(w);
      if (su >= 0.0 && m < 9) next[m++] = u;
      if ((su >= 0.0) != (sw >= 0.0) && m < 9) {
        const double t = su / (su - sw);
        next[m++] = u + t * (w - u);
      }
    }
    n = m;
    poly = next;
  }
  double twice = 0.0;
  for (int k = 0; k < n; ++k)
    twice += poly[k].x * poly[(k + 1) % n].y - poly[k].y * poly[(k + 1) % n].x;
  return std::max(0.5 * twice, 0.0);
}

bool segment_meets_triangle_interior(Vec2 a, Vec2 b, Vec2 p, Vec2 q, Vec2 r) {
  // Separating axes of a triangle and a segment: the triangle's three edge lines and the segment's line. With the
  // closed half-planes (touching separates), no separating line means the open sets meet.
  const Vec2 t[3] = {p, q, r};
  for (int e = 0; e < 3; ++e)
    if (orient2d_sign(t[e], t[(e + 1) % 3], a) <= 0 && orient2d_sign(t[e], t[(e + 1) % 3], b) <= 0) return false;
  const int sp = orient2d_sign(a, b, p), sq = orient2d_sign(a, b, q), sr = orient2d_sign(a, b, r);
  if (sp >= 0 && sq >= 0 && sr >= 0) return false;
  if (sp <= 0 && sq <= 0 && sr <= 0) return false;
  return true;
}

bool segment_meets_closed_triangle(Vec2 a, Vec2 b, Vec2 p, Vec2 q, Vec2 r) {
  const Vec2 t[3] = {p, q, r};
  for (int e = 0; e < 3; ++e)
    if (orient2d_sign(t[e], t[(e + 1) % 3], a) < 0 && orient2d_sign(t[e], t[(e + 1) % 3], b) < 0) return false;
  const int sp = orient2d_sign(a, b, p), sq = orient2d_sign(a, b, q), sr = orient2d_sign(a, b, r);
  if (sp > 0 && sq > 0 && sr > 0) return false;
  if (sp < 0 && sq < 0 && sr < 0) return false;
  if (a == b) // a point: inside or on the closed triangle (the edge tests above passed)
    return orient2d_sign(p, q, a) >= 0 && orient2d_sign(q, r, a) >= 0 && orient2d_sign(r, p, a) >= 0;
  return true;
}

std::vector<std::array<int, 2>> overlapping_pairs_brute_force(std::span<const Vec2> xy, std::span<const Tri> tris) {
  const int nt = static_cast<int>(tris.size());
  std::vector<Box2> boxes(tris.size());
  for (int t = 0; t < nt; ++t)
    boxes[t] = tri_box(xy, tris[t]);
  const BoxGrid grid(boxes, 2.0 * mean_box_extent(boxes), 4 * tris.size() + 16);
  std::vector<std::array<int, 2>> out;
  std::vector<int> cand;
  for (int i = 0; i < nt; ++i) {
    if (orient2d_sign(xy[tris[i][0]], xy[tris[i][1]], xy[tris[i][2]]) <= 0) continue;
    cand.clear();
    grid.visit(boxes[i], [&](int j) {
      if (j > i) cand.push_back(j);
    });
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    for (const int j : cand)
      if (boxes_meet(boxes[i], boxes[j]) && orient2d_sign(xy[tris[j][0]], xy[tris[j][1]], xy[tris[j][2]]) > 0 &&
          pair_overlaps(xy, tris, i, j))
        out.push_back({i, j});
  }
  return out;
}

namespace {

/// The exact orientation of every triangle: the clockwise ones into res.inverted, the zero-area ones into
/// res.degenerate; returns per triangle whether it is counter-clockwise.
std::vector<std::uint8_t> orientations(std::span<const Vec2> xy, std::span<const Tri> tris, EmbeddingCheck& res) {
  const int nt = static_cast<int>(tris.size());
  std::vector<std::uint8_t> ok(tris.size(), 0);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nt; ++t)
    ok[t] = static_cast<std::uint8_t>(orient2d_sign(xy[tris[t][0]], xy[tris[t][1]], xy[tris[t][2]]) + 1); // 0, 1, 2
  for (int t = 0; t < nt; ++t)
    if (ok[t] == 0)
      res.inverted.push_back(t);
    else if (ok[t] == 1)
      res.degenerate.push_back(t);
  for (int t = 0; t < nt; ++t)
    ok[t] = ok[t] == 2;
  return ok;
}

/// Per half-edge 3·t + k: whether it is a boundary half-edge, a → b with not exactly one triangle holding b → a.
std::vector<std::uint8_t> boundary_half_edges(std::span<const Tri> tris, const VertexTriangles& vt) {
  const int nt = static_cast<int>(tris.size());
  const std::vector<int>& off = vt.offsets;
  const std::vector<int>& list = vt.triangles;
  std::vector<std::uint8_t> boundary_half(3 * tris.size(), 0);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = tris[t][k], b = tris[t][(k + 1) % 3];
      int twins = 0;
      for (int i = off[b]; i < off[b + 1]; ++i) {
        const Tri& u = tris[list[i]];
        const int kb = u[0] == b ? 0 : u[1] == b ? 1 : 2;
        if (u[(kb + 1) % 3] == a) ++twins;
      }
      boundary_half[3 * t + k] = twins != 1;
    }
  return boundary_half;
}

/// Local injectivity: the corner angles at each vertex (only where all its triangles are counter-clockwise, `ok`);
/// the interior vertices whose sum is not 2π into res.bad_vertices, bad_angle_sums and bad_on_boundary.
void check_angle_sums(std::span<const Vec2> xy, std::span<const Tri> tris, const VertexTriangles& vt,
                      const std::vector<std::uint8_t>& ok, const std::vector<std::uint8_t>& on_boundary,
                      EmbeddingCheck& res) {
  const int nv = static_cast<int>(xy.size());
  const std::vector<int>& off = vt.offsets;
  const std::vector<int>& list = vt.triangles;
  std::vector<std::uint8_t> bad_vertex(static_cast<std::size_t>(nv), 0);
  std::vector<double> angle_sum(static_cast<std::size_t>(nv), 0.0);
#pragma omp parallel for schedule(dynamic, 2048)
  for (int v = 0; v < nv; ++v) {
    double sum = 0.0;
    bool all_ok = off[v] < off[v + 1];
    for (int i = off[v]; i < off[v + 1] && all_ok; ++i) {
      const int t = list[i];
      if (!ok[t]) {
        all_ok = false;
        break;
      }
      const Tri& tr = tris[t];
      const int k = tr[0] == v ? 0 : tr[1] == v ? 1 : 2;
      const Vec2 e1 = xy[tr[(k + 1) % 3]] - xy[v], e2 = xy[tr[(k + 2) % 3]] - xy[v];
      sum += std::atan2(std::fabs(e1.x * e2.y - e1.y * e2.x), e1.x * e2.x + e1.y * e2.y);
    }
    if (!all_ok) continue;
    constexpr double two_pi = 2.0 * std::numbers::pi;
    // A boundary vertex whose fan turns past 2π puts one of its boundary edges into the interior of its last or first
    // triangle, which the boundary-edge test finds exactly; its angle sum near 2π (a spike of zero width) is beyond
    // what a sum of rounded angles can decide, so only interior vertices are judged here.
    bad_vertex[v] = !on_boundary[v] && std::fabs(sum - two_pi) > 1e-6;
    angle_sum[v] = sum;
  }
  for (int v = 0; v < nv; ++v)
    if (bad_vertex[v]) {
      res.bad_vertices.push_back(v);
      res.bad_angle_sums.push_back(angle_sum[v]);
      res.bad_on_boundary.push_back(on_boundary[v]);
    }
}

/// Boundary edges against the interiors of the counter-clockwise triangles they do not belong to: per triangle,
/// whether it is crossed by one or owns one that crosses another, or lies at a bad vertex (`bad_vertices`).
std::vector<std::uint8_t> flag_crossings(std::span<const Vec2> xy, std::span<const Tri> tris,
                                         const std::vector<std::uint8_t>& boundary_half,
                                         const std::vector<std::uint8_t>& ok, const VertexTriangles& vt,
                                         const std::vector<int>& bad_vertices) {
  const int nt = static_cast<int>(tris.size());
  std::vector<std::array<int, 3>> bedges; // a, b, owner triangle
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      if (boundary_half[3 * t + k]) bedges.push_back({tris[t][k], tris[t][(k + 1) % 3], t});
  std::vector<std::uint8_t> flagged(tris.size(), 0);
  for (const int v : bad_vertices)
    for (int i = vt.offsets[v]; i < vt.offsets[v + 1]; ++i)
      flagged[vt.triangles[i]] = 1;
  if (bedges.empty()) return flagged;
  std::vector<Box2> eboxes(bedges.size());
  for (std::size_t e = 0; e < bedges.size(); ++e) {
    const Vec2 a = xy[bedges[e][0]], b = xy[bedges[e][1]];
    eboxes[e] = segment_box(a, b);
  }
  const BoxGrid grid(eboxes, 2.0 * mean_box_extent(eboxes), 4 * bedges.size() + 16);
  std::vector<std::uint8_t> owner_flag(bedges.size(), 0);
#pragma omp parallel for schedule(dynamic, 1024)
  for (int t = 0; t < nt; ++t) {
    if (!ok[t]) continue;
    const Tri& tr = tris[t];
    const auto box = tri_box(xy, tr);
    grid.visit(box, [&](int e) {
      const int a = bedges[e][0], b = bedges[e][1];
      const bool has_a = a == tr[0] || a == tr[1] || a == tr[2];
      const bool has_b = b == tr[0] || b == tr[1] || b == tr[2];
      if ((has_a && has_b) || !boxes_meet(box, eboxes[e])) return;
      if (segment_meets_triangle_interior(xy[a], xy[b], xy[tr[0]], xy[tr[1]], xy[tr[2]])) {
        flagged[t] = 1;
        owner_flag[e] = 1; // a benign race: every writer stores 1
      }
    });
  }
  for (std::size_t e = 0; e < bedges.size(); ++e)
    if (owner_flag[e]) flagged[bedges[e][2]] = 1;
  return flagged;
}

/// The overlapping pairs into res.overlapping (sorted, unique): from the flagged counter-clockwise triangles out
/// through the overlap relation.
void collect_overlaps(std::span<const Vec2> xy, std::span<const Tri> tris, const std::vector<std::uint8_t>& ok,
                      const std::vector<std::uint8_t>& flagged, EmbeddingCheck& res) {
  const int nt = static_cast<int>(tris.size());
  std::vector<Box2> boxes(tris.size());
  for (int t = 0; t < nt; ++t)
    boxes[t] = tri_box(xy, tris[t]);
  const BoxGrid grid(boxes, 2.0 * mean_box_extent(boxes), 4 * tris.size() + 16);
  std::vector<int> queue;
  std::vector<std::uint8_t> queued(tris.size(), 0);
  for (int t = 0; t < nt; ++t)
    if (flagged[t] && ok[t]) queue.push_back(t), queued[t] = 1;
  std::vector<int> cand;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int i = queue[head];
    cand.clear();
    grid.visit(boxes[i], [&](int j) {
      if (j != i && ok[j]) cand.push_back(j);
    });
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    for (const int j : cand) {
      if (!boxes_meet(boxes[i], boxes[j]) || !pair_overlaps(xy, tris, i, j)) continue;
      res.overlapping.push_back({std::min(i, j), std::max(i, j)});
      if (!queued[j]) queued[j] = 1, queue.push_back(j);
    }
  }
  std::sort(res.overlapping.begin(), res.overlapping.end());
  res.overlapping.erase(std::unique(res.overlapping.begin(), res.overlapping.end()), res.overlapping.end());
}

} // namespace

EmbeddingCheck check_embedding(std::span<const Vec2> xy, std::span<const Tri> tris) {
  EmbeddingCheck res;
  const std::vector<std::uint8_t> ok = orientations(xy, tris, res);
  const VertexTriangles vt = vertex_triangles(static_cast<int>(xy.size()), tris);
  const std::vector<std::uint8_t> boundary_half = boundary_half_edges(tris, vt);
  std::vector<std::uint8_t> on_boundary(xy.size(), 0);
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (boundary_half[3 * t + k]) on_boundary[tris[t][k]] = on_boundary[tris[t][(k + 1) % 3]] = 1;
  check_angle_sums(xy, tris, vt, ok, on_boundary, res);
  const std::vector<std::uint8_t> flagged = flag_crossings(xy, tris, boundary_half, ok, vt, res.bad_vertices);
  if (std::find(flagged.begin(), flagged.end(), 1) == flagged.end()) return res;
  collect_overlaps(xy, tris, ok, flagged, res);
  return res;
}

} // namespace bsgen
