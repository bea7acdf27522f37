#include "bsgen/mesh/quad_mesh.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "bsgen/geometry/quad_shape.hpp"
#include "bsgen/mesh/edge_key.hpp"

namespace bsgen {

namespace {

void check_indices(const QuadMesh& mesh) {
  const int n = static_cast<int>(mesh.xy.size());
  for (std::size_t q = 0; q < mesh.quads.size(); ++q) {
    const auto& v = mesh.quads[q];
    for (int k = 0; k < 4; ++k) {
      if (v[k] < 0 || v[k] >= n)
        throw std::invalid_argument("quad " + std::to_string(q) + ": node index " + std::to_string(v[k]) +
                                    " out of range");
      for (int j = 0; j < k; ++j)
        if (v[j] == v[k])
          throw std::invalid_argument("quad " + std::to_string(q) + " repeats node " + std::to_string(v[k]));
    }
  }
}

} // namespace

QuadAdjacency quad_adjacency(const QuadMesh& mesh) {
  check_indices(mesh);
  const std::size_t nq = mesh.quads.size();
  // Directed side → (quad, side); a side seen twice in the same direction means overlapping or flipped quads.
  std::unordered_map<std::uint64_t, int> owner;
  owner.reserve(nq * 8);
  for (std::size_t q = 0; q < nq; ++q)
    for (int k = 0; k < 4; ++k) {
      const auto& v = mesh.quads[q];
      auto [it, fresh] = owner.try_emplace(directed_key(v[k], v[(k + 1) % 4]), static_cast<int>(q * 4 + k));
      if (!fresh)
        throw std::invalid_argument("side (" + std::to_string(v[k]) + ", " + std::to_string(v[(k + 1) % 4]) +
                                    ") used in the same direction by quads " + std::to_string(it->second / 4) +
                                    " and " + std::to_string(q));
    }
  QuadAdjacency adj;
  adj.neighbour.assign(nq, {-1, -1, -1, -1});
  adj.neighbour_side.assign(nq, {-1, -1, -1, -1});
  for (std::size_t q = 0; q < nq; ++q)
    for (int k = 0; k < 4; ++k) {
      const auto& v = mesh.quads[q];
      if (auto it = owner.find(directed_key(v[(k + 1) % 4], v[k])); it != owner.end()) {
        adj.neighbour[q][k] = it->second / 4;
        adj.neighbour_side[q][k] = it->second % 4;
      }
    }
  // With each direction used at most once, an undirected side has at most two quads: edge-manifold.
  return adj;
}

std::vector<QuadBoundaryEdge> unshared_sides(const QuadMesh& mesh, const QuadAdjacency& adjacency) {
  std::vector<QuadBoundaryEdge> out;
  for (std::size_t q = 0; q < mesh.quads.size(); ++q)
    for (int k = 0; k < 4; ++k)
      if (adjacency.neighbour[q][k] < 0)
        out.push_back({mesh.quads[q][k], mesh.quads[q][(k + 1) % 4], BoundaryKind::Land, static_cast<int>(q), k});
  return out;
}

std::vector<int> non_manifold_nodes(const QuadMesh& mesh) {
  // Around node v, each incident corner (q, k) has an outgoing side v→next and an incoming side prev→v. The corner
  // clockwise-after it (sharing side v→next) is the one whose incoming side is next→v. A manifold node's corners form
  // one chain (boundary node) or one cycle (interior node).
  const std::size_t nn = mesh.xy.size();
  std::vector<int> start(nn + 1, 0);
  for (const auto& v : mesh.quads)
    for (int k = 0; k < 4; ++k)
      ++start[v[k] + 1];
  for (std::size_t i = 0; i < nn; ++i)
    start[i + 1] += start[i];
  std::vector<int> corner(start.back());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t q = 0; q < mesh.quads.size(); ++q)
    for (int k = 0; k < 4; ++k)
      corner[fill[mesh.quads[q][k]]++] = static_cast<int>(q * 4 + k);

  std::vector<int> bad;
  for (std::size_t v = 0; v < nn; ++v) {
    const int b = start[v], e = start[v + 1], m = e - b;
    if (m == 0) continue;
    auto next_of = [&](int c) { return mesh.quads[c / 4][(c % 4 + 1) % 4]; };
    auto prev_of = [&](int c) { return mesh.quads[c / 4][(c % 4 + 3) % 4]; };
    // successor[i]: index (within the node's list) of the corner whose prev equals corner i's next, or −1.
    std::vector<int> succ(m, -1), pred_count(m, 0);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        if (i != j && prev_of(corner[b + j]) == next_of(corner[b + i])) {
          succ[i] = j;
          ++pred_count[j];
        }
    int first = 0, chains = 0;
    bool ok = true;
    for (int i = 0; i < m; ++i) {
      if (pred_count[i] > 1) ok = false;
      if (pred_count[i] == 0) {
        ++chains;
        first = i;
      }
    }
    if (ok && chains <= 1) {
      int visited = 0;
      for (int i = first; i >= 0 && visited <= m; i = succ[i]) {
        ++visited;
        if (succ[i] == first) break;
      }
      ok = visited == m;
    } else {
      ok = false;
    }
    if (!ok) bad.push_back(static_cast<int>(v));
  }
  return bad;
}

double quad_area(const QuadMesh& mesh, std::size_t q) {
  const auto c = mesh.corners(q);
  double s = 0.0;
  for (int k = 0; k < 4; ++k)
    s += cross(c[k], c[(k + 1) % 4]);
  return 0.5 * s;
}

std::string check_quad_mesh(const QuadMesh& mesh) {
  try {
    if (mesh.depth.size() != mesh.xy.size())
      return "depth has " + std::to_string(mesh.depth.size()) + " values for " + std::to_string(mesh.xy.size()) +
             " nodes";
    const auto adj = quad_adjacency(mesh);
    for (std::size_t q = 0; q < mesh.quads.size(); ++q)
      if (!is_simple_ccw_quad(mesh.corners(q))) return "quad " + std::to_string(q) + " is not simple and CCW";
    if (auto bad = non_manifold_nodes(mesh); !bad.empty()) return "node " + std::to_string(bad[0]) + " is non-manifold";
    auto sides = unshared_sides(mesh, adj);
    if (sides.size() != mesh.boundary.size())
      return std::to_string(mesh.boundary.size()) + " boundary edges listed but " + std::to_string(sides.size()) +
             " unshared sides";
    for (std::size_t i = 0; i < mesh.boundary.size(); ++i) {
      const auto& e = mesh.boundary[i];
      if (e.quad < 0 || e.quad >= static_cast<int>(mesh.quads.size()) || e.side < 0 || e.side > 3 ||
          mesh.quads[e.quad][e.side] != e.a || mesh.quads[e.quad][(e.side + 1) % 4] != e.b ||
          adj.neighbour[e.quad][e.side] >= 0)
        return "boundary edge " + std::to_string(i) + " (" + std::to_string(e.a) + ", " + std::to_string(e.b) +
               ") is not an unshared side of its quad";
      if (e.kind == BoundaryKind::Interior) return "boundary edge " + std::to_string(i) + " has kind Interior";
    }
    // Counts match and each listed edge is a distinct unshared side (distinct directed sides ⇒ distinct entries).
    std::unordered_map<std::uint64_t, int> seen;
    for (const auto& e : mesh.boundary)
      if (!seen.try_emplace(directed_key(e.a, e.b), 0).second)
        return "boundary edge (" + std::to_string(e.a) + ", " + std::to_string(e.b) + ") listed twice";
  } catch (const std::exception& ex) {
    return ex.what();
  }
  return {};
}

} // namespace bsgen
