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

struct Layout {
  int n = 0;
  int inner = 0;         ///< n − 2 nodes inside each coarse edge
  int edge_base = 0;     ///< first edge node
  int interior_base = 0; ///< first fragment-interior node
};

} // namespace

BlockGrid refine_blocks(const QuadMesh& mesh, const RefinementOptions& options, RefinementReport* report) {
  const auto t_start = std::chrono::steady_clock::now();
  const int n = options.n;
  if (n < 2) throw OptionError("refinement: nodes per block edge must be at least 2, got " + std::to_string(n));
  if (n > 46341) throw OptionError("refinement: nodes per block edge too large: " + std::to_string(n));
  if (n > 2) dmo::detail::check_params(options.repair_dmo);
  if (mesh.depth.size() != mesh.xy.size())
    throw std::invalid_argument("refinement: depth has " + std::to_string(mesh.depth.size()) + " entries for " +
                                std::to_string(mesh.xy.size()) + " nodes");
  const int nq = static_cast<int>(mesh.quads.size());
  const QuadAdjacency adj = quad_adjacency(mesh);

  std::vector<std::array<Vec2, 4>> corners(nq);
  std::vector<char> convex(nq);
  for (int q = 0; q < nq; ++q) {
    corners[q] = mesh.corners(q);
    if (!is_simple_ccw_quad(corners[q]))
      throw std::invalid_argument("refinement: quad " + std::to_string(q) + " is not a simple counter-clockwise quad");
    convex[q] = is_convex(corners[q]) ? 1 : 0;
  }

  // Boundary kinds per (quad, side).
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

  // Node numbering: corners, edge nodes, interior nodes.
  std::vector<int> corner_id(mesh.num_nodes(), -1);
  for (const auto& v : mesh.quads)
    for (int c : v)
      corner_id[c] = 0;
  int n_corners = 0;
  for (int& id : corner_id)
    if (id == 0) id = n_corners++;

  std::vector<std::array<int, 4>> edge_of(nq);
  std::vector<std::array<char, 4>> forward(nq);
  std::vector<std::array<int, 2>> edge_ends;
  for (int q = 0; q < nq; ++q)
    for (int k = 0; k < 4; ++k) {
      const int nb = adj.neighbour[q][k];
      if (nb < 0 || q < nb) {
        edge_of[q][k] = static_cast<int>(edge_ends.size());
        forward[q][k] = 1;
        edge_ends.push_back({mesh.quads[q][k], mesh.quads[q][(k + 1) % 4]});
      }
    }
  for (int q = 0; q < nq; ++q)
    for (int k = 0; k < 4; ++k) {
      const int nb = adj.neighbour[q][k];
      if (nb >= 0 && q > nb) {
        edge_of[q][k] = edge_of[nb][adj.neighbour_side[q][k]];
        forward[q][k] = 0;
      }
    }

  Layout lay;
  lay.n = n;
  lay.inner = n - 2;
  const long long n_interior = static_cast<long long>(n - 2) * (n - 2);
  const long long total = n_corners + static_cast<long long>(edge_ends.size()) * lay.inner + nq * n_interior;
  if (total > INT_MAX || static_cast<long long>(nq) * n * n > INT_MAX)
    throw OptionError("refinement: " + std::to_string(total) + " nodes exceed the index range");
  lay.edge_base = n_corners;
  lay.interior_base = n_corners + static_cast<int>(edge_ends.size()) * lay.inner;

  BlockGrid grid;
  grid.title = mesh.title;
  grid.crs = mesh.crs;
  grid.n = n;
  grid.fragments.resize(nq);
  grid.fragment_nodes.assign(static_cast<std::size_t>(nq) * n * n, -1);
  grid.xy.resize(total);
  grid.depth.resize(total);
  grid.source_node.assign(total, -1);
  for (int v = 0; v < static_cast<int>(corner_id.size()); ++v)
    if (corner_id[v] >= 0) {
      grid.xy[corner_id[v]] = mesh.xy[v];
      grid.depth[corner_id[v]] = mesh.depth[v];
      grid.source_node[corner_id[v]] = v;
    }
  const double inv = 1.0 / (n - 1);
  for (std::size_t e = 0; e < edge_ends.size(); ++e) {
    const int a = edge_ends[e][0], b = edge_ends[e][1];
    for (int t = 1; t + 1 < n; ++t) {
      const double s = t * inv;
      const int id = lay.edge_base + static_cast<int>(e) * lay.inner + t - 1;
      grid.xy[id] = mesh.xy[a] * (1.0 - s) + mesh.xy[b] * s;
      grid.depth[id] = mesh.depth[a] * (1.0 - s) + mesh.depth[b] * s;
    }
  }

  // Global node of canonical-frame border position (i, j) of quad q.
  auto border_node = [&](int q, int i, int j) -> int {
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
    return lay.edge_base + edge_of[q][side] * lay.inner + along - 1;
  };

  // The repair's DMO solver on the local fragment-frame grid (same connectivity for every block).
  const std::vector<std::array<int, 3>> local_tris = local_triangles(n);
  std::vector<int> local_free;
  for (int i = 1; i + 1 < n; ++i)
    for (int j = 1; j + 1 < n; ++j)
      local_free.push_back(i * n + j);
  const OneRings local_rings = build_one_rings(n * n, local_tris);
  const DmoSolver solver(local_rings, local_free);
  DmoParams dmo_params = options.repair_dmo;
  dmo_params.compute_stats = false;

  std::vector<BlockChoice> choices(nq);
  std::exception_ptr failure;
#pragma omp parallel
  {
    std::vector<Vec2> g(static_cast<std::size_t>(n) * n);
    std::array<std::vector<Vec2>, 2> repaired{std::vector<Vec2>(g.size()), std::vector<Vec2>(g.size())};
#pragma omp for schedule(dynamic, 16)
    for (int q = 0; q < nq; ++q) {
      try {
        const std::array<Vec2, 4>& c = corners[q];
        // Canonical bilinear grid, its border taken from the shared nodes.
        for (int i = 0; i < n; ++i) {
          const double v = i * inv;
          for (int j = 0; j < n; ++j) {
            Vec2& p = g[static_cast<std::size_t>(i) * n + j];
            if (i == 0 || j == 0 || i == n - 1 || j == n - 1) {
              p = grid.xy[border_node(q, i, j)];
            } else {
              const double u = j * inv;
              p = (c[0] * (1.0 - u) + c[1] * u) * (1.0 - v) + (c[3] * (1.0 - u) + c[2] * u) * v;
            }
          }
        }
        std::array<TriangulationQuality, 2> qual;
        std::array<bool, 2> rep{false, false};
        qual[0] = structured_quality(g, n, 0);
        qual[1] = structured_quality(g, n, 1);
        // Repair only blocks whose better bilinear orientation is poor, and there each poor orientation.
        const bool poor_block = !(std::max(qual[0].min, qual[1].min) >= options.repair_below);
        for (int r = 0; r < 2 && poor_block; ++r) {
          if (qual[r].min >= options.repair_below || n <= 2 || !affine_split_valid(c, r)) continue;
          // Piecewise-affine placement over the SE–NW diagonal in the fragment frame, then DMO.
          std::vector<Vec2>& f = repaired[r];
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
          solver.optimize(std::span<Vec2>(f), dmo::MeanRatio{}, dmo_params);
          const TriangulationQuality fixed = structured_quality(f, n, 0);
          if (better_quality(fixed, qual[r])) {
            qual[r] = fixed;
            rep[r] = true;
          }
        }

        BlockChoice& ch = choices[q];
        ch.convex = convex[q] != 0;
        int r = 0;
        switch (options.orientation) {
        case OrientationRule::MeanRatio: r = better_quality(qual[1], qual[0]) ? 1 : 0; break;
        case OrientationRule::MaxAngle: r = max_angle_rotation(c); break;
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
        ch.repaired = rep[r];

        Fragment& frag = grid.fragments[q];
        frag.quad = q;
        frag.rotation = r;
        int* out = grid.fragment_nodes.data() + static_cast<std::size_t>(q) * n * n;
        const std::array<double, 4> d = {mesh.depth[mesh.quads[q][0]], mesh.depth[mesh.quads[q][1]],
                                         mesh.depth[mesh.quads[q][2]], mesh.depth[mesh.quads[q][3]]};
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            const auto ij = canonical_cell(n, r, i, j);
            const int ci = ij[0], cj = ij[1];
            if (ci == 0 || cj == 0 || ci == n - 1 || cj == n - 1) {
              out[i * n + j] = border_node(q, ci, cj);
              continue;
            }
            const int id = lay.interior_base + static_cast<int>(q * n_interior) + (i - 1) * (n - 2) + (j - 1);
            out[i * n + j] = id;
            grid.xy[id] =
                rep[r] ? repaired[r][static_cast<std::size_t>(i) * n + j] : g[static_cast<std::size_t>(ci) * n + cj];
            const double u = cj * inv, v = ci * inv;
            grid.depth[id] = (d[0] * (1.0 - u) + d[1] * u) * (1.0 - v) + (d[3] * (1.0 - u) + d[2] * u) * v;
          }
      } catch (...) {
#pragma omp critical(bsgen_refine_failure)
        if (!failure) failure = std::current_exception();
      }
    }
  }
  if (failure) std::rethrow_exception(failure);

  // Sides, now that every fragment's rotation is known.
  for (int q = 0; q < nq; ++q) {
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
  index_nodes(grid);

  if (report) {
    RefinementReport& rep = *report;
    rep = RefinementReport{};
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
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  }
  return grid;
}

} // namespace bsgen
