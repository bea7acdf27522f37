// Metrics and background fields on the largest shared mesh (mediterranean.14: 83k nodes, 134k triangles, metres).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <benchmark/benchmark.h>
#include <omp.h>

#include "bsgen/fields/size_field.hpp"
#include "bsgen/metrics/cfl.hpp"
#include "bsgen/metrics/quality.hpp"

namespace {

// Nodes and elements of a fort.14 (boundaries ignored), triangles made CCW: enough for the metrics.
bsgen::OceanMesh read_nodes_and_elements(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::size_t ne = 0, np = 0;
  in >> ne >> np;
  bsgen::OceanMesh m;
  m.xy.resize(np);
  m.depth.resize(np);
  for (std::size_t i = 0; i < np; ++i) {
    long id;
    in >> id >> m.xy[i].x >> m.xy[i].y >> m.depth[i];
  }
  m.triangles.resize(ne);
  for (auto& t : m.triangles) {
    long id, three;
    in >> id >> three >> t[0] >> t[1] >> t[2];
    for (int& v : t)
      --v;
    if (bsgen::orient2d(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]]) < 0) std::swap(t[1], t[2]);
  }
  if (!in) throw std::runtime_error("cannot parse " + path);
  return m;
}

const bsgen::OceanMesh* mediterranean() {
  static const bsgen::OceanMesh* mesh = [] {
    const char* env = std::getenv("BSGEN_MESH_DIR");
    const std::filesystem::path file = std::filesystem::path(env ? env : BSGEN_DEFAULT_MESH_DIR) / "mediterranean.14";
    return std::filesystem::exists(file) ? new bsgen::OceanMesh(read_nodes_and_elements(file.string())) : nullptr;
  }();
  return mesh;
}

#define REQUIRE_MESH(state)                                                                                            \
  const bsgen::OceanMesh* mesh = mediterranean();                                                                      \
  if (!mesh) {                                                                                                         \
    (state).SkipWithError("mediterranean.14 not found (set BSGEN_MESH_DIR)");                                          \
    return;                                                                                                            \
  }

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
  bsgen::HarmonicReport r;
  for (auto _ : state)
    benchmark::DoNotOptimize(bsgen::build_field(*mesh, h, geometry, {}, &r));
  state.counters["levels"] = r.levels;
  state.counters["pcg_iterations"] = r.iterations;
}
BENCHMARK(BM_SizeFieldOnly)->Unit(benchmark::kMillisecond);

} // namespace
