#pragma once
// Vertex quality metrics for Discrete Mesh Optimization (Zint & Grosso, IMR 2019), as small inlineable functors.
//
// A metric rates a free vertex v at a batch of candidate positions given its ordered one-ring fan (higher = better).
// Interface (what the DMO engine calls, once per level with all NQ×NQ candidates, and with one candidate for the
// starting quality):
//
//   template <class T> void operator()(const FanView<T>& fan, const T* cx, const T* cy, int m, T* q) const;
//
// cx, cy are the m candidate positions in the fan's *local frame* (absolute = fan.origin + fan.scale·local); q receives
// m qualities. Working in the local frame (origin at the vertex, unit ≈ ring radius) keeps float evaluation accurate
// for coordinates in metres and makes every purely geometric metric scale invariant by construction.
// Optionally, `template <class T> void prepare(const FanView<T>& fan) const` computes what does not depend on the
// candidate (size samples) into fan.scratch once per fan; the engine calls it through prepare_fan.
//
// Why batches: a loop "for each fan triangle: for each candidate: q[c] = min(q[c], ...)" has a fixed-length,
// branch-free inner loop that the compiler vectorises (16 float lanes with AVX-512); the branchy "evaluate, if better
// keep" form is about ten times slower (docs/performance-notes.md). Metrics are marked always_inline so that they
// compile into the engine's ISA-specific kernels; custom metrics should be too (BSGEN_DMO_INLINE).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>
#include <vector>

#include "bsgen/geometry/vec2.hpp"

#define BSGEN_DMO_INLINE [[gnu::always_inline]] inline

namespace bsgen::dmo {

/// Upper bound on NQ×NQ candidates per level (DmoParams::grid_size ≤ 16).
inline constexpr int kMaxCandidates = 256;

/// One free vertex's ordered one-ring, in a local frame, as the metrics see it.
/// Fan triangles are (v, k, k+1) for k = 0 … n−2, counter-clockwise when the mesh is valid. A closed (interior) fan
/// repeats its first neighbour at entry n−1; an open (boundary) fan lists its `n` distinct neighbours.
template <class T> struct FanView {
  const T* x = nullptr; ///< neighbour coordinates in the local frame, n entries
  const T* y = nullptr;
  int n = 0;
  bool closed = false;
  int vertex = -1;              ///< global index of v
  const int* ring = nullptr;    ///< global neighbour indices, n entries
  const Vec2* points = nullptr; ///< all absolute positions (for metrics that need absolute coordinates)
  Vec2 origin;                  ///< v's current position: local (0, 0)
  double scale = 1.0;           ///< local unit length
  T* scratch = nullptr;         ///< for the metric's own use: at least n + 4·kMaxCandidates entries
  /// The metric's prepare() has filled its part of `scratch` for this fan (see prepare_fan).
  bool prepared = false;

  int triangles() const { return n - 1; }
  /// Number of distinct neighbours.
  int spokes() const { return closed ? n - 1 : n; }
  Vec2 absolute(double lx, double ly) const { return {origin.x + scale * lx, origin.y + scale * ly}; }
};

namespace detail {

/// sqrt without the errno side path: the project builds with the default -fmath-errno, under which GCC refuses to
/// vectorise std::sqrt (and no per-function attribute changes that). Bit-trick seed + Newton steps on 1/√a give full
/// float precision in 3 steps and double precision in 4; exact 0 for a = 0. Precondition: a ≥ 0 and finite.
template <class T> BSGEN_DMO_INLINE T newton_sqrt(T a) {
  if constexpr (std::is_same_v<T, float>) {
    T y = std::bit_cast<float>(std::uint32_t{0x5f3759dfu} - (std::bit_cast<std::uint32_t>(a) >> 1));
    for (int i = 0; i < 3; ++i)
      y = y * (T(1.5) - T(0.5) * a * y * y);
    return a * y;
  } else {
    T y = std::bit_cast<double>(std::uint64_t{0x5fe6eb50c7b537a9ull} - (std::bit_cast<std::uint64_t>(a) >> 1));
    for (int i = 0; i < 4; ++i)
      y = y * (T(1.5) - T(0.5) * a * y * y);
    return a * y;
  }
}

} // namespace detail

namespace detail {

// Explicit SIMD through GCC/Clang vector extensions: one 64-byte vector of candidates (16 floats / 8 doubles) that
// compiles to one zmm register in the AVX-512 kernels, two ymm in the AVX2 ones and four xmm in the baseline ones.
// The auto-vectoriser did not keep per-candidate accumulators in registers across the fan's triangles.
template <class T> struct Simd;
template <> struct Simd<float> {
  typedef float type __attribute__((vector_size(64)));
  typedef std::int32_t itype __attribute__((vector_size(64)));
};
template <> struct Simd<double> {
  typedef double type __attribute__((vector_size(64)));
  typedef std::int64_t itype __attribute__((vector_size(64)));
};

/// newton_sqrt on a whole SIMD vector, in place (same seed and steps, lane by lane identical to the scalar version).
/// By reference: passing or returning a 64-byte vector by value changes the ABI between the ISA variants (-Wpsabi).
template <class T> BSGEN_DMO_INLINE void newton_sqrt_v(typename Simd<T>::type& a) {
  using V = typename Simd<T>::type;
  using I = typename Simd<T>::itype;
  I bits;
  __builtin_memcpy(&bits, &a, sizeof(V));
  if constexpr (std::is_same_v<T, float>)
    bits = std::int32_t{0x5f3759df} - (bits >> 1);
  else
    bits = std::int64_t{0x5fe6eb50c7b537a9} - (bits >> 1);
  V y;
  __builtin_memcpy(&y, &bits, sizeof(V));
  for (int i = 0; i < (std::is_same_v<T, float> ? 3 : 4); ++i)
    y = y * (T(1.5) - T(0.5) * a * y * y);
  a = a * y;
}

} // namespace detail

/// Calls metric.prepare(fan) where the metric has one, and marks the fan prepared. A metric's prepare() computes
/// what depends only on the fan (not on the candidate), e.g. size-field samples, into fan.scratch once per vertex
/// update; the engine evaluates a fan up to five times per update (start, three levels, re-check), and a metric
/// called on an unprepared fan prepares it itself.
template <class Metric, class T> BSGEN_DMO_INLINE void prepare_fan(const Metric& metric, FanView<T>& fan) {
  if constexpr (requires(const FanView<T>& f) { metric.prepare(f); }) {
    metric.prepare(static_cast<const FanView<T>&>(fan));
    fan.prepared = true;
  }
}

/// Candidates per SIMD block.
template <class T> inline constexpr int kBlock = 64 / static_cast<int>(sizeof(T));

namespace detail {

/// The fan's minimum mean ratio for one SIMD block of candidates (the squared spoke length of each triangle's second
/// vertex is carried over as the next one's first). With kDensity, also the density term's relative spoke lengths
/// r_i = |v_i − x|·√w[i] (w: squared weights): their minimum and maximum are returned in rmin/rmax, from the same
/// squared lengths in the same pass over the ring.
template <class T, bool kDensity>
BSGEN_DMO_INLINE void mean_ratio_pass_simd(const FanView<T>& fan, const T* cx, const T* cy, const T* __restrict w,
                                           typename Simd<T>::type& q, typename Simd<T>::type& rmin,
                                           typename Simd<T>::type& rmax) {
  using V = typename Simd<T>::type;
  V px, py;
  __builtin_memcpy(&px, cx, sizeof(V));
  __builtin_memcpy(&py, cy, sizeof(V));
  // The running minimum is kept as a fraction num/den (den > 0) and compared by cross-multiplication: two multiplies
  // instead of a division per triangle and candidate (the division's throughput bounded the sweep).
  V num = px * T(0) + T(1), den = num;
  const T tiny = std::numeric_limits<T>::min();
  V dax = fan.x[0] - px, day = fan.y[0] - py;
  V la = dax * dax + day * day; // |v_0 − x|²
  if constexpr (kDensity) {
    rmin = px * T(0) + std::numeric_limits<T>::max();
    rmax = px * T(0);
    const V r2 = la * w[0];
    rmin = r2 < rmin ? r2 : rmin;
    rmax = r2 > rmax ? r2 : rmax;
  }
  const int spokes = fan.spokes();
  for (int t = 0; t + 1 < fan.n; ++t) {
    const T ax = fan.x[t], ay = fan.y[t], bx = fan.x[t + 1], by = fan.y[t + 1];
    const T lab = (bx - ax) * (bx - ax) + (by - ay) * (by - ay);
    const V dbx = bx - px, dby = by - py;
    const V bxx = dbx * dbx, byy = dby * dby;
    const V a2 = dax * dby - day * dbx;
    V s = la + bxx + byy + lab;
    s = s > tiny ? s : tiny; // only a duplicate ring vertex under the candidate gives 0/0; it yields quality 0
    const auto smaller = a2 * den < num * s;
    num = smaller ? a2 : num;
    den = smaller ? s : den;
    la = bxx + byy;
    if constexpr (kDensity) {
      if (t + 1 < spokes) { // a closed fan's last entry repeats spoke 0
        const V r2 = la * w[t + 1];
        rmin = r2 < rmin ? r2 : rmin;
        rmax = r2 > rmax ? r2 : rmax;
      }
    }
    dax = dbx;
    day = dby;
  }
  if constexpr (kDensity) {
    // √ is monotonic: two square roots per candidate instead of one per spoke.
    newton_sqrt_v<T>(rmin);
    newton_sqrt_v<T>(rmax);
  }
  // a2/s ≤ 1/(2√3) < 1 for every triangle, so the first one always replaces the initial 1/1.
  q = num / den * T(3.4641016151377545870548926830117447); // 2√3 for the doubled area a2
}

template <class T> BSGEN_DMO_INLINE void min_mean_ratio_simd(const FanView<T>& fan, const T* cx, const T* cy, T* q) {
  typename Simd<T>::type qv, unused_min, unused_max;
  mean_ratio_pass_simd<T, false>(fan, cx, cy, nullptr, qv, unused_min, unused_max);
  __builtin_memcpy(q, &qv, sizeof(qv));
}

template <class T> BSGEN_DMO_INLINE T min_mean_ratio_one(const FanView<T>& fan, T px, T py) {
  T acc = std::numeric_limits<T>::max();
  for (int t = 0; t + 1 < fan.n; ++t) {
    const T ax = fan.x[t], ay = fan.y[t], bx = fan.x[t + 1], by = fan.y[t + 1];
    const T lab = (bx - ax) * (bx - ax) + (by - ay) * (by - ay);
    const T dax = ax - px, day = ay - py, dbx = bx - px, dby = by - py;
    const T a2 = dax * dby - day * dbx;
    const T s = std::max(dax * dax + day * day + dbx * dbx + dby * dby + lab, std::numeric_limits<T>::min());
    acc = std::min(acc, a2 / s);
  }
  return acc * T(3.4641016151377545870548926830117447);
}

} // namespace detail

/// q[c] = min over the fan triangles (v at candidate c, k, k+1) of the signed mean ratio 4√3·A/Σl² (Eq. 1 of the
/// paper; 1 for equilateral, ≤ 0 for degenerate or inverted triangles, so untangling is an improvement).
template <class T>
BSGEN_DMO_INLINE void fan_min_mean_ratio(const FanView<T>& fan, const T* __restrict cx, const T* __restrict cy, int m,
                                         T* __restrict q) {
  constexpr int B = kBlock<T>;
  int c = 0;
  for (; c + B <= m; c += B)
    detail::min_mean_ratio_simd(fan, cx + c, cy + c, q + c);
  for (; c < m; ++c)
    q[c] = detail::min_mean_ratio_one(fan, cx[c], cy[c]);
}

/// Minimum mean ratio over the fan (the paper's mean-ratio vertex metric).
struct MeanRatio {
  /// Continuous in the candidate (no branch on a threshold): a large float gain is a double gain (optimize_vertex).
  static constexpr bool continuous = true;
  template <class T>
  BSGEN_DMO_INLINE void operator()(const FanView<T>& fan, const T* cx, const T* cy, int m, T* q) const {
    fan_min_mean_ratio(fan, cx, cy, m, q);
  }
};

/// q_iso (paper §3.2): mean ratio where it is below `threshold` (0.5), else threshold + 1/(|p̄ − x|²/h² + 1) with p̄
/// the centroid of the distinct ring neighbours: a Laplace pull that only acts once the fan is well shaped.
/// Unlike the authors' code (absolute units, so with metres the Laplace term is ≈ 0 everywhere), h is the mean length
/// of the fan's outer (link) edges, which do not depend on x: the metric is scale invariant.
struct Iso {
  double threshold = 0.5;

  template <class T>
  BSGEN_DMO_INLINE void operator()(const FanView<T>& fan, const T* cx, const T* cy, int m, T* q) const {
    fan_min_mean_ratio(fan, cx, cy, m, q);
    const int k = fan.spokes();
    T px = 0, py = 0, h = 0;
    for (int i = 0; i < k; ++i) {
      px += fan.x[i];
      py += fan.y[i];
    }
    for (int i = 0; i + 1 < fan.n; ++i)
      h += detail::newton_sqrt((fan.x[i + 1] - fan.x[i]) * (fan.x[i + 1] - fan.x[i]) +
                               (fan.y[i + 1] - fan.y[i]) * (fan.y[i + 1] - fan.y[i]));
    px /= T(k);
    py /= T(k);
    h /= T(std::max(1, fan.n - 1));
    const T inv_h2 = T(1) / std::max(h * h, std::numeric_limits<T>::min());
    const T thr = T(threshold);
    for (int c = 0; c < m; ++c) {
      const T d2 = ((px - cx[c]) * (px - cx[c]) + (py - cy[c]) * (py - cy[c])) * inv_h2;
      const T lap = thr + T(1) / (d2 + T(1));
      q[c] = q[c] < thr ? q[c] : lap;
    }
  }
};

/// Density quality with a mean-ratio floor (paper §4.1): q = mrm if mrm ≤ q̂, else q̂ + q_d with
/// q_d = 1/(r_max − r_min + 1) over the relative spoke lengths r_k = |x − v_k| / h̄_k. Maximising q_d equalises the
/// relative lengths around v, so edge lengths follow the size function h.
/// h̄_k = (h(v) + h(v_k))/2, the trapezoidal mean of h along the spoke, with h(v) taken at the vertex's CURRENT
/// position for all candidates of one evaluation: the candidates lie within one ring of v, where h changes by a
/// small fraction, and that change scales all r_k alike (it moves r_max − r_min only at second order). This keeps h
/// out of the candidate loop (one sample per spoke and one for v per evaluation), so the loop is pure arithmetic in
/// SIMD registers; sampling h per candidate cost 10× the mean-ratio sweep. (The authors average h at v_k, its two
/// ring neighbours and x; the paper says "+1" where their code has +1e-4 — we follow the paper.)
/// SizeFn: any callable double(Vec2) returning h > 0 at absolute positions (e.g. a ScalarGrid sampler).
template <class SizeFn> struct DensityMeanRatio {
  SizeFn h;
  double q_hat = 0.3;

  /// scratch[k] = 1 / h̄_k² in local units, per spoke k (the size samples do not depend on the candidate; squared, as
  /// the kernel compares squared relative lengths and takes the root of the extremes only).
  template <class T> BSGEN_DMO_INLINE void prepare(const FanView<T>& fan) const {
    // h at ring vertex w, from the run's cache when there is one (see the sweep hooks below).
    const auto h_of = [this, &fan](int w) { return cached_ ? h_at_[w] : h(fan.points[w]); };
    const double h0 = cached_ ? h_at_[fan.vertex] : h(fan.origin);
    for (int i = 0; i < fan.spokes(); ++i) {
      const double w = 2.0 * fan.scale / (h0 + h_of(fan.ring[i]));
      fan.scratch[i] = T(w * w);
    }
  }

  // Sweep hooks (DmoSolver::optimize): during a run h is sampled once per vertex and again when it moves, not twice
  // per update for each of its neighbours (the float search and the double re-check each prepare the fan). The values
  // are h at the same positions, so the run is bit-identical.
  /// Samples h at the current positions of the free vertices and their ring neighbours (CSR one-rings).
  void begin_sweeps(std::span<const Vec2> pos, std::span<const int> free, std::span<const int> offsets,
                    std::span<const int> ring) const {
    h_at_.resize(pos.size());
    const int n = static_cast<int>(pos.size());
    if (4 * free.size() >= pos.size()) {
#pragma omp parallel for schedule(static)
      for (int v = 0; v < n; ++v)
        h_at_[v] = h(pos[v]);
    } else {
      for (const int v : free) {
        h_at_[v] = h(pos[v]);
        for (int k = offsets[v]; k < offsets[v + 1]; ++k)
          h_at_[ring[k]] = h(pos[ring[k]]);
      }
    }
    cached_ = true;
  }
  /// v moved to p (called by the thread that moved it; no other thread reads v's entry in that colour phase).
  void vertex_moved(int v, Vec2 p) const {
    if (cached_) h_at_[v] = h(p);
  }
  void end_sweeps() const { cached_ = false; }

  template <class T>
  BSGEN_DMO_INLINE void operator()(const FanView<T>& fan, const T* __restrict cx, const T* __restrict cy, int m,
                                   T* __restrict q) const {
    const int k = fan.spokes();
    if (!fan.prepared) prepare(fan);
    const T* __restrict w = fan.scratch; // per spoke: 1 / h̄_k² in local units
    const T qh = T(q_hat);
    constexpr int B = kBlock<T>;
    int c = 0;
    for (; c + B <= m; c += B) {
      using V = typename detail::Simd<T>::type;
      V qm, rmin, rmax;
      detail::mean_ratio_pass_simd<T, true>(fan, cx + c, cy + c, w, qm, rmin, rmax);
      const V qd = qh + T(1) / (rmax - rmin + T(1));
      const V out = qm <= qh ? qm : qd;
      __builtin_memcpy(q + c, &out, sizeof(V));
    }
    for (; c < m; ++c) {
      q[c] = detail::min_mean_ratio_one(fan, cx[c], cy[c]);
      T rmin = std::numeric_limits<T>::max(), rmax = T(0);
      for (int i = 0; i < k; ++i) {
        const T dx = fan.x[i] - cx[c], dy = fan.y[i] - cy[c];
        const T r2 = (dx * dx + dy * dy) * w[i];
        rmin = std::min(rmin, r2);
        rmax = std::max(rmax, r2);
      }
      const T qd = qh + T(1) / (detail::newton_sqrt(rmax) - detail::newton_sqrt(rmin) + T(1));
      q[c] = q[c] <= qh ? q[c] : qd;
    }
  }

  /// How far the fan's mean ratio at local (x, y) lies from q̂, where this metric jumps: optimize_vertex skips the
  /// double re-check of a move only when both its ends are clear of the jump.
  template <class T> BSGEN_DMO_INLINE T jump_distance(const FanView<T>& fan, T x, T y) const {
    T qm;
    fan_min_mean_ratio(fan, &x, &y, 1, &qm);
    return std::fabs(qm - T(q_hat));
  }

  // The per-vertex samples of a run in progress (a cache: the metric's value does not depend on it).
  mutable std::vector<double> h_at_{};
  mutable bool cached_ = false;
};

template <class SizeFn> DensityMeanRatio(SizeFn, double) -> DensityMeanRatio<SizeFn>;

/// −∞ wherever `pred` rejects the candidate, else the inner metric. Pred is callable as bool(Vec2 x) or as
/// bool(Vec2 x, Vec2 start) with x the absolute candidate and start the vertex's current position (e.g. "signed
/// distance does not increase"). A vertex whose start violates the predicate has quality −∞ and moves to any admissible
/// candidate that the inner metric ranks best.
template <class Inner, class Pred> struct Constrained {
  Inner inner;
  Pred pred;

  template <class T> BSGEN_DMO_INLINE void prepare(const FanView<T>& fan) const requires requires {
    inner.prepare(fan);
  }
  { inner.prepare(fan); }

  template <class T>
  BSGEN_DMO_INLINE void operator()(const FanView<T>& fan, const T* cx, const T* cy, int m, T* q) const {
    inner(fan, cx, cy, m, q);
    for (int c = 0; c < m; ++c) {
      const Vec2 x = fan.absolute(double(cx[c]), double(cy[c]));
      bool ok;
      if constexpr (std::is_invocable_v<const Pred&, Vec2, Vec2>)
        ok = pred(x, fan.origin);
      else
        ok = pred(x);
      if (!ok) q[c] = -std::numeric_limits<T>::infinity();
    }
  }
};

template <class Inner, class Pred> Constrained(Inner, Pred) -> Constrained<Inner, Pred>;

} // namespace bsgen::dmo
