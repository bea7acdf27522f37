#pragma once
// The simplification stage's checks, shared by its unit tests and its end-to-end tests on the shared meshes.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "bsgen/fields/size_field.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/simplify/edge_collapse_simplification.hpp"
#include "test_support.hpp"

namespace bsgen::test {

// Point-in-mesh queries on the simplified mesh through a uniform grid of triangle bounding boxes.
class CoverIndex {
public:
  explicit CoverIndex(const OceanMesh& m) : m_(m) {
    for (const Vec2& p : m.xy)
      box_.add(p);
    n_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(m.num_triangles()))));
    cells_.resize(static_cast<std::size_t>(n_) * n_);
    for (std::size_t t = 0; t < m.num_triangles(); ++t) {
      BBox b;
      for (int v : m.triangles[t])
        b.add(m.xy[v]);
      const auto [i0, j0] = cell(b.lo);
      const auto [i1, j1] = cell(b.hi);
      for (int i = i0; i <= i1; ++i)
        for (int j = j0; j <= j1; ++j)
          cells_[i * n_ + j].push_back(static_cast<int>(t));
    }
    for (const BoundaryEdge& e : boundary_edges(m))
      boundary_.push_back({m.xy[e.a], m.xy[e.b]});
  }
  bool inside(Vec2 p) const {
    if (!box_.contains(p)) return false;
    const auto [i, j] = cell(p);
    for (int t : cells_[i * n_ + j]) {
      const auto& tri = m_.triangles[t];
      const Vec2 a = m_.xy[tri[0]], b = m_.xy[tri[1]], c = m_.xy[tri[2]];
      if (orient2d(a, b, p) >= 0 && orient2d(b, c, p) >= 0 && orient2d(c, a, p) >= 0) return true;
    }
    return false;
  }
  // Distance to the nearest boundary edge and that edge's length (brute force: only for the few outside points).
  std::pair<double, double> boundary_distance(Vec2 p) const {
    double best = std::numeric_limits<double>::infinity(), len = 0.0;
    for (const auto& [a, b] : boundary_) {
      const Vec2 d = b - a;
      const double t = std::clamp(dot(p - a, d) / norm2(d), 0.0, 1.0);
      const double dist = distance(p, a + d * t);
      if (dist < best) best = dist, len = norm(d);
    }
    return {best, len};
  }

private:
  std::pair<int, int> cell(Vec2 p) const {
    const Vec2 s = box_.size();
    const int i = std::clamp(static_cast<int>((p.x - box_.lo.x) / s.x * n_), 0, n_ - 1);
    const int j = std::clamp(static_cast<int>((p.y - box_.lo.y) / s.y * n_), 0, n_ - 1);
    return {i, j};
  }
  const OceanMesh& m_;
  BBox box_;
  int n_ = 1;
  std::vector<std::vector<int>> cells_;
  std::vector<std::pair<Vec2, Vec2>> boundary_;
};

/// The number of islands (hole boundary loops) of `m`.
inline std::size_t holes(const OceanMesh& m) {
  std::size_t n = 0;
  for (const auto& loop : boundary_loops(m))
    n += loop.is_island() ? 1 : 0;
  return n;
}

/// What simplify_and_check measured: the stage's statistics, its mesh check, the coarse mesh and how well it covers the
/// input.
struct Outcome {
  SimplifyStats stats;
  MeshCheck check;
  OceanMesh coarse;
  double worst_uncovered = 0.0; ///< max distance of an input vertex outside the coarse mesh / nearest edge length
  std::size_t uncovered = 0;
};

/// Simplifies `input` to 2·`blocks` faces and measures the result against the input (printed with BSGEN_VERBOSE set).
inline Outcome simplify_and_check(const OceanMesh& input, int blocks, SimplifyOptions opt = {}) {
  const MeshFields fields = build_fields(input);
  opt.target_faces = 2 * static_cast<std::size_t>(blocks);
  SimplifyResult r = simplify_to_faces(input, fields.size, opt);
  Outcome o;
  o.stats = r.stats;
  o.check = check_mesh(r.mesh, opt.min_mean_ratio);
  o.coarse = to_ocean_mesh(r.mesh);
  const CoverIndex cover(o.coarse);
  for (const Vec2& p : input.xy) {
    if (cover.inside(p)) continue;
    ++o.uncovered;
    const auto [d, len] = cover.boundary_distance(p);
    o.worst_uncovered = std::max(o.worst_uncovered, d / len);
  }
  if (std::getenv("BSGEN_VERBOSE"))
    std::printf("N_B=%d faces=%zu collapses=%zu boundary=%zu bridges=%zu closed=%zu holes %zu->%zu minq=%.3f "
                "uncovered=%zu worst=%.4f features=%zu time=%.3fs\n",
                blocks, o.stats.faces, o.stats.collapses, o.stats.boundary_collapses, o.stats.virtual_contractions,
                o.stats.islands_removed, holes(input), holes(o.coarse), o.check.min_quality, o.uncovered,
                o.worst_uncovered, test::boundary_feature_points(input).size(), o.stats.seconds);
  return o;
}

// The properties every simplified mesh must have.
inline void expect_sound(const Outcome& o, int blocks) {
  const std::size_t target = 2 * static_cast<std::size_t>(blocks);
  EXPECT_TRUE(o.stats.reached_target);
  EXPECT_LE(o.stats.faces, target);
  EXPECT_GE(o.stats.faces, target - 1);
  EXPECT_EQ(o.check.faces, o.stats.faces);
  EXPECT_EQ(o.check.nonmanifold_vertices, 0u);
  EXPECT_EQ(o.check.inverted, 0u);
  EXPECT_EQ(o.check.below_quality, 0u) << "min quality " << o.check.min_quality;
  // Covering: input vertices outside the coarse mesh lie within a small fraction of the nearest coarse boundary
  // edge (straight-boundary midpoints within the 3° convexity tolerance cut at most ~tan(3°)/2 of an edge).
  EXPECT_LT(o.worst_uncovered, 0.03) << o.uncovered << " input vertices outside";
}

} // namespace bsgen::test
