#pragma once
// Shared by the libFuzzer targets: the checks a reader's result must pass. A violated invariant aborts, which
// libFuzzer reports as a crash with the input that caused it.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen::fuzz {

[[noreturn]] inline void violated(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

inline void require(bool ok, const char* what) {
  if (!ok) violated(what);
}

/// With BSGEN_FUZZ_VERBOSE set, prints why an input was rejected (for triage: `BSGEN_FUZZ_VERBOSE=1 ./x_fuzz FILE`).
inline void rejected(const std::exception& e) {
  static const bool verbose = std::getenv("BSGEN_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "rejected: %s\n", e.what());
}

/// The OceanMesh invariants a reader promises (ocean_mesh.hpp, validate.hpp): finite coordinates and depths, one depth
/// per node, every triangle in range, counter-clockwise and non-degenerate, every node used, segments in range.
inline void check_mesh(const OceanMesh& mesh) {
  const std::size_t nn = mesh.num_nodes();
  require(mesh.depth.empty() || mesh.depth.size() == nn, "one depth per node");
  require(!mesh.triangles.empty(), "a mesh has triangles");
  for (std::size_t i = 0; i < nn; ++i) {
    require(is_finite(mesh.xy[i]), "finite coordinates");
    require(mesh.depth.empty() || std::isfinite(mesh.depth[i]), "finite depth");
  }
  std::vector<char> used(nn, 0);
  for (const auto& t : mesh.triangles) {
    for (int v : t)
      require(v >= 0 && static_cast<std::size_t>(v) < nn, "triangle node in range");
    require(t[0] != t[1] && t[1] != t[2] && t[0] != t[2], "triangle nodes distinct");
    require(orient2d(mesh.xy[t[0]], mesh.xy[t[1]], mesh.xy[t[2]]) > 0.0, "triangle counter-clockwise");
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  for (char u : used)
    require(u != 0, "every node used");
  for (const auto& s : mesh.segments) {
    for (int v : s.nodes)
      require(v >= 0 && static_cast<std::size_t>(v) < nn, "segment node in range");
    for (int v : s.paired)
      require(v >= 0 && static_cast<std::size_t>(v) < nn, "paired node in range");
    require(s.extra_stride >= 0, "extra stride not negative");
  }
}

} // namespace bsgen::fuzz
