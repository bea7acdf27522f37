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

/// n×n unit cells, interior nodes jittered by up to 0.3, random diagonals: 2n² triangles.
OceanMesh jittered_grid(int n, unsigned seed) {
  OceanMesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-0.3, 0.3);
  std::bernoulli_distribution flip(0.5);
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool interior = i > 0 && j > 0 && i < n && j < n;
      m.xy.push_back({i + (interior ? d(rng) : 0.0), j + (interior ? d(rng) : 0.0)});
      m.depth.push_back(10.0);
    }
  auto pos = [&](int a, int b, int c) { return orient2d(m.xy[a], m.xy[b], m.xy[c]) > 0.0; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), e = id(i, j + 1);
      if ((flip(rng) && pos(a, b, e) && pos(b, c, e)) || !(pos(a, b, c) && pos(a, c, e))) {
        m.triangles.push_back({a, b, e});
        m.triangles.push_back({b, c, e});
      } else {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, e});
      }
    }
  return m;
}

void BM_MatchGrid(benchmark::State& state) {
  const OceanMesh m = jittered_grid(static_cast<int>(state.range(0)), 7);
  for (auto _ : state)
    benchmark::DoNotOptimize(match_triangles(m));
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
}
BENCHMARK(BM_MatchGrid)->Arg(50)->Arg(71)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_BlossomQuadGrid(benchmark::State& state) {
  const OceanMesh m = jittered_grid(static_cast<int>(state.range(0)), 7);
  BlossomQuadReport rep;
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
  BlossomQuadReport rep;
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
