// Timings of the quad conversion (paper §3.3): the dual-graph matching alone and the whole Blossom-Quad + merging,
// on a perturbed grid with random diagonals (~10^4 triangles) and on the shared Gulf of Mexico / WNAT meshes.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <random>

#include "bench_support.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/quad/blossom_quad.hpp"
#include "bsgen/quad/parity_split.hpp"

namespace {

using namespace bsgen;

void BM_MatchGrid(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const OceanMesh m = bench::jittered_grid(n, n, 7);
  for (auto _ : state)
    benchmark::DoNotOptimize(match_triangles(m));
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
}
BENCHMARK(BM_MatchGrid)->Arg(50)->Arg(71)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_BlossomQuadGrid(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const OceanMesh m = bench::jittered_grid(n, n, 7);
  BlossomQuadResult rep;
  for (auto _ : state)
    benchmark::DoNotOptimize(blossom_quad(m, &rep));
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
  state.counters["mean_eta"] = rep.quality.mean_blossom;
  state.counters["nonconvex"] = static_cast<double>(rep.quality.nonconvex);
}
BENCHMARK(BM_BlossomQuadGrid)->Arg(71)->Unit(benchmark::kMillisecond);

void real_mesh(benchmark::State& state, const char* name) {
  const auto path = bench::mesh_path(name);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("shared mesh not found (set BSGEN_MESH_DIR)");
    return;
  }
  Diagnostics diag;
  OceanMesh m = io::read_fort14(path.string(), diag);
  split_for_even_parity(m);
  BlossomQuadResult rep;
  for (auto _ : state)
    benchmark::DoNotOptimize(blossom_quad(m, &rep));
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
  state.counters["matching_s"] = rep.matching_s;
  state.counters["merging_s"] = rep.merging_s;
  state.counters["external_pairs"] = rep.matching.external_pairs;
  state.counters["mean_eta"] = rep.quality.mean_blossom;
  state.counters["nonconvex"] = static_cast<double>(rep.quality.nonconvex);
}
void BM_BlossomQuadGulfOfMexico(benchmark::State& state) { real_mesh(state, "gulf_of_mexico.14"); }
void BM_BlossomQuadWnatEast(benchmark::State& state) { real_mesh(state, "wnat_east.14"); }
BENCHMARK(BM_BlossomQuadGulfOfMexico)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BlossomQuadWnatEast)->Unit(benchmark::kMillisecond);

} // namespace
