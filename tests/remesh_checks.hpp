#pragma once
// The remeshing stage's checks, shared by its unit tests and its end-to-end tests on the shared meshes.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "bsgen/fields/size_field.hpp"
#include "bsgen/remesh/isotropic_remeshing.hpp"
#include "bsgen/simplify/edge_collapse_simplification.hpp"
#include "test_support.hpp"

namespace bsgen::test {

/// The number of live edges of kind `k`.
inline std::size_t edges_of_kind(const HalfedgeMesh& hm, BoundaryKind k) {
  std::size_t n = 0;
  for (auto e : hm.mesh.edges())
    n += !hm.mesh.status(e).deleted() && hm.mesh.property(hm.kind, e) == k ? 1 : 0;
  return n;
}

// Every boundary edge carries a boundary kind and every interior edge Interior.
inline bool kinds_consistent(const HalfedgeMesh& hm) {
  for (auto e : hm.mesh.edges()) {
    if (hm.mesh.status(e).deleted()) continue;
    const bool b = hm.mesh.is_boundary(e);
    if (b != (hm.mesh.property(hm.kind, e) != BoundaryKind::Interior)) return false;
  }
  return true;
}

/// What simplify_and_remesh measured: the remeshing result, the mesh check, open-sea edges and boundary features before
/// and after.
struct StageOutcome {
  RemeshResult r;
  MeshCheck check;
  std::size_t open_before = 0, open_after = 0;
  std::vector<Vec2> features_before, features_after;
};

/// Simplifies `input` to 2·`blocks` faces, remeshes the result to exactly that count and measures both (printed with
/// BSGEN_VERBOSE set).
inline StageOutcome simplify_and_remesh(const OceanMesh& input, int blocks, const RemeshOptions& ro = {}) {
  const MeshFields fields = build_fields(input);
  SimplifyOptions so;
  so.target_faces = 2 * static_cast<std::size_t>(blocks);
  SimplifyResult s = simplify_to_faces(input, fields.size, so);
  StageOutcome o;
  o.open_before = edges_of_kind(s.mesh, BoundaryKind::OpenSea);
  o.features_before = test::boundary_feature_points(to_ocean_mesh(s.mesh));
  o.r = remesh_to_faces(s.mesh, fields.size, 2 * blocks, ro);
  o.check = check_mesh(s.mesh, 0.0);
  o.open_after = edges_of_kind(s.mesh, BoundaryKind::OpenSea);
  o.features_after = test::boundary_feature_points(to_ocean_mesh(s.mesh));
  EXPECT_TRUE(kinds_consistent(s.mesh));
  if (std::getenv("BSGEN_VERBOSE")) {
    const RemeshResult& r = o.r;
    std::printf("N_B=%d in=%zu out=%zu it=%d conv=%d exact +%zu/-%zu q %.3f/%.3f -> %.3f/%.3f band in %.2f -> %.2f "
                "(below %.2f->%.2f above %.2f->%.2f) open %zu->%zu feat %zu->%zu %.3fs (split %.3f coll %.3f flip "
                "%.3f smooth %.3f exact %.3f)\n",
                blocks, r.input_faces, r.faces, r.iterations, int(r.converged), r.exact_splits, r.exact_collapses,
                r.min_quality_before, r.mean_quality_before, r.min_quality_after, r.mean_quality_after,
                r.bands_before.inside, r.bands_after.inside, r.bands_before.below, r.bands_after.below,
                r.bands_before.above, r.bands_after.above, o.open_before, o.open_after, o.features_before.size(),
                o.features_after.size(), r.total_s, r.split_s, r.collapse_s, r.flip_s, r.smooth_s, r.exact_s);
    if (std::getenv("BSGEN_VERBOSE")[0] == '2')
      for (const RemeshIteration& it : r.per_iteration)
        std::printf("  +%zu -%zu flips %zu -> %zu\n", it.splits, it.collapses, it.flips, it.faces);
  }
  return o;
}

// Properties every remeshed mesh must have. `min_q` is the honest lower bound measured on these meshes.
inline void expect_sound(const StageOutcome& o, int blocks, double min_q) {
  const std::size_t target = 2 * static_cast<std::size_t>(blocks);
  EXPECT_EQ(o.r.faces, target);
  EXPECT_EQ(o.check.faces, target);
  EXPECT_EQ(o.check.nonmanifold_vertices, 0u);
  EXPECT_EQ(o.check.inverted, 0u);
  EXPECT_GE(o.check.min_quality, min_q);
  EXPECT_GT(o.r.mean_quality_after, o.r.mean_quality_before);
  if (o.r.input_faces >= target - 1) {
    EXPECT_GT(o.r.min_quality_after, o.r.min_quality_before) << "remeshing did not raise the minimum quality";
  }
  // The spread shrinks when the stage starts from the simplifier's uneven mesh. When N_B exceeds what the input can
  // be simplified to, the input itself (a fine, usually very uniform mesh) is refined and only has to stay mostly
  // inside the band.
  if (o.r.input_faces >= target - 1) {
    EXPECT_GT(o.r.bands_after.inside, o.r.bands_before.inside);
  } else {
    EXPECT_GT(o.r.bands_after.inside, 0.8);
  }
  EXPECT_GT(o.open_after, 0u);
  EXPECT_GT(o.open_before, 0u);
  for (const Vec2& f : o.features_before)
    EXPECT_NE(std::find(o.features_after.begin(), o.features_after.end(), f), o.features_after.end())
        << "feature moved or lost at " << f.x << " " << f.y;
}

} // namespace bsgen::test
