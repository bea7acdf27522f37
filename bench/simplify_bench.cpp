// Simplification stage timings (fields are built once, outside the timed loop):
//   BM_SimplifyGulf/samples   Gulf of Mexico (14,269 triangles) → 600 faces (N_B = 300), h̄ with 2, 4, 10 samples
//   BM_SimplifyMediterranean  mediterranean.14 (134,059 triangles) → 16,000 faces
// Counters report the stats of the last run (collapses, bridges, islands closed, holes left, min quality).

#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "bsgen/core/error.hpp"
#include "bsgen/fields/size_field.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/simplify/edge_collapse_simplification.hpp"

namespace {

using namespace bsgen;

using Loaded = bench::MeshWithFields;
const Loaded* load(const std::string& name) { return bench::mesh_with_fields(name); }

void run(benchmark::State& state, const Loaded* l, std::size_t faces, int samples, bool bridges = true) {
  if (!l) {
    state.SkipWithError("mesh not found (set BSGEN_MESH_DIR)");
    return;
  }
  SimplifyOptions opt;
  opt.target_faces = faces;
  opt.size_samples = samples;
  opt.virtual_contractions = bridges;
  const HalfedgeMesh base = to_halfedge(l->mesh);
  SimplifyStats stats;
  MeshCheck check;
  double cpu = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    HalfedgeMesh hm = base;
    state.ResumeTiming();
    timespec t0{}, t1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
    stats = simplify_mesh(hm, l->fields.size, opt);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
    cpu = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    state.PauseTiming();
    check = check_mesh(hm, opt.min_mean_ratio);
    state.ResumeTiming();
  }
  // Thread CPU time of the last run: the shared 2-core machine makes wall time noisy.
  state.counters["cpu_s"] = cpu;
  state.counters["faces"] = static_cast<double>(stats.faces);
  state.counters["rebuilds"] = static_cast<double>(stats.index_rebuilds);
  state.counters["collapses"] = static_cast<double>(stats.collapses);
  state.counters["bridges"] = static_cast<double>(stats.virtual_contractions);
  state.counters["closed"] = static_cast<double>(stats.islands_removed);
  state.counters["holes"] = static_cast<double>(check.holes);
  state.counters["minq"] = check.min_quality;
  state.counters["below_q"] = static_cast<double>(check.below_quality);
  state.counters["poor_closures"] = static_cast<double>(stats.poor_closures);
  state.counters["nonmanifold"] = static_cast<double>(check.nonmanifold_vertices);
}

void BM_SimplifyGulf(benchmark::State& state) {
  run(state, load("gulf_of_mexico.14"), 600, static_cast<int>(state.range(0)), state.range(1) != 0);
}
// Args: size-field samples, virtual contractions on/off.
BENCHMARK(BM_SimplifyGulf)->Args({2, 1})->Args({4, 1})->Args({10, 1})->Args({4, 0})->Unit(benchmark::kMillisecond);

void BM_SimplifyMediterranean(benchmark::State& state) { run(state, load("mediterranean.14"), 16000, 4); }
BENCHMARK(BM_SimplifyMediterranean)->Unit(benchmark::kMillisecond)->Iterations(1);

} // namespace
