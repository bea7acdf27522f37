#include "bsgen/dmo/dmo.hpp"

#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

namespace bsgen {
namespace {

constexpr std::size_t kMaxCandidatesForTest = dmo::kMaxCandidates;

struct TestMesh {
  std::vector<Vec2> pos;
  std::vector<std::array<int, 3>> tris;
  std::vector<int> interior;
  int n = 0;
  int id(int i, int j) const { return j * n + i; }
};

// Uniform in [−1, 1) from the raw mt19937 stream (the distributions are implementation-defined).
double jitter(std::mt19937& rng) { return 2.0 * (double(rng()) / 4294967296.0) - 1.0; }

// n×n lattice with spacing h, each cell split along the same diagonal; interior vertices jittered by ±amp·h.
TestMesh grid(int n, double h = 1.0, double amp = 0.0, unsigned seed = 1) {
  TestMesh m;
  m.n = n;
  std::mt19937 rng(seed);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      Vec2 p{i * h, j * h};
      const bool inner = i > 0 && j > 0 && i + 1 < n && j + 1 < n;
      if (inner) {
        p.x += amp * h * jitter(rng);
        p.y += amp * h * jitter(rng);
        m.interior.push_back(j * n + i);
      }
      m.pos.push_back(p);
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      m.tris.push_back({a, b, c});
      m.tris.push_back({a, c, d});
    }
  return m;
}

double reference_mean_ratio(Vec2 a, Vec2 b, Vec2 c) {
  return 2.0 * std::sqrt(3.0) * orient2d(a, b, c) / (norm2(b - a) + norm2(c - b) + norm2(a - c));
}

double min_mean_ratio(const std::vector<Vec2>& p, const std::vector<std::array<int, 3>>& t) {
  double q = INFINITY;
  for (const auto& f : t)
    q = std::min(q, reference_mean_ratio(p[f[0]], p[f[1]], p[f[2]]));
  return q;
}

TEST(DmoOneRings, FansAreOrderedClosedInsideOpenOnBoundary) {
  // Square 0..3 with centre 4.
  const std::vector<std::array<int, 3>> t = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  const OneRings r = build_one_rings(5, t);
  EXPECT_EQ(r.kind[4], OneRings::Closed);
  auto f = r.fan(4);
  ASSERT_EQ(f.size(), 5u);
  EXPECT_EQ(f.front(), f.back());
  // Consecutive entries form the CCW fan triangles (4, f[k], f[k+1]).
  for (std::size_t k = 0; k + 1 < f.size(); ++k)
    EXPECT_EQ((f[k + 1] - f[k] + 4) % 4, 1);
  EXPECT_EQ(r.kind[0], OneRings::Open);
  auto f0 = r.fan(0);
  ASSERT_EQ(f0.size(), 3u);
  EXPECT_EQ(f0[0], 1); // boundary neighbour after 0, then the centre, then the one before
  EXPECT_EQ(f0[1], 4);
  EXPECT_EQ(f0[2], 3);
}

TEST(DmoOneRings, NonManifoldAndBadInput) {
  // Bow tie: vertex 0 shared by two triangles with no common edge.
  const std::vector<std::array<int, 3>> bow = {{0, 1, 2}, {0, 3, 4}};
  const OneRings r = build_one_rings(5, bow);
  EXPECT_EQ(r.kind[0], OneRings::NonManifold);
  EXPECT_EQ(r.fan(0).size(), 0u);
  EXPECT_EQ(r.kind[1], OneRings::Open);
  std::vector<Vec2> p(5);
  const std::vector<int> free = {0};
  EXPECT_THROW(DmoSolver(r, free), InputError);
  EXPECT_THROW(build_one_rings(3, std::vector<std::array<int, 3>>{{0, 1, 3}}), InputError);
  EXPECT_THROW(build_one_rings(3, std::vector<std::array<int, 3>>{{0, 1, 1}}), InputError);
  const OneRings iso = build_one_rings(4, std::vector<std::array<int, 3>>{{0, 1, 2}});
  EXPECT_EQ(iso.kind[3], OneRings::Isolated);
}

TEST(DmoOneRings, HighValenceHasNoFixedLimit) {
  // A fan of 40 triangles around vertex 0.
  const int k = 40;
  std::vector<std::array<int, 3>> t;
  for (int i = 0; i < k; ++i)
    t.push_back({0, 1 + i, 1 + (i + 1) % k});
  const OneRings r = build_one_rings(k + 1, t);
  EXPECT_EQ(r.kind[0], OneRings::Closed);
  EXPECT_EQ(r.fan(0).size(), std::size_t(k + 1));
  std::vector<Vec2> p(k + 1);
  for (int i = 0; i < k; ++i)
    p[1 + i] = {std::cos(2 * M_PI * i / k), std::sin(2 * M_PI * i / k)};
  p[0] = {0.3, -0.2};
  const std::vector<int> free = {0};
  const DmoSolver s(r, free);
  const double q0 = vertex_quality(r, p, 0, dmo::MeanRatio{});
  s.optimize(std::span<Vec2>(p), dmo::MeanRatio{});
  EXPECT_GT(vertex_quality(r, p, 0, dmo::MeanRatio{}), q0);
  EXPECT_LT(norm(p[0]), 0.05); // the optimum is the centre
}

TEST(DmoMeanRatio, RaisesMinQualityMonotonicallyOnJitteredGrid) {
  TestMesh m = grid(30, 1.0, 0.4, 7);
  const OneRings rings = build_one_rings(int(m.pos.size()), m.tris);
  const DmoSolver solver(rings, m.interior);
  const double q_start = min_mean_ratio(m.pos, m.tris);
  DmoParams one;
  one.max_iterations = 1;
  double prev = q_start;
  for (int sweep = 0; sweep < 15; ++sweep) {
    const DmoResult st = solver.optimize(std::span<Vec2>(m.pos), dmo::MeanRatio{}, one);
    const double q = min_mean_ratio(m.pos, m.tris);
    // Every accepted move raises the minimum over the moved fan, so the global minimum never drops.
    EXPECT_GE(q, prev) << "sweep " << sweep;
    EXPECT_GE(st.min_quality_after, st.min_quality_before);
    prev = q;
  }
  EXPECT_GT(prev, q_start + 0.2) << "start " << q_start;
  EXPECT_GT(prev, 0.75);
}

TEST(DmoMeanRatio, SingleVertexStepNeverLowersItsQuality) {
  TestMesh m = grid(20, 1.0, 0.45, 3);
  const OneRings rings = build_one_rings(int(m.pos.size()), m.tris);
  int moved = 0;
  for (int v : m.interior) {
    const double before = vertex_quality(rings, m.pos, v, dmo::MeanRatio{});
    const auto np = dmo_step(rings, m.pos, v, dmo::MeanRatio{});
    if (!np) continue;
    ++moved;
    m.pos[v] = *np;
    EXPECT_GT(vertex_quality(rings, m.pos, v, dmo::MeanRatio{}), before) << "vertex " << v;
  }
  EXPECT_GT(moved, int(m.interior.size()) / 2);
}

TEST(DmoMeanRatio, FullRunConvergesAndReportsStats) {
  TestMesh m = grid(30, 1.0, 0.4, 11);
  const std::vector<Vec2> start = m.pos;
  const DmoResult st = optimize_mesh(m.pos, m.tris, m.interior, dmo::MeanRatio{});
  EXPECT_TRUE(st.converged);
  EXPECT_LT(st.iterations, 100);
  EXPECT_GT(st.moves, 0);
  EXPECT_GT(st.moved_vertices, 700);
  EXPECT_GT(st.min_quality_after, st.min_quality_before);
  EXPECT_GT(st.mean_quality_after, st.mean_quality_before);
  EXPECT_LE(st.last_max_relative_move, DmoParams{}.tolerance);
  // The active set shrinks: later sweeps touch fewer vertices than the first.
  ASSERT_GE(st.updates_per_sweep.size(), 2u);
  EXPECT_LT(st.updates_per_sweep.back(), st.updates_per_sweep.front());
  // Fixed vertices stay put.
  for (int j = 0; j < m.n; ++j)
    for (int i = 0; i < m.n; ++i)
      if (i == 0 || j == 0 || i == m.n - 1 || j == m.n - 1) {
        EXPECT_EQ(m.pos[m.id(i, j)], start[m.id(i, j)]);
      }
}

TEST(DmoMeanRatio, EquilateralLatticeDoesNotMove) {
  // Rows shifted by half a spacing: every triangle equilateral.
  const int n = 16;
  TestMesh m;
  m.n = n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m.pos.push_back({i + 0.5 * (j % 2), j * std::sqrt(3.0) / 2});
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      if (j % 2 == 0) {
        m.tris.push_back({a, b, d});
        m.tris.push_back({b, c, d});
      } else {
        m.tris.push_back({a, b, c});
        m.tris.push_back({a, c, d});
      }
    }
  for (int j = 1; j + 1 < n; ++j)
    for (int i = 1; i + 1 < n; ++i)
      m.interior.push_back(j * n + i);
  ASSERT_GT(min_mean_ratio(m.pos, m.tris), 1 - 1e-12);
  const std::vector<Vec2> start = m.pos;
  for (bool use_float : {true, false}) {
    DmoParams p;
    p.float_candidates = use_float;
    const DmoResult st = optimize_mesh(m.pos, m.tris, m.interior, dmo::MeanRatio{}, p);
    EXPECT_EQ(st.moves, 0);
    EXPECT_EQ(st.iterations, 1);
    EXPECT_TRUE(st.converged);
    EXPECT_EQ(m.pos, start);
  }
}

TEST(DmoMeanRatio, UntanglesInvertedVertices) {
  TestMesh m = grid(24, 1.0, 0.2, 5);
  // Throw isolated interior vertices past a neighbour: their fans contain inverted triangles.
  std::vector<int> tangled;
  for (int j = 3; j + 3 < m.n; j += 5)
    for (int i = 3; i + 3 < m.n; i += 5) {
      const int v = m.id(i, j);
      m.pos[v] = m.pos[v] + Vec2{1.4, 0.9};
      tangled.push_back(v);
    }
  const OneRings rings = build_one_rings(int(m.pos.size()), m.tris);
  for (int v : tangled)
    ASSERT_LT(vertex_quality(rings, m.pos, v, dmo::MeanRatio{}), 0);
  ASSERT_LT(min_mean_ratio(m.pos, m.tris), 0);
  const DmoSolver solver(rings, m.interior);
  solver.optimize(std::span<Vec2>(m.pos), dmo::MeanRatio{});
  for (int v : tangled)
    EXPECT_GT(vertex_quality(rings, m.pos, v, dmo::MeanRatio{}), 0.3) << "vertex " << v;
  for (const auto& t : m.tris)
    EXPECT_GT(orient2d(m.pos[t[0]], m.pos[t[1]], m.pos[t[2]]), 0);
  EXPECT_GT(min_mean_ratio(m.pos, m.tris), 0.5);
}

TEST(DmoIso, ScaleInvariant) {
  TestMesh a = grid(20, 1.0, 0.35, 9);
  TestMesh b = a;
  // Metres far from the origin: scale by 1e5 and shift.
  const double s = 1e5;
  const Vec2 shift{3.2e6, -1.7e6};
  for (Vec2& p : b.pos)
    p = p * s + shift;
  DmoParams params;
  params.max_iterations = 10;
  const DmoResult sa = optimize_mesh(a.pos, a.tris, a.interior, dmo::Iso{}, params);
  const DmoResult sb = optimize_mesh(b.pos, b.tris, b.interior, dmo::Iso{}, params);
  EXPECT_GT(sa.moves, 0);
  EXPECT_NEAR(sa.mean_quality_after, sb.mean_quality_after, 1e-3);
  EXPECT_NEAR(sa.min_quality_after, sb.min_quality_after, 1e-3);
  // The Laplace term must act at both scales (the authors' absolute-unit version is ≈ 0.5 in metres).
  EXPECT_GT(sb.mean_quality_after, 1.2);
  double max_dev = 0;
  int differ = 0;
  for (std::size_t i = 0; i < a.pos.size(); ++i) {
    const double d = distance(a.pos[i], (b.pos[i] - shift) / s);
    max_dev = std::max(max_dev, d);
    if (d > 1e-6) ++differ;
  }
  // Rounding may flip a rare discrete choice; nearly all vertices agree to 1e-6 edge lengths.
  EXPECT_LE(differ, int(a.pos.size()) / 50) << "max deviation " << max_dev;
}

struct GradedSize {
  double operator()(Vec2 p) const { return 0.02 + 0.06 * p.x; }
};

// Over edges between interior vertices (the fixed uniform boundary cannot follow h): the coefficient of variation of
// length / h(midpoint), and the correlation of length with h.
struct LengthFit {
  double spread = 0, correlation = 0;
};
LengthFit length_fit(const TestMesh& m, GradedSize h) {
  auto fixed = [&](int v) { return v % m.n == 0 || v / m.n == 0 || v % m.n == m.n - 1 || v / m.n == m.n - 1; };
  std::vector<double> r, l, s;
  for (const auto& t : m.tris)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a > b || fixed(a) || fixed(b)) continue;
      l.push_back(distance(m.pos[a], m.pos[b]));
      s.push_back(h(midpoint(m.pos[a], m.pos[b])));
      r.push_back(l.back() / s.back());
    }
  auto mean = [](const std::vector<double>& x) {
    double sum = 0;
    for (double v : x)
      sum += v;
    return sum / double(x.size());
  };
  const double mr = mean(r), ml = mean(l), ms = mean(s);
  double vr = 0, vl = 0, vs = 0, cls = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    vr += (r[i] - mr) * (r[i] - mr);
    vl += (l[i] - ml) * (l[i] - ml);
    vs += (s[i] - ms) * (s[i] - ms);
    cls += (l[i] - ml) * (s[i] - ms);
  }
  return {std::sqrt(vr / double(r.size())) / mr, cls / std::sqrt(vl * vs)};
}

TEST(DmoDensity, EdgeLengthsFollowTheSizeFunction) {
  TestMesh m = grid(30, 1.0 / 29, 0.0);
  const GradedSize h;
  const LengthFit before = length_fit(m, h);
  const OneRings rings = build_one_rings(int(m.pos.size()), m.tris);
  const DmoSolver solver(rings, m.interior);
  const DmoResult st = solver.optimize(std::span<Vec2>(m.pos), dmo::DensityMeanRatio<GradedSize>{h, 0.3});
  const LengthFit after = length_fit(m, h);
  EXPECT_GT(st.moves, 0);
  // A uniform grid: lengths are uncorrelated with h before; afterwards they follow it (measured: 0.0 -> 0.43,
  // spread 0.42 -> 0.36; the redistribution is diffusive, so 100 sweeps of a 30x30 grid do not reach the optimum).
  EXPECT_LT(std::fabs(before.correlation), 0.05);
  EXPECT_GT(after.correlation, 0.35);
  EXPECT_LT(after.spread, 0.9 * before.spread) << "before " << before.spread << " after " << after.spread;
  // Density never trades validity: the mean-ratio floor q̂ = 0.3 holds.
  EXPECT_GT(min_mean_ratio(m.pos, m.tris), 0.3);
  // The small cells are on the left: interior vertices moved towards x = 0 on average.
  double shift = 0;
  for (int v : m.interior)
    shift += m.pos[v].x - (v % m.n) / 29.0;
  EXPECT_LT(shift, 0);
  // A final mean-ratio sweep keeps (improves) the shapes.
  DmoParams one;
  one.max_iterations = 1;
  const DmoResult st2 = solver.optimize(std::span<Vec2>(m.pos), dmo::MeanRatio{}, one);
  EXPECT_GE(st2.min_quality_after, st2.min_quality_before);
}

// The run's per-vertex size cache (DensityMeanRatio's sweep hooks) only saves samples: hiding the hooks behind a
// wrapper, which makes every fan sample h itself, gives the same positions bit for bit, for a free set small enough
// to fill the cache vertex by vertex and for one large enough to fill it in parallel.
struct HiddenHooks {
  dmo::DensityMeanRatio<GradedSize> inner;
  template <class T> void prepare(const dmo::FanView<T>& fan) const { inner.prepare(fan); }
  template <class T> void operator()(const dmo::FanView<T>& fan, const T* cx, const T* cy, int m, T* q) const {
    inner(fan, cx, cy, m, q);
  }
};

TEST(DmoDensity, SizeCacheIsBitIdenticalToSampling) {
  TestMesh m = grid(40, 1.0 / 39, 0.3, 5);
  const OneRings rings = build_one_rings(int(m.pos.size()), m.tris);
  const std::vector<int> few(m.interior.begin(), m.interior.begin() + 60);
  for (const std::vector<int>* free : std::array<const std::vector<int>*, 2>{&few, &m.interior}) {
    const DmoSolver solver(rings, *free);
    DmoParams p;
    p.max_iterations = 6;
    const dmo::DensityMeanRatio<GradedSize> cached{GradedSize{}, 0.3};
    std::vector<Vec2> a = m.pos, b = m.pos;
    const DmoResult sa = solver.optimize(std::span<Vec2>(a), cached, p);
    const DmoResult sb = solver.optimize(std::span<Vec2>(b), HiddenHooks{{GradedSize{}, 0.3}}, p);
    EXPECT_GT(sa.moves, 0);
    EXPECT_EQ(sa.moves, sb.moves);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec2)), 0);
    EXPECT_FALSE(cached.cached_) << "the cache is off again after the run";
  }
}

// The SIMD kernels (one pass over the ring for the mean ratio and, for density, the relative spoke lengths compared
// squared) against the definitions evaluated candidate by candidate in double: for a closed fan (whose last ring
// entry repeats the first spoke) and an open one, in float and in double.
template <class T> void expect_kernels_match_definition() {
  TestMesh m = grid(5, 0.1, 0.3, 11);
  const OneRings rings = build_one_rings(int(m.pos.size()), m.tris);
  const GradedSize h;
  const dmo::DensityMeanRatio<GradedSize> density{h, 0.3};
  std::mt19937 rng(3);
  for (const int v : {m.id(2, 2), m.id(2, 0)}) {
    const bool closed = rings.kind[v] == OneRings::Closed;
    ASSERT_EQ(closed, v == m.id(2, 2));
    const auto fan_ids = rings.fan(v);
    const Vec2 o = m.pos[v];
    const double scale = 0.1;
    dmo::detail::Workspace ws(int(fan_ids.size()));
    auto fan = dmo::detail::make_fan<T>(rings, m.pos.data(), v, o, scale, ws);
    dmo::prepare_fan(density, fan);
    constexpr int kM = 64;
    std::vector<T> cx(kM), cy(kM), qd(kM), qm(kM);
    for (int c = 0; c < kM; ++c) {
      cx[c] = T(0.4 * jitter(rng));
      cy[c] = T(0.4 * jitter(rng));
    }
    density(fan, cx.data(), cy.data(), kM, qd.data());
    dmo::MeanRatio{}(fan, cx.data(), cy.data(), kM, qm.data());
    const int spokes = closed ? int(fan_ids.size()) - 1 : int(fan_ids.size());
    for (int c = 0; c < kM; ++c) {
      const Vec2 x{o.x + scale * double(cx[c]), o.y + scale * double(cy[c])};
      double mr = INFINITY, rmin = INFINITY, rmax = 0;
      for (std::size_t k = 0; k + 1 < fan_ids.size(); ++k)
        mr = std::min(mr, reference_mean_ratio(x, m.pos[fan_ids[k]], m.pos[fan_ids[k + 1]]));
      for (int k = 0; k < spokes; ++k) {
        const Vec2 w = m.pos[fan_ids[k]];
        const double r = distance(x, w) / (0.5 * (h(o) + h(w)));
        rmin = std::min(rmin, r);
        rmax = std::max(rmax, r);
      }
      const double want = mr <= 0.3 ? mr : 0.3 + 1.0 / (rmax - rmin + 1.0);
      const double tol = std::is_same_v<T, float> ? 2e-5 : 1e-12;
      EXPECT_NEAR(double(qm[c]), mr, tol) << "vertex " << v << " candidate " << c;
      EXPECT_NEAR(double(qd[c]), want, tol) << "vertex " << v << " candidate " << c;
      // The single-candidate path (start positions, tails) gives the same values.
      T one;
      density(fan, &cx[c], &cy[c], 1, &one);
      EXPECT_NEAR(double(one), want, tol);
    }
  }
}

TEST(DmoDensity, SimdKernelsMatchTheDefinition) {
  expect_kernels_match_definition<float>();
  expect_kernels_match_definition<double>();
}

template <class Metric> void expect_thread_independent(const Metric& metric, bool use_float) {
  TestMesh m = grid(64, 1.0, 0.4, 21);
  const OneRings rings = build_one_rings(int(m.pos.size()), m.tris);
  const DmoSolver solver(rings, m.interior);
  DmoParams p;
  p.max_iterations = 8;
  p.float_candidates = use_float;
  std::vector<Vec2> p1 = m.pos, p2 = m.pos;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const DmoResult s1 = solver.optimize(std::span<Vec2>(p1), metric, p);
  omp_set_num_threads(2);
  const DmoResult s2 = solver.optimize(std::span<Vec2>(p2), metric, p);
  omp_set_num_threads(saved);
  EXPECT_GT(s1.moves, 0);
  EXPECT_EQ(std::memcmp(p1.data(), p2.data(), p1.size() * sizeof(Vec2)), 0);
  EXPECT_EQ(s1.moves, s2.moves);
  EXPECT_EQ(s1.updates_per_sweep, s2.updates_per_sweep);
  EXPECT_EQ(s1.mean_quality_after, s2.mean_quality_after);
}

TEST(DmoDeterminism, BitIdenticalForOneAndTwoThreads) {
  expect_thread_independent(dmo::MeanRatio{}, true);
  expect_thread_independent(dmo::MeanRatio{}, false);
  expect_thread_independent(dmo::Iso{}, true);
  struct H {
    double operator()(Vec2 p) const { return 0.5 + 0.03 * p.x; }
  };
  expect_thread_independent(dmo::DensityMeanRatio<H>{H{}, 0.3}, true);
}

TEST(DmoColoring, CallerSuppliedColoringIsUsedAndChecked) {
  TestMesh m = grid(30, 1.0, 0.4, 13);
  const OneRings rings = build_one_rings(int(m.pos.size()), m.tris);
  // The lattice's own 3-colouring: (i + j) mod 3 separates all six neighbours.
  std::vector<int> labels(m.pos.size(), -1);
  for (int v : m.interior)
    labels[v] = (v % m.n + v / m.n) % 3;
  const DmoSolver solver(rings, coloring_from_labels(labels));
  EXPECT_EQ(solver.coloring().n_colors(), 3);
  const DmoResult st = solver.optimize(std::span<Vec2>(m.pos), dmo::MeanRatio{});
  EXPECT_GT(st.min_quality_after, st.min_quality_before + 0.2);
  // (i − j) mod 3 puts the diagonal neighbours (i±1, j±1) in the same class.
  for (int v : m.interior)
    labels[v] = ((v % m.n - v / m.n) % 3 + 3) % 3;
  EXPECT_THROW(DmoSolver(rings, coloring_from_labels(labels)), std::invalid_argument);
  // The greedy colouring of the solver is proper.
  const DmoSolver greedy(rings, m.interior);
  EXPECT_TRUE(is_proper_coloring(greedy.coloring(), rings.offsets, rings.ring));
}

TEST(DmoBoundary, ProjectionKeepsBoundaryVerticesOnTheCurve) {
  TestMesh m = grid(20, 1.0, 0.3, 17);
  // Bottom-row vertices (except corners) are free too, jittered along the line y = 0.
  std::mt19937 rng(4);
  std::vector<int> free = m.interior;
  std::vector<int> bottom;
  for (int i = 1; i + 1 < m.n; ++i) {
    m.pos[m.id(i, 0)].x += 0.35 * jitter(rng);
    bottom.push_back(m.id(i, 0));
    free.push_back(m.id(i, 0));
  }
  const OneRings rings = build_one_rings(int(m.pos.size()), m.tris);
  for (int v : bottom)
    ASSERT_EQ(rings.kind[v], OneRings::Open);
  struct OntoBottom {
    const TestMesh* m;
    Vec2 operator()(int v, Vec2 x) const { return v < m->n ? Vec2{x.x, 0.0} : x; }
  };
  const double q0 = min_mean_ratio(m.pos, m.tris);
  const DmoSolver solver(rings, free);
  const DmoResult st = solver.optimize(std::span<Vec2>(m.pos), dmo::MeanRatio{}, DmoParams{}, OntoBottom{&m});
  EXPECT_GT(min_mean_ratio(m.pos, m.tris), q0);
  int moved_bottom = 0;
  for (int v : bottom) {
    EXPECT_EQ(m.pos[v].y, 0.0);
    moved_bottom += m.pos[v].x != double(v % m.n);
  }
  EXPECT_GT(moved_bottom, 0);
  EXPECT_GT(st.moves, 0);
}

TEST(DmoConstrained, RejectedCandidatesAreNeverTaken) {
  TestMesh m = grid(20, 1.0, 0.4, 19);
  const std::vector<Vec2> start = m.pos;
  // Only moves that do not increase x are admissible.
  auto left_only = [](Vec2 x, Vec2 from) { return x.x <= from.x; };
  const dmo::Constrained metric{dmo::MeanRatio{}, left_only};
  const DmoResult st = optimize_mesh(m.pos, m.tris, m.interior, metric);
  EXPECT_GT(st.moves, 0);
  for (std::size_t v = 0; v < m.pos.size(); ++v)
    EXPECT_LE(m.pos[v].x, start[v].x);
}

// The SIMD argmax against the plain scan: the first maximum among entries above −∞, ties and NaN included, for
// lengths that fill whole SIMD blocks, part of one, or several plus a tail.
template <class T> void check_first_argmax() {
  std::mt19937 rng(3);
  std::vector<T> q(kMaxCandidatesForTest);
  for (int trial = 0; trial < 2000; ++trial) {
    const int m = 1 + static_cast<int>(rng() % q.size());
    for (int c = 0; c < m; ++c) {
      const unsigned r = rng() % 16;
      q[c] = r == 0   ? std::numeric_limits<T>::quiet_NaN()
             : r == 1 ? -std::numeric_limits<T>::infinity()
                      : T(rng() % 8) / T(8); // few distinct values: many ties
    }
    int expect = 0;
    T best = -std::numeric_limits<T>::infinity();
    for (int c = 0; c < m; ++c)
      if (q[c] > best) best = q[c], expect = c;
    ASSERT_EQ(dmo::detail::first_argmax(q.data(), m), expect) << trial << " m=" << m;
  }
}
TEST(DmoArgmax, FirstMaximumAsAPlainScan) {
  check_first_argmax<float>();
  check_first_argmax<double>();
}

TEST(DmoParamsCheck, InvalidParametersThrow) {
  TestMesh m = grid(5);
  DmoParams p;
  p.grid_size = 1;
  EXPECT_THROW(optimize_mesh(m.pos, m.tris, m.interior, dmo::MeanRatio{}, p), OptionError);
  p = {};
  p.depth = 0;
  EXPECT_THROW(optimize_mesh(m.pos, m.tris, m.interior, dmo::MeanRatio{}, p), OptionError);
  p = {};
  p.grid_size = 17;
  EXPECT_THROW(optimize_mesh(m.pos, m.tris, m.interior, dmo::MeanRatio{}, p), OptionError);
  const OneRings rings = build_one_rings(int(m.pos.size()), m.tris);
  const DmoSolver solver(rings, m.interior);
  std::vector<Vec2> wrong(3);
  EXPECT_THROW(solver.optimize(std::span<Vec2>(wrong), dmo::MeanRatio{}), std::invalid_argument);
}

} // namespace
} // namespace bsgen
