// The whole pipeline (`bsgen generate`: §3 and §4) with each stage's time as a counter ("<stage>_s"; the
// adaptation's steps as "adapt.<step>_s"), on the four cases and the paper's Table 1 (Mediterranean; issue 8:
// `./build/bsgen_bench --benchmark_filter=Mediterranean`). In-process: reading and writing are not included (the
// CLI's end-to-end figures are in docs/results.md).

#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "bsgen/pipeline/generate.hpp"

namespace {

void run(benchmark::State& state, const char* mesh, int blocks, int n) {
  const bsgen::io::LoadedMesh* lm = bsgen::bench::loaded_mesh(mesh);
  if (!lm) {
    state.SkipWithError("shared mesh not found (set BSGEN_MESH_DIR)");
    return;
  }
  bsgen::Options opt;
  opt.blocks = blocks;
  opt.refine.n = n;
  bsgen::GeneratedGrid g;
  for (auto _ : state)
    g = bsgen::generate_grid(lm->metric, opt);
  for (const auto& t : g.timings)
    state.counters[t.stage + "_s"] = t.seconds;
  state.counters["active"] = static_cast<double>(g.adapt.mask.active_triangles);
  state.counters["mu"] = g.adapt.mask.masked_fraction;
  state.counters["triangles"] = static_cast<double>(g.grid.num_triangles());
}

void BM_GenerateBahamas53U32(benchmark::State& s) { run(s, "bahamas.14", 53, 5); }
void BM_GenerateGulf300U128(benchmark::State& s) { run(s, "gulf_of_mexico.14", 300, 9); }
void BM_GenerateWnat1000U32(benchmark::State& s) { run(s, "wnat_east.14", 1000, 5); }
void BM_GenerateGalveston120U128(benchmark::State& s) { run(s, "galveston_utm.14", 120, 9); }
BENCHMARK(BM_GenerateBahamas53U32)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GenerateGulf300U128)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_GenerateWnat1000U32)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_GenerateGalveston120U128)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// Table 1 of the paper (Mediterranean with masks): 8000 × 32, 4000 × 128, 2000 × 128.
void BM_GenerateMediterranean(benchmark::State& s) {
  run(s, "mediterranean.14", static_cast<int>(s.range(0)), static_cast<int>(s.range(1)));
}
BENCHMARK(BM_GenerateMediterranean)
    ->Args({8000, 5})
    ->Args({4000, 9})
    ->Args({2000, 9})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

} // namespace