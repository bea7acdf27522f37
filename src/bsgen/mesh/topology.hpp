#pragma once
// Topology queries on the indexed mesh: edges, boundary loops, islands, connected components.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

/// Undirected edge key for hash maps (smaller index first).
inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

/// Number of triangles incident to every undirected edge.
std::unordered_map<std::uint64_t, int> edge_triangle_counts(const std::vector<std::array<int, 3>>& triangles);

/// One closed loop of boundary edges, following the boundary with the domain on the left.
struct BoundaryLoop {
  std::vector<int> nodes;     ///< loop nodes in order (not repeated at the end)
  std::vector<int> triangles; ///< triangle of edge (nodes[i], nodes[i+1])
  double signed_area = 0.0;   ///< > 0: an outer boundary of a component (CCW); < 0: a hole, i.e. an island (CW)
  int component = -1;         ///< connected component of the mesh it bounds
  bool is_island() const { return signed_area < 0.0; }
};

/// All boundary loops of a valid mesh (OceanMesh invariants), in a deterministic order: by the smallest node index
/// on the loop. Each loop starts at its smallest node index.
std::vector<BoundaryLoop> boundary_loops(const OceanMesh& mesh);

/// Connected component id per triangle (triangles sharing an edge are connected) and the number of components.
struct Components {
  std::vector<int> of_triangle;
  int count = 0;
};
Components connected_components(const OceanMesh& mesh);

} // namespace bsgen
