// Meshing time of the built-in examples at their default sizes and at ~100k triangles.
#include <benchmark/benchmark.h>

#include "bsgen/examples/example_domains.hpp"

namespace {

void BM_Example(benchmark::State& state, const char* name, double size) {
  std::size_t triangles = 0;
  for (auto _ : state) {
    const bsgen::OceanMesh m = bsgen::make_example({name, size, 1});
    triangles = m.num_triangles();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}

BENCHMARK_CAPTURE(BM_Example, harbour_default, "harbour", 0.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Example, archipelago_default, "archipelago", 0.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Example, harbour_120k, "harbour", 800.0)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_Example, archipelago_107k, "archipelago", 600.0)->Unit(benchmark::kMillisecond)->Iterations(2);

} // namespace
