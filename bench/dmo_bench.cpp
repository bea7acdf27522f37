// One DMO sweep over a 512×512 vertex lattice (262,144 vertices, every cell split along the same diagonal, interior
// jittered), MeanRatio and DensityMeanRatio, float and double candidates, 1 and 2 threads. The calibration in
// docs/performance-notes.md: ≈ 0.064 s per sweep on 2 threads.

#include <benchmark/benchmark.h>
#include <omp.h>

#include <random>

#include "bsgen/dmo/dmo.hpp"

namespace {

using namespace bsgen;

struct Lattice {
  std::vector<Vec2> pos;
  std::vector<std::array<int, 3>> tris;
  std::vector<int> interior;
};

const Lattice& lattice() {
  static const Lattice l = [] {
    const int n = 512;
    Lattice m;
    std::mt19937 rng(42);
    auto jitter = [&] { return 0.6 * (double(rng()) / 4294967296.0 - 0.5); };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const bool inner = i > 0 && j > 0 && i + 1 < n && j + 1 < n;
        m.pos.push_back({i + (inner ? jitter() : 0.0), j + (inner ? jitter() : 0.0)});
        if (inner) m.interior.push_back(j * n + i);
      }
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i) {
        const int a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
        m.tris.push_back({a, b, c});
        m.tris.push_back({a, c, d});
      }
    return m;
  }();
  return l;
}

struct Size {
  double operator()(Vec2 p) const { return 0.5 + p.x / 512.0; }
};

template <class Metric> void run_sweep(benchmark::State& state, const Metric& metric) {
  const Lattice& m = lattice();
  static const OneRings rings = build_one_rings(static_cast<int>(m.pos.size()), m.tris);
  const DmoSolver solver(rings, m.interior);
  DmoParams params;
  params.max_iterations = 1;
  params.compute_stats = false;
  params.float_candidates = state.range(1) != 0;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  std::vector<Vec2> pos;
  std::int64_t moves = 0;
  for (auto _ : state) {
    state.PauseTiming();
    pos = m.pos;
    state.ResumeTiming();
    moves = solver.optimize(std::span<Vec2>(pos), metric, params).moves;
    benchmark::DoNotOptimize(pos.data());
  }
  omp_set_num_threads(saved);
  state.counters["vertices"] = static_cast<double>(m.interior.size());
  state.counters["moves"] = static_cast<double>(moves);
  state.counters["us_per_vertex"] =
      benchmark::Counter(static_cast<double>(m.interior.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["colours"] = solver.coloring().n_colors();
}

void BM_DmoSweepMeanRatio(benchmark::State& state) { run_sweep(state, dmo::MeanRatio{}); }
void BM_DmoSweepDensity(benchmark::State& state) { run_sweep(state, dmo::DensityMeanRatio<Size>{Size{}, 0.3}); }

// Args: threads, float candidates (1) or double (0).
BENCHMARK(BM_DmoSweepMeanRatio)
    ->ArgsProduct({{1, 2}, {1, 0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);
BENCHMARK(BM_DmoSweepDensity)
    ->ArgsProduct({{1, 2}, {1, 0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

void BM_DmoBuildOneRingsAndColouring(benchmark::State& state) {
  const Lattice& m = lattice();
  for (auto _ : state) {
    const OneRings rings = build_one_rings(static_cast<int>(m.pos.size()), m.tris);
    const DmoSolver solver(rings, m.interior);
    benchmark::DoNotOptimize(solver.coloring().vertices.data());
  }
}
BENCHMARK(BM_DmoBuildOneRingsAndColouring)->Unit(benchmark::kMillisecond);

} // namespace
