#pragma once
// Shared helpers for the benchmarks: where the real meshes are, and a cache of loaded meshes.

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "bsgen/fields/size_field.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen::bench {

/// $BSGEN_MESH_DIR/name, else the CMake setting (default ../shared/meshes)/name.
inline std::filesystem::path mesh_path(const std::string& name) {
  const char* env = std::getenv("BSGEN_MESH_DIR");
  return std::filesystem::path(env && *env ? env : BSGEN_DEFAULT_MESH_DIR) / name;
}

/// The shared mesh `name` loaded with load_mesh (projected to metres when lon/lat), cached; nullptr when absent.
inline const io::LoadedMesh* loaded_mesh(const std::string& name) {
  static std::map<std::string, std::unique_ptr<io::LoadedMesh>> cache;
  auto& slot = cache[name];
  if (!slot) {
    const auto path = mesh_path(name);
    if (!std::filesystem::exists(path)) return nullptr;
    Diagnostics diag;
    slot = std::make_unique<io::LoadedMesh>(io::load_mesh(path.string(), {}, diag));
  }
  return slot.get();
}

/// nx×ny unit cells, interior nodes jittered by up to 0.3, random valid diagonals: 2·nx·ny triangles.
inline OceanMesh jittered_grid(int nx, int ny, unsigned seed) {
  OceanMesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-0.3, 0.3);
  std::bernoulli_distribution flip(0.5);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const bool interior = i > 0 && j > 0 && i < nx && j < ny;
      m.xy.push_back({i + (interior ? d(rng) : 0.0), j + (interior ? d(rng) : 0.0)});
      m.depth.push_back(10.0 + i);
    }
  auto pos = [&](int a, int b, int c) { return orient2d(m.xy[a], m.xy[b], m.xy[c]) > 0.0; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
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

/// The metric mesh of shared mesh `name` with its size and depth fields, cached; nullptr when absent.
struct MeshWithFields {
  OceanMesh mesh;
  MeshFields fields;
};
inline const MeshWithFields* mesh_with_fields(const std::string& name) {
  static std::map<std::string, std::unique_ptr<MeshWithFields>> cache;
  auto& slot = cache[name];
  if (!slot) {
    const io::LoadedMesh* lm = loaded_mesh(name);
    if (!lm) return nullptr;
    slot = std::make_unique<MeshWithFields>();
    slot->mesh = lm->metric;
    slot->fields = build_fields(slot->mesh);
  }
  return slot.get();
}

} // namespace bsgen::bench

/// Skips a benchmark when the shared mesh is absent; defines `lm` (const io::LoadedMesh*).
#define BSGEN_BENCH_MESH(state, name)                                                                                  \
  const ::bsgen::io::LoadedMesh* lm = ::bsgen::bench::loaded_mesh(name);                                               \
  if (!lm) {                                                                                                           \
    (state).SkipWithError("shared mesh " name " not found (set BSGEN_MESH_DIR)");                                      \
    return;                                                                                                            \
  }
