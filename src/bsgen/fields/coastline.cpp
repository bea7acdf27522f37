#include "bsgen/fields/coastline.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <immintrin.h>

#include "bsgen/core/cpu_features.hpp"
#include "bsgen/core/error.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/geometry/point_in_polygon.hpp"
#include "bsgen/geometry/segment_distance.hpp"
#include "bsgen/mesh/topology.hpp"

namespace bsgen {

namespace {

constexpr int kLeafSize = 4;
constexpr int kMaxStack = 128; // the median-split tree has depth ≤ log2(E) + 2
constexpr int kMaxLocal = 64;  // nearest_cluster: gathered segments at most

/// nearest_cluster's gathered segments, structure of arrays padded to whole vectors of 8: d = b − a and |d|² as
/// project_to_segment computes them.
struct LocalSegments {
  alignas(64) double ax[kMaxLocal + 8], ay[kMaxLocal + 8], bx[kMaxLocal + 8], by[kMaxLocal + 8];
  alignas(64) double dx[kMaxLocal + 8], dy[kMaxLocal + 8], len2[kMaxLocal + 8];
  int sid[kMaxLocal + 8];
  int n = 0;
};

// project_to_segment's squared distance for eight segments at once: the same operations in the same order (no FMA
// contraction here; the clamps by compare-and-blend, t ≤ 0 before t ≥ 1), so each lane equals the scalar value bit
// for bit. Then the (distance², id) minimum, as the scalar loop takes it. The per-point matching of a cluster was
// most of nearest_cluster's time, a tenth of the boundary DMO sweeps'.
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
[[gnu::target("avx512f,avx512dq")]] int nearest_local_avx512(const LocalSegments& s, Vec2 p) {
  const __m512d px = _mm512_set1_pd(p.x), py = _mm512_set1_pd(p.y);
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const __m512d inf = _mm512_set1_pd(std::numeric_limits<double>::infinity());
  alignas(64) double d2s[kMaxLocal + 8];
  __m512d best = inf;
  for (int j = 0; j < s.n; j += 8) {
    const __mmask8 live = static_cast<__mmask8>(s.n - j >= 8 ? 0xFFu : (1u << (s.n - j)) - 1u);
    const __m512d ax = _mm512_load_pd(s.ax + j), ay = _mm512_load_pd(s.ay + j);
    const __m512d dx = _mm512_load_pd(s.dx + j), dy = _mm512_load_pd(s.dy + j);
    const __m512d len2 = _mm512_load_pd(s.len2 + j);
    // t_raw = dot(p − a, d) / |d|² where |d|² > 0, else 0.
    const __m512d dot =
        _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(px, ax), dx), _mm512_mul_pd(_mm512_sub_pd(py, ay), dy));
    const __mmask8 positive = _mm512_cmp_pd_mask(len2, zero, _CMP_GT_OQ);
    const __m512d t = _mm512_mask_div_pd(zero, positive, dot, len2);
    const __mmask8 at_a = _mm512_cmp_pd_mask(t, zero, _CMP_LE_OQ);
    const __mmask8 at_b = static_cast<__mmask8>(_mm512_cmp_pd_mask(t, one, _CMP_GE_OQ) & ~at_a);
    __m512d qx = _mm512_add_pd(ax, _mm512_mul_pd(dx, t)), qy = _mm512_add_pd(ay, _mm512_mul_pd(dy, t));
    qx = _mm512_mask_blend_pd(at_b, qx, _mm512_load_pd(s.bx + j));
    qy = _mm512_mask_blend_pd(at_b, qy, _mm512_load_pd(s.by + j));
    qx = _mm512_mask_blend_pd(at_a, qx, ax);
    qy = _mm512_mask_blend_pd(at_a, qy, ay);
    const __m512d rx = _mm512_sub_pd(px, qx), ry = _mm512_sub_pd(py, qy);
    const __m512d d2 = _mm512_mask_blend_pd(live, inf, _mm512_add_pd(_mm512_mul_pd(rx, rx), _mm512_mul_pd(ry, ry)));
    _mm512_store_pd(d2s + j, d2);
    best = _mm512_min_pd(best, d2);
  }
  const double b = _mm512_reduce_min_pd(best);
  int id = INT_MAX;
  for (int j = 0; j < s.n; ++j)
    if (d2s[j] == b && s.sid[j] < id) id = s.sid[j];
  return id;
}
#pragma GCC pop_options

double polygon_area(const std::vector<Vec2>& pts) {
  if (pts.empty()) return 0.0;
  const Vec2 o = pts.front();
  double a2 = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    a2 += cross(pts[i] - o, pts[(i + 1) % pts.size()] - o);
  return 0.5 * a2;
}

/// The record of a loop whose segments start at index `first`, one segment per point of `pts` (in order): their
/// count and the polygon's signed area.
CoastLoop loop_record(int first, const std::vector<Vec2>& pts) {
  CoastLoop loop;
  loop.first = first;
  loop.count = static_cast<int>(pts.size());
  loop.signed_area = polygon_area(pts);
  return loop;
}

// Crossing-number point-in-polygon for the nesting depth of from_loops (p is not on the polygon there).
bool in_polygon(Vec2 p, const std::vector<Vec2>& pts) {
  bool in = false;
  for (std::size_t i = 0, j = pts.size() - 1; i < pts.size(); j = i++) {
    if (crosses_ray_right(p, pts[j], pts[i])) in = !in;
  }
  return in;
}

} // namespace

int CoastGrid::cell_of(Vec2 p) const {
  const double fx = std::floor((p.x - origin.x) / cell.x), fy = std::floor((p.y - origin.y) / cell.y);
  const int i = fx < 0 ? 0 : (fx >= nx ? nx - 1 : static_cast<int>(fx));
  const int j = fy < 0 ? 0 : (fy >= ny ? ny - 1 : static_cast<int>(fy));
  return j * nx + i;
}

bool CoastGrid::covers(Vec2 p) const {
  return nx > 0 && p.x >= origin.x && p.y >= origin.y && p.x <= origin.x + nx * cell.x && p.y <= origin.y + ny * cell.y;
}

Coastline Coastline::from_loops(const std::vector<PolylineLoop>& input) {
  Coastline c;
  std::vector<std::vector<Vec2>> pts(input.size());
  for (std::size_t l = 0; l < input.size(); ++l) {
    const auto& in = input[l];
    if (in.points.size() < 3) throw OptionError("coastline loop " + std::to_string(l) + " has fewer than 3 points");
    if (!in.kinds.empty() && in.kinds.size() != in.points.size())
      throw OptionError("coastline loop " + std::to_string(l) + ": kinds must be empty or one per edge");
    for (Vec2 p : in.points)
      if (!is_finite(p)) throw OptionError("coastline loop " + std::to_string(l) + " has a non-finite point");
    pts[l] = in.points;
  }
  for (std::size_t l = 0; l < input.size(); ++l) {
    // Nesting depth: the domain is inside an even number of loops, so loops at even depth are outer boundaries.
    int depth = 0;
    for (std::size_t m = 0; m < input.size(); ++m)
      if (m != l && in_polygon(pts[l][0], pts[m])) ++depth;
    const bool hole = depth % 2 == 1;
    std::vector<Vec2> p = pts[l];
    std::vector<BoundaryKind> k = input[l].kinds;
    const double area = polygon_area(p);
    if ((area > 0.0) == hole) {
      // Reverse: edge i (p[i] → p[i+1]) becomes the edge p[i+1] → p[i].
      std::reverse(p.begin(), p.end());
      if (!k.empty()) {
        std::reverse(k.begin(), k.end());
        std::rotate(k.begin(), k.begin() + 1, k.end());
      }
    }
    const CoastLoop loop = loop_record(static_cast<int>(c.segments_.size()), p);
    const int li = static_cast<int>(c.loops_.size());
    for (int i = 0; i < loop.count; ++i) {
      CoastSegment s;
      s.a = p[i];
      s.b = p[(i + 1) % loop.count];
      s.kind = k.empty() ? (hole ? BoundaryKind::Island : BoundaryKind::Land) : k[i];
      s.loop = li;
      s.prev = loop.first + (i + loop.count - 1) % loop.count;
      s.next = loop.first + (i + 1) % loop.count;
      c.segments_.push_back(s);
    }
    c.loops_.push_back(loop);
  }
  c.finish();
  return c;
}

Coastline build_coastline(const OceanMesh& mesh) {
  Coastline c;
  const auto edges = boundary_edges(mesh);
  std::size_t i = 0;
  while (i < edges.size()) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].loop == edges[i].loop)
      ++j;
    // Which side is water: the third vertex of each edge's triangle. Majority vote so that a single sliver cannot
    // flip a loop (for a valid mesh all votes agree).
    long vote = 0;
    for (std::size_t e = i; e < j; ++e) {
      const auto& t = mesh.triangles[edges[e].triangle];
      int third = t[0];
      for (int v : t)
        if (v != edges[e].a && v != edges[e].b) third = v;
      const double o = orient2d(mesh.xy[edges[e].a], mesh.xy[edges[e].b], mesh.xy[third]);
      vote += o > 0 ? 1 : (o < 0 ? -1 : 0);
    }
    std::vector<BoundaryEdge> loop_edges(edges.begin() + i, edges.begin() + j);
    if (vote < 0) {
      std::reverse(loop_edges.begin(), loop_edges.end());
      for (auto& e : loop_edges)
        std::swap(e.a, e.b);
    }
    std::vector<Vec2> pts;
    for (const auto& e : loop_edges)
      pts.push_back(mesh.xy[e.a]);
    const CoastLoop loop = loop_record(static_cast<int>(c.segments_.size()), pts); // one point per edge
    const int li = static_cast<int>(c.loops_.size());
    // boundary_edges follows each loop in order; next/prev are still taken from the node ids so that they are right
    // by construction.
    for (int k = 0; k < loop.count; ++k) {
      const auto& e = loop_edges[k];
      CoastSegment s;
      s.a = mesh.xy[e.a];
      s.b = mesh.xy[e.b];
      s.node_a = e.a;
      s.node_b = e.b;
      s.kind = e.segment >= 0 ? e.kind : (loop.is_island() ? BoundaryKind::Island : BoundaryKind::Land);
      s.loop = li;
      c.segments_.push_back(s);
    }
    std::vector<int> from_node;
    for (int k = 0; k < loop.count; ++k) {
      auto& s = c.segments_[loop.first + k];
      const int nk = loop.first + (k + 1) % loop.count, pk = loop.first + (k + loop.count - 1) % loop.count;
      s.next = c.segments_[nk].node_a == s.node_b ? nk : -1;
      s.prev = c.segments_[pk].node_b == s.node_a ? pk : -1;
      if (s.next < 0 || s.prev < 0) throw std::logic_error("build_coastline: boundary loop is not closed in order");
    }
    c.loops_.push_back(loop);
    i = j;
  }
  c.finish();
  return c;
}

void Coastline::finish() {
  bbox_ = BBox{};
  for (const auto& s : segments_) {
    bbox_.add(s.a);
    bbox_.add(s.b);
  }
  tol_ = bbox_.empty() ? 0.0
                       : 1e-13 * std::max({std::fabs(bbox_.lo.x), std::fabs(bbox_.lo.y), std::fabs(bbox_.hi.x),
                                           std::fabs(bbox_.hi.y), bbox_.size().x, bbox_.size().y});
  build_tree();
  build_grid();
}

void Coastline::build_tree() {
  nodes_.clear();
  const int n = static_cast<int>(segments_.size());
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  leaf_a_.clear();
  leaf_b_.clear();
  if (n == 0) return;
  std::vector<Vec2> mid(n);
  for (int s = 0; s < n; ++s)
    mid[s] = midpoint(segments_[s].a, segments_[s].b);
  nodes_.reserve(2 * (n / kLeafSize + 1));
  // Median split on the longer axis of the midpoints' box; depth-first layout (left child = parent + 1). Recursion
  // depth is log2(n).
  auto build = [&](auto&& self, int first, int count) -> int {
    const int id = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Node nd;
    nd.lo = {INFINITY, INFINITY};
    nd.hi = {-INFINITY, -INFINITY};
    BBox mb;
    for (int k = first; k < first + count; ++k) {
      const auto& s = segments_[order_[k]];
      nd.lo = {std::fmin(nd.lo.x, std::fmin(s.a.x, s.b.x)), std::fmin(nd.lo.y, std::fmin(s.a.y, s.b.y))};
      nd.hi = {std::fmax(nd.hi.x, std::fmax(s.a.x, s.b.x)), std::fmax(nd.hi.y, std::fmax(s.a.y, s.b.y))};
      mb.add(mid[order_[k]]);
    }
    if (count <= kLeafSize) {
      nd.first = first;
      nd.count = count;
      nodes_[id] = nd;
      return id;
    }
    const bool split_x = mb.size().x >= mb.size().y;
    const int half = count / 2;
    // Ties on the coordinate are ordered by id so that the tree does not depend on the library's nth_element.
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](int u, int v) {
                       const double cu = split_x ? mid[u].x : mid[u].y, cv = split_x ? mid[v].x : mid[v].y;
                       return cu < cv || (cu == cv && u < v);
                     });
    self(self, first, half);
    nd.first = self(self, first + half, count - half);
    nd.count = 0;
    nodes_[id] = nd;
    return id;
  };
  build(build, 0, n);
  leaf_a_.resize(n);
  leaf_b_.resize(n);
  for (int k = 0; k < n; ++k) {
    leaf_a_[k] = segments_[order_[k]].a;
    leaf_b_[k] = segments_[order_[k]].b;
  }
}

void Coastline::build_grid() {
  grid_ = CoastGrid{};
  const int n = static_cast<int>(segments_.size());
  if (n == 0) return;
  // About 4 cells per segment: most non-empty cells then hold a handful of segments, and the grid stays O(E).
  const Vec2 ext = bbox_.size();
  const double target = std::clamp(4.0 * n, 64.0, 4.0e6);
  const double span = std::max(ext.x, ext.y);
  double s = (ext.x > 0 && ext.y > 0) ? std::sqrt(ext.x * ext.y / target) : span / target;
  if (!(s > 0)) s = 1.0; // all endpoints equal: any cell size works
  const int inx = std::clamp(static_cast<int>(std::ceil(ext.x / s)), 1, 1 << 14);
  const int iny = std::clamp(static_cast<int>(std::ceil(ext.y / s)), 1, 1 << 14);
  grid_.cell = {ext.x > 0 ? ext.x / inx : s, ext.y > 0 ? ext.y / iny : s};
  grid_.nx = inx + 2; // one empty margin cell on each side: column 0 is outside the domain
  grid_.ny = iny + 2;
  grid_.origin = bbox_.lo - grid_.cell;
  const std::size_t cells = static_cast<std::size_t>(grid_.nx) * grid_.ny;
  // Conservative registration: the segment against the cell box grown by a tiny margin (so rounding in cell_of
  // can never miss a segment touching the cell).
  const double eps = 1e-9 * std::max(grid_.cell.x, grid_.cell.y);
  auto for_cells = [&](int sid, auto&& f) {
    const auto& sg = segments_[sid];
    const Vec2 lo{std::fmin(sg.a.x, sg.b.x) - eps, std::fmin(sg.a.y, sg.b.y) - eps};
    const Vec2 hi{std::fmax(sg.a.x, sg.b.x) + eps, std::fmax(sg.a.y, sg.b.y) + eps};
    const int c0 = grid_.cell_of(lo), c1 = grid_.cell_of(hi);
    const int i0 = c0 % grid_.nx, j0 = c0 / grid_.nx, i1 = c1 % grid_.nx, j1 = c1 / grid_.nx;
    const Vec2 d = sg.b - sg.a;
    const double slack = eps * (std::fabs(d.x) + std::fabs(d.y));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        if (i0 != i1 && j0 != j1) {
          // Separating axis of the segment's line: skip cells whose four corners are strictly on one side.
          const Vec2 clo{grid_.origin.x + i * grid_.cell.x - eps, grid_.origin.y + j * grid_.cell.y - eps};
          const Vec2 chi{grid_.origin.x + (i + 1) * grid_.cell.x + eps, grid_.origin.y + (j + 1) * grid_.cell.y + eps};
          const double o1 = cross(d, clo - sg.a), o2 = cross(d, Vec2{chi.x, clo.y} - sg.a), o3 = cross(d, chi - sg.a),
                       o4 = cross(d, Vec2{clo.x, chi.y} - sg.a);
          if ((o1 > slack && o2 > slack && o3 > slack && o4 > slack) ||
              (o1 < -slack && o2 < -slack && o3 < -slack && o4 < -slack))
            continue;
        }
        f(static_cast<std::size_t>(j) * grid_.nx + i);
      }
  };
  grid_.start.assign(cells + 1, 0);
  for (int sid = 0; sid < n; ++sid)
    for_cells(sid, [&](std::size_t c) { ++grid_.start[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c)
    grid_.start[c + 1] += grid_.start[c];
  grid_.items.resize(grid_.start[cells]);
  std::vector<int> fill(grid_.start.begin(), grid_.start.end() - 1);
  for (int sid = 0; sid < n; ++sid)
    for_cells(sid, [&](std::size_t c) { grid_.items[fill[c]++] = sid; });
  detail::compute_grid_references(segments_, grid_);
}

NearestHit Coastline::nearest(Vec2 p) const { return nearest(p, -1); }

NearestHit Coastline::nearest(Vec2 p, int seed) const {
  NearestHit hit;
  if (segments_.empty()) return hit;
  if (!is_finite(p)) {
    hit.distance = NAN; // no meaningful answer; never index with it
    return hit;
  }
  const double tol = tol_ + 1e-13 * (std::fabs(p.x) + std::fabs(p.y));
  double best2 = INFINITY;
  int best = -1;
  if (seed >= 0 && seed < static_cast<int>(segments_.size())) {
    best2 = segment_distance2(p, segments_[seed].a, segments_[seed].b);
    best = seed;
  }
  // Prune a box only when it is farther than the best distance plus rounding slack, so that a segment whose computed
  // distance ties or beats the best is never skipped: the result is the exact (distance², id) minimum.
  auto limit = [&](double d2) {
    const double d = std::sqrt(d2) + tol;
    return d * d;
  };
  double lim = limit(best2);
  int stack[kMaxStack];
  double stack_d[kMaxStack];
  int sp = 0;
  stack[sp] = 0;
  stack_d[sp++] = box_distance2(p, nodes_[0].lo, nodes_[0].hi);
  while (sp > 0) {
    --sp;
    if (stack_d[sp] > lim) continue;
    const Node& nd = nodes_[stack[sp]];

    if (nd.count > 0) {
      for (int k = nd.first; k < nd.first + nd.count; ++k) {
        const double d2 = segment_distance2(p, leaf_a_[k], leaf_b_[k]);
        const int id = order_[k];
        if (d2 < best2 || (d2 == best2 && id < best)) {
          best2 = d2;
          best = id;
          lim = limit(best2);
        }
      }
      continue;
    }
    const int l = stack[sp] + 1, r = nd.first;
    const double dl = box_distance2(p, nodes_[l].lo, nodes_[l].hi);
    const double dr = box_distance2(p, nodes_[r].lo, nodes_[r].hi);
    // Push the farther child first so the nearer one is searched first.
    const bool left_first = dl <= dr;
    const int far = left_first ? r : l, near = left_first ? l : r;
    const double dfar = left_first ? dr : dl, dnear = left_first ? dl : dr;
    if (dfar <= lim) {
      stack[sp] = far;
      stack_d[sp++] = dfar;
    }
    if (dnear <= lim) {
      stack[sp] = near;
      stack_d[sp++] = dnear;
    }
  }
  const auto& s = segments_[best];
  const SegmentProjection pr = project_to_segment(p, s.a, s.b);
  hit.distance = std::sqrt(pr.distance2);
  hit.point = pr.point;
  hit.segment = best;
  hit.t = pr.t;
  hit.kind = s.kind;
  return hit;
}

std::vector<NearestHit> Coastline::nearest(std::span<const Vec2> points) const {
  std::vector<NearestHit> out(points.size());
  const long n = static_cast<long>(points.size());
#pragma omp parallel
  {
    int seed = -1;
#pragma omp for schedule(dynamic, 256)
    for (long i = 0; i < n; ++i) {
      out[i] = nearest(points[i], seed);
      seed = out[i].segment;
    }
  }
  return out;
}

NearestHit Coastline::classify(Vec2 p) const {
  NearestHit hit = nearest(p);
  if (hit.segment < 0 || (hit.t > 0.0 && hit.t < 1.0)) return hit;
  const auto& s = segments_[hit.segment];
  // The closest point is the vertex v shared by `s` and its neighbour o along the loop.
  const bool at_start = hit.t == 0.0;
  const int other = at_start ? s.prev : s.next;
  if (other < 0 || other == hit.segment) return hit;
  const auto& o = segments_[other];
  const Vec2 v = at_start ? s.a : s.b;
  const Vec2 w = p - v;
  // Unit directions pointing from v into each segment; the larger dot product wins (smaller angle with p − v).
  const Vec2 ds = at_start ? s.b - s.a : s.a - s.b;
  const Vec2 dn = at_start ? o.a - o.b : o.b - o.a;
  const double ls = norm(ds), ln = norm(dn);
  const double ks = ls > 0 ? dot(w, ds) / ls : -INFINITY, kn = ln > 0 ? dot(w, dn) / ln : -INFINITY;
  if (kn > ks || (kn == ks && other < hit.segment)) {
    hit.segment = other;
    hit.t = at_start ? 1.0 : 0.0;
    hit.kind = o.kind;
  }
  return hit;
}

template <class F> void Coastline::visit_near(Vec2 p, double box_limit2, F&& f) const {
  int stack[kMaxStack];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const int id = stack[--sp];
    const Node& nd = nodes_[id];
    if (box_distance2(p, nd.lo, nd.hi) > box_limit2) continue;
    if (nd.count == 0) {
      stack[sp++] = nd.first;
      stack[sp++] = id + 1;
      continue;
    }
    for (int k = nd.first; k < nd.first + nd.count; ++k)
      if (!f(k)) return;
  }
}

void Coastline::nearest_cluster(std::span<const Vec2> points, std::span<NearestHit> out, int seed) const {
  if (points.empty()) return;
  if (segments_.empty()) {
    std::fill(out.begin(), out.end(), NearestHit{});
    return;
  }
  Vec2 lo = points[0], hi = points[0];
  for (const Vec2 p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const Vec2 c = 0.5 * (lo + hi);
  double reach2 = 0.0;
  for (const Vec2 p : points)
    reach2 = std::max(reach2, norm2(p - c));
  // An upper bound of d(c): the seed segment's distance when there is one (a DMO vertex's own segment, next to the
  // cluster: one tree query less per call, and the radius below only grows by the seed's excess over d(c)); else
  // the nearest segment's.
  const bool seeded = seed >= 0 && seed < static_cast<int>(segments_.size());
  const int bound_segment = seeded ? seed : nearest(c, seed).segment;
  const double dc = std::sqrt(segment_distance2(c, segments_[bound_segment].a, segments_[bound_segment].b));
  // Every segment within r of c (closed), in leaf order; the slack covers the rounding of the distances compared.
  const double r = (dc + 2.0 * std::sqrt(reach2)) * (1.0 + 1e-9) + tol_ + 1e-12 * (std::fabs(c.x) + std::fabs(c.y));
  int local[kMaxLocal];
  int n = 0;
  const double lim = r * r;
  visit_near(c, lim, [&](int k) {
    if (segment_distance2(c, leaf_a_[k], leaf_b_[k]) > lim) return true;
    if (n == kMaxLocal) {
      n = kMaxLocal + 1;
      return false;
    }
    local[n++] = k;
    return true;
  });
  static const bool avx512 = cpu_has_avx512();
  LocalSegments soa;
  if (avx512 && n <= kMaxLocal) {
    soa.n = n;
    const int padded = (n + 7) / 8 * 8;
    for (int j = 0; j < padded; ++j) {
      const int k = local[std::min(j, n - 1)]; // the padding repeats the last segment (masked off)
      const Vec2 a = leaf_a_[k], b = leaf_b_[k], d = b - a;
      soa.ax[j] = a.x, soa.ay[j] = a.y, soa.bx[j] = b.x, soa.by[j] = b.y;
      soa.dx[j] = d.x, soa.dy[j] = d.y, soa.len2[j] = norm2(d);
      soa.sid[j] = order_[k];
    }
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2 p = points[i];
    if (n > kMaxLocal) {
      out[i] = nearest(p, bound_segment);
      continue;
    }
    // The same (distance², id) minimum as nearest(), over the gathered segments.
    int best = -1;
    if (avx512) {
      best = nearest_local_avx512(soa, p);
    } else {
      double best2 = INFINITY;
      for (int j = 0; j < n; ++j) {
        const int k = local[j];
        const double d2 = segment_distance2(p, leaf_a_[k], leaf_b_[k]);
        const int sid = order_[k];
        if (d2 < best2 || (d2 == best2 && sid < best)) {
          best2 = d2;
          best = sid;
        }
      }
    }
    const auto& sg = segments_[best];
    const SegmentProjection pr = project_to_segment(p, sg.a, sg.b);
    NearestHit& h = out[i];
    h.distance = std::sqrt(pr.distance2);
    h.point = pr.point;
    h.segment = best;
    h.t = pr.t;
    h.kind = sg.kind;
  }
}

std::vector<NearestHit> Coastline::within(Vec2 p, double r) const {
  std::vector<NearestHit> out;
  if (segments_.empty() || !(r >= 0.0) || !is_finite(p)) return out;
  const double tol = tol_ + 1e-13 * (std::fabs(p.x) + std::fabs(p.y));
  const double lim = (r + tol) * (r + tol), r2 = r * r;
  visit_near(p, lim, [&](int k) {
    const SegmentProjection pr = project_to_segment(p, leaf_a_[k], leaf_b_[k]);
    if (pr.distance2 > r2) return true;
    NearestHit h;
    h.distance = std::sqrt(pr.distance2);
    h.point = pr.point;
    h.segment = order_[k];
    h.t = pr.t;
    h.kind = segments_[h.segment].kind;
    out.push_back(h);
    return true;
  });
  std::sort(out.begin(), out.end(), [](const NearestHit& a, const NearestHit& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.segment < b.segment);
  });
  return out;
}

} // namespace bsgen
