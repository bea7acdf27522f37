#include "bsgen/refine/structured_refinement.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <exception>
#include <string>

#include "bsgen/core/error.hpp"
#include "bsgen/metrics/quad_quality.hpp"

namespace bsgen {

namespace {

/// Local triangles of an n×n fragment-frame grid (node i·n + j), in BlockGrid order.
std::vector<std::array<int, 3>> local_triangles(int n) {
  std::vector<std::array<int, 3>> tris;
  tris.reserve(2 * (n - 1) * (n - 1));
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j;
      tris.push_back({a, a + 1, a + n});
      tris.push_back({a + n + 1, a + n, a + 1});
    }
  return tris;
}

/// True when the fragment of rotation r has a positive SE–NW split: (SW, SE, NW) and (NE, NW, SE) both CCW.
bool affine_split_valid(const std::array<Vec2, 4>& c, int r) {
  const Vec2 sw = c[r % 4], se = c[(r + 1) % 4], ne = c[(r + 2) % 4], nw = c[(r + 3) % 4];
  return orient2d(sw, se, nw) > 0.0 && orient2d(ne, nw, se) > 0.0;
}

/// Throws as refine_blocks documents for an n out of range, invalid repair_dmo parameters, or a depth array of the
/// wrong size.
void check_refinement_input(const QuadMesh& mesh, const RefinementOptions& options) {
  const int n = options.n;
  if (n < 2) throw OptionError("refinement: nodes per block edge must be at least 2, got " + std::to_string(n));
  if (n > 46341) throw OptionError("refinement: nodes per block edge too large: " + std::to_string(n));
  if (n > 2) dmo::detail::check_params(options.repair_dmo);
  if (mesh.depth.size() != mesh.xy.size())
    throw std::invalid_argument("refinement: depth has " + std::to_string(mesh.depth.size()) + " entries for " +
                                std::to_string(mesh.xy.size()) + " nodes");
}

/// The corners of every quad and whether it is convex; throws std::invalid_argument for a quad that is not simple CCW.
void quad_corners(const QuadMesh& mesh, std::vector<std::array<Vec2, 4>>& corners, std::vector<char>& convex) {
  const int nq = static_cast<int>(mesh.quads.size());
  corners.resize(nq);
  convex.resize(nq);
  for (int q = 0; q < nq; ++q) {
    corners[q] = mesh.corners(q);
    if (!is_simple_ccw_quad(corners[q]))
      throw std::invalid_argument("refinement: quad " + std::to_string(q) + " is not a simple counter-clockwise quad");
    convex[q] = is_convex(corners[q]) ? 1 : 0;
  }
}

/// The boundary kind of every (quad, side) from mesh.boundary (Interior where none applies); throws
/// std::invalid_argument for an unshared side that mesh.boundary does not list.
std::vector<std::array<BoundaryKind, 4>> side_kinds(const QuadMesh& mesh, const QuadAdjacency& adj) {
  const int nq = static_cast<int>(mesh.quads.size());
  std::vector<std::array<BoundaryKind, 4>> kind(nq);
  std::vector<std::array<char, 4>> has_kind(nq, {0, 0, 0, 0});
  for (auto& k : kind)
    k.fill(BoundaryKind::Interior);
  for (const QuadBoundaryEdge& e : mesh.boundary) {
    if (e.quad < 0 || e.quad >= nq || e.side < 0 || e.side > 3) continue;
    const auto& v = mesh.quads[e.quad];
    if (v[e.side] != e.a || v[(e.side + 1) % 4] != e.b || adj.neighbour[e.quad][e.side] >= 0) continue;
    kind[e.quad][e.side] = e.kind;
    has_kind[e.quad][e.side] = 1;
  }
  for (int q = 0; q < nq; ++q)
    for (int k = 0; k < 4; ++k)
      if (adj.neighbour[q][k] < 0 && !has_kind[q][k])
        throw std::invalid_argument("refinement: unshared side " + std::to_string(k) + " of quad " + std::to_string(q) +
                                    " is not listed in the boundary");
  return kind;
}

/// The global node numbering (refine_blocks' contract): corners, the n − 2 inner nodes of each coarse edge, then the
/// (n − 2)² interior nodes of each fragment.
struct NodeNumbering {
  int n = 0;
  int inner = 0;                             ///< n − 2 nodes inside each coarse edge
  int edge_base = 0;                         ///< first edge node
  int interior_base = 0;                     ///< first fragment-interior node
  long long n_interior = 0;                  ///< interior nodes per fragment
  long long total = 0;                       ///< all nodes
  std::vector<int> corner_id;                ///< per quad-mesh node: its grid node, −1 when no quad uses it
  std::vector<std::array<int, 4>> edge_of;   ///< per (quad, side): its coarse edge
  std::vector<std::array<char, 4>> forward;  ///< per (quad, side): whether it runs in its edge's direction
  std::vector<std::array<int, 2>> edge_ends; ///< per coarse edge: its end nodes in the quad mesh

  /// Global node of canonical-frame border position (i, j) of quad q.
  int border_node(const QuadMesh& mesh, int q, int i, int j) const {
    const auto& v = mesh.quads[q];
    int side, t;
    if (i == 0) {
      if (j == 0) return corner_id[v[0]];
      if (j == n - 1) return corner_id[v[1]];
      side = 0, t = j;
    } else if (i == n - 1) {
      if (j == n - 1) return corner_id[v[2]];
      if (j == 0) return corner_id[v[3]];
      side = 2, t = n - 1 - j;
    } else if (j == n - 1) {
      side = 1, t = i;
    } else {
      side = 3, t = n - 1 - i;
    }
    const int along = forward[q][side] ? t : n - 1 - t;
    return edge_base + edge_of[q][side] * inner + along - 1;
  }
};

/// Numbers the nodes of the refinement of `mesh` into fragments of n × n; throws OptionError when they exceed the
/// int index range.
NodeNumbering number_nodes(const QuadMesh& mesh, const QuadAdjacency& adj, int n) {
  const int nq = static_cast<int>(mesh.quads.size());
  NodeNumbering num;
  num.corner_id.assign(mesh.num_nodes(), -1);
  for (const auto& v : mesh.quads)
    for (int c : v)
      num.corner_id[c] = 0;
  int n_corners = 0;
  for (int& id : num.corner_id)
    if (id == 0) id = n_corners++;

  num.edge_of.resize(nq);
  num.forward.resize(nq);
  for (int q = 0; q < nq; ++q)
    for (int k = 0; k < 4; ++k) {
      const int nb = adj.neighbour[q][k];
      if (nb < 0 || q < nb) {
        num.edge_of[q][k] = static_cast<int>(num.edge_ends.size());
        num.forward[q][k] = 1;
        num.edge_ends.push_back({mesh.quads[q][k], mesh.quads[q][(k + 1) % 4]});
      }
    }
  for (int q = 0; q < nq; ++q)
    for (int k = 0; k < 4; ++k) {
      const int nb = adj.neighbour[q][k];
      if (nb >= 0 && q > nb) {
        num.edge_of[q][k] = num.edge_of[nb][adj.neighbour_side[q][k]];
        num.forward[q][k] = 0;
      }
    }

  num.n = n;
  num.inner = n - 2;
  num.n_interior = static_cast<long long>(n - 2) * (n - 2);
  num.total = n_corners + static_cast<long long>(num.edge_ends.size()) * num.inner + nq * num.n_interior;
  if (num.total > INT_MAX || static_cast<long long>(nq) * n * n > INT_MAX)
    throw OptionError("refinement: " + std::to_string(num.total) + " nodes exceed the index range");
  num.edge_base = n_corners;
  num.interior_base = n_corners + static_cast<int>(num.edge_ends.size()) * num.inner;
  return num;
}

/// The grid with its arrays sized and the shared nodes placed: the corners at the quad nodes, the edge nodes evenly
/// between their edge's ends (position and depth).
BlockGrid grid_with_shared_nodes(const QuadMesh& mesh, const NodeNumbering& num) {
  const int n = num.n, nq = static_cast<int>(mesh.quads.size());
  BlockGrid grid;
  grid.title = mesh.title;
  grid.crs = mesh.crs;
  grid.n = n;
  grid.fragments.resize(nq);
  grid.fragment_nodes.assign(static_cast<std::size_t>(nq) * n * n, -1);
  grid.xy.resize(num.total);
  grid.depth.resize(num.total);
  grid.source_node.assign(num.total, -1);
  for (int v = 0; v < static_cast<int>(num.corner_id.size()); ++v)
    if (num.corner_id[v] >= 0) {
      grid.xy[num.corner_id[v]] = mesh.xy[v];
      grid.depth[num.corner_id[v]] = mesh.depth[v];
      grid.source_node[num.corner_id[v]] = v;
    }
  const double inv = 1.0 / (n - 1);
  for (std::size_t e = 0; e < num.edge_ends.size(); ++e) {
    const int a = num.edge_ends[e][0], b = num.edge_ends[e][1];
    for (int t = 1; t + 1 < n; ++t) {
      const double s = t * inv;
      const int id = num.edge_base + static_cast<int>(e) * num.inner + t - 1;
      grid.xy[id] = mesh.xy[a] * (1.0 - s) + mesh.xy[b] * s;
      grid.depth[id] = mesh.depth[a] * (1.0 - s) + mesh.depth[b] * s;
    }
  }
  return grid;
}

/// Places the interior nodes of every block (header: bilinear, or repaired where poor) and picks its rotation.
class BlockPlacer {
public:
  BlockPlacer(const QuadMesh& mesh, const RefinementOptions& options, const NodeNumbering& num,
              const std::vector<std::array<Vec2, 4>>& corners, const std::vector<char>& convex)
      : mesh_(mesh), options_(options), num_(num), corners_(corners), convex_(convex), n_(options.n),
        inv_(1.0 / (options.n - 1)), local_tris_(local_triangles(options.n)),
        local_rings_(build_one_rings(options.n * options.n, local_tris_)), local_free_(interior_nodes(options.n)),
        solver_(local_rings_, local_free_), dmo_params_(options.repair_dmo) {
    dmo_params_.compute_stats = false;
  }

  /// Every block, in parallel; the first exception a block throws is rethrown after all.
  void place_all(BlockGrid& grid, std::vector<BlockChoice>& choices) const {
    const int nq = static_cast<int>(mesh_.quads.size());
    std::exception_ptr failure;
#pragma omp parallel
    {
      std::vector<Vec2> g(static_cast<std::size_t>(n_) * n_);
      std::array<std::vector<Vec2>, 2> repaired{std::vector<Vec2>(g.size()), std::vector<Vec2>(g.size())};
#pragma omp for schedule(dynamic, 16)
      for (int q = 0; q < nq; ++q) {
        try {
          place(q, grid, g, repaired, choices[q]);
        } catch (...) {
#pragma omp critical(bsgen_refine_failure)
          if (!failure) failure = std::current_exception();
        }
      }
    }
    if (failure) std::rethrow_exception(failure);
  }

private:
  static std::vector<int> interior_nodes(int n) {
    std::vector<int> free;
    for (int i = 1; i + 1 < n; ++i)
      for (int j = 1; j + 1 < n; ++j)
        free.push_back(i * n + j);
    return free;
  }

  /// Block q: its placements compared, its rotation chosen, its fragment written (`g`, `repaired`: scratch).
  void place(int q, BlockGrid& grid, std::vector<Vec2>& g, std::array<std::vector<Vec2>, 2>& repaired,
             BlockChoice& ch) const {
    const std::array<Vec2, 4>& c = corners_[q];
    bilinear(q, grid, g);
    std::array<TriangulationQuality, 2> qual;
    std::array<bool, 2> rep{false, false};
    qual[0] = structured_quality(g, n_, 0);
    qual[1] = structured_quality(g, n_, 1);
    // Repair only blocks whose better bilinear orientation is poor, and there each poor orientation.
    const bool poor_block = !(std::max(qual[0].min, qual[1].min) >= options_.repair_below);
    for (int r = 0; r < 2 && poor_block; ++r) {
      if (qual[r].min >= options_.repair_below || n_ <= 2 || !affine_split_valid(c, r)) continue;
      rep[r] = repair(c, r, g, repaired[r], qual[r]);
    }
    ch.convex = convex_[q] != 0;
    const int r = choose_rotation(q, qual, ch);
    ch.repaired = rep[r];
    write_fragment(q, r, rep[r] ? &repaired[r] : nullptr, g, grid);
  }

  /// Canonical bilinear grid of block q into `g`, its border taken from the shared nodes.
  void bilinear(int q, const BlockGrid& grid, std::vector<Vec2>& g) const {
    const int n = n_;
    const std::array<Vec2, 4>& c = corners_[q];
    for (int i = 0; i < n; ++i) {
      const double v = i * inv_;
      for (int j = 0; j < n; ++j) {
        Vec2& p = g[static_cast<std::size_t>(i) * n + j];
        if (i == 0 || j == 0 || i == n - 1 || j == n - 1) {
          p = grid.xy[num_.border_node(mesh_, q, i, j)];
        } else {
          const double u = j * inv_;
          p = (c[0] * (1.0 - u) + c[1] * u) * (1.0 - v) + (c[3] * (1.0 - u) + c[2] * u) * v;
        }
      }
    }
  }

  /// The repair of rotation r into `f` (fragment frame): piecewise-affine placement over the SE–NW diagonal, the
  /// border from `g`, then DMO. Whether it beats `qual`, which it then replaces.
  bool repair(const std::array<Vec2, 4>& c, int r, const std::vector<Vec2>& g, std::vector<Vec2>& f,
              TriangulationQuality& qual) const {
    const int n = n_;
    const double inv = inv_;
    const Vec2 sw = c[r], se = c[(r + 1) % 4], ne = c[(r + 2) % 4], nw = c[(r + 3) % 4];
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        Vec2& p = f[static_cast<std::size_t>(i) * n + j];
        if (i == 0 || j == 0 || i == n - 1 || j == n - 1) {
          const auto ij = canonical_cell(n, r, i, j);
          p = g[static_cast<std::size_t>(ij[0]) * n + ij[1]];
        } else if (i + j <= n - 1) {
          p = sw + (se - sw) * (j * inv) + (nw - sw) * (i * inv);
        } else {
          p = ne + (nw - ne) * ((n - 1 - j) * inv) + (se - ne) * ((n - 1 - i) * inv);
        }
      }
    solver_.optimize(std::span<Vec2>(f), dmo::MeanRatio{}, dmo_params_);
    const TriangulationQuality fixed = structured_quality(f, n, 0);
    if (!better_quality(fixed, qual)) return false;
    qual = fixed;
    return true;
  }

  /// The rotation of block q by options.orientation, overridden where that one has an inverted triangle and the
  /// other has none (ch.rotation, chosen, other, rule_overridden set). Throws InputError when neither is valid.
  int choose_rotation(int q, const std::array<TriangulationQuality, 2>& qual, BlockChoice& ch) const {
    int r = 0;
    switch (options_.orientation) {
    case OrientationRule::MeanRatio: r = better_quality(qual[1], qual[0]) ? 1 : 0; break;
    case OrientationRule::MaxAngle: r = max_angle_rotation(corners_[q]); break;
    case OrientationRule::First: r = 0; break;
    }
    if (!(qual[r].min > 0.0) && qual[1 - r].min > 0.0) {
      r = 1 - r;
      ch.rule_overridden = true;
    }
    // The guarantee: no inverted or degenerate triangle. ch.chosen was computed from exactly the final positions
    // with each triangle's vertices in its BlockGrid order, so min > 0 means orient2d > 0 for all of them.
    if (!(qual[r].min > 0.0))
      throw InputError("", 0,
                       "refinement: block " + std::to_string(q) +
                           " cannot be triangulated without an inverted triangle (quad too thin or degenerate)");
    ch.rotation = r;
    ch.chosen = qual[r];
    ch.other = qual[1 - r];
    return r;
  }

  /// Fragment q of rotation r: its node indices, and its interior nodes' positions (from `repaired`, in the fragment
  /// frame, when given, else from the canonical `g`) and bilinear depths.
  void write_fragment(int q, int r, const std::vector<Vec2>* repaired, const std::vector<Vec2>& g,
                      BlockGrid& grid) const {
    const int n = n_;
    Fragment& frag = grid.fragments[q];
    frag.quad = q;
    frag.rotation = r;
    int* out = grid.fragment_nodes.data() + static_cast<std::size_t>(q) * n * n;
    const std::array<double, 4> d = {mesh_.depth[mesh_.quads[q][0]], mesh_.depth[mesh_.quads[q][1]],
                                     mesh_.depth[mesh_.quads[q][2]], mesh_.depth[mesh_.quads[q][3]]};
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const auto ij = canonical_cell(n, r, i, j);
        const int ci = ij[0], cj = ij[1];
        if (ci == 0 || cj == 0 || ci == n - 1 || cj == n - 1) {
          out[i * n + j] = num_.border_node(mesh_, q, ci, cj);
          continue;
        }
        const int id = num_.interior_base + static_cast<int>(q * num_.n_interior) + (i - 1) * (n - 2) + (j - 1);
        out[i * n + j] = id;
        grid.xy[id] =
            repaired ? (*repaired)[static_cast<std::size_t>(i) * n + j] : g[static_cast<std::size_t>(ci) * n + cj];
        const double u = cj * inv_, v = ci * inv_;
        grid.depth[id] = (d[0] * (1.0 - u) + d[1] * u) * (1.0 - v) + (d[3] * (1.0 - u) + d[2] * u) * v;
      }
  }

  const QuadMesh& mesh_;
  const RefinementOptions& options_;
  const NodeNumbering& num_;
  const std::vector<std::array<Vec2, 4>>& corners_;
  const std::vector<char>& convex_;
  const int n_;
  const double inv_;
  // The repair's DMO solver on the local fragment-frame grid (same connectivity for every block).
  const std::vector<std::array<int, 3>> local_tris_;
  const OneRings local_rings_;
  const std::vector<int> local_free_;
  const DmoSolver solver_;
  DmoParams dmo_params_;
};

/// The fragments' sides, once every fragment's rotation is known: neighbour, its side and direction, or the boundary
/// kind.
void link_sides(BlockGrid& grid, const QuadMesh& mesh, const QuadAdjacency& adj,
                const std::vector<std::array<BoundaryKind, 4>>& kind) {
  for (int q = 0; q < static_cast<int>(mesh.quads.size()); ++q) {
    Fragment& frag = grid.fragments[q];
    for (int k = 0; k < 4; ++k) {
      const int s = (frag.rotation + k) % 4;
      FragmentSide& side = frag.sides[k];
      const int nb = adj.neighbour[q][s];
      if (nb < 0) {
        side.neighbour = -1;
        side.kind = kind[q][s];
        continue;
      }
      side.neighbour = nb;
      side.neighbour_side = static_cast<Side>((adj.neighbour_side[q][s] - grid.fragments[nb].rotation + 4) % 4);
      side.kind = BoundaryKind::Interior;
      // Both fragments run their sides counter-clockwise, so the shared edge is traversed in opposite directions:
      // this fragment's side starts where the neighbour's ends.
      side.reversed = mesh.quads[q][s] == mesh.quads[nb][(adj.neighbour_side[q][s] + 1) % 4];
    }
  }
}

/// The report: the per-block choices, their counts and the quality over all blocks.
void summarise(std::vector<BlockChoice> choices, RefinementResult& rep) {
  const int nq = static_cast<int>(choices.size());
  rep = RefinementResult{};
  double lo = INFINITY, sum = 0.0;
  for (const BlockChoice& ch : choices) {
    rep.nonconvex_blocks += ch.convex ? 0 : 1;
    rep.repaired_blocks += ch.repaired ? 1 : 0;
    rep.rotated_blocks += ch.rotation == 1 ? 1 : 0;
    rep.overridden_blocks += ch.rule_overridden ? 1 : 0;
    lo = std::min(lo, ch.chosen.min);
    sum += ch.chosen.mean;
  }
  rep.quality = nq ? TriangulationQuality{lo, sum / nq} : TriangulationQuality{};
  rep.blocks = std::move(choices);
}

} // namespace

BlockGrid refine_blocks(const QuadMesh& mesh, const RefinementOptions& options, RefinementResult* report) {
  const auto t_start = std::chrono::steady_clock::now();
  check_refinement_input(mesh, options);
  const QuadAdjacency adj = quad_adjacency(mesh);
  std::vector<std::array<Vec2, 4>> corners;
  std::vector<char> convex;
  quad_corners(mesh, corners, convex);
  const std::vector<std::array<BoundaryKind, 4>> kind = side_kinds(mesh, adj);
  const NodeNumbering num = number_nodes(mesh, adj, options.n);
  BlockGrid grid = grid_with_shared_nodes(mesh, num);
  std::vector<BlockChoice> choices(mesh.quads.size());
  BlockPlacer(mesh, options, num, corners, convex).place_all(grid, choices);
  link_sides(grid, mesh, adj, kind);
  index_nodes(grid);
  if (report) {
    summarise(std::move(choices), *report);
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  }
  return grid;
}

} // namespace bsgen
