#include "bsgen/quad/quad_smoothing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>
#include <immintrin.h>

#include "bsgen/core/cpu_features.hpp"
#include "bsgen/core/error.hpp"
#include "bsgen/geometry/segment_intersection.hpp"

namespace bsgen {

void QuadSmoothingOptions::validate() const {
  if (grid_size < 3 || grid_size > 16)
    throw OptionError(fmt::format("quad smoothing: grid_size must be in 3 … 16 (got {})", grid_size));
  if (depth < 1) throw OptionError(fmt::format("quad smoothing: depth must be at least 1 (got {})", depth));
  if (!(initial_scale > 0) || !std::isfinite(initial_scale))
    throw OptionError(fmt::format("quad smoothing: initial_scale must be positive (got {})", initial_scale));
  if (max_sweeps < 1)
    throw OptionError(fmt::format("quad smoothing: max_sweeps must be at least 1 (got {})", max_sweeps));
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    throw OptionError(fmt::format("quad smoothing: tolerance must be non-negative (got {})", tolerance));
  if (resplit_rounds < 0)
    throw OptionError(fmt::format("quad smoothing: resplit_rounds must be non-negative (got {})", resplit_rounds));
}

namespace {

constexpr double kGain = 1e-12; // a strict improvement must beat rounding noise (all values are O(1))

double corner_value(Vec2 prev, Vec2 p, Vec2 next, QuadCornerMetric metric) {
  const Vec2 a = next - p, b = prev - p;
  const double la = norm2(a), lb = norm2(b);
  if (la == 0.0 || lb == 0.0) return -1.0; // degenerate side: as bad as a flat corner can be and worse
  const double cr = cross(a, b);
  double cond = 2.0 * cr / (la + lb);
  if (metric == QuadCornerMetric::Condition) return cond;
  constexpr double half_pi = 0.5 * std::numbers::pi;
  double alpha = std::atan2(cr, dot(a, b));
  if (alpha < 0.0) alpha += 2.0 * std::numbers::pi;
  const double ang = 1.0 - std::fabs(half_pi - alpha) / half_pi;
  if (metric == QuadCornerMetric::Angle) return ang;
  return std::min(cond, ang);
}

std::array<double, 4> corner_values(const std::array<Vec2, 4>& c, QuadCornerMetric metric) {
  std::array<double, 4> v;
  for (int k = 0; k < 4; ++k)
    v[k] = corner_value(c[(k + 3) % 4], c[k], c[(k + 1) % 4], metric);
  return v;
}

/// What a vertex position gives its neighbourhood.
struct Local {
  bool valid = false;
  int nonconvex = 0;
  double min_dep = std::numeric_limits<double>::infinity(); ///< min over corners depending on the vertex
  double sum = 0;                                           ///< sum of the incident quads' qualities
};

/// Better for selection: fewer non-convex, then higher min, then higher sum.
bool better(const Local& a, const Local& b) {
  if (a.nonconvex != b.nonconvex) return a.nonconvex < b.nonconvex;
  if (a.min_dep != b.min_dep) return a.min_dep > b.min_dep;
  return a.sum > b.sum;
}
/// May replace `cur` without breaking the monotonicity guarantees.
bool admissible(const Local& a, const Local& cur) {
  return a.valid && a.nonconvex <= cur.nonconvex && a.min_dep >= cur.min_dep && a.sum >= cur.sum;
}
bool strictly_improves(const Local& a, const Local& cur) {
  return a.nonconvex < cur.nonconvex || a.min_dep > cur.min_dep + kGain || a.sum > cur.sum + kGain;
}

/// One incident quad seen from the moving corner x: (x, next, opp, prev) counter-clockwise.
struct Wedge {
  Vec2 prev, next, opp;
  double opp_value; ///< the corner value at opp, which does not depend on x
  bool opp_convex;
};

// Smoother::evaluate for eight candidates at once under the Condition metric: per lane the same operations in the
// same order (no FMA contraction here; std::min's first-of-equals rule by compare-and-blend), so every Local equals
// the scalar one bit for bit. Lanes whose quad at wedge k is not strictly convex are the bits of nonconvex_mask[k];
// the caller runs the scalar simplicity test on them. The candidates' evaluation was the quad smoothing's whole
// cost, and the stage is sequential.
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
#define BSGEN_AVX512 gnu::target("avx512f,avx512dq"), gnu::always_inline
// corner_value(prev, p, next) for a = next − p, b = prev − p given by components (Condition metric).
[[BSGEN_AVX512]] inline __m512d corner8(__m512d ax, __m512d ay, __m512d bx, __m512d by) {
  const __m512d la = _mm512_add_pd(_mm512_mul_pd(ax, ax), _mm512_mul_pd(ay, ay));
  const __m512d lb = _mm512_add_pd(_mm512_mul_pd(bx, bx), _mm512_mul_pd(by, by));
  const __m512d cr = _mm512_sub_pd(_mm512_mul_pd(ax, by), _mm512_mul_pd(ay, bx));
  const __m512d cond = _mm512_div_pd(_mm512_mul_pd(_mm512_set1_pd(2.0), cr), _mm512_add_pd(la, lb));
  const __m512d zero = _mm512_setzero_pd();
  const __mmask8 degenerate = _mm512_cmp_pd_mask(la, zero, _CMP_EQ_OQ) | _mm512_cmp_pd_mask(lb, zero, _CMP_EQ_OQ);
  return _mm512_mask_blend_pd(degenerate, cond, _mm512_set1_pd(-1.0));
}
// (c < r) ? c : r, std::min_element's rule.
[[BSGEN_AVX512]] inline __m512d keep_less8(__m512d r, __m512d c) {
  return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(c, r, _CMP_LT_OQ), r, c);
}
// orient2d(a, b, c) > 0, with orient2d = cross(b − a, c − a).
[[BSGEN_AVX512]] inline __mmask8 left8(__m512d ax, __m512d ay, __m512d bx, __m512d by, __m512d cx, __m512d cy) {
  const __m512d ux = _mm512_sub_pd(bx, ax), uy = _mm512_sub_pd(by, ay);
  const __m512d vx = _mm512_sub_pd(cx, ax), vy = _mm512_sub_pd(cy, ay);
  return _mm512_cmp_pd_mask(_mm512_sub_pd(_mm512_mul_pd(ux, vy), _mm512_mul_pd(uy, vx)), _mm512_setzero_pd(),
                            _CMP_GT_OQ);
}
#undef BSGEN_AVX512

[[gnu::target("avx512f,avx512dq")]] void condition_batch_avx512(const Wedge* fan, int nw, const double* xs,
                                                                const double* ys, int n, int* nonconvex,
                                                                double* min_dep, double* sum,
                                                                std::uint8_t* nonconvex_mask) {
  const __mmask8 m = static_cast<__mmask8>((1u << n) - 1u);
  const __m512d x = _mm512_maskz_loadu_pd(m, xs), y = _mm512_maskz_loadu_pd(m, ys);
  const __m512d zero = _mm512_setzero_pd();
  __m512d md = _mm512_set1_pd(std::numeric_limits<double>::infinity()), sm = zero;
  __m512i nc = _mm512_setzero_si512();
  const __m512i one = _mm512_set1_epi64(1);
  for (int k = 0; k < nw; ++k) {
    const Wedge& w = fan[k];
    const __m512d prx = _mm512_set1_pd(w.prev.x), pry = _mm512_set1_pd(w.prev.y);
    const __m512d nxx = _mm512_set1_pd(w.next.x), nxy = _mm512_set1_pd(w.next.y);
    const __m512d opx = _mm512_set1_pd(w.opp.x), opy = _mm512_set1_pd(w.opp.y);
    // c_prev = corner_value(opp, prev, x); c_x = corner_value(prev, x, next); c_next = corner_value(x, next, opp).
    const __m512d c_prev = corner8(_mm512_sub_pd(x, prx), _mm512_sub_pd(y, pry), _mm512_set1_pd(w.opp.x - w.prev.x),
                                   _mm512_set1_pd(w.opp.y - w.prev.y));
    const __m512d c_x =
        corner8(_mm512_sub_pd(nxx, x), _mm512_sub_pd(nxy, y), _mm512_sub_pd(prx, x), _mm512_sub_pd(pry, y));
    const __m512d c_next = corner8(_mm512_set1_pd(w.opp.x - w.next.x), _mm512_set1_pd(w.opp.y - w.next.y),
                                   _mm512_sub_pd(x, nxx), _mm512_sub_pd(y, nxy));
    __mmask8 convex = 0;
    if (w.opp_convex)
      convex = left8(opx, opy, prx, pry, x, y) & left8(prx, pry, x, y, nxx, nxy) & left8(x, y, nxx, nxy, opx, opy);
    const __mmask8 bad = static_cast<__mmask8>(~convex & m);
    nonconvex_mask[k] = bad;
    nc = _mm512_mask_add_epi64(nc, bad, nc, one);
    md = keep_less8(keep_less8(keep_less8(md, c_prev), c_x), c_next);
    sm = _mm512_add_pd(sm, keep_less8(keep_less8(keep_less8(c_prev, c_x), c_next), _mm512_set1_pd(w.opp_value)));
  }
  alignas(64) std::int64_t ncs[8];
  _mm512_store_si512(ncs, nc);
  _mm512_mask_storeu_pd(min_dep, m, md);
  _mm512_mask_storeu_pd(sum, m, sm);
  for (int l = 0; l < n; ++l)
    nonconvex[l] = static_cast<int>(ncs[l]);
}
#pragma GCC pop_options

/// Quads around each node: CSR of (quad, corner index).
struct Incidence {
  std::vector<int> offsets;
  std::vector<std::array<int, 2>> items;
};

Incidence build_incidence(const QuadMesh& qm) {
  Incidence inc;
  const std::size_t n = qm.num_nodes();
  inc.offsets.assign(n + 1, 0);
  for (const auto& q : qm.quads)
    for (int v : q)
      ++inc.offsets[v + 1];
  for (std::size_t i = 0; i < n; ++i)
    inc.offsets[i + 1] += inc.offsets[i];
  inc.items.resize(inc.offsets[n]);
  std::vector<int> fill(inc.offsets.begin(), inc.offsets.end() - 1);
  for (std::size_t q = 0; q < qm.quads.size(); ++q)
    for (int k = 0; k < 4; ++k)
      inc.items[fill[qm.quads[q][k]]++] = {static_cast<int>(q), k};
  return inc;
}

class Smoother {
public:
  Smoother(QuadMesh& qm, const QuadSmoothingOptions& o, const std::vector<int>& free)
      : qm_(qm), o_(o), free_(free), inc_(build_incidence(qm)) {}

  Local evaluate(const std::vector<Wedge>& fan, Vec2 x) const {
    Local l;
    l.valid = true;
    for (const Wedge& w : fan) {
      const double c_prev = corner_value(w.opp, w.prev, x, o_.metric);
      const double c_x = corner_value(w.prev, x, w.next, o_.metric);
      const double c_next = corner_value(x, w.next, w.opp, o_.metric);
      // Fast path: four left turns make the quad strictly convex (hence simple CCW).
      const bool convex = w.opp_convex && orient2d(w.opp, w.prev, x) > 0.0 && orient2d(w.prev, x, w.next) > 0.0 &&
                          orient2d(x, w.next, w.opp) > 0.0;
      if (!convex) {
        ++l.nonconvex;
        if (!is_simple_ccw_quad({x, w.next, w.opp, w.prev})) l.valid = false;
      }
      l.min_dep = std::min({l.min_dep, c_prev, c_x, c_next});
      l.sum += std::min({c_prev, c_x, c_next, w.opp_value});
    }
    return l;
  }

  /// One DMO-style update; returns the relative move (0 when v stays).
  double update(int v, std::int64_t& moves) {
    const Vec2 o = qm_.xy[v];
    double ex = 0, ey = 0, spoke = 0;
    int spokes = 0;
    fan_.clear();
    for (int i = inc_.offsets[v]; i < inc_.offsets[v + 1]; ++i) {
      const auto [q, k] = inc_.items[i];
      const auto& f = qm_.quads[q];
      Wedge w{qm_.xy[f[(k + 3) % 4]], qm_.xy[f[(k + 1) % 4]], qm_.xy[f[(k + 2) % 4]], 0.0, false};
      w.opp_value = corner_value(w.next, w.opp, w.prev, o_.metric);
      w.opp_convex = orient2d(w.next, w.opp, w.prev) > 0.0;
      fan_.push_back(w);
      for (const Vec2 p : {w.prev, w.next}) {
        ex = std::max(ex, std::fabs(p.x - o.x));
        ey = std::max(ey, std::fabs(p.y - o.y));
        spoke += distance(p, o);
        ++spokes;
      }
    }
    if (spokes == 0 || !(std::max(ex, ey) > 0)) return 0.0;
    if (ex == 0) ex = ey;
    if (ey == 0) ey = ex;
    const Local cur = evaluate(fan_, o);
    Local best = cur;
    Vec2 bx = o;
    const int nq = o_.grid_size;
    const double unit = 2.0 / (nq - 1);
    double s = o_.initial_scale;
    for (int level = 0; level < o_.depth; ++level) {
      const Vec2 centre = bx;
      int c = 0;
      for (int i = 0; i < nq; ++i)
        for (int j = 0; j < nq; ++j, ++c) {
          xs_[c] = centre.x + s * ex * (j * unit - 1.0);
          ys_[c] = centre.y + s * ey * (i * unit - 1.0);
        }
      evaluate_all(c);
      for (int k = 0; k < c; ++k)
        if (admissible(locals_[k], cur) && better(locals_[k], best)) {
          best = locals_[k];
          bx = {xs_[k], ys_[k]};
        }
      s *= unit;
    }
    if (!strictly_improves(best, cur)) return 0.0;
    qm_.xy[v] = bx;
    ++moves;
    return distance(bx, o) / (spoke / spokes);
  }

  /// Sweeps until nothing moves more than the tolerance or max_sweeps.
  /// `active`: per node, 1 for the free vertices to visit first (consumed).
  void run(QuadSmoothingResult& rep, std::vector<char>& moved, std::vector<char>& active) {
    rep.converged = false;
    for (int sweep = 0; sweep < o_.max_sweeps; ++sweep) {
      int visited = 0;
      double max_move = 0;
      for (int v : free_) {
        if (!active[v]) continue;
        active[v] = 0;
        ++visited;
        ++rep.updates;
        const std::int64_t before = rep.moves;
        const double rel = update(v, rep.moves);
        if (rep.moves != before) moved[v] = 1;
        max_move = std::max(max_move, rel);
        if (rel > o_.tolerance)
          for (int i = inc_.offsets[v]; i < inc_.offsets[v + 1]; ++i)
            for (int u : qm_.quads[inc_.items[i][0]])
              if (is_free_(u)) active[u] = 1;
      }
      if (visited == 0) {
        rep.converged = true;
        break;
      }
      ++rep.sweeps;
      if (!(max_move > o_.tolerance)) {
        rep.converged = true;
        break;
      }
    }
  }

  void set_free_flags(const std::vector<char>* flags) { flags_ = flags; }

private:
  bool is_free_(int u) const { return (*flags_)[u] != 0; }

  QuadMesh& qm_;
  const QuadSmoothingOptions& o_;
  const std::vector<int>& free_;
  Incidence inc_;
  const std::vector<char>* flags_ = nullptr;
  // evaluate() for the candidates xs_[k], ys_[k], k < n, into locals_: eight at a time with AVX-512 under the
  // Condition metric (bit-identical), else one by one.
  void evaluate_all(int n) {
    static const bool simd = cpu_has_avx512();
    if (!simd || !o_.vectorised || o_.metric != QuadCornerMetric::Condition) {
      for (int k = 0; k < n; ++k)
        locals_[k] = evaluate(fan_, {xs_[k], ys_[k]});
      return;
    }
    const int nw = static_cast<int>(fan_.size());
    mask_.resize(fan_.size());
    for (int k0 = 0; k0 < n; k0 += 8) {
      const int m = std::min(8, n - k0);
      int nonconvex[8];
      double min_dep[8], sum[8];
      condition_batch_avx512(fan_.data(), nw, xs_ + k0, ys_ + k0, m, nonconvex, min_dep, sum, mask_.data());
      for (int l = 0; l < m; ++l) {
        Local& out = locals_[k0 + l];
        out.valid = true;
        out.nonconvex = nonconvex[l];
        out.min_dep = min_dep[l];
        out.sum = sum[l];
        if (nonconvex[l] == 0) continue;
        const Vec2 x{xs_[k0 + l], ys_[k0 + l]};
        for (int w = 0; w < nw && out.valid; ++w)
          if (mask_[w] >> l & 1u) out.valid = is_simple_ccw_quad({x, fan_[w].next, fan_[w].opp, fan_[w].prev});
      }
    }
  }

  std::vector<Wedge> fan_; // scratch of update()
  std::vector<std::uint8_t> mask_;
  double xs_[256], ys_[256]; // candidates of one level (grid_size ≤ 16)
  Local locals_[256];
};

std::uint64_t key(int a, int b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); }

/// Segments ab and cd intersect, touching included (a diagonal through another hexagon node is rejected).

/// Segment from polygon corner p (neighbours prev, next, CCW polygon) towards b starts strictly inside the polygon.
bool starts_inside(Vec2 prev, Vec2 p, Vec2 next, Vec2 b) {
  if (orient2d(p, next, prev) > 0.0) return orient2d(p, b, prev) > 0.0 && orient2d(b, p, next) > 0.0;
  return !(orient2d(p, b, next) >= 0.0 && orient2d(b, p, prev) >= 0.0);
}

/// Hexagon re-splits of non-convex quads (see the header). Returns how many were made.
int resplit_nonconvex(QuadMesh& qm, const std::vector<char>& on_boundary, QuadCornerMetric metric,
                      std::vector<char>& touched) {
  std::unordered_map<std::uint64_t, int> owner;
  owner.reserve(qm.quads.size() * 4);
  std::vector<int> valence(qm.num_nodes(), 0);
  for (std::size_t q = 0; q < qm.quads.size(); ++q)
    for (int k = 0; k < 4; ++k) {
      owner[key(qm.quads[q][k], qm.quads[q][(k + 1) % 4])] = static_cast<int>(q);
      ++valence[qm.quads[q][k]];
    }
  auto find = [&](int a, int b) {
    const auto it = owner.find(key(a, b));
    return it == owner.end() ? -1 : it->second;
  };
  struct Pair {
    int nonconvex;
    double min, sum;
  };
  auto score = [&](const std::array<int, 4>& A, const std::array<int, 4>& B) {
    const auto ca = std::array<Vec2, 4>{qm.xy[A[0]], qm.xy[A[1]], qm.xy[A[2]], qm.xy[A[3]]};
    const auto cb = std::array<Vec2, 4>{qm.xy[B[0]], qm.xy[B[1]], qm.xy[B[2]], qm.xy[B[3]]};
    const double qa = quad_metric_quality(ca, metric), qb = quad_metric_quality(cb, metric);
    return Pair{int(!is_convex(ca)) + int(!is_convex(cb)), std::min(qa, qb), qa + qb};
  };
  int count = 0;
  for (int q = 0; q < static_cast<int>(qm.quads.size()); ++q) {
    for (int k = 0; k < 4; ++k) {
      if (is_convex(qm.corners(q))) break;
      const std::array<int, 4> Q = qm.quads[q];
      const int a = Q[k], b = Q[(k + 1) % 4];
      const int r = find(b, a);
      if (r < 0) continue;
      const std::array<int, 4> R = qm.quads[r];
      int m = 0;
      while (!(R[m] == b && R[(m + 1) % 4] == a))
        ++m;
      const std::array<int, 6> H{b, Q[(k + 2) % 4], Q[(k + 3) % 4], a, R[(m + 2) % 4], R[(m + 3) % 4]};
      bool distinct = true;
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < i; ++j)
          distinct = distinct && H[i] != H[j];
      if (!distinct) continue;
      // a and b lose a quad: an interior node must keep three.
      if ((!on_boundary[a] && valence[a] <= 3) || (!on_boundary[b] && valence[b] <= 3)) continue;
      const Pair cur = score(Q, R);
      Pair best = cur;
      int best_i = -1;
      for (int i : {1, 2}) {
        const int d0 = H[i], d1 = H[i + 3];
        if (find(d0, d1) >= 0 || find(d1, d0) >= 0) continue;
        const Vec2 p0 = qm.xy[d0], p1 = qm.xy[d1];
        if (!starts_inside(qm.xy[H[i - 1]], p0, qm.xy[H[i + 1]], p1) ||
            !starts_inside(qm.xy[H[i + 2]], p1, qm.xy[H[(i + 4) % 6]], p0))
          continue;
        if (segments_touch(p0, p1, qm.xy[H[i + 1]], qm.xy[H[i + 2]]) ||
            segments_touch(p0, p1, qm.xy[H[(i + 4) % 6]], qm.xy[H[(i + 5) % 6]]))
          continue;
        const std::array<int, 4> A{H[i], H[i + 1], H[i + 2], H[i + 3]};
        const std::array<int, 4> B{H[i + 3], H[(i + 4) % 6], H[(i + 5) % 6], H[i]};
        const auto ca = std::array<Vec2, 4>{qm.xy[A[0]], qm.xy[A[1]], qm.xy[A[2]], qm.xy[A[3]]};
        const auto cb = std::array<Vec2, 4>{qm.xy[B[0]], qm.xy[B[1]], qm.xy[B[2]], qm.xy[B[3]]};
        if (!is_simple_ccw_quad(ca) || !is_simple_ccw_quad(cb)) continue;
        const Pair s = score(A, B);
        // Convexity first: the pair's non-convex count and minimum never get worse, one of them improves; the sum may
        // drop (the re-split quads are not smoothed yet, the next smoothing round recovers most of it).
        if (s.nonconvex > cur.nonconvex || s.min < cur.min) continue;
        if (!(s.nonconvex < cur.nonconvex || s.min > cur.min + kGain)) continue;
        if (best_i < 0 || s.nonconvex < best.nonconvex || (s.nonconvex == best.nonconvex && s.min > best.min)) {
          best = s;
          best_i = i;
        }
      }
      if (best_i < 0) continue;
      const int i = best_i;
      for (const auto* F : {&Q, &R})
        for (int j = 0; j < 4; ++j)
          owner.erase(key((*F)[j], (*F)[(j + 1) % 4]));
      qm.quads[q] = {H[i], H[i + 1], H[i + 2], H[i + 3]};
      qm.quads[r] = {H[i + 3], H[(i + 4) % 6], H[(i + 5) % 6], H[i]};
      for (int f : {q, r})
        for (int j = 0; j < 4; ++j)
          owner[key(qm.quads[f][j], qm.quads[f][(j + 1) % 4])] = f;
      --valence[a];
      --valence[b];
      ++valence[H[i]];
      ++valence[H[i + 3]];
      for (int h : H)
        touched[h] = 1;
      ++count;
    }
  }
  if (count > 0) {
    // Boundary sides are untouched (only interior diagonals changed) but may now belong to a re-split quad.
    for (QuadBoundaryEdge& e : qm.boundary) {
      e.quad = find(e.a, e.b);
      const auto& f = qm.quads[e.quad];
      e.side = 0;
      while (f[e.side] != e.a)
        ++e.side;
    }
  }
  return count;
}

void metric_summary(const QuadMesh& qm, QuadCornerMetric metric, double& mn, double& mean) {
  mn = std::numeric_limits<double>::infinity();
  double sum = 0;
  for (std::size_t q = 0; q < qm.num_quads(); ++q) {
    const double v = quad_metric_quality(qm.corners(q), metric);
    mn = std::min(mn, v);
    sum += v;
  }
  if (qm.num_quads() == 0)
    mn = mean = std::numeric_limits<double>::quiet_NaN();
  else
    mean = sum / double(qm.num_quads());
}

} // namespace

double quad_metric_quality(const std::array<Vec2, 4>& q, QuadCornerMetric metric) {
  const auto v = corner_values(q, metric);
  return std::min({v[0], v[1], v[2], v[3]});
}

QuadSmoothingResult smooth_quad_mesh(QuadMesh& qm, const QuadSmoothingOptions& options) {
  options.validate();
  if (const std::string problem = check_quad_mesh(qm); !problem.empty())
    throw std::invalid_argument("smooth_quad_mesh: invalid quad mesh: " + problem);
  const auto t0 = std::chrono::steady_clock::now();
  QuadSmoothingResult rep;
  rep.before = quad_quality_stats(qm);
  metric_summary(qm, options.metric, rep.metric_min_before, rep.metric_mean_before);

  std::vector<char> on_boundary(qm.num_nodes(), 0), used(qm.num_nodes(), 0), is_free(qm.num_nodes(), 0);
  for (const QuadBoundaryEdge& e : qm.boundary)
    on_boundary[e.a] = on_boundary[e.b] = 1;
  for (const auto& q : qm.quads)
    for (int v : q)
      used[v] = 1;
  std::vector<int> free;
  for (int v = 0; v < static_cast<int>(qm.num_nodes()); ++v)
    if (used[v] && !on_boundary[v]) {
      free.push_back(v);
      is_free[v] = 1;
    }
  rep.free_vertices = static_cast<int>(free.size());

  std::vector<char> moved(qm.num_nodes(), 0);
  // Round 0 visits every free vertex; later rounds start from the nodes of the re-split hexagons (the active set
  // spreads from there as vertices move).
  std::vector<char> active = is_free;
  for (int round = 0;; ++round) {
    Smoother smoother(qm, options, free);
    smoother.set_free_flags(&is_free);
    smoother.run(rep, moved, active);
    if (!options.resplit || round >= options.resplit_rounds) break;
    std::vector<char> touched(qm.num_nodes(), 0);
    const int n = resplit_nonconvex(qm, on_boundary, options.metric, touched);
    for (std::size_t v = 0; v < qm.num_nodes(); ++v)
      active[v] = touched[v] && is_free[v];
    rep.resplits += n;
    if (n == 0) break;
  }
  rep.moved_vertices = static_cast<int>(std::count(moved.begin(), moved.end(), char{1}));
  rep.after = quad_quality_stats(qm);
  metric_summary(qm, options.metric, rep.metric_min_after, rep.metric_mean_after);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

} // namespace bsgen
