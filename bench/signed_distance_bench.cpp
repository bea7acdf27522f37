// Signed distance to the coastline on the largest shared mesh (mediterranean.14: 370 loops, ~40k boundary edges):
// coastline build (BVH + bucket grid + reference parities), and 512k queries (the vertex count of the finest
// N_B = 4000, U = 128 grid) on 1 and 2 threads, coherent (a lattice in row order) and random.
#include <random>
#include <span>
#include <vector>

#include <benchmark/benchmark.h>
#include <omp.h>

#include "bench_support.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/fields/triangle_locator.hpp"

namespace {

constexpr int kQueries = 1 << 19; // 524 288

std::vector<bsgen::Vec2> lattice(const bsgen::BBox& b, int nx, int ny) {
  std::vector<bsgen::Vec2> pts;
  pts.reserve(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      pts.push_back({b.lo.x + (i + 0.5) * b.size().x / nx, b.lo.y + (j + 0.5) * b.size().y / ny});
  return pts;
}

std::vector<bsgen::Vec2> random_points(const bsgen::BBox& b, int n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> ux(b.lo.x, b.hi.x), uy(b.lo.y, b.hi.y);
  std::vector<bsgen::Vec2> pts(n);
  for (auto& p : pts)
    p = {ux(rng), uy(rng)};
  return pts;
}

const bsgen::Coastline& med_coast(const bsgen::OceanMesh& mesh) {
  static const bsgen::Coastline coast = bsgen::build_coastline(mesh);
  return coast;
}

void BM_CoastlineBuild(benchmark::State& state) {
  BSGEN_BENCH_MESH(state, "mediterranean.14");
  omp_set_num_threads(static_cast<int>(state.range(0)));
  std::size_t segs = 0;
  for (auto _ : state) {
    const auto c = bsgen::build_coastline(lm->metric);
    segs = c.size();
    benchmark::DoNotOptimize(c);
  }
  state.counters["segments"] = static_cast<double>(segs);
  const auto& g = med_coast(lm->metric).grid();
  state.counters["grid_cells"] = static_cast<double>(g.nx) * g.ny;
}
BENCHMARK(BM_CoastlineBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void run_sdf(benchmark::State& state, const std::vector<bsgen::Vec2>& pts, const bsgen::Coastline& coast) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  long inside = 0;
  for (auto _ : state) {
    const auto sdf = bsgen::signed_distance(coast, std::span<const bsgen::Vec2>(pts));
    inside = 0;
    for (double v : sdf)
      inside += v < 0;
    benchmark::DoNotOptimize(sdf.data());
  }
  state.counters["points"] = static_cast<double>(pts.size());
  state.counters["inside_fraction"] = static_cast<double>(inside) / static_cast<double>(pts.size());
  state.SetItemsProcessed(state.iterations() * static_cast<long>(pts.size()));
}

void BM_SignedDistance512kLattice(benchmark::State& state) {
  BSGEN_BENCH_MESH(state, "mediterranean.14");
  const auto& coast = med_coast(lm->metric);
  static const auto pts = lattice(coast.bbox(), 1024, kQueries / 1024);
  run_sdf(state, pts, coast);
}
BENCHMARK(BM_SignedDistance512kLattice)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SignedDistance512kRandom(benchmark::State& state) {
  BSGEN_BENCH_MESH(state, "mediterranean.14");
  const auto& coast = med_coast(lm->metric);
  static const auto pts = random_points(coast.bbox(), kQueries);
  run_sdf(state, pts, coast);
}
BENCHMARK(BM_SignedDistance512kRandom)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The parts on their own (1 thread): the inside test alone and the nearest query alone.
void BM_InsideTest512k(benchmark::State& state) {
  BSGEN_BENCH_MESH(state, "mediterranean.14");
  const auto& coast = med_coast(lm->metric);
  static const auto pts = lattice(coast.bbox(), 1024, kQueries / 1024);
  for (auto _ : state) {
    long inside = 0;
    for (const auto& p : pts)
      inside += bsgen::inside_domain(coast, p);
    benchmark::DoNotOptimize(inside);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(pts.size()));
}
BENCHMARK(BM_InsideTest512k)->Unit(benchmark::kMillisecond);

void BM_Nearest512k(benchmark::State& state) {
  BSGEN_BENCH_MESH(state, "mediterranean.14");
  const auto& coast = med_coast(lm->metric);
  static const auto pts = lattice(coast.bbox(), 1024, kQueries / 1024);
  omp_set_num_threads(1);
  for (auto _ : state)
    benchmark::DoNotOptimize(coast.nearest(std::span<const bsgen::Vec2>(pts)));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(pts.size()));
}
BENCHMARK(BM_Nearest512k)->Unit(benchmark::kMillisecond);

void BM_TriangleLocate512k(benchmark::State& state) {
  BSGEN_BENCH_MESH(state, "mediterranean.14");
  static const bsgen::TriangleLocator loc(lm->metric);
  static const auto pts = lattice(med_coast(lm->metric).bbox(), 1024, kQueries / 1024);
  omp_set_num_threads(1);
  for (auto _ : state)
    benchmark::DoNotOptimize(loc.locate(std::span<const bsgen::Vec2>(pts)));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(pts.size()));
}
BENCHMARK(BM_TriangleLocate512k)->Unit(benchmark::kMillisecond);

void BM_TriangleLocatorBuild(benchmark::State& state) {
  BSGEN_BENCH_MESH(state, "mediterranean.14");
  for (auto _ : state)
    benchmark::DoNotOptimize(bsgen::TriangleLocator(lm->metric));
}
BENCHMARK(BM_TriangleLocatorBuild)->Unit(benchmark::kMillisecond);

} // namespace
