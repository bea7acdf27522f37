// Metrics and background fields on the largest shared mesh (mediterranean.14: 83k nodes, 134k triangles, metres).
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <omp.h>

#include "bench_support.hpp"
#include "bsgen/fields/size_field.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/mesh/validate.hpp"
#include "bsgen/metrics/cfl.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/report/mesh_info.hpp"

namespace {

#define REQUIRE_MESH(state)                                                                                            \
  BSGEN_BENCH_MESH(state, "mediterranean.14");                                                                         \
  const bsgen::OceanMesh* mesh = &lm->metric

// Reading the largest shared mesh: parse + validation (the fort.15/.17 lookup is not part of it).
void BM_ReadFort14(benchmark::State& state) {
  const auto path = bsgen::bench::mesh_path("mediterranean.14");
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("mediterranean.14 not found (set BSGEN_MESH_DIR)");
    return;
  }
  for (auto _ : state) {
    bsgen::Diagnostics diag;
    benchmark::DoNotOptimize(bsgen::io::read_fort14(path.string(), diag));
  }
}
BENCHMARK(BM_ReadFort14)->Unit(benchmark::kMillisecond);

void BM_ValidateMesh(benchmark::State& state) {
  REQUIRE_MESH(state);
  for (auto _ : state) {
    bsgen::OceanMesh copy = *mesh;
    bsgen::SourceLines lines;
    bsgen::Diagnostics diag;
    bsgen::validate_mesh(copy, "mediterranean.14", lines, diag);
    benchmark::DoNotOptimize(copy);
  }
}
BENCHMARK(BM_ValidateMesh)->Unit(benchmark::kMillisecond);

// Everything `bsgen info` computes: topology, boundary kinds, quality, CFL, size range.
void BM_MeshInfo(benchmark::State& state) {
  BSGEN_BENCH_MESH(state, "mediterranean.14");
  bsgen::Diagnostics diag;
  for (auto _ : state)
    benchmark::DoNotOptimize(bsgen::compute_mesh_info(*lm, diag));
}
BENCHMARK(BM_MeshInfo)->Unit(benchmark::kMillisecond);

void BM_TriangleQuality(benchmark::State& state) {
  REQUIRE_MESH(state);
  for (auto _ : state)
    benchmark::DoNotOptimize(bsgen::quality_stats(bsgen::triangle_quality(*mesh)));
  state.counters["triangles"] = static_cast<double>(mesh->num_triangles());
}
BENCHMARK(BM_TriangleQuality)->Unit(benchmark::kMillisecond);

void BM_CflQuotients(benchmark::State& state) {
  REQUIRE_MESH(state);
  bsgen::CflStats s;
  for (auto _ : state)
    benchmark::DoNotOptimize(s = bsgen::cfl_stats(bsgen::cfl_quotients(*mesh)));
  state.counters["cfl_min"] = s.min;
  state.counters["cfl_max"] = s.max;
}
BENCHMARK(BM_CflQuotients)->Unit(benchmark::kMillisecond);

void BM_VertexMeanEdgeLength(benchmark::State& state) {
  REQUIRE_MESH(state);
  for (auto _ : state)
    benchmark::DoNotOptimize(bsgen::vertex_mean_edge_length(*mesh));
}
BENCHMARK(BM_VertexMeanEdgeLength)->Unit(benchmark::kMillisecond);

// Size + depth field at the default ~1M grid nodes; the argument is the OpenMP thread count.
void BM_BuildFields(benchmark::State& state) {
  REQUIRE_MESH(state);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  bsgen::MeshFields f;
  for (auto _ : state)
    benchmark::DoNotOptimize(f = bsgen::build_fields(*mesh));
  omp_set_num_threads(threads);
  state.counters["grid_nodes"] = static_cast<double>(f.size.values().size());
}
BENCHMARK(BM_BuildFields)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// One harmonic extension alone (the size field), to separate it from rasterisation.
void BM_SizeFieldOnly(benchmark::State& state) {
  REQUIRE_MESH(state);
  const auto h = bsgen::vertex_mean_edge_length(*mesh);
  const bsgen::ScalarGrid geometry = bsgen::field_grid(*mesh, h, {});
  bsgen::HarmonicResult r;
  for (auto _ : state)
    benchmark::DoNotOptimize(bsgen::build_field(*mesh, h, geometry, {}, &r));
  state.counters["levels"] = r.levels;
  state.counters["pcg_iterations"] = r.iterations;
}
BENCHMARK(BM_SizeFieldOnly)->Unit(benchmark::kMillisecond);

} // namespace
