#include "bsgen/examples/mesh_improve.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <tuple>

namespace bsgen {
namespace {

using Tri = std::array<int, 3>;

/// Neighbour across the edge opposite local vertex i of each triangle, −1 on the boundary.
std::vector<Tri> build_adjacency(const std::vector<Tri>& tris) {
  std::vector<std::tuple<std::uint64_t, int, int>> half; // (undirected edge key, triangle, local opposite vertex)
  half.reserve(tris.size() * 3);
  for (int t = 0; t < static_cast<int>(tris.size()); ++t)
    for (int i = 0; i < 3; ++i) {
      auto a = static_cast<std::uint32_t>(tris[t][(i + 1) % 3]);
      auto b = static_cast<std::uint32_t>(tris[t][(i + 2) % 3]);
      if (a > b) std::swap(a, b);
      half.emplace_back((static_cast<std::uint64_t>(a) << 32) | b, t, i);
    }
  std::sort(half.begin(), half.end());
  std::vector<Tri> nbr(tris.size(), Tri{-1, -1, -1});
  for (std::size_t k = 0; k + 1 < half.size(); ++k)
    if (std::get<0>(half[k]) == std::get<0>(half[k + 1])) {
      const auto [key, t, i] = half[k];
      const auto [key2, u, j] = half[k + 1];
      nbr[t][i] = u;
      nbr[u][j] = t;
      ++k;
    }
  return nbr;
}

double tri_quality(const std::vector<Vec2>& xy, const Tri& t) { return mean_ratio(xy[t[0]], xy[t[1]], xy[t[2]]); }

/// Incident triangles per node in compressed form.
struct Stars {
  std::vector<int> offset;
  std::vector<int> tri;
};

Stars build_stars(std::size_t num_nodes, const std::vector<Tri>& tris) {
  Stars s;
  s.offset.assign(num_nodes + 1, 0);
  for (const auto& t : tris)
    for (int v : t)
      ++s.offset[v + 1];
  for (std::size_t i = 0; i < num_nodes; ++i)
    s.offset[i + 1] += s.offset[i];
  s.tri.resize(s.offset.back());
  std::vector<int> fill(s.offset.begin(), s.offset.end() - 1);
  for (int t = 0; t < static_cast<int>(tris.size()); ++t)
    for (int v : tris[t])
      s.tri[fill[v]++] = t;
  return s;
}

/// Minimum quality of the star of v if v were at p (≤ 0 when some triangle would invert).
double star_quality(const std::vector<Vec2>& xy, const std::vector<Tri>& tris, const Stars& st, int v, Vec2 p) {
  double q = std::numeric_limits<double>::infinity();
  for (int k = st.offset[v]; k < st.offset[v + 1]; ++k) {
    const Tri& t = tris[st.tri[k]];
    Vec2 c[3];
    for (int i = 0; i < 3; ++i)
      c[i] = t[i] == v ? p : xy[t[i]];
    q = std::min(q, mean_ratio(c[0], c[1], c[2]));
  }
  return q;
}

/// Quality-guarded Laplacian move of v; returns true when v moved.
bool smooth_node(std::vector<Vec2>& xy, const std::vector<Tri>& tris, const Stars& st, int v) {
  const int n = st.offset[v + 1] - st.offset[v];
  if (n == 0) return false;
  Vec2 sum{};
  for (int k = st.offset[v]; k < st.offset[v + 1]; ++k) {
    const Tri& t = tris[st.tri[k]];
    for (int u : t)
      if (u != v) sum += xy[u];
  }
  const Vec2 target = sum / (2.0 * n);
  const double q0 = star_quality(xy, tris, st, v, xy[v]);
  for (double step : {1.0, 0.5, 0.25}) {
    const Vec2 p = xy[v] + step * (target - xy[v]);
    if (star_quality(xy, tris, st, v, p) > q0 + 1e-12) {
      xy[v] = p;
      return true;
    }
  }
  return false;
}

/// Derivative-free max–min search on the star of v (for the few nodes of triangles still below target).
void optimise_node(std::vector<Vec2>& xy, const std::vector<Tri>& tris, const Stars& st, int v) {
  double len = 0.0;
  int cnt = 0;
  for (int k = st.offset[v]; k < st.offset[v + 1]; ++k)
    for (int u : tris[st.tri[k]])
      if (u != v) len += distance(xy[u], xy[v]), ++cnt;
  if (cnt == 0) return;
  double step = 0.2 * len / cnt;
  double best = star_quality(xy, tris, st, v, xy[v]);
  static constexpr Vec2 kDirs[8] = {
      {1, 0},  {0.7071067811865476, 0.7071067811865476},   {0, 1},  {-0.7071067811865476, 0.7071067811865476},
      {-1, 0}, {-0.7071067811865476, -0.7071067811865476}, {0, -1}, {0.7071067811865476, -0.7071067811865476}};
  for (int it = 0; it < 40 && step > 1e-4 * len / cnt; ++it) {
    Vec2 best_p = xy[v];
    for (Vec2 d : kDirs) {
      const Vec2 p = xy[v] + step * d;
      const double q = star_quality(xy, tris, st, v, p);
      if (q > best + 1e-12) best = q, best_p = p;
    }
    if (best_p == xy[v])
      step *= 0.5;
    else
      xy[v] = best_p;
  }
}

/// One sweep of flips over all interior edges; flips when the worse triangle of the pair improves.
int flip_sweep(const std::vector<Vec2>& xy, std::vector<Tri>& tris, std::vector<Tri>& nbr) {
  int flips = 0;
  for (int t = 0; t < static_cast<int>(tris.size()); ++t) {
    for (int i = 0; i < 3; ++i) {
      const int u = nbr[t][i];
      if (u < 0 || u < t) continue; // each interior edge once per sweep (from its lower triangle)
      const int a = tris[t][i], b = tris[t][(i + 1) % 3], c = tris[t][(i + 2) % 3];
      int j = 0;
      while (nbr[u][j] != t)
        ++j;
      const int d = tris[u][j];
      if (orient2d(xy[a], xy[b], xy[d]) <= 0.0 || orient2d(xy[a], xy[d], xy[c]) <= 0.0) continue;
      const double q_old = std::min(tri_quality(xy, tris[t]), tri_quality(xy, tris[u]));
      const double q_new = std::min(mean_ratio(xy[a], xy[b], xy[d]), mean_ratio(xy[a], xy[d], xy[c]));
      if (q_new <= q_old + 1e-9) continue;
      const int tca = nbr[t][(i + 1) % 3], tab = nbr[t][(i + 2) % 3];
      const int ubd = nbr[u][(j + 1) % 3], udc = nbr[u][(j + 2) % 3];
      tris[t] = {a, b, d};
      nbr[t] = {ubd, u, tab};
      tris[u] = {a, d, c};
      nbr[u] = {udc, tca, t};
      if (ubd >= 0)
        for (int& x : nbr[ubd])
          if (x == u) x = t;
      if (tca >= 0)
        for (int& x : nbr[tca])
          if (x == t) x = u;
      ++flips;
      i = -1; // triangle t changed: re-examine all its edges
    }
  }
  return flips;
}

double min_quality(const std::vector<Vec2>& xy, const std::vector<Tri>& tris) {
  double q = tris.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  for (const auto& t : tris)
    q = std::min(q, tri_quality(xy, t));
  return q;
}

} // namespace

ImproveResult improve_mesh(std::vector<Vec2>& xy, std::vector<Tri>& triangles, const std::vector<char>& fixed,
                           const ImproveOptions& opt) {
  ImproveResult res;
  std::vector<Tri> nbr = build_adjacency(triangles);
  // A node on an edge with a single triangle is on the boundary: never move it, even if the caller forgot.
  std::vector<char> frozen = fixed;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int i = 0; i < 3; ++i)
      if (nbr[t][i] < 0) frozen[triangles[t][(i + 1) % 3]] = frozen[triangles[t][(i + 2) % 3]] = 1;

  for (int s = 0; s < opt.sweeps; ++s) {
    res.flips += flip_sweep(xy, triangles, nbr);
    const Stars st = build_stars(xy.size(), triangles);
    for (int v = 0; v < static_cast<int>(xy.size()); ++v)
      if (!frozen[v]) smooth_node(xy, triangles, st, v);
  }
  res.flips += flip_sweep(xy, triangles, nbr);

  // Targeted repair: the few triangles below target (plus margin) get their free nodes optimised max–min.
  const double goal = opt.target_quality + 0.02;
  for (int r = 0; r < opt.repair_rounds; ++r) {
    std::vector<char> mark(xy.size(), 0);
    bool any = false;
    for (const auto& t : triangles)
      if (tri_quality(xy, t) < goal)
        for (int v : t)
          if (!frozen[v]) mark[v] = 1, any = true;
    if (!any) break;
    const Stars st = build_stars(xy.size(), triangles);
    for (int v = 0; v < static_cast<int>(xy.size()); ++v)
      if (mark[v]) optimise_node(xy, triangles, st, v);
    const int f = flip_sweep(xy, triangles, nbr);
    res.flips += f;
  }
  res.min_quality = min_quality(xy, triangles);
  return res;
}

} // namespace bsgen
