// Timings of the rank partition (issue 5 item 1): Gulf of Mexico N_B = 300 over 12 ranks (the case), and
// 4000 Blossom-Quad blocks of a jittered grid over 40 and 400 ranks, in both balance modes. Counters give the shared
// sides of the result and of the index-order assignment.
#include <benchmark/benchmark.h>

#include "bench_support.hpp"

#include "bsgen/partition/rank_partition.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/quad/blossom_quad.hpp"
#include "bsgen/quad/parity_split.hpp"
#include "bsgen/refine/structured_refinement.hpp"

namespace {

using namespace bsgen;

const BlockGrid& grid4000() {
  static const BlockGrid g = [] {
    OceanMesh m = bench::jittered_grid(80, 50, 42);
    split_for_even_parity(m);
    return refine_blocks(blossom_quad(m), {.n = 3});
  }();
  return g;
}

void run(benchmark::State& state, const BlockGrid& g, int ranks, BalanceMode mode) {
  RankPartition r;
  for (auto _ : state) {
    r = partition_ranks(g, {}, {.ranks = ranks, .balance = mode});
    benchmark::DoNotOptimize(r.rank.data());
  }
  state.counters["fragments"] = g.num_fragments();
  state.counters["shared"] = r.shared_sides;
  state.counters["imbalance"] = r.active_imbalance;
  if (g.num_fragments() % ranks == 0) state.counters["shared_index"] = index_order_partition(g, {}, ranks).shared_sides;
}

void BM_PartitionGulf300(benchmark::State& state) {
  const bench::MeshWithFields* mf = bench::mesh_with_fields("gulf_of_mexico.14");
  if (!mf) {
    state.SkipWithError("shared mesh gulf_of_mexico.14 not found (set BSGEN_MESH_DIR)");
    return;
  }
  static const BlockGrid g = [&] {
    Options opt;
    opt.blocks = 300;
    return refine_blocks(build_block_structure(mf->mesh, opt, nullptr, &mf->fields).quads, {.n = 3});
  }();
  run(state, g, 12, BalanceMode::Fragments);
}
BENCHMARK(BM_PartitionGulf300)->Unit(benchmark::kMillisecond);

void BM_Partition4000(benchmark::State& state) {
  run(state, grid4000(), static_cast<int>(state.range(0)), BalanceMode::Fragments);
}
BENCHMARK(BM_Partition4000)->Arg(40)->Arg(400)->Unit(benchmark::kMillisecond);

void BM_Partition4000Active(benchmark::State& state) {
  run(state, grid4000(), static_cast<int>(state.range(0)), BalanceMode::Active);
}
BENCHMARK(BM_Partition4000Active)->Arg(40)->Unit(benchmark::kMillisecond);

} // namespace
