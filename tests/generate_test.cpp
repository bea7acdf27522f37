// End-to-end tests of the final grid: structured refinement, DMO, masking, boundary fitting.
// Suites named *Slow* run only in the Release CI pass (the sanitizer pass excludes them).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <omp.h>

#include "bsgen/adapt/masking.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/report/grid_report.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

struct Case {
  GeneratedGrid g;
  GridReport r;
};

Case run(const OceanMesh& metric, int blocks, int n, bool masks = true, double outside_size_factor = 0.0) {
  Options o;
  if (outside_size_factor > 0.0) o.adapt.density.outside_size_factor = outside_size_factor;
  o.blocks = blocks;
  o.refine.n = n;
  o.adapt.masks = masks;
  Case c{generate_grid(metric, o), {}};
  c.r = measure_grid(c.g, metric);
  const auto& f = c.r.fidelity;
  std::printf("[generate] N_B %d n %d masks %d: |F| %zu mu %.3f q %.3f/%.3f cfl %.1f-%.1f (input %.1f-%.1f) "
              "fidelity p95 %.3f/%.3f h, islands %d/%d, boundary %d/%d on coast, %.2f s\n",
              blocks, n, masks, c.r.active_triangles, c.r.masked_fraction, c.r.active_quality.min,
              c.r.active_quality.mean, c.r.active_cfl.min, c.r.active_cfl.max, c.r.input_cfl.min, c.r.input_cfl.max,
              f.grid_to_coast.p95_relative, f.coast_to_grid.p95_relative, f.islands.visible, f.islands.resolvable,
              c.g.adapt.report.boundary_on_contour, c.g.adapt.report.boundary_vertices, c.g.total_seconds);
  return c;
}

/// The properties every generated grid must have, masked or not.
void expect_valid_grid(const Case& c, int blocks, int n) {
  const int U = 2 * (n - 1) * (n - 1);
  EXPECT_EQ(c.g.grid.num_fragments(), blocks);
  EXPECT_EQ(c.r.triangles, static_cast<std::size_t>(blocks) * U);
  EXPECT_EQ(c.g.adapt.active.size(), c.r.triangles);
  EXPECT_EQ(check_block_grid(c.g.grid), "");
  EXPECT_EQ(c.r.all_quality.inverted, 0u) << "masked triangles must stay untangled too";
  EXPECT_GT(c.r.all_quality.min, 0.0);
  EXPECT_EQ(c.r.active_quality.count, c.r.active_triangles);
  for (double d : c.g.grid.depth)
    ASSERT_TRUE(std::isfinite(d));
}

/// Masked runs: the quality targets of the final grid.
void expect_masked_targets(const Case& c, double max_mu = 0.15) {
  EXPECT_GE(c.r.active_quality.min, 0.30);
  EXPECT_LE(c.r.masked_fraction, max_mu);
  EXPECT_GT(c.r.masked_fraction, 0.0);
  // CFL of the same order as the input's (within a factor 10 at both ends).
  EXPECT_GT(c.r.active_cfl.min, c.r.input_cfl.min / 10);
  EXPECT_LT(c.r.active_cfl.max, c.r.input_cfl.max * 10);
  // The active boundary follows the coast: 95 % of its points within 0.25 h of it, and all mapped vertices on it.
  EXPECT_LT(c.r.fidelity.grid_to_coast.p95_relative, 0.25);
  const AdaptStepsResult& a = c.g.adapt.report;
  EXPECT_GE(a.boundary_on_contour, a.boundary_vertices * 98 / 100);
  EXPECT_EQ(count_non_manifold_vertices(c.g.grid.num_nodes(), c.g.grid.triangles(), c.g.adapt.active), 0);
}

TEST(Generate, ArchipelagoKeepsItsSmallIslandsAndTheStrait) {
  const OceanMesh m = make_example({"archipelago", 0, 1});
  const Case c = run(m, 120, 9);
  expect_valid_grid(c, 120, 9);
  expect_masked_targets(c);
  // All 7 islands (3 of them smaller than a block) come back as holes through masking.
  EXPECT_EQ(c.r.fidelity.islands.islands, 7);
  EXPECT_EQ(c.r.fidelity.islands.visible, c.r.fidelity.islands.resolvable);
  EXPECT_GE(c.r.fidelity.islands.visible, 6);
  // The strait (3 elements of the input wide) stays open: the water is one edge-connected active region.
  std::vector<int> comp;
  EXPECT_EQ(active_components(c.g.grid.num_nodes(), c.g.grid.triangles(), c.g.adapt.active, comp), 1);
}

TEST(Generate, ArchipelagoWithoutMasksPutsTheBoundaryOnTheCoast) {
  const OceanMesh m = make_example({"archipelago", 0, 1});
  const Case c = run(m, 60, 5, false);
  expect_valid_grid(c, 60, 5);
  EXPECT_EQ(c.r.active_triangles, c.r.triangles);
  const AdaptStepsResult& a = c.g.adapt.report;
  EXPECT_EQ(a.boundary_on_contour, a.boundary_vertices);
}

TEST(Generate, IsDeterministicForAnyThreadCount) {
  const OceanMesh m = make_example({"archipelago", 3000.0, 2});
  Options o;
  o.blocks = 40;
  o.refine.n = 5;
  const GeneratedGrid a = generate_grid(m, o);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const GeneratedGrid b = generate_grid(m, o);
  omp_set_num_threads(threads);
  EXPECT_EQ(a.grid.xy, b.grid.xy);
  EXPECT_EQ(a.grid.depth, b.grid.depth);
  EXPECT_EQ(a.adapt.active, b.adapt.active);
  EXPECT_EQ(a.mask_codes, b.mask_codes);
}

TEST(Generate, BahamasN53U32) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  Diagnostics diag;
  const auto lm = io::load_mesh(path.string(), {}, diag);
  const Case c = run(lm.metric, 53, 5);
  expect_valid_grid(c, 53, 5);
  expect_masked_targets(c);
  EXPECT_EQ(c.r.fidelity.islands.visible, c.r.fidelity.islands.resolvable);
  const Case u = run(lm.metric, 53, 5, false);
  expect_valid_grid(u, 53, 5);
  EXPECT_EQ(u.g.adapt.report.boundary_on_contour, u.g.adapt.report.boundary_vertices);
}

TEST(Generate, NorthSeaWithoutMasksKeepsBoundaryVerticesApart) {
  // The sweep's case: without masks, boundary vertices either side of a narrow coast spike met on its tip, once in
  // the smoothing of the fit step and again in the slide step; the grid then had two nodes on one point. The land
  // inflation of that time (4) reproduces the meeting.
  BSGEN_REQUIRE_MESH(path, "north_sea.msh");
  Diagnostics diag;
  const auto lm = io::load_mesh(path.string(), {}, diag);
  const Case c = run(lm.metric, 259, 5, false, 4.0);
  expect_valid_grid(c, 259, 5); // no two nodes on one point
  // The meeting is undone either as a coincidence or, now that the grid boundary may not fold, as a fold.
  EXPECT_GT(c.g.adapt.report.slide_returned + c.g.adapt.report.fold_returned, 0);
}

TEST(GenerateSlowNoMasks, WnatLiftsABlockCornerFlatOnTheCoast) {
  // The sweep's case: without masks a block corner on a straight stretch of coast made a triangle with its three
  // vertices on the coast (mean ratio 0.0012 after fitting, however they slid). The release step frees such a
  // triangle's boundary vertices (three sweeps of a quarter of their ring each at most): a few leave the coast.
  BSGEN_REQUIRE_MESH(path, "wnat_east.14");
  Diagnostics diag;
  const auto lm = io::load_mesh(path.string(), {}, diag);
  const Case c = run(lm.metric, 1171, 9, false);
  expect_valid_grid(c, 1171, 9);
  EXPECT_EQ(c.r.active_triangles, c.r.triangles);
  EXPECT_GE(c.r.active_quality.min, 0.1); // 0.148; the mapping floor without masks is 0.1
  const AdaptStepsResult& a = c.g.adapt.report;
  EXPECT_GT(a.released_vertices, 0);
  EXPECT_LE(a.released_vertices, 20);
  EXPECT_GE(a.boundary_on_contour, a.boundary_vertices * 99 / 100);
  EXPECT_LT(a.boundary_max_relative, 2.0); // within two mean edge lengths of the coast
  EXPECT_LT(c.r.fidelity.grid_to_coast.p95_relative, 0.05);
}

/// The four real acceptance cases with masks, and without.
struct RealCase {
  const char* mesh;
  int blocks;
  int n;
  double max_mu;
  bool cfl_target_met; ///< the CFL target of adapt/cfl_raise.hpp is reached (Galveston's is not yet)
};

void PrintTo(const RealCase& c, std::ostream* os) { *os << c.mesh << " " << c.blocks << " blocks, n = " << c.n; }

class GenerateSlow : public ::testing::TestWithParam<RealCase> {};

TEST_P(GenerateSlow, MeetsTheTargets) {
  const RealCase rc = GetParam();
  BSGEN_REQUIRE_MESH(path, rc.mesh);
  Diagnostics diag;
  const auto lm = io::load_mesh(path.string(), {}, diag);
  const Case c = run(lm.metric, rc.blocks, rc.n);
  expect_valid_grid(c, rc.blocks, rc.n);
  expect_masked_targets(c, rc.max_mu);
  // Most islands larger than a few elements stay visible.
  EXPECT_GE(c.r.fidelity.islands.visible * 10, c.r.fidelity.islands.resolvable * 6);
  // The time step: the smallest active CFL quotient never drops in the raise, and reaches the target where stated.
  EXPECT_GT(c.g.cfl.target, 0.0);
  EXPECT_GE(c.r.active_cfl.min, c.g.cfl.min_before);
  if (rc.cfl_target_met) {
    EXPECT_GE(c.r.active_cfl.min, c.g.cfl.target);
  }
  const Case u = run(lm.metric, rc.blocks, rc.n, false);
  expect_valid_grid(u, rc.blocks, rc.n);
  const AdaptStepsResult& a = u.g.adapt.report;
  // Without masks a boundary vertex stays off the coast where reaching it would fold the grid (Gulf of Mexico 300:
  // 1546 of 1568 on the coast and no overlapping triangles, where putting 1565 there folded 47 pairs).
  EXPECT_GE(a.boundary_on_contour, a.boundary_vertices * 98 / 100);
}

INSTANTIATE_TEST_SUITE_P(Shared, GenerateSlow,
                         ::testing::Values(RealCase{"gulf_of_mexico.14", 300, 9, 0.15, true},
                                           RealCase{"wnat_east.14", 1000, 5, 0.15, true},
                                           RealCase{"galveston_utm.14", 120, 9, 0.155, false}),
                         [](const auto& info) {
                           std::string s = info.param.mesh;
                           return s.substr(0, s.find('.'));
                         });

/// Paper §5.2, Table 1, on the Mediterranean stand-in: N_B, n, and the targets: q ≥ 0.35, and μ at most 2 points above
/// what the paper's masking gave (4.91 / 6.70 / 8.14 %): keeping land closed masks the water beside barriers too.
struct Table1Case {
  int blocks;
  int n;
  double min_q;
  double max_mu;
};

void PrintTo(const Table1Case& c, std::ostream* os) { *os << "Mediterranean " << c.blocks << " blocks, n = " << c.n; }

class MediterraneanSlow : public ::testing::TestWithParam<Table1Case> {};

TEST_P(MediterraneanSlow, Table1RunIsValidWithTheRightTopology) {
  const Table1Case tc = GetParam();
  BSGEN_REQUIRE_MESH(path, "mediterranean.14");
  Diagnostics diag;
  const auto lm = io::load_mesh(path.string(), {}, diag);
  const Case c = run(lm.metric, tc.blocks, tc.n);
  expect_valid_grid(c, tc.blocks, tc.n);
  EXPECT_GE(c.r.active_quality.min, tc.min_q);
  EXPECT_LE(c.r.masked_fraction, tc.max_mu);
  EXPECT_GT(c.g.blocks.simplify.channel_triangles, 0u) << "the Suez Canal is closed before simplifying";
  EXPECT_EQ(count_non_manifold_vertices(c.g.grid.num_nodes(), c.g.grid.triangles(), c.g.adapt.active), 0);

  // The water's topology (as scripts/check_topology --mediterranean): every sea point has an active triangle within
  // 30 km and all of them lie in one edge-connected active region; the land points lie in no active triangle.
  const auto tris = c.g.grid.triangles();
  std::vector<int> comp;
  active_components(c.g.grid.num_nodes(), tris, c.g.adapt.active, comp);
  const auto project = [](double lon, double lat) {
    constexpr double R = 6378206.4, deg = 3.14159265358979323846 / 180.0;
    return Vec2{R * (lon - 18.0) * deg * std::cos(39.0 * deg), R * lat * deg};
  };
  const auto centroid = [&](std::size_t t) {
    const auto& v = tris[t];
    return (c.g.grid.xy[v[0]] + c.g.grid.xy[v[1]] + c.g.grid.xy[v[2]]) / 3.0;
  };
  const struct {
    const char* name;
    double lon, lat;
  } sea[] = {{"western basin", 5.0, 39.0}, {"Adriatic", 15.0, 43.0},           {"Gulf of Corinth", 22.5, 38.2},
             {"Aegean", 25.0, 39.0},       {"Marmara", 28.0, 40.75},           {"Black Sea", 34.0, 43.0},
             {"Azov", 36.5, 46.0},         {"Strait of Messina", 15.63, 38.2}, {"Bosporus", 29.06, 41.12},
             {"Dardanelles", 26.4, 40.2},  {"Kerch Strait", 36.6, 45.3}},
    land[] = {{"Sicily", 14.2, 37.5}, {"Peloponnese", 22.2, 37.5}, {"Crimea", 34.2, 45.0}};
  int water_body = -1;
  for (const auto& s : sea) {
    const Vec2 x = project(s.lon, s.lat);
    double best = 3.0e4;
    int at = -1;
    for (std::size_t t = 0; t < tris.size(); ++t)
      if (c.g.adapt.active[t] && distance(centroid(t), x) < best) {
        best = distance(centroid(t), x);
        at = static_cast<int>(t);
      }
    ASSERT_GE(at, 0) << s.name << ": no active triangle within 30 km";
    if (water_body < 0) water_body = comp[at];
    EXPECT_EQ(comp[at], water_body) << s.name << " is cut off from the western basin";
  }
  for (const auto& l : land) {
    const Vec2 x = project(l.lon, l.lat);
    for (std::size_t t = 0; t < tris.size(); ++t) {
      if (!c.g.adapt.active[t]) continue;
      const Vec2 a = c.g.grid.xy[tris[t][0]], b = c.g.grid.xy[tris[t][1]], d = c.g.grid.xy[tris[t][2]];
      const bool inside = orient2d(a, b, x) >= 0 && orient2d(b, d, x) >= 0 && orient2d(d, a, x) >= 0;
      EXPECT_FALSE(inside) << l.name << " lies in active triangle " << t;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Table1, MediterraneanSlow,
                         ::testing::Values(Table1Case{8000, 5, 0.35, 0.069}, Table1Case{4000, 9, 0.35, 0.087},
                                           Table1Case{2000, 9, 0.35, 0.101}),
                         [](const auto& info) {
                           return std::to_string(info.param.blocks) + "x" +
                                  std::to_string(2 * (info.param.n - 1) * (info.param.n - 1));
                         });

} // namespace
} // namespace bsgen
