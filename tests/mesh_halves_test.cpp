// Cutting a mesh into two halves for the partitioned simplification, and joining them again.

#include <algorithm>
#include <map>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "bsgen/core/error.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/fields/size_field.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/simplify/edge_collapse_simplification.hpp"
#include "bsgen/simplify/mesh_halves.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

OceanMesh archipelago() {
  ExampleOptions eo;
  eo.name = "archipelago";
  return make_example(eo);
}

std::map<BoundaryKind, std::size_t> kind_counts(const OceanMesh& m) {
  std::map<BoundaryKind, std::size_t> n;
  for (const BoundaryEdge& e : boundary_edges(m))
    ++n[e.kind];
  return n;
}

TEST(MeshHalves, EveryFaceInOneManifoldHalfAndTheCutShared) {
  const OceanMesh input = archipelago();
  const HalfedgeMesh hm = to_halfedge(input);
  MeshHalves h;
  ASSERT_TRUE(split_in_halves(hm, h));
  EXPECT_EQ(h.faces[0] + h.faces[1], input.num_triangles());
  // Median split: the manifold repair moves only a few faces across.
  EXPECT_LT(std::max(h.faces[0], h.faces[1]) - std::min(h.faces[0], h.faces[1]), input.num_triangles() / 20);
  EXPECT_GT(h.cut_vertices, 0u);
  std::size_t frozen[2] = {0, 0};
  for (int p = 0; p < 2; ++p) {
    SCOPED_TRACE(p);
    const auto& pm = h.part[p].mesh;
    EXPECT_EQ(pm.n_faces(), h.faces[p]);
    EXPECT_EQ(check_mesh(h.part[p], 0.0).nonmanifold_vertices, 0u);
    for (auto v : pm.vertices()) {
      const int s = h.source[p][v.idx()];
      EXPECT_EQ(h.part[p].point(v), input.xy[s]);
      EXPECT_EQ(pm.property(h.part[p].origin, v), s);
      if (h.frozen[p][v.idx()]) {
        ++frozen[p];
        EXPECT_TRUE(pm.is_boundary(v)) << "a cut vertex borders the other half";
      }
    }
  }
  EXPECT_EQ(frozen[0], h.cut_vertices);
  EXPECT_EQ(frozen[1], h.cut_vertices);

  std::vector<std::pair<int, int>> origin_of;
  const HalfedgeMesh joined = stitch_halves(h, origin_of);
  const OceanMesh back = to_ocean_mesh(joined);
  EXPECT_EQ(back.num_triangles(), input.num_triangles());
  EXPECT_EQ(back.num_nodes(), input.num_nodes());
  EXPECT_EQ(origin_of.size(), input.num_nodes());
  EXPECT_EQ(boundary_loops(back).size(), boundary_loops(input).size());
  EXPECT_EQ(kind_counts(back), kind_counts(input)); // the cut edges are interior again
}

TEST(MeshHalves, TooSmallToSplit) {
  const OceanMesh tiny = test::grid_mesh(1, 1); // two triangles
  MeshHalves h;
  EXPECT_FALSE(split_in_halves(to_halfedge(tiny), h));
}

TEST(MeshHalves, PartitionedSimplificationIsSoundAndThreadIndependent) {
  const OceanMesh input = archipelago();
  const MeshFields fields = build_fields(input);
  SimplifyOptions opt;
  opt.target_faces = 400;
  opt.split_min_faces = 1; // the example is below the default threshold
  const auto run = [&] { return simplify_to_faces(input, fields.size, opt); };
  const SimplifyResult a = run();
  EXPECT_GT(a.stats.cut_vertices, 0u);
  EXPECT_TRUE(a.stats.reached_target);
  EXPECT_GE(a.stats.faces + 1, opt.target_faces);
  EXPECT_LE(a.stats.faces, opt.target_faces);
  const MeshCheck c = check_mesh(a.mesh, opt.min_mean_ratio);
  EXPECT_EQ(c.nonmanifold_vertices, 0u);
  EXPECT_EQ(c.inverted, 0u);
  EXPECT_EQ(c.below_quality, 0u);
  const OceanMesh coarse = to_ocean_mesh(a.mesh);
  EXPECT_EQ(kind_counts(coarse).count(BoundaryKind::Interior), 0u); // no cut edge left on the boundary
  // No band of fine triangles is left along the cut: its vertices survive no more often than the others.
  MeshHalves h;
  ASSERT_TRUE(split_in_halves(to_halfedge(input), h));
  std::vector<char> survived(input.num_nodes(), 0);
  for (auto v : a.mesh.mesh.vertices())
    survived[a.mesh.mesh.property(a.mesh.origin, v)] = 1;
  std::size_t cut = 0, cut_survived = 0;
  for (std::size_t i = 0; i < h.source[0].size(); ++i)
    if (h.frozen[0][i]) {
      ++cut;
      cut_survived += survived[h.source[0][i]];
    }
  const double overall = double(a.mesh.mesh.n_vertices()) / double(input.num_nodes());
  EXPECT_LE(double(cut_survived) / double(cut), 2.0 * overall) << cut_survived << " of " << cut << " cut vertices";

  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const SimplifyResult b = run();
  omp_set_num_threads(threads);
  const OceanMesh coarse_b = to_ocean_mesh(b.mesh);
  EXPECT_EQ(coarse.xy, coarse_b.xy);
  EXPECT_EQ(coarse.triangles, coarse_b.triangles);

  opt.split_min_faces = 0; // one piece: also sound (the grids differ)
  const SimplifyResult one = run();
  EXPECT_EQ(one.stats.cut_vertices, 0u);
  EXPECT_EQ(check_mesh(one.mesh, opt.min_mean_ratio).below_quality, 0u);

  // 47 cut vertices are too many for 200 faces (half of them would survive as a fine band): one piece.
  opt.split_min_faces = 1;
  opt.target_faces = 200;
  EXPECT_EQ(run().stats.cut_vertices, 0u);
}

TEST(MeshHalves, SplitSlackBelowOneThrows) {
  const OceanMesh input = test::grid_mesh(4, 4);
  SimplifyOptions opt;
  opt.target_faces = 4;
  opt.split_slack = 0.5;
  EXPECT_THROW(simplify_to_faces(input, build_fields(input).size, opt), OptionError);
}

} // namespace
} // namespace bsgen
