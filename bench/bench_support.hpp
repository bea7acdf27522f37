#pragma once
// Shared helpers for the benchmarks: where the real meshes are, and a cache of loaded meshes.

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "bsgen/io/load_mesh.hpp"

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

} // namespace bsgen::bench

/// Skips a benchmark when the shared mesh is absent; defines `lm` (const io::LoadedMesh*).
#define BSGEN_BENCH_MESH(state, name)                                                                                  \
  const ::bsgen::io::LoadedMesh* lm = ::bsgen::bench::loaded_mesh(name);                                               \
  if (!lm) {                                                                                                           \
    (state).SkipWithError("shared mesh " name " not found (set BSGEN_MESH_DIR)");                                      \
    return;                                                                                                            \
  }
