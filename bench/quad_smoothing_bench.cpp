// Timings of the quad block smoothing (quad/quad_smoothing.hpp): a jittered 45×45 quad grid (2025 quads) and the raw
// Blossom-Quad output of the pipeline on Gulf of Mexico (N_B = 300) and WNAT (N_B = 1000, 2000).
#include <benchmark/benchmark.h>

#include <map>
#include <random>

#include "bench_support.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/quad/quad_smoothing.hpp"

namespace {

using namespace bsgen;

QuadMesh jittered_quad_grid(int n, double jitter, unsigned seed) {
  QuadMesh m;
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-jitter, jitter);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool interior = i > 0 && j > 0 && i < n && j < n;
      m.xy.push_back({i + (interior ? d(rng) : 0.0), j + (interior ? d(rng) : 0.0)});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m.quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  m.depth.assign(m.xy.size(), 10.0);
  m.boundary = unshared_sides(m, quad_adjacency(m));
  return m;
}

void report(benchmark::State& state, const QuadSmoothingResult& r) {
  state.counters["quads"] = static_cast<double>(r.after.count);
  state.counters["nonconvex_before"] = static_cast<double>(r.before.nonconvex);
  state.counters["nonconvex_after"] = static_cast<double>(r.after.nonconvex);
  state.counters["eta_mean_before"] = r.before.mean_blossom;
  state.counters["eta_mean_after"] = r.after.mean_blossom;
  state.counters["sweeps"] = r.sweeps;
  state.counters["resplits"] = r.resplits;
}

void BM_SmoothJitteredGrid(benchmark::State& state) {
  // Jitter 0.3 keeps every quad of the unit grid simple CCW (corners move less than half a cell diagonal apart).
  const QuadMesh raw = jittered_quad_grid(45, 0.3, 5);
  QuadSmoothingResult r;
  for (auto _ : state) {
    QuadMesh m = raw;
    r = smooth_quad_mesh(m);
    benchmark::DoNotOptimize(m.xy.data());
  }
  report(state, r);
}
BENCHMARK(BM_SmoothJitteredGrid)->Unit(benchmark::kMillisecond);

void BM_SmoothPipeline(benchmark::State& state, const char* name) {
  const io::LoadedMesh* lm = bench::loaded_mesh(name);
  if (!lm) {
    state.SkipWithError("shared mesh not found (set BSGEN_MESH_DIR)");
    return;
  }
  static std::map<std::pair<std::string, int>, QuadMesh> cache;
  const int blocks = static_cast<int>(state.range(0));
  auto& raw = cache[{name, blocks}];
  if (raw.quads.empty()) {
    Options o;
    o.blocks = blocks;
    o.quad_smoothing.enabled = false;
    raw = build_block_structure(lm->metric, o).quads;
  }
  QuadSmoothingResult r;
  for (auto _ : state) {
    QuadMesh m = raw;
    r = smooth_quad_mesh(m);
    benchmark::DoNotOptimize(m.xy.data());
  }
  report(state, r);
}
BENCHMARK_CAPTURE(BM_SmoothPipeline, gulf_of_mexico, "gulf_of_mexico.14")->Arg(300)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SmoothPipeline, wnat_east, "wnat_east.14")->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

} // namespace
