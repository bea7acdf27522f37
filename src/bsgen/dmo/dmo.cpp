#include "bsgen/dmo/dmo.hpp"

#include <string>

#include "bsgen/core/cpu_features.hpp"

namespace bsgen {

OneRings build_one_rings(int n_vertices, std::span<const std::array<int, 3>> triangles) {
  if (n_vertices < 0) throw InputError("", 0, "one-rings: negative vertex count");
  const int nt = static_cast<int>(triangles.size());
  // Vertex → incident triangles (CSR by counting sort).
  std::vector<int> inc_off(n_vertices + 1, 0);
  for (int t = 0; t < nt; ++t) {
    const auto& tri = triangles[t];
    for (int i = 0; i < 3; ++i)
      if (tri[i] < 0 || tri[i] >= n_vertices)
        throw InputError("", 0,
                         "triangle " + std::to_string(t) + " has vertex index " + std::to_string(tri[i]) +
                             " outside [0, " + std::to_string(n_vertices) + ")");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      throw InputError("", 0, "triangle " + std::to_string(t) + " repeats a vertex");
    for (int i = 0; i < 3; ++i)
      ++inc_off[tri[i] + 1];
  }
  for (int v = 0; v < n_vertices; ++v)
    inc_off[v + 1] += inc_off[v];
  std::vector<int> inc(inc_off.back());
  {
    std::vector<int> fill(inc_off.begin(), inc_off.end() - 1);
    for (int t = 0; t < nt; ++t)
      for (int i = 0; i < 3; ++i)
        inc[fill[triangles[t][i]]++] = t;
  }

  OneRings r;
  r.kind.assign(n_vertices, OneRings::Isolated);
  r.offsets.assign(n_vertices + 1, 0);
  r.ring.reserve(inc.size() + n_vertices);
  std::vector<int> from, to; // link edges a → b of the fan triangles (v, a, b)
  for (int v = 0; v < n_vertices; ++v) {
    r.offsets[v] = static_cast<int>(r.ring.size());
    const int d = inc_off[v + 1] - inc_off[v];
    if (d == 0) continue;
    from.clear();
    to.clear();
    for (int i = inc_off[v]; i < inc_off[v + 1]; ++i) {
      const auto& tri = triangles[inc[i]];
      const int j = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
      from.push_back(tri[(j + 1) % 3]);
      to.push_back(tri[(j + 2) % 3]);
    }
    // Manifold ⇔ no source or target repeats and the link edges form a single chain or cycle.
    bool ok = true;
    int start = -1; // link edge whose source is no edge's target (open fan), else any (closed fan)
    for (int i = 0; i < d && ok; ++i) {
      int as_target = 0;
      for (int k = 0; k < d; ++k) {
        if (k != i && (from[k] == from[i] || to[k] == to[i])) ok = false;
        if (to[k] == from[i]) ++as_target;
      }
      if (as_target == 0) {
        if (start >= 0) ok = false; // a second chain
        start = i;
      }
    }
    if (!ok) {
      r.kind[v] = OneRings::NonManifold;
      continue;
    }
    const bool closed = start < 0;
    if (closed) start = 0;
    std::vector<int>::size_type base = r.ring.size();
    r.ring.push_back(from[start]);
    int cur = start, steps = 0;
    while (true) {
      const int next_vertex = to[cur];
      r.ring.push_back(next_vertex);
      ++steps;
      if (steps == d) break;
      int nxt = -1;
      for (int k = 0; k < d; ++k)
        if (from[k] == next_vertex) nxt = k;
      if (nxt < 0 || nxt == start) break;
      cur = nxt;
    }
    // Every link edge must be used once; a closed fan must come back to its first neighbour.
    const bool complete = steps == d && (!closed || r.ring.back() == r.ring[base]);
    if (!complete) {
      r.ring.resize(base);
      r.kind[v] = OneRings::NonManifold;
      continue;
    }
    r.kind[v] = closed ? OneRings::Closed : OneRings::Open;
  }
  r.offsets[n_vertices] = static_cast<int>(r.ring.size());
  return r;
}

namespace dmo::detail {

Isa detect_isa() {
  if (cpu_has_avx512()) return Isa::Avx512;
  if (cpu_has_avx2()) return Isa::Avx2;
  return Isa::Generic;
}

void check_params(const DmoParams& p) {
  if (p.grid_size < 2 || p.grid_size * p.grid_size > kMaxCandidates)
    throw OptionError("DMO: grid_size must be in [2, 16], got " + std::to_string(p.grid_size));
  if (p.depth < 1) throw OptionError("DMO: depth must be >= 1");
  if (!(p.initial_scale > 0) || !std::isfinite(p.initial_scale))
    throw OptionError("DMO: initial_scale must be positive");
  if (p.max_iterations < 0) throw OptionError("DMO: max_iterations must be >= 0");
  if (!(p.tolerance >= 0) || !std::isfinite(p.tolerance)) throw OptionError("DMO: tolerance must be >= 0");
}

} // namespace dmo::detail

DmoSolver::DmoSolver(const OneRings& rings, std::span<const int> free_vertices)
    : rings_(&rings), coloring_(greedy_vertex_coloring(rings.offsets, rings.ring, free_vertices)) {
  check_fans();
}

DmoSolver::DmoSolver(const OneRings& rings, VertexColoring coloring) : rings_(&rings), coloring_(std::move(coloring)) {
  if (coloring_.color.size() != static_cast<std::size_t>(rings.n_vertices()))
    throw std::invalid_argument("DMO: the colouring has " + std::to_string(coloring_.color.size()) + " labels for " +
                                std::to_string(rings.n_vertices()) + " vertices");
  if (!is_proper_coloring(coloring_, rings.offsets, rings.ring))
    throw std::invalid_argument("DMO: the supplied colouring is not proper (adjacent free vertices share a colour)");
  check_fans();
}

void DmoSolver::check_fans() {
  for (int v : coloring_.vertices) {
    if (rings_->kind[v] == OneRings::NonManifold)
      throw InputError("", 0, "DMO: free vertex " + std::to_string(v) + " has a non-manifold one-ring");
    max_fan_ = std::max(max_fan_, rings_->offsets[v + 1] - rings_->offsets[v]);
  }
}

} // namespace bsgen
