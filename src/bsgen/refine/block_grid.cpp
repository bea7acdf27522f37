#include "bsgen/refine/block_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <fmt/format.h>

#include "bsgen/core/error.hpp"
#include "bsgen/core/side_by_side.hpp"
#include "bsgen/mesh/embedding.hpp"

namespace bsgen {

char side_letter(Side side) {
  static constexpr char letters[4] = {'S', 'E', 'N', 'W'};
  return letters[static_cast<int>(side) & 3];
}

bool exastencils_compatible(int n) {
  if (n < 2) return false;
  const unsigned m = static_cast<unsigned>(n - 1);
  return (m & (m - 1)) == 0;
}

int nodes_for_block_elements(int u) {
  const int m = static_cast<int>(std::lround(std::sqrt(std::max(u, 2) / 2.0)));
  if (u >= 2 && 2 * m * m == u) return m + 1;
  const int lo = std::max(1, m - (2 * m * m > u ? 1 : 0)), hi = lo + 1;
  throw OptionError(fmt::format("--block-elements {} is not of the form 2·(n−1)² (nearest: {} or {}; "
                                "ExaStencils needs n−1 a power of two: 32, 128, 512, 2048)",
                                u, 2 * lo * lo, 2 * hi * hi));
}

std::array<int, 2> side_cell(int n, Side s, int t) {
  switch (s) {
  case Side::S: return {0, t};
  case Side::E: return {t, n - 1};
  case Side::N: return {n - 1, n - 1 - t};
  case Side::W: return {n - 1 - t, 0};
  }
  return {0, 0};
}

int BlockGrid::corner(int f, Corner c) const {
  const auto ij = side_cell(n, static_cast<Side>(c), 0);
  return node(f, ij[0], ij[1]);
}

std::vector<int> BlockGrid::side_nodes(int f, Side s) const {
  std::vector<int> out(n);
  for (int t = 0; t < n; ++t) {
    const auto ij = side_cell(n, s, t);
    out[t] = node(f, ij[0], ij[1]);
  }
  return out;
}

std::array<int, 3> BlockGrid::triangle(std::size_t t) const {
  const std::size_t u = static_cast<std::size_t>(triangles_per_fragment());
  const int f = static_cast<int>(t / u);
  const int local = static_cast<int>(t % u);
  const int cell = local / 2;
  const int i = cell / (n - 1), j = cell % (n - 1);
  if (local % 2 == 0) return {node(f, i, j), node(f, i, j + 1), node(f, i + 1, j)};
  return {node(f, i + 1, j + 1), node(f, i + 1, j), node(f, i, j + 1)};
}

std::vector<std::array<int, 3>> BlockGrid::triangles() const {
  std::vector<std::array<int, 3>> out;
  out.reserve(num_triangles());
  for (int f = 0; f < num_fragments(); ++f)
    for (int i = 0; i + 1 < n; ++i)
      for (int j = 0; j + 1 < n; ++j) {
        out.push_back({node(f, i, j), node(f, i, j + 1), node(f, i + 1, j)});
        out.push_back({node(f, i + 1, j + 1), node(f, i + 1, j), node(f, i, j + 1)});
      }
  return out;
}

namespace {

bool is_border(int n, int i, int j) { return i == 0 || j == 0 || i == n - 1 || j == n - 1; }

} // namespace

void index_nodes(BlockGrid& grid) {
  const int nn = grid.num_nodes();
  const std::size_t per = static_cast<std::size_t>(grid.n) * grid.n;
  if (grid.n < 2 || grid.fragment_nodes.size() != grid.fragments.size() * per)
    throw std::invalid_argument("index_nodes: fragment_nodes does not hold n·n nodes per fragment");
  for (int v : grid.fragment_nodes)
    if (v < 0 || v >= nn) throw std::invalid_argument("index_nodes: node index out of range");
  grid.on_skeleton.assign(nn, 0);
  std::vector<int> count(nn + 1, 0), last(nn, -1);
  for (int f = 0; f < grid.num_fragments(); ++f)
    for (int i = 0; i < grid.n; ++i)
      for (int j = 0; j < grid.n; ++j) {
        const int v = grid.node(f, i, j);
        if (is_border(grid.n, i, j)) grid.on_skeleton[v] = 1;
        if (last[v] != f) {
          last[v] = f;
          ++count[v + 1];
        }
      }
  for (int v = 0; v < nn; ++v)
    count[v + 1] += count[v];
  grid.node_fragment_offsets = count;
  grid.node_fragment_list.assign(count[nn], -1);
  std::fill(last.begin(), last.end(), -1);
  // Fragments are visited in increasing order, so each node's list comes out sorted.
  for (int f = 0; f < grid.num_fragments(); ++f)
    for (std::size_t k = 0; k < per; ++k) {
      const int v = grid.fragment_nodes[f * per + k];
      if (last[v] != f) {
        last[v] = f;
        grid.node_fragment_list[count[v]++] = f;
      }
    }
}

namespace {

/// The per-node arrays against the node count, and every node used by some fragment at a finite position; `refs`:
/// per node, how many fragment entries name it. The first problem, or empty.
std::string check_node_arrays(const BlockGrid& grid, std::vector<int>& refs) {
  const int n = grid.n;
  const int nf = grid.num_fragments();
  const int nn = grid.num_nodes();
  const std::size_t per = static_cast<std::size_t>(n) * n;
  if (grid.fragment_nodes.size() != static_cast<std::size_t>(nf) * per)
    return "fragment_nodes holds " + std::to_string(grid.fragment_nodes.size()) +
           " entries, expected N_B·n² = " + std::to_string(static_cast<std::size_t>(nf) * per);
  if (grid.depth.size() != grid.xy.size() || grid.on_skeleton.size() != grid.xy.size() ||
      grid.source_node.size() != grid.xy.size())
    return "per-node arrays (depth, on_skeleton, source_node) do not match the node count";
  if (grid.node_fragment_offsets.size() != static_cast<std::size_t>(nn) + 1)
    return "node_fragment_offsets has the wrong size";
  refs.assign(nn, 0);
  for (std::size_t k = 0; k < grid.fragment_nodes.size(); ++k) {
    const int v = grid.fragment_nodes[k];
    if (v < 0 || v >= nn) return "fragment " + std::to_string(k / per) + " names node " + std::to_string(v);
    ++refs[v];
  }
  for (int v = 0; v < nn; ++v) {
    if (refs[v] == 0) return "node " + std::to_string(v) + " is used by no fragment";
    if (!is_finite(grid.xy[v])) return "node " + std::to_string(v) + " has a non-finite position";
  }
  return {};
}

/// Fragment f on its own and against its neighbours: distinct nodes, skeleton flags, unshared interior, boundary and
/// shared sides consistent. The messages are built only on failure (`own`, `theirs`, `mine`: scratch).
std::string fragment_problem(const BlockGrid& grid, const std::vector<int>& refs, int f, std::vector<int>& own,
                             std::vector<int>& theirs, std::vector<int>& mine) {
  const int n = grid.n;
  const int nf = grid.num_fragments();
  const std::size_t per = static_cast<std::size_t>(n) * n;
  const auto fs = [f] { return "fragment " + std::to_string(f); };
  // Distinct nodes inside one fragment (so the four corners are distinct too).
  own.assign(grid.fragment_nodes.begin() + f * per, grid.fragment_nodes.begin() + (f + 1) * per);
  std::sort(own.begin(), own.end());
  if (std::adjacent_find(own.begin(), own.end()) != own.end()) return fs() + " references a node twice";
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int v = grid.node(f, i, j);
      const bool border = is_border(n, i, j);
      if (border != (grid.on_skeleton[v] != 0))
        return fs() + " node (" + std::to_string(i) + "," + std::to_string(j) + ") has a wrong on_skeleton flag";
      if (!border && refs[v] != 1)
        return fs() + " interior node (" + std::to_string(i) + "," + std::to_string(j) + ") is shared";
    }
  for (int k = 0; k < 4; ++k) {
    const FragmentSide& s = grid.fragments[f].sides[k];
    const auto ss = [&] { return fs() + " side " + side_letter(static_cast<Side>(k)); };
    mine = grid.side_nodes(f, static_cast<Side>(k));
    if (s.neighbour < 0) {
      if (s.neighbour != -1) return ss() + " has neighbour " + std::to_string(s.neighbour);
      if (s.kind == BoundaryKind::Interior) return ss() + " is on the boundary but has kind Interior";
      for (int t = 1; t + 1 < n; ++t)
        if (refs[mine[t]] != 1) return ss() + " is a boundary side whose nodes other fragments share";
      continue;
    }
    if (s.neighbour >= nf) return ss() + " names neighbour " + std::to_string(s.neighbour);
    if (s.kind != BoundaryKind::Interior) return ss() + " is shared but has a boundary kind";
    const FragmentSide& back = grid.fragments[s.neighbour].sides[static_cast<int>(s.neighbour_side)];
    if (back.neighbour != f || static_cast<int>(back.neighbour_side) != k)
      return ss() + ": neighbour relation is not mutual";
    if (back.reversed != s.reversed) return ss() + ": the two sides disagree about the direction";
    theirs = grid.side_nodes(s.neighbour, s.neighbour_side);
    if (s.reversed) std::reverse(theirs.begin(), theirs.end());
    if (theirs != mine)
      return ss() + ": shared side nodes differ from the neighbour's (or the direction flag is wrong)";
    for (int t = 1; t + 1 < n; ++t)
      if (refs[mine[t]] != 2) return ss() + ": a side node is referenced by a third fragment";
  }
  return {};
}

/// fragment_problem of every fragment, in parallel: the first failing one in index order, as a sequential check would
/// report it, or empty.
std::string check_fragments(const BlockGrid& grid, const std::vector<int>& refs) {
  const int nf = grid.num_fragments();
  std::vector<std::string> problem(static_cast<std::size_t>(nf));
#pragma omp parallel
  {
    std::vector<int> own, theirs, mine;
#pragma omp for schedule(dynamic, 64)
    for (int f = 0; f < nf; ++f)
      problem[f] = fragment_problem(grid, refs, f, own, theirs, mine);
  }
  for (const std::string& p : problem)
    if (!p.empty()) return p;
  return {};
}

/// The node → fragment index against the fragments: the first problem, or empty.
std::string check_node_fragment_index(const BlockGrid& grid) {
  const int nf = grid.num_fragments();
  const int nn = grid.num_nodes();
  const std::size_t per = static_cast<std::size_t>(grid.n) * grid.n;
  for (int v = 0; v < nn; ++v) {
    const int lo = grid.node_fragment_offsets[v], hi = grid.node_fragment_offsets[v + 1];
    if (lo < 0 || hi < lo || static_cast<std::size_t>(hi) > grid.node_fragment_list.size())
      return "node_fragment_offsets is not monotone";
  }
  if (static_cast<std::size_t>(grid.node_fragment_offsets[nn]) != grid.node_fragment_list.size())
    return "node_fragment_list has the wrong size";
  std::vector<int> cursor(grid.node_fragment_offsets.begin(), grid.node_fragment_offsets.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (std::size_t k = 0; k < per; ++k) {
      const int v = grid.fragment_nodes[f * per + k];
      if (cursor[v] >= grid.node_fragment_offsets[v + 1] || grid.node_fragment_list[cursor[v]] != f)
        return "node " + std::to_string(v) + ": node → fragment index does not match the fragments";
      ++cursor[v];
    }
  return {};
}

/// The first triangle that is not counter-clockwise (found in parallel), or empty.
std::string check_orientation(const BlockGrid& grid) {
  const long long nt = static_cast<long long>(grid.num_triangles());
  long long first_cw = nt;
#pragma omp parallel for schedule(static) reduction(min : first_cw)
  for (long long t = 0; t < nt; ++t) {
    const auto tri = grid.triangle(static_cast<std::size_t>(t));
    if (!(orient2d(grid.xy[tri[0]], grid.xy[tri[1]], grid.xy[tri[2]]) > 0.0)) first_cw = std::min(first_cw, t);
  }
  if (first_cw < nt)
    return "triangle " + std::to_string(first_cw) + " (fragment " +
           std::to_string(first_cw / static_cast<long long>(grid.triangles_per_fragment())) +
           ") is not counter-clockwise";
  return {};
}

/// Folds: every triangle counter-clockwise, and still two of them may cover the same area where the grid boundary
/// crosses another part of the grid (mesh/embedding.hpp). check_embedding's result goes into `ec`.
std::string check_folds(const BlockGrid& grid, EmbeddingCheck& ec) {
  const std::vector<std::array<int, 3>> tris = grid.triangles();
  ec = check_embedding(grid.xy, tris);
  if (ec.unfolded()) return {};
  if (!ec.overlapping.empty()) {
    const auto [i, j] = ec.overlapping.front();
    const Vec2 c = (grid.xy[tris[i][0]] + grid.xy[tris[i][1]] + grid.xy[tris[i][2]]) / 3.0;
    return fmt::format("the grid folds over itself: {} pairs of triangles overlap, the first triangles {} and {} "
                       "near ({:.1f}, {:.1f})",
                       ec.overlapping.size(), i, j, c.x, c.y);
  }
  const Vec2 c = grid.xy[ec.bad_vertices.front()];
  return fmt::format("the grid folds over itself around {}node {} at ({:.1f}, {:.1f}): its triangles turn through "
                     "{:.6f} degrees there",
                     ec.bad_on_boundary.front() ? "boundary " : "", ec.bad_vertices.front(), c.x, c.y,
                     ec.bad_angle_sums.front() * 180.0 / 3.14159265358979323846);
}

/// Distinct positions: two nodes on one point tangle nothing, yet solvers and mesh readers refuse the grid.
std::string check_distinct_positions(const BlockGrid& grid) {
  const int nn = grid.num_nodes();
  std::vector<int> order(static_cast<std::size_t>(nn));
  for (int v = 0; v < nn; ++v)
    order[v] = v;
  const auto before = [&](int a, int b) {
    const Vec2 pa = grid.xy[a], pb = grid.xy[b];
    return pa.x != pb.x ? pa.x < pb.x : (pa.y != pb.y ? pa.y < pb.y : a < b);
  };
  // A strict total order (ties by index), so two sorted halves merged give the one sorted order.
  const auto mid = order.begin() + nn / 2;
  run_side_by_side([&] { std::sort(order.begin(), mid, before); }, [&] { std::sort(mid, order.end(), before); });
  std::inplace_merge(order.begin(), mid, order.end(), before);
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    const Vec2 pa = grid.xy[order[k]], pb = grid.xy[order[k + 1]];
    if (pa.x == pb.x && pa.y == pb.y)
      return "nodes " + std::to_string(order[k]) + " and " + std::to_string(order[k + 1]) + " share one position";
  }
  return {};
}

} // namespace

std::string check_block_grid(const BlockGrid& grid, EmbeddingCheck* embedding) {
  if (grid.n < 2) return "n = " + std::to_string(grid.n) + " < 2";
  std::vector<int> refs;
  std::string problem = check_node_arrays(grid, refs);
  if (problem.empty()) problem = check_fragments(grid, refs);
  if (problem.empty()) problem = check_node_fragment_index(grid);
  if (problem.empty()) problem = check_orientation(grid);
  if (!problem.empty()) return problem;
  EmbeddingCheck own;
  problem = check_folds(grid, embedding ? *embedding : own);
  if (problem.empty()) problem = check_distinct_positions(grid);
  return problem;
}

OceanMesh to_ocean_mesh(const BlockGrid& grid) {
  OceanMesh mesh;
  mesh.title = grid.title;
  mesh.crs = grid.crs;
  mesh.xy = grid.xy;
  mesh.depth = grid.depth;
  mesh.triangles = grid.triangles();
  // Kind of every fine boundary edge, keyed by its directed node pair (domain on the left, as in the fragment).
  std::unordered_map<std::uint64_t, BoundaryKind> kinds;
  auto key = [](int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); };
  for (int f = 0; f < grid.num_fragments(); ++f)
    for (int k = 0; k < 4; ++k) {
      const FragmentSide& s = grid.fragments[f].sides[k];
      if (s.neighbour >= 0) continue;
      const std::vector<int> nodes = grid.side_nodes(f, static_cast<Side>(k));
      for (int t = 0; t + 1 < grid.n; ++t)
        kinds[key(nodes[t], nodes[t + 1])] = s.kind;
    }
  std::vector<BoundaryEdge> edges = boundary_edges(mesh);
  for (BoundaryEdge& e : edges) {
    const auto it = kinds.find(key(e.a, e.b));
    if (it == kinds.end())
      throw std::invalid_argument("to_ocean_mesh: boundary edge " + std::to_string(e.a) + "-" + std::to_string(e.b) +
                                  " is on no fragment boundary side");
    e.kind = it->second;
    e.segment = -1;
  }
  mesh.segments = segments_from_edges(mesh, edges);
  return mesh;
}

} // namespace bsgen
