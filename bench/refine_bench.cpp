// Timings of the structured refinement (paper §3.3 end): 4000 quad blocks from Blossom-Quad on a jittered grid,
// refined with n = 5, 9, 17 (n = 9: 512,000 triangles), plus the validation and the OceanMesh view, and Bahamas.
// Target: n = 9 on 4000 blocks well under 0.1 s.
#include <benchmark/benchmark.h>

#include "bench_support.hpp"

#include <cstdlib>
#include <filesystem>
#include <random>

#include "bsgen/io/fort14.hpp"
#include "bsgen/quad/blossom_quad.hpp"
#include "bsgen/quad/parity_split.hpp"
#include "bsgen/refine/structured_refinement.hpp"

namespace {

using namespace bsgen;

const QuadMesh& blocks4000() {
  static const QuadMesh q = [] {
    OceanMesh m = bench::jittered_grid(80, 50, 42);
    split_for_even_parity(m);
    return blossom_quad(m);
  }();
  return q;
}

void BM_Refine4000(benchmark::State& state) {
  const QuadMesh& q = blocks4000();
  const int n = static_cast<int>(state.range(0));
  RefinementResult rep;
  for (auto _ : state) {
    BlockGrid g = refine_blocks(q, {.n = n}, &rep);
    benchmark::DoNotOptimize(g.xy.data());
  }
  state.counters["blocks"] = static_cast<double>(q.quads.size());
  state.counters["triangles"] = static_cast<double>(q.quads.size()) * 2.0 * (n - 1) * (n - 1);
  state.counters["repaired"] = rep.repaired_blocks;
  state.counters["nonconvex"] = rep.nonconvex_blocks;
  state.counters["q_min"] = rep.quality.min;
}
BENCHMARK(BM_Refine4000)->Arg(5)->Arg(9)->Arg(17)->Unit(benchmark::kMillisecond);

void BM_Refine4000FixedRotation(benchmark::State& state) {
  // Rotation 0 everywhere and no repairs (both orientations are still evaluated): the cost floor of the placement.
  const QuadMesh& q = blocks4000();
  for (auto _ : state) {
    BlockGrid g = refine_blocks(q, {.n = 9, .orientation = OrientationRule::First, .repair_below = 0.0});
    benchmark::DoNotOptimize(g.xy.data());
  }
}
BENCHMARK(BM_Refine4000FixedRotation)->Unit(benchmark::kMillisecond);

void BM_CheckBlockGrid4000(benchmark::State& state) {
  const BlockGrid g = refine_blocks(blocks4000(), {.n = 9});
  for (auto _ : state)
    benchmark::DoNotOptimize(check_block_grid(g));
}
BENCHMARK(BM_CheckBlockGrid4000)->Unit(benchmark::kMillisecond);

void BM_OceanMeshView4000(benchmark::State& state) {
  const BlockGrid g = refine_blocks(blocks4000(), {.n = 9});
  for (auto _ : state) {
    OceanMesh m = to_ocean_mesh(g);
    benchmark::DoNotOptimize(m.triangles.data());
  }
}
BENCHMARK(BM_OceanMeshView4000)->Unit(benchmark::kMillisecond);

void BM_RefineBahamas(benchmark::State& state) {
  const char* env = std::getenv("BSGEN_MESH_DIR");
  const auto path = std::filesystem::path(env ? env : BSGEN_DEFAULT_MESH_DIR) / "bahamas.14";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("bahamas.14 not found");
    return;
  }
  Diagnostics diag;
  OceanMesh m = io::read_fort14(path.string(), diag);
  split_for_even_parity(m);
  const QuadMesh q = blossom_quad(m);
  const int n = static_cast<int>(state.range(0));
  RefinementResult rep;
  for (auto _ : state) {
    BlockGrid g = refine_blocks(q, {.n = n}, &rep);
    benchmark::DoNotOptimize(g.xy.data());
  }
  state.counters["blocks"] = static_cast<double>(q.quads.size());
  state.counters["repaired"] = rep.repaired_blocks;
  state.counters["q_min"] = rep.quality.min;
}
BENCHMARK(BM_RefineBahamas)->Arg(9)->Unit(benchmark::kMillisecond);

} // namespace
