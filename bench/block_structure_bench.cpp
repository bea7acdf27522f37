// The §3 pipeline end to end (fields, simplify, remesh, quads) with each stage's time as a counter.

#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "bsgen/pipeline/block_structure.hpp"

namespace {

void run(benchmark::State& state, const char* mesh, int blocks) {
  const bsgen::io::LoadedMesh* lm = bsgen::bench::loaded_mesh(mesh);
  if (!lm) {
    state.SkipWithError("shared mesh not found (set BSGEN_MESH_DIR)");
    return;
  }
  bsgen::Options opt;
  opt.blocks = blocks;
  bsgen::BlockStructure bs;
  for (auto _ : state)
    bs = bsgen::build_block_structure(lm->metric, opt);
  for (const auto& t : bs.timings)
    state.counters[t.stage + "_s"] = t.seconds;
  state.counters["quads"] = static_cast<double>(bs.quads.num_quads());
  state.counters["eta_mean"] = bs.quad_smoothing.after.mean_blossom;
  state.counters["nonconvex"] = static_cast<double>(bs.quad_smoothing.after.nonconvex);
}

void BM_BlocksBahamas53(benchmark::State& s) { run(s, "bahamas.14", 53); }
void BM_BlocksGulf300(benchmark::State& s) { run(s, "gulf_of_mexico.14", 300); }
void BM_BlocksWnat1000(benchmark::State& s) { run(s, "wnat_east.14", 1000); }
BENCHMARK(BM_BlocksBahamas53)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BlocksGulf300)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BlocksWnat1000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

} // namespace
