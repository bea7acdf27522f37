// Grid attributes on the largest shared mesh (mediterranean.14, 134k triangles, ~40k boundary edges) taken as an
// all-active "grid": active-boundary classification (5 contour lookups per boundary edge), mask codes, and depth
// interpolation at every triangle centroid.
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "bsgen/attributes/grid_attributes.hpp"

namespace {

struct MedSetup {
  bsgen::Coastline coast;
  bsgen::TriangleLocator locator;
  std::vector<std::uint8_t> active;
  std::vector<bsgen::Vec2> centroids;
};

const MedSetup* med(const bsgen::io::LoadedMesh& lm) {
  static const MedSetup s = [&] {
    MedSetup r;
    r.coast = bsgen::build_coastline(lm.metric);
    r.locator = bsgen::TriangleLocator(lm.metric);
    r.active.assign(lm.metric.triangles.size(), 1);
    for (const auto& t : lm.metric.triangles)
      r.centroids.push_back((lm.metric.xy[t[0]] + lm.metric.xy[t[1]] + lm.metric.xy[t[2]]) / 3.0);
    return r;
  }();
  return &s;
}

void BM_ClassifyActiveBoundary(benchmark::State& state) {
  BSGEN_BENCH_MESH(state, "mediterranean.14");
  const MedSetup* s = med(*lm);
  std::size_t edges = 0;
  for (auto _ : state) {
    const auto b = bsgen::classify_active_boundary(lm->metric.xy, lm->metric.triangles, s->active, s->coast);
    edges = b.edges.size();
    benchmark::DoNotOptimize(b.node_kind.data());
  }
  state.counters["boundary_edges"] = static_cast<double>(edges);
}
BENCHMARK(BM_ClassifyActiveBoundary)->Unit(benchmark::kMillisecond);

void BM_MaskCodes(benchmark::State& state) {
  BSGEN_BENCH_MESH(state, "mediterranean.14");
  const MedSetup* s = med(*lm);
  const auto b = bsgen::classify_active_boundary(lm->metric.xy, lm->metric.triangles, s->active, s->coast);
  for (auto _ : state) {
    const auto codes = bsgen::exastencils_mask_codes(lm->metric.triangles, s->active, b);
    benchmark::DoNotOptimize(codes.data());
  }
}
BENCHMARK(BM_MaskCodes)->Unit(benchmark::kMillisecond);

void BM_InterpolateDepth(benchmark::State& state) {
  BSGEN_BENCH_MESH(state, "mediterranean.14");
  const MedSetup* s = med(*lm);
  for (auto _ : state) {
    const auto d = bsgen::interpolate_depth(s->centroids, lm->metric, s->locator, nullptr);
    benchmark::DoNotOptimize(d.data());
  }
  state.SetItemsProcessed(static_cast<long long>(state.iterations() * s->centroids.size()));
}
BENCHMARK(BM_InterpolateDepth)->Unit(benchmark::kMillisecond);

} // namespace
