// Remeshing stage timings (fields built once, outside the timed region):
//   BM_RemeshGulf600            Gulf of Mexico (14,269 triangles) simplified to 600 faces, then remeshed to 600
//   BM_SimplifyRemeshGulf600    simplification + remeshing together (the "well under 1 s" figure)
// cpu_s counters are process CPU time of the last run (DMO may use OpenMP threads); the shared 2-core machine makes
// wall time noisy.

#include <ctime>
#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "bsgen/fields/size_field.hpp"
#include "bsgen/remesh/isotropic_remeshing.hpp"
#include "bsgen/simplify/edge_collapse_simplification.hpp"

namespace {

using namespace bsgen;

using Loaded = bench::MeshWithFields;
const Loaded* load(const std::string& name) { return bench::mesh_with_fields(name); }

double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

void report(benchmark::State& state, const RemeshResult& r, double cpu_remesh, double cpu_total) {
  state.counters["cpu_s"] = cpu_total;
  state.counters["remesh_cpu_s"] = cpu_remesh;
  state.counters["faces"] = static_cast<double>(r.faces);
  state.counters["iterations"] = r.iterations;
  state.counters["exact_ops"] = static_cast<double>(r.exact_splits + r.exact_collapses);
  state.counters["minq_before"] = r.min_quality_before;
  state.counters["minq_after"] = r.min_quality_after;
  state.counters["meanq_before"] = r.mean_quality_before;
  state.counters["meanq_after"] = r.mean_quality_after;
  state.counters["band_in_before"] = r.bands_before.inside;
  state.counters["band_in_after"] = r.bands_after.inside;
  state.counters["smooth_s"] = r.smooth_s;
  state.counters["collapse_s"] = r.collapse_s;
}

void BM_RemeshGulf600(benchmark::State& state) {
  const Loaded* l = load("gulf_of_mexico.14");
  if (!l) {
    state.SkipWithError("mesh not found (set BSGEN_MESH_DIR)");
    return;
  }
  SimplifyOptions so;
  so.target_faces = 600;
  const SimplifyResult s = simplify_to_faces(l->mesh, l->fields.size, so);
  RemeshResult r;
  double cpu = 0;
  for (auto _ : state) {
    state.PauseTiming();
    HalfedgeMesh hm = s.mesh;
    state.ResumeTiming();
    const double c0 = cpu_now();
    r = remesh_to_faces(hm, l->fields.size, 600, {});
    cpu = cpu_now() - c0;
  }
  report(state, r, cpu, cpu);
}
BENCHMARK(BM_RemeshGulf600)->Unit(benchmark::kMillisecond);

void BM_SimplifyRemeshGulf600(benchmark::State& state) {
  const Loaded* l = load("gulf_of_mexico.14");
  if (!l) {
    state.SkipWithError("mesh not found (set BSGEN_MESH_DIR)");
    return;
  }
  SimplifyOptions so;
  so.target_faces = 600;
  RemeshResult r;
  double cpu = 0, cpu_remesh = 0;
  for (auto _ : state) {
    const double c0 = cpu_now();
    SimplifyResult s = simplify_to_faces(l->mesh, l->fields.size, so);
    const double c1 = cpu_now();
    r = remesh_to_faces(s.mesh, l->fields.size, 600, {});
    const double c2 = cpu_now();
    cpu = c2 - c0;
    cpu_remesh = c2 - c1;
  }
  report(state, r, cpu_remesh, cpu);
}
BENCHMARK(BM_SimplifyRemeshGulf600)->Unit(benchmark::kMillisecond);

} // namespace
