// Simplification stage (paper §3.1) on the shared real meshes and the archipelago example: face count, manifoldness,
// CCW triangles above the quality threshold, covering of the input domain, islands, boundary kinds and features.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "bsgen/core/error.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/fields/size_field.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/simplify/collapse_rules.hpp"
#include "bsgen/simplify/edge_collapse_simplification.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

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

std::size_t holes(const OceanMesh& m) {
  std::size_t n = 0;
  for (const auto& loop : boundary_loops(m))
    n += loop.is_island() ? 1 : 0;
  return n;
}

std::size_t open_sea_edges(const OceanMesh& m) {
  std::size_t n = 0;
  for (const auto& e : boundary_edges(m))
    n += e.kind == BoundaryKind::OpenSea ? 1 : 0;
  return n;
}

struct Outcome {
  SimplifyStats stats;
  MeshCheck check;
  OceanMesh coarse;
  double worst_uncovered = 0.0; ///< max distance of an input vertex outside the coarse mesh / nearest edge length
  std::size_t uncovered = 0;
};

Outcome simplify_and_check(const OceanMesh& input, int blocks, SimplifyOptions opt = {}) {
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
void expect_sound(const Outcome& o, int blocks) {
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

TEST(Simplify, BahamasBlockCounts) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  const OceanMesh input = test::load_metric(path.string());
  const auto in_features = test::boundary_feature_points(input);
  ASSERT_EQ(holes(input), 1u);
  for (int blocks : {50, 53, 100, 250}) {
    SCOPED_TRACE(blocks);
    const Outcome o = simplify_and_check(input, blocks);
    expect_sound(o, blocks);
    EXPECT_GT(open_sea_edges(o.coarse), 0u);
    // Every feature of the input is still a feature, at exactly its position.
    const auto out_features = test::boundary_feature_points(o.coarse);
    for (const Vec2& f : in_features)
      EXPECT_NE(std::find(out_features.begin(), out_features.end(), f), out_features.end()) << f.x << " " << f.y;
    if (blocks == 250) {
      EXPECT_EQ(holes(o.coarse), 1u) << "the island is large relative to a block";
    }
  }
}

TEST(Simplify, GulfOfMexico) {
  BSGEN_REQUIRE_MESH(path, "gulf_of_mexico.14");
  const OceanMesh input = test::load_metric(path.string(), CppProjection{-94.5, 29.0});
  const Outcome o = simplify_and_check(input, 300);
  expect_sound(o, 300);
  EXPECT_GT(open_sea_edges(o.coarse), 0u);
  EXPECT_LT(holes(o.coarse), holes(input)); // small islands disappear
  EXPECT_GT(o.stats.islands_removed, 0u);
  EXPECT_GT(o.stats.virtual_contractions, 0u); // the bridges ran, and the mesh stayed manifold (expect_sound)
  for (const Vec2& f : test::boundary_feature_points(input)) {
    const auto out = test::boundary_feature_points(o.coarse);
    EXPECT_NE(std::find(out.begin(), out.end(), f), out.end());
  }
}

TEST(Simplify, WesternNorthAtlantic) {
  BSGEN_REQUIRE_MESH(path, "wnat_east.14");
  const OceanMesh input = test::load_metric(path.string());
  const Outcome o = simplify_and_check(input, 1000);
  expect_sound(o, 1000);
  EXPECT_GT(open_sea_edges(o.coarse), 0u);
}

TEST(Simplify, ArchipelagoIslands) {
  ExampleOptions eo;
  eo.name = "archipelago";
  const OceanMesh input = make_example(eo);
  const ArchipelagoLayout layout = describe_archipelago(1);
  ASSERT_EQ(holes(input), layout.islands.size());
  const Outcome o = simplify_and_check(input, 100);
  expect_sound(o, 100);
  // Which islands remain: an island survives when some coarse hole loop lies within its (slightly grown) box.
  auto survives = [&](const ArchipelagoIsland& isl) {
    for (const auto& loop : boundary_loops(o.coarse)) {
      if (!loop.is_island()) continue;
      BBox grown = isl.box;
      const double pad = 0.5 * isl.radius;
      grown.add(grown.lo - Vec2{pad, pad});
      grown.add(grown.hi + Vec2{pad, pad});
      bool all = true;
      for (int v : loop.nodes)
        all = all && grown.contains(o.coarse.xy[v]);
      if (all) return true;
    }
    return false;
  };
  for (const auto& isl : layout.islands) {
    if (isl.cls == IslandClass::Large) {
      EXPECT_TRUE(survives(isl)) << "large island lost";
    }
    if (isl.cls == IslandClass::Small) {
      EXPECT_FALSE(survives(isl)) << "small island kept at " << isl.centre.x;
    }
  }
}

TEST(Simplify, VirtualContractionsOffStillSound) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  const OceanMesh input = test::load_metric(path.string());
  SimplifyOptions opt;
  opt.virtual_contractions = false;
  const Outcome o = simplify_and_check(input, 53, opt);
  expect_sound(o, 53);
  EXPECT_EQ(o.stats.virtual_contractions, 0u);
}

TEST(Simplify, GridWithHoleClosesTheIsland) {
  // A 12×12 grid with a 4×4 hole: at 8 faces the hole cannot survive (it would need ≥ 3 edges of its own).
  const OceanMesh input = test::grid_mesh(12, 12, 1.0, true);
  ASSERT_EQ(holes(input), 1u);
  const Outcome o = simplify_and_check(input, 4);
  expect_sound(o, 4);
  EXPECT_EQ(holes(o.coarse), 0u);
  EXPECT_GE(o.stats.islands_removed, 1u);
}

TEST(Simplify, BadOptionsThrow) {
  const OceanMesh input = test::grid_mesh(4, 4);
  const MeshFields fields = build_fields(input);
  SimplifyOptions opt;
  EXPECT_THROW(simplify_to_faces(input, fields.size, opt), OptionError); // no target
  opt.target_faces = 4;
  opt.size_samples = 0;
  EXPECT_THROW(simplify_to_faces(input, fields.size, opt), OptionError);
  opt.size_samples = 4;
  EXPECT_THROW(simplify_to_faces(input, ScalarGrid{}, opt), OptionError);
  OceanMesh geo = input;
  geo.crs.kind = CoordinateKind::Geographic;
  EXPECT_THROW(simplify_to_faces(geo, fields.size, opt), OptionError);
}

} // namespace
} // namespace bsgen
