#pragma once
// Discrete Mesh Optimization (DMO; Zint & Grosso, "Discrete Mesh Optimization on GPU", IMR 2019) on the CPU.
//
// Each free vertex is moved to the best of NQ×NQ candidates on a box around it (the box shrinks and recentres over
// DEPTH levels) if that beats its current quality under a vertex metric (dmo_metrics.hpp). Independent sets from a
// vertex colouring are updated in parallel with OpenMP, colours in sequence, so the result is bit-identical for any
// thread count. Sweeps repeat only for vertices whose neighbourhood moved noticeably (active set) until nothing moves
// more than `tolerance` × the local edge length.
//
// Speed (docs/performance-notes.md): candidates are evaluated "all into an array, then pick the best", in float by
// default, in kernels compiled for AVX-512 / AVX2 / baseline and chosen at run time (the project builds without
// -march=native).

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

#include <omp.h>

#include "bsgen/core/error.hpp"
#include "bsgen/core/progress.hpp"
#include "bsgen/dmo/dmo_metrics.hpp"
#include "bsgen/dmo/vertex_coloring.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// Ordered one-ring fans of every vertex in CSR form (variable valence, no fixed maximum).
/// fan(v) lists v's neighbours counter-clockwise (for a CCW mesh) so that the fan triangles are (v, f[k], f[k+1]),
/// k = 0 … size−2. Closed (interior) fans repeat their first neighbour at the end (valence+1 entries); open (boundary)
/// fans list valence entries from the boundary neighbour after v to the one before it. Isolated and non-manifold
/// vertices (several fans, branching, duplicate triangles) have an empty fan and the matching kind.
struct OneRings {
  enum Kind : std::uint8_t { Isolated = 0, Closed = 1, Open = 2, NonManifold = 3 };
  std::vector<int> offsets; ///< n_vertices+1 entries into ring
  std::vector<int> ring;
  std::vector<std::uint8_t> kind; ///< per vertex

  int n_vertices() const { return static_cast<int>(kind.size()); }
  std::span<const int> fan(int v) const {
    return {ring.data() + offsets[v], static_cast<std::size_t>(offsets[v + 1] - offsets[v])};
  }
};

/// Builds the fans from indexed triangles (orientation as given; inverted triangles of a tangled mesh are fine as long
/// as the list is consistently oriented). Throws InputError (no file) for a vertex index outside [0, n_vertices) or a
/// triangle with a repeated vertex.
OneRings build_one_rings(int n_vertices, std::span<const std::array<int, 3>> triangles);

/// DMO parameters; defaults are the authors' (docs/reference-implementation.md).
struct DmoParams {
  int grid_size = 8;            ///< NQ: NQ×NQ candidates per level, 2 … 16
  int depth = 3;                ///< levels of box refinement per vertex update, ≥ 1
  double initial_scale = 0.5;   ///< s at level 0: the box is current ± s·maxDist (per axis, over the one-ring)
  int max_iterations = 100;     ///< maximum sweeps over the (active) free vertices
  double tolerance = 1e-2;      ///< a move below tolerance × mean spoke length does not re-activate the neighbourhood;
                                ///< a sweep without a larger move ends the optimisation (converged)
  bool float_candidates = true; ///< evaluate candidates in float (positions stay double; an accepted move is re-checked
                                ///< in double, so a vertex's quality never decreases in double precision)
  bool compute_stats = true;    ///< fill the min/mean quality fields of DmoResult (two extra metric passes)
  /// Told (update) after each sweep the fraction sweeps done / max_iterations, outside the parallel region; null:
  /// no reporting. The result does not depend on it.
  Progress* progress = nullptr;
};
// The shrink factor per level is 2/(NQ−1): the next box spans two candidate spacings of the current one.

/// What an optimisation did.
struct DmoResult {
  int iterations = 0;                ///< sweeps performed
  bool converged = false;            ///< stopped because no vertex moved more than the tolerance
  std::int64_t updates = 0;          ///< vertex updates evaluated (all sweeps)
  std::int64_t moves = 0;            ///< accepted moves
  int moved_vertices = 0;            ///< distinct vertices moved at least once
  double last_max_relative_move = 0; ///< largest move / mean spoke length in the last sweep
  std::vector<int> updates_per_sweep;
  // Metric quality over the free vertices (double precision); NaN unless compute_stats.
  double min_quality_before = NAN, mean_quality_before = NAN, min_quality_after = NAN, mean_quality_after = NAN;
};

/// Candidate projection that does nothing (interior vertices). A custom projection is callable as
/// Vec2(int vertex, Vec2 candidate) on absolute positions (e.g. "onto the coastline") and must be thread safe. It may
/// also offer project_batch(int v, Vec2 origin, double scale, T* cx, T* cy, int m), projecting one level's m
/// candidates given in v's local frame in place, with the same results as operator() on each (ContourProjection).
struct IdentityProjection {
  static constexpr bool is_identity = true;
  Vec2 operator()(int, Vec2 x) const { return x; }
};

namespace dmo::detail {

enum class Isa { Generic, Avx2, Avx512 };
/// The widest kernel set this CPU runs.
Isa detect_isa();

template <class P> constexpr bool is_identity_projection() {
  if constexpr (requires { P::is_identity; })
    return P::is_identity;
  else
    return false;
}

/// Per-thread buffers, sized once per parallel region.
struct Workspace {
  std::vector<float> fx, fy, fcx, fcy, fq, fscratch;
  std::vector<double> dx, dy, dcx, dcy, dq, dscratch;
  explicit Workspace(int max_n)
      : fx(max_n), fy(max_n), fcx(kMaxCandidates), fcy(kMaxCandidates), fq(kMaxCandidates),
        fscratch(max_n + 4 * kMaxCandidates), dx(max_n), dy(max_n), dcx(kMaxCandidates), dcy(kMaxCandidates),
        dq(kMaxCandidates), dscratch(max_n + 4 * kMaxCandidates) {}
  template <class T> BSGEN_DMO_INLINE std::array<T*, 6> get() {
    if constexpr (std::is_same_v<T, float>)
      return {fx.data(), fy.data(), fcx.data(), fcy.data(), fq.data(), fscratch.data()};
    else
      return {dx.data(), dy.data(), dcx.data(), dcy.data(), dq.data(), dscratch.data()};
  }
};

template <class T>
BSGEN_DMO_INLINE FanView<T> make_fan(const OneRings& rings, const Vec2* pos, int v, Vec2 origin, double scale,
                                     Workspace& ws) {
  auto b = ws.get<T>();
  const int first = rings.offsets[v];
  FanView<T> f;
  f.n = rings.offsets[v + 1] - first;
  f.ring = rings.ring.data() + first;
  f.closed = rings.kind[v] == OneRings::Closed;
  f.vertex = v;
  f.points = pos;
  f.origin = origin;
  f.scale = scale;
  f.scratch = b[5];
  const double inv = 1.0 / scale;
  for (int k = 0; k < f.n; ++k) {
    const Vec2 p = pos[f.ring[k]];
    b[0][k] = T((p.x - origin.x) * inv);
    b[1][k] = T((p.y - origin.y) * inv);
  }
  f.x = b[0];
  f.y = b[1];
  return f;
}

template <class T, class Metric>
BSGEN_DMO_INLINE T evaluate_at(const Metric& metric, const FanView<T>& fan, T lx, T ly, T* q) {
  const T cx[1] = {lx}, cy[1] = {ly};
  metric(fan, cx, cy, 1, q);
  return q[0];
}

/// maxDist of the paper: the largest |Δx| and |Δy| from v to its ring neighbours.
BSGEN_DMO_INLINE std::array<double, 2> ring_extent(const OneRings& rings, const Vec2* pos, int v) {
  const Vec2 o = pos[v];
  double ex = 0, ey = 0;
  for (int k = rings.offsets[v]; k < rings.offsets[v + 1]; ++k) {
    const Vec2 q = pos[rings.ring[k]];
    ex = std::max(ex, std::fabs(q.x - o.x));
    ey = std::max(ey, std::fabs(q.y - o.y));
  }
  return {ex, ey};
}

/// An accepted move must gain this much quality in double precision (all metrics here are O(1)): it keeps "quality
/// never decreases" robust to the rounding of re-evaluating in a frame centred on the new position.
inline constexpr double kMinGain = 1e-12;
/// A float-precision gain above which the double re-check of a move without projection is skipped (optimize_vertex).
inline constexpr double kSureGain = 1e-3;
/// For a metric with a jump (DensityMeanRatio::jump_distance): how clear of it, in float, both ends must be.
inline constexpr double kJumpMargin = 1e-4;

/// Index of the first maximum of q[0 … m) among the entries above −∞ (NaN entries never win); 0 if there is none.
/// One SIMD pass keeps each lane's best value and the index where it first occurred; the lanes are then merged
/// (larger value, then smaller index). The earlier "SIMD max, then scan for its position" spent a fifth of the
/// mean-ratio sweep in the scan's mispredicted branches.
template <class T> BSGEN_DMO_INLINE int first_argmax(const T* __restrict q, int m) {
  constexpr int B = kBlock<T>;
  T best = -std::numeric_limits<T>::infinity();
  int bi = 0;
  int c = 0;
  if (m >= B) {
    using V = typename Simd<T>::type;
    using I = typename Simd<T>::itype;
    V vm = V{} - std::numeric_limits<T>::infinity();
    I vi = {}, idx = {};
    for (int l = 0; l < B; ++l)
      idx[l] = l;
    for (; c + B <= m; c += B) {
      V x;
      __builtin_memcpy(&x, q + c, sizeof(V));
      const auto gt = x > vm;
      vm = gt ? x : vm;
      vi = gt ? idx : vi;
      idx += B;
    }
    for (int l = 0; l < B; ++l) {
      const T v = vm[l];
      const int i = static_cast<int>(vi[l]);
      const bool take = v > best || (v == best && v > -std::numeric_limits<T>::infinity() && i < bi);
      best = take ? v : best;
      bi = take ? i : bi;
    }
  }
  for (; c < m; ++c)
    if (q[c] > best) {
      best = q[c];
      bi = c;
    }
  return bi;
}

struct VertexOutcome {
  Vec2 position;
  double relative_move = 0; ///< |move| / mean spoke length
  double q_before = 0, q_after = 0;
};

/// One DMO update of vertex v (reads only v's ring from pos). True with `out` filled when the vertex should move.
template <class T, class Metric, class Projection>
BSGEN_DMO_INLINE bool optimize_vertex(const OneRings& rings, const Vec2* pos, int v, const Metric& metric,
                                      const Projection& projection, const DmoParams& p, Workspace& ws,
                                      VertexOutcome& out) {
  const int first = rings.offsets[v], n = rings.offsets[v + 1] - first;
  if (n < 2) return false;
  const Vec2 o = pos[v];
  const auto [ex, ey] = ring_extent(rings, pos, v);
  const double scale = std::max(ex, ey);
  if (!(scale > 0) || !std::isfinite(scale)) return false;
  // Box half-extents at s = 1 in the local frame; an axis without extent (collinear ring) borrows the other's.
  const T hx = T(ex > 0 ? ex / scale : 1.0), hy = T(ey > 0 ? ey / scale : 1.0);

  FanView<T> fan = make_fan<T>(rings, pos, v, o, scale, ws);
  prepare_fan(metric, fan);
  auto b = ws.get<T>();
  T* __restrict cx = b[2];
  T* __restrict cy = b[3];
  T* __restrict q = b[4];

  const T q0 = evaluate_at(metric, fan, T(0), T(0), q);
  T best = q0, bx = 0, by = 0;
  const int nq = p.grid_size, m = nq * nq;
  const T unit = T(2.0 / (nq - 1));
  double s = p.initial_scale;
  for (int level = 0; level < p.depth; ++level) {
    const T sx = T(s) * hx, sy = T(s) * hy;
    for (int i = 0; i < nq; ++i) {
      const T y = by + sy * (T(i) * unit - T(1));
      for (int j = 0; j < nq; ++j) {
        cx[i * nq + j] = bx + sx * (T(j) * unit - T(1));
        cy[i * nq + j] = y;
      }
    }
    if constexpr (requires { projection.project_batch(v, o, scale, cx, cy, m); }) {
      projection.project_batch(v, o, scale, cx, cy, m);
    } else if constexpr (!is_identity_projection<Projection>()) {
      for (int c = 0; c < m; ++c) {
        const Vec2 a = projection(v, fan.absolute(double(cx[c]), double(cy[c])));
        cx[c] = T((a.x - o.x) / scale);
        cy[c] = T((a.y - o.y) / scale);
      }
    }
    metric(fan, cx, cy, m, q);
    const int ib = first_argmax(q, m);
    if (q[ib] > best) {
      best = q[ib];
      bx = cx[ib];
      by = cy[ib];
    }
    s *= 2.0 / (nq - 1);
  }
  if (!(best > q0)) return false;

  double lx = bx, ly = by;
  Vec2 target = fan.absolute(lx, ly);
  double qb = q0, qa = best;
  bool skip_check = false;
  if constexpr (!is_identity_projection<Projection>()) {
    // Land exactly on the projection's image rather than on its float rounding.
    target = projection(v, target);
    lx = (target.x - o.x) / scale;
    ly = (target.y - o.y) / scale;
  }
  if constexpr (is_identity_projection<Projection>() && std::is_same_v<T, float>) {
    const bool large =
        std::isfinite(double(q0)) && std::isfinite(double(best)) && double(best) - double(q0) > kSureGain;
    if constexpr (requires { requires Metric::continuous; }) {
      skip_check = large;
    } else if constexpr (requires { metric.jump_distance(fan, T(0), T(0)); }) {
      skip_check = large && metric.jump_distance(fan, T(0), T(0)) > T(kJumpMargin) &&
                   metric.jump_distance(fan, bx, by) > T(kJumpMargin);
    }
  }
  if (skip_check) {
    // A float gain this large is a double gain above kMinGain too for a continuous metric (the float kernels err
    // by about 1e-6 on these O(1) values in the fan's unit frame), so the re-check could only agree: skipped, the
    // same decision. The density metric jumps at q̂ (a float value just above q̂ can be q̂ in double), so for it
    // both ends of the move must also lie clear of the jump.
  } else {
    // Re-check in double (also for T = double: kMinGain applies to every accepted move).
    FanView<double> fd = make_fan<double>(rings, pos, v, o, scale, ws);
    prepare_fan(metric, fd);
    double* qd = ws.get<double>()[4];
    qb = evaluate_at(metric, fd, 0.0, 0.0, qd);
    qa = evaluate_at(metric, fd, lx, ly, qd);
    if (!(qa > qb + kMinGain)) return false;
  }
  double spoke = 0;
  const int k_spokes = fan.spokes();
  for (int k = 0; k < k_spokes; ++k)
    spoke += std::sqrt(double(fan.x[k]) * double(fan.x[k]) + double(fan.y[k]) * double(fan.y[k]));
  spoke /= k_spokes;
  out.position = target;
  out.relative_move = std::sqrt(lx * lx + ly * ly) / spoke;
  out.q_before = qb;
  out.q_after = qa;
  return true;
}

struct alignas(64) ThreadTotals {
  std::int64_t updates = 0, moves = 0;
  double max_relative_move = 0;
};

template <class Metric, class Projection> struct SweepArgs {
  const OneRings* rings;
  Vec2* positions;
  const Metric* metric;
  const Projection* projection;
  const DmoParams* params;
  std::uint8_t* active;
  std::uint8_t* moved;
};

template <class T, class Metric, class Projection>
BSGEN_DMO_INLINE void sweep_range_impl(const SweepArgs<Metric, Projection>& a, const int* list, int count,
                                       Workspace& ws, ThreadTotals& tt) {
  const OneRings& rings = *a.rings;
  for (int i = 0; i < count; ++i) {
    const int v = list[i];
    // The fans of a colour class are scattered over the mesh: fetch the ring of the vertex after next and the
    // neighbours' positions of the next one while this one computes.
    if (i + 2 < count) {
      const int w = list[i + 2];
      __builtin_prefetch(rings.ring.data() + rings.offsets[w]);
      __builtin_prefetch(a.positions + w);
    }
    if (i + 1 < count) {
      const int w = list[i + 1];
      for (int k = rings.offsets[w]; k < rings.offsets[w + 1]; ++k)
        __builtin_prefetch(a.positions + rings.ring[k]);
    }
    ++tt.updates;
    VertexOutcome out;
    if (!optimize_vertex<T>(rings, a.positions, v, *a.metric, *a.projection, *a.params, ws, out)) continue;
    // Safe without locks: no vertex of this colour reads v (a proper colouring has no adjacent pair in one class).
    a.positions[v] = out.position;
    if constexpr (requires { a.metric->vertex_moved(v, out.position); }) a.metric->vertex_moved(v, out.position);
    a.moved[v] = 1;
    ++tt.moves;
    tt.max_relative_move = std::max(tt.max_relative_move, out.relative_move);
    if (out.relative_move > a.params->tolerance) {
      // Neighbours are other colours, possibly flagged by several threads at once: relaxed atomic stores of the same
      // value keep that race-free and the resulting flags deterministic.
      std::atomic_ref<std::uint8_t>(a.active[v]).store(1, std::memory_order_relaxed);
      for (int k = rings.offsets[v]; k < rings.offsets[v + 1]; ++k)
        std::atomic_ref<std::uint8_t>(a.active[rings.ring[k]]).store(1, std::memory_order_relaxed);
    }
  }
}

// The same kernel compiled for three instruction sets; the metric inlines into each (BSGEN_DMO_INLINE).
template <class T, class Metric, class Projection>
[[gnu::target("avx512f,avx512vl,avx512bw,avx512dq")]] void sweep_range_avx512(const SweepArgs<Metric, Projection>& a,
                                                                              const int* list, int count, Workspace& ws,
                                                                              ThreadTotals& tt) {
  sweep_range_impl<T>(a, list, count, ws, tt);
}
template <class T, class Metric, class Projection>
[[gnu::target("avx2")]] void sweep_range_avx2(const SweepArgs<Metric, Projection>& a, const int* list, int count,
                                              Workspace& ws, ThreadTotals& tt) {
  sweep_range_impl<T>(a, list, count, ws, tt);
}
template <class T, class Metric, class Projection>
void sweep_range_generic(const SweepArgs<Metric, Projection>& a, const int* list, int count, Workspace& ws,
                         ThreadTotals& tt) {
  sweep_range_impl<T>(a, list, count, ws, tt);
}

template <class T, class Metric, class Projection>
void sweep_range(Isa isa, const SweepArgs<Metric, Projection>& a, const int* list, int count, Workspace& ws,
                 ThreadTotals& tt) {
  switch (isa) {
  case Isa::Avx512: sweep_range_avx512<T>(a, list, count, ws, tt); break;
  case Isa::Avx2: sweep_range_avx2<T>(a, list, count, ws, tt); break;
  default: sweep_range_generic<T>(a, list, count, ws, tt); break;
  }
}

/// Throws OptionError for parameters outside their documented ranges.
void check_params(const DmoParams& params);

} // namespace dmo::detail

/// Quality of vertex v at its current position under `metric`, in double precision; NaN when v has no fan.
template <class Metric>
double vertex_quality(const OneRings& rings, std::span<const Vec2> positions, int v, const Metric& metric) {
  const int n = rings.offsets[v + 1] - rings.offsets[v];
  if (n < 2) return NAN;
  const auto [ex, ey] = dmo::detail::ring_extent(rings, positions.data(), v);
  const double scale = std::max(ex, ey);
  if (!(scale > 0) || !std::isfinite(scale)) return NAN;
  dmo::detail::Workspace ws(n);
  // The same frame as the acceptance test in optimize_vertex, so "before" values agree bit for bit.
  auto fan = dmo::detail::make_fan<double>(rings, positions.data(), v, positions[v], scale, ws);
  dmo::prepare_fan(metric, fan);
  return dmo::detail::evaluate_at(metric, fan, 0.0, 0.0, ws.get<double>()[4]);
}

/// One DMO update of a single vertex (sequential, baseline ISA; for tests and small jobs). Returns the new position
/// when it improves v's quality (in double precision), else nothing. Throws OptionError for invalid params.
template <class Metric, class Projection = IdentityProjection>
std::optional<Vec2> dmo_step(const OneRings& rings, std::span<const Vec2> positions, int v, const Metric& metric,
                             const DmoParams& params = {}, const Projection& projection = {}) {
  dmo::detail::check_params(params);
  const int n = rings.offsets[v + 1] - rings.offsets[v];
  if (n < 2) return std::nullopt;
  dmo::detail::Workspace ws(n);
  dmo::detail::VertexOutcome out;
  const bool moved =
      params.float_candidates
          ? dmo::detail::optimize_vertex<float>(rings, positions.data(), v, metric, projection, params, ws, out)
          : dmo::detail::optimize_vertex<double>(rings, positions.data(), v, metric, projection, params, ws, out);
  if (!moved) return std::nullopt;
  return out.position;
}

/// A DMO set-up for fixed connectivity and a fixed set of free vertices: fans and colouring are built once and reused
/// by every optimize() call (e.g. a density pass, then a mean-ratio pass). Holds a reference to `rings`, which must
/// outlive the solver.
class DmoSolver {
public:
  /// Colours `free_vertices` (duplicates ignored) greedily in index order. Throws std::invalid_argument for an index
  /// outside the mesh, InputError when a free vertex is non-manifold.
  DmoSolver(const OneRings& rings, std::span<const int> free_vertices);
  /// Uses a caller-supplied colouring (its coloured vertices are the free ones). Throws std::invalid_argument when it
  /// does not fit the mesh or is not proper, InputError when a free vertex is non-manifold.
  DmoSolver(const OneRings& rings, VertexColoring coloring);

  const VertexColoring& coloring() const { return coloring_; }
  const OneRings& rings() const { return *rings_; }

  /// Runs up to params.max_iterations sweeps over the free vertices of `positions` (size n_vertices, updated in
  /// place). Bit-identical results for any OpenMP thread count. Metric and projection must be thread safe (const
  /// calls). Throws OptionError for invalid params, std::invalid_argument for a wrong positions size.
  template <class Metric, class Projection = IdentityProjection>
  DmoResult optimize(std::span<Vec2> positions, const Metric& metric, const DmoParams& params = {},
                    const Projection& projection = {}) const;

private:
  void check_fans();
  template <class Metric>
  void summarize(std::span<const Vec2> positions, const Metric& metric, double& min_q, double& mean_q) const;

  const OneRings* rings_;
  VertexColoring coloring_;
  int max_fan_ = 0;
};

/// Convenience: builds fans and a greedy colouring and optimises once. Same contract as DmoSolver.
template <class Metric, class Projection = IdentityProjection>
DmoResult optimize_mesh(std::vector<Vec2>& positions, std::span<const std::array<int, 3>> triangles,
                       std::span<const int> free_vertices, const Metric& metric, const DmoParams& params = {},
                       const Projection& projection = {}) {
  const OneRings rings = build_one_rings(static_cast<int>(positions.size()), triangles);
  const DmoSolver solver(rings, free_vertices);
  return solver.optimize(std::span<Vec2>(positions), metric, params, projection);
}

// ---- implementation of the templates ----

template <class Metric>
void DmoSolver::summarize(std::span<const Vec2> positions, const Metric& metric, double& min_q, double& mean_q) const {
  const std::vector<int>& verts = coloring_.vertices;
  std::vector<double> q(verts.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < verts.size(); ++i)
    q[i] = vertex_quality(*rings_, positions, verts[i], metric);
  // Serial reduction: the mean does not depend on the thread count.
  double lo = INFINITY, sum = 0;
  std::size_t k = 0;
  for (double x : q)
    if (!std::isnan(x)) {
      lo = std::min(lo, x);
      sum += x;
      ++k;
    }
  min_q = k ? lo : NAN;
  mean_q = k ? sum / double(k) : NAN;
}

template <class Metric, class Projection>
DmoResult DmoSolver::optimize(std::span<Vec2> positions, const Metric& metric, const DmoParams& params,
                             const Projection& projection) const {
  using namespace dmo::detail;
  check_params(params);
  if (static_cast<int>(positions.size()) != rings_->n_vertices())
    throw std::invalid_argument("DMO: positions size does not match the mesh");
  DmoResult st;
  if (params.compute_stats) summarize(positions, metric, st.min_quality_before, st.mean_quality_before);

  const int n = rings_->n_vertices();
  // A metric with sweep hooks (a per-vertex cache, DensityMeanRatio) is told where the run starts and when it ends.
  struct SweepScope {
    const Metric& m;
    ~SweepScope() {
      if constexpr (requires { m.end_sweeps(); }) m.end_sweeps();
    }
  } scope{metric};
  if constexpr (requires { metric.begin_sweeps(positions, coloring_.vertices, rings_->offsets, rings_->ring); })
    metric.begin_sweeps(positions, coloring_.vertices, rings_->offsets, rings_->ring);
  std::vector<std::uint8_t> active(n, 0), moved(n, 0);
  for (int v : coloring_.vertices)
    active[v] = 1;
  const SweepArgs<Metric, Projection> args{rings_,  positions.data(), &metric,     &projection,
                                           &params, active.data(),    moved.data()};
  const Isa isa = detect_isa();
  const int max_threads = omp_get_max_threads();
  // A vertex update with a projection (the contour's nearest point for every candidate) costs about ten of the
  // others: the polish's contour classes of 50–150 vertices are then worth sharing.
  constexpr int kMinChunk = is_identity_projection<Projection>() ? 64 : 16;
  std::vector<ThreadTotals> totals(max_threads);
  std::vector<int> list;
  list.reserve(coloring_.vertices.size());

  for (int it = 0; it < params.max_iterations; ++it) {
    ThreadTotals sweep;
    for (int c = 0; c < coloring_.n_colors(); ++c) {
      list.clear();
      for (int v : coloring_.color_class(c))
        if (active[v]) {
          active[v] = 0;
          list.push_back(v);
        }
      const int count = static_cast<int>(list.size());
      if (count == 0) continue;
      std::fill(totals.begin(), totals.end(), ThreadTotals{});
      // Contiguous chunks handed out as threads become free: on a shared VM one core is often slower, and equal
      // static halves left the other waiting at every colour's barrier. Any assignment gives the same result (the
      // class is an independent set; the totals are integer sums and maxima). Tiny classes run on the calling
      // thread (same result, less overhead). Chunks of 512, or an eighth of a smaller class (down to kMinChunk): the
      // remesher's classes of about 600 vertices made one chunk of 512 and a rest, so one core did nearly all.
      const int kChunk = std::clamp((count + 7) / 8, kMinChunk, 512);
      const int chunks = (count + kChunk - 1) / kChunk;
#pragma omp parallel num_threads(max_threads) if (count >= 4 * kMinChunk)
      {
        const int t = omp_get_thread_num();
        Workspace ws(max_fan_);
#pragma omp for schedule(dynamic, 1) nowait
        for (int ch = 0; ch < chunks; ++ch) {
          const int lo = ch * kChunk, len = std::min(kChunk, count - lo);
          if (params.float_candidates)
            sweep_range<float>(isa, args, list.data() + lo, len, ws, totals[t]);
          else
            sweep_range<double>(isa, args, list.data() + lo, len, ws, totals[t]);
        }
      }
      for (const ThreadTotals& t : totals) {
        sweep.updates += t.updates;
        sweep.moves += t.moves;
        sweep.max_relative_move = std::max(sweep.max_relative_move, t.max_relative_move);
      }
    }
    if (sweep.updates == 0) {
      st.converged = true;
      break;
    }
    ++st.iterations;
    st.updates += sweep.updates;
    st.moves += sweep.moves;
    st.updates_per_sweep.push_back(static_cast<int>(sweep.updates));
    st.last_max_relative_move = sweep.max_relative_move;
    // A sweep without a significant move set no flag, and consumed every earlier one: nothing is left to do.
    if (!(sweep.max_relative_move > params.tolerance)) {
      st.converged = true;
      break;
    }
    if (params.progress) params.progress->update(double(it + 1) / params.max_iterations);
  }
  st.moved_vertices = static_cast<int>(std::count(moved.begin(), moved.end(), std::uint8_t{1}));
  if (params.compute_stats) summarize(positions, metric, st.min_quality_after, st.mean_quality_after);
  return st;
}

} // namespace bsgen
