// End-to-end tests of masking, partitioning and the final grid on ../shared/meshes, each skipped with a message where
// absent.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bsgen/adapt/masking.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/partition/rank_partition.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "bsgen/report/grid_report.hpp"
#include "cli_json.hpp"
#include "generate_checks.hpp"
#include "rank_partition_checks.hpp"
#include "test_support.hpp"
#include "topology_checks.hpp"

namespace fs = std::filesystem;

namespace bsgen::test::e2e_pipeline {

// ---- Masking (unit tests: masking_test.cpp)

/// Shared checks of a masked real grid: no non-manifold vertex, no active triangle entirely outside, every triangle
/// wholly inside an island masked. Returns the number of such island triangles.
int expect_real_mask(const std::vector<Vec2>& xy, const std::vector<std::array<int, 3>>& tris, const Coastline& coast,
                     const MaskResult& r) {
  EXPECT_EQ(r.non_manifold_vertices, 0);
  EXPECT_EQ(count_non_manifold_vertices(xy.size(), tris, r.active), 0);
  int fully_out_active = 0, island_tris = 0, island_active = 0;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto& v = tris[t];
    const double h =
        std::min({distance(xy[v[0]], xy[v[1]]), distance(xy[v[1]], xy[v[2]]), distance(xy[v[2]], xy[v[0]])});
    const double tol = 1e-6 * h;
    const Vec2 c = (xy[v[0]] + xy[v[1]] + xy[v[2]]) / 3.0;
    fully_out_active +=
        r.active[t] && r.sdf[v[0]] > tol && r.sdf[v[1]] > tol && r.sdf[v[2]] > tol && signed_distance(coast, c) > 0;
    const NearestHit hit = coast.nearest(c);
    if (hit.segment >= 0 && coast.loops()[coast.segments()[hit.segment].loop].is_island() &&
        r.outside_fraction[t] == 1.0) {
      ++island_tris;
      island_active += r.active[t];
    }
  }
  EXPECT_EQ(fully_out_active, 0);
  EXPECT_EQ(island_active, 0) << island_tris << " island triangles";
  return island_tris;
}

TEST(Masking, BahamasUnderARectangularGrid) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  const io::LoadedMesh lm = test::load_shared(path);
  const Coastline coast = build_coastline(lm.metric);
  const BBox box = coast.bbox();
  const double h = std::max(box.size().x, box.size().y) / 12.0;
  const int nx = static_cast<int>(std::ceil(box.size().x / h)), ny = static_cast<int>(std::ceil(box.size().y / h));
  const BlockGrid g = refine_blocks(test::square_quads(box.lo, nx, ny, h), {.n = 9});
  const auto tris = g.triangles();
  const MaskResult r = mask_grid(g.xy, tris, coast);
  const int island_tris = expect_real_mask(g.xy, tris, coast, r);
  EXPECT_GT(island_tris, 0);
  double out_area = 0, total = 0;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const double a = 0.5 * orient2d(g.xy[tris[t][0]], g.xy[tris[t][1]], g.xy[tris[t][2]]);
    out_area += r.outside_fraction[t] * a;
    total += a;
  }
  EXPECT_NEAR(r.masked_fraction, out_area / total, 0.03);
  // The local crossing parity of the sampler agrees with the exact domain_side at the same samples.
  int compared = 0, sample_diff = 0;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    if (!(r.outside_fraction[t] > 0.0 && r.outside_fraction[t] < 1.0)) continue;
    const Vec2 a = g.xy[tris[t][0]], b = g.xy[tris[t][1]], c = g.xy[tris[t][2]];
    const Vec2 e1 = (b - a) / 16.0, e2 = (c - a) / 16.0;
    int out = 0;
    for (int i = 0; i < 16; ++i)
      for (int j = 0; i + j < 16; ++j) {
        out += domain_side(coast, a + (i + 1.0 / 3.0) * e1 + (j + 1.0 / 3.0) * e2) == DomainSide::Outside;
        if (i + j < 15)
          out += domain_side(coast, a + (i + 2.0 / 3.0) * e1 + (j + 2.0 / 3.0) * e2) == DomainSide::Outside;
      }
    sample_diff += std::abs(out - static_cast<int>(std::lround(r.outside_fraction[t] * 256)));
    ++compared;
  }
  EXPECT_GT(compared, 100);
  EXPECT_EQ(sample_diff, 0);
  std::cout << "bahamas under " << nx << "x" << ny << " blocks, n=9: |T| " << tris.size() << ", mu "
            << r.masked_fraction << " (outside area share " << out_area / total << "), island triangles " << island_tris
            << ", restored " << r.counts.strait_restored << ", rules " << r.counts.outside << "/"
            << r.counts.major_outside << "/" << r.counts.vertex_rule << "/" << r.counts.manifold_masked << "-"
            << r.counts.manifold_unmasked << "/" << r.counts.zigzag << ", mask_grid " << r.seconds << " s\n";
}

TEST(Masking, BahamasN53N9) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  const io::LoadedMesh lm = test::load_shared(path);
  Options opt;
  opt.blocks = 53;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const BlockStructure bs = build_block_structure(lm.metric, opt);
  const auto t1 = Clock::now();
  ASSERT_EQ(check_quad_mesh(bs.quads), "");
  BlockGrid g;
  try {
    g = refine_blocks(bs.quads, {.n = 9});
  } catch (const std::exception& e) {
    FAIL() << e.what();
  }
  const auto tris = g.triangles();
  const auto t2 = Clock::now();
  const Coastline coast = build_coastline(lm.metric);
  const auto t3 = Clock::now();
  const MaskResult r = mask_grid(g.xy, tris, coast);
  ASSERT_EQ(tris.size(), 53u * 128u);
  EXPECT_GT(r.masked_fraction, 0.02);
  EXPECT_LT(r.masked_fraction, 0.2);
  const int island_tris = expect_real_mask(g.xy, tris, coast, r);
  EXPECT_GT(island_tris, 0);
  auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::cout << "bahamas timings: block structure " << sec(t0, t1) << " s, refine " << sec(t1, t2) << " s, coastline "
            << sec(t2, t3) << " s\n";
  std::cout << "bahamas N_B=53 n=9: |T| " << tris.size() << ", |F| " << r.active_triangles << ", mu "
            << r.masked_fraction << ", island triangles masked " << island_tris << ", restored "
            << r.counts.strait_restored << ", rules " << r.counts.outside << "/" << r.counts.major_outside << "/"
            << r.counts.vertex_rule << "/" << r.counts.manifold_masked << "-" << r.counts.manifold_unmasked << "/"
            << r.counts.zigzag << ", mask_grid " << r.seconds << " s\n";
}

// ---- Rank partition (unit tests: rank_partition_test.cpp)

BlockGrid real_block_grid(const std::filesystem::path& path, int blocks) {
  const io::LoadedMesh lm = test::load_shared(path);
  Options opt;
  opt.blocks = blocks;
  const BlockStructure bs = build_block_structure(lm.metric, opt);
  return refine_blocks(bs.quads, {.n = 3});
}

void compare_on_real_mesh(const BlockGrid& grid, int P, const std::string& what) {
  SCOPED_TRACE(what);
  const auto t0 = std::chrono::steady_clock::now();
  const RankPartition r = partition_ranks(grid, {}, {.ranks = P});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const RankPartition idx = index_order_partition(grid, {}, P);
  expect_consistent(grid, {}, r);
  expect_exact(grid, r);
  EXPECT_LT(r.shared_sides, idx.shared_sides);
  std::cout << "[ figures  ] " << what << ": shared sides " << r.method << " " << r.shared_sides << " vs index order "
            << idx.shared_sides << "; split ranks " << r.split_ranks << " vs " << idx.split_ranks << " ("
            << seconds * 1e3 << " ms)\n";
}

// Slow under the sanitizers (20 s): the Release pass runs it.
TEST(RankPartitionRealSlow, BahamasAndGulfOfMexicoBeatIndexOrder) {
  BSGEN_REQUIRE_MESH(bahamas, "bahamas.14");
  compare_on_real_mesh(real_block_grid(bahamas, 84), 4, "Bahamas N_B=84 P=4");
  BSGEN_REQUIRE_MESH(gulf, "gulf_of_mexico.14");
  compare_on_real_mesh(real_block_grid(gulf, 300), 12, "Gulf of Mexico N_B=300 P=12");
}

// ---- The final grid (unit tests: generate_test.cpp)

TEST(Generate, BahamasN53U32) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  const auto lm = test::load_shared(path);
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
  const auto lm = test::load_shared(path);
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
  const auto lm = test::load_shared(path);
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
  const auto lm = test::load_shared(path);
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
  const auto lm = test::load_shared(path);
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

// ---- Water topology (unit tests: grid_topology_test.cpp)

struct TopologyCase {
  const char* mesh;
  int blocks;
  double min_quality = 0.35; ///< of the active triangles
};

void PrintTo(const TopologyCase& c, std::ostream* os) { *os << c.mesh << " " << c.blocks << " blocks"; }

class TopologySlow : public ::testing::TestWithParam<TopologyCase> {};

TEST_P(TopologySlow, RealMeshKeepsItsWaterTopology) {
  const TopologyCase rc = GetParam();
  BSGEN_REQUIRE_MESH(path, rc.mesh);
  const auto lm = test::load_shared(path);
  const GeneratedGrid g = generate(lm.metric, rc.blocks, 9);
  EXPECT_EQ(check_block_grid(g.grid), "");
  const TopologyAudit a = measure_grid_topology(g);
  print(rc.mesh, rc.blocks, 9, g, a);
  expect_clean(a);
  double q = 1.0;
  const auto tris = g.grid.triangles();
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (g.adapt.active[t])
      q = std::min(q, mean_ratio(g.grid.xy[tris[t][0]], g.grid.xy[tris[t][1]], g.grid.xy[tris[t][2]]));
  EXPECT_GE(q, rc.min_quality);
}

INSTANTIATE_TEST_SUITE_P(Shared, TopologySlow,
                         ::testing::Values(TopologyCase{"gulf_of_mexico.14", 300},
                                           TopologyCase{"gulf_of_mexico.14", 112}, TopologyCase{"north_sea.msh", 170},
                                           TopologyCase{"north_sea.msh", 86}, TopologyCase{"galveston_utm.14", 50},
                                           TopologyCase{"galveston_utm.14", 120},
                                           // very coarse: released coast vertices once went 130 km out to sea
                                           TopologyCase{"mediterranean.14", 1171, 0.2}),
                         [](const auto& info) {
                           std::string s = info.param.mesh;
                           return s.substr(0, s.find('.')) + "_" + std::to_string(info.param.blocks);
                         });

// ---- `bsgen generate` is deterministic (unit tests: determinism_test.cpp)

TEST(DeterminismSlow, GenerateWritesIdenticalFilesForOneAndTwoThreadsAndTwoRuns) {
  BSGEN_REQUIRE_MESH(mesh, "bahamas.14");
  bsgen::test::TempDir dir;
  std::map<std::string, std::string> first;
  int run_index = 0;
  for (const int threads : {1, 2, 2}) {
    const fs::path out = dir / ("run" + std::to_string(run_index++));
    std::string log;
    ASSERT_EQ(run_command(cli_path() + " -q --threads " + std::to_string(threads) + " generate " + mesh.string() +
                              " --blocks 84 --block-elements 32 --ranks 4 --stages -o " + out.string(),
                          &log),
              0)
        << log;
    const auto files = output_files(out);
    if (first.empty()) {
      // The run wrote every kind of output, so the comparison below covers them all.
      for (const char* f : {"grid.vtu", "grid.14", "grid.15", "grid.nc", "report.json", "overview.png", "quality.png",
                            "stages.png", "cfl.png", "exastencils/bahamas.bsg", "exastencils/b3_5.block",
                            "exastencils/bath_b0_5.txt", "exastencils/maskLower_b2_5.txt"})
        EXPECT_TRUE(files.count(f)) << f;
      first = files;
      continue;
    }
    std::vector<std::string> names_a, names_b;
    for (const auto& [k, v] : first)
      names_a.push_back(k);
    for (const auto& [k, v] : files)
      names_b.push_back(k);
    ASSERT_EQ(names_a, names_b) << "run " << run_index - 1 << " (" << threads << " threads) wrote other files";
    for (const auto& [name, bytes] : first) {
      const std::string& other = files.at(name);
      EXPECT_TRUE(bytes == other) << name << " differs between run 0 (1 thread) and run " << run_index - 1 << " ("
                                  << threads << " threads): " << bytes.size() << " vs " << other.size() << " bytes";
    }
  }
}

} // namespace bsgen::test::e2e_pipeline
