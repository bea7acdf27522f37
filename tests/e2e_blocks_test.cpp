// End-to-end tests of the block-structure stages on ../shared/meshes, each skipped with a message where absent.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "block_structure_checks.hpp"
#include "blossom_checks.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/mesh/mesh_projection.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/metrics/cfl.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/quad/blossom_quad.hpp"
#include "bsgen/quad/parity_split.hpp"
#include "bsgen/quad/quad_smoothing.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "quad_smoothing_checks.hpp"
#include "refinement_checks.hpp"
#include "remesh_checks.hpp"
#include "signed_distance_checks.hpp"
#include "simplify_checks.hpp"
#include "test_support.hpp"

namespace bsgen::test::e2e_blocks {

// ---- Simplification (unit tests: simplify_test.cpp)

std::size_t open_sea_edges(const OceanMesh& m) {
  std::size_t n = 0;
  for (const auto& e : boundary_edges(m))
    n += e.kind == BoundaryKind::OpenSea ? 1 : 0;
  return n;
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

TEST(Simplify, VirtualContractionsOffStillSound) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  const OceanMesh input = test::load_metric(path.string());
  SimplifyOptions opt;
  opt.virtual_contractions = false;
  const Outcome o = simplify_and_check(input, 53, opt);
  expect_sound(o, 53);
  EXPECT_EQ(o.stats.virtual_contractions, 0u);
}

// ---- Remeshing (unit tests: remesh_test.cpp)

TEST(RemeshStage, Bahamas) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  const OceanMesh input = test::load_metric(path.string());
  for (int blocks : {50, 53, 100, 250, 2000}) {
    SCOPED_TRACE(blocks);
    const StageOutcome o = simplify_and_remesh(input, blocks);
    expect_sound(o, blocks, 0.45); // measured min 0.501 … 0.676
  }
}

// The larger real meshes are Slow (20–30 s each under the sanitizers, which keep RemeshStage.Bahamas).
TEST(RemeshStageSlow, GulfOfMexico) {
  BSGEN_REQUIRE_MESH(path, "gulf_of_mexico.14");
  const OceanMesh input = test::load_metric(path.string(), CppProjection{-94.5, 29.0});
  for (int blocks : {300, 999}) {
    SCOPED_TRACE(blocks);
    const StageOutcome o = simplify_and_remesh(input, blocks);
    // Measured min 0.468 (N_B = 300; simplified 0.149) and 0.397 (N_B = 999). Without the final quality flips
    // N_B = 300 ends at 0.178: a poor triangle with all vertices on the coast, which smoothing cannot move.
    expect_sound(o, blocks, 0.35);
  }
}

TEST(RemeshStageSlow, WesternNorthAtlantic) {
  BSGEN_REQUIRE_MESH(path, "wnat_east.14");
  const OceanMesh input = test::load_metric(path.string());
  const StageOutcome o = simplify_and_remesh(input, 1000);
  expect_sound(o, 1000, 0.4); // measured min 0.500
}

// ---- Blossom-Quad (unit tests: blossom_quad_test.cpp)

void convert_real(const std::string& name, std::size_t expected_triangles) {
  BSGEN_REQUIRE_MESH(path, name);
  Diagnostics diag;
  OceanMesh m = io::read_fort14(path.string(), diag);
  ASSERT_EQ(m.triangles.size(), expected_triangles);
  split_for_even_parity(m);
  BlossomQuadResult rep;
  QuadMesh q = blossom_quad(m, &rep);
  expect_valid_conversion(m, q);
  std::cout << name << ": " << m.triangles.size() << " triangles -> " << q.quads.size() << " quads; external pairs "
            << rep.matching.external_pairs << (rep.matching.used_vertex_fallback ? " (vertex fallback)" : "")
            << ", merge steps " << rep.merge.steps << ", repairs " << rep.repairs << ", nonconvex "
            << rep.quality.nonconvex << ", eta min/mean " << rep.quality.min_blossom << "/" << rep.quality.mean_blossom
            << ", matching " << rep.matching_s << " s, merging " << rep.merging_s << " s\n";
}

TEST(BlossomQuad, RealBahamas) { convert_real("bahamas.14", 1696); }
TEST(BlossomQuad, RealGalveston) { convert_real("galveston_utm.14", 3397); }
TEST(BlossomQuad, RealGulfOfMexico3k) { convert_real("gulf_of_mexico_3k.14", 3325); }
TEST(BlossomQuad, RealGulfOfMexico) { convert_real("gulf_of_mexico.14", 14269); }
TEST(BlossomQuad, RealWnatEast3k) { convert_real("wnat_east_3k.14", 3420); }
TEST(BlossomQuad, RealWnatEast) { convert_real("wnat_east.14", 18578); }

TEST(BlossomQuad, BahamasGivesExactly848Quads) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  Diagnostics diag;
  OceanMesh m = io::read_fort14(path.string(), diag);
  EXPECT_EQ(split_for_even_parity(m), 0);
  EXPECT_EQ(blossom_quad(m).quads.size(), 848u);
}

// ---- Quad smoothing (unit tests: quad_smoothing_test.cpp)

/// Where the reflex (or flat) corners of the non-convex quads sit: "b<k>" a boundary node in k quads, "i<k>" an
/// interior node of valence k.
std::string reflex_corners(const QuadMesh& m) {
  std::vector<int> valence(m.num_nodes(), 0);
  std::vector<char> boundary(m.num_nodes(), 0);
  for (const auto& q : m.quads)
    for (int v : q)
      ++valence[v];
  for (const auto& e : m.boundary)
    boundary[e.a] = boundary[e.b] = 1;
  std::string out;
  for (std::size_t q = 0; q < m.num_quads(); ++q) {
    const auto c = m.corners(q);
    for (int k = 0; k < 4; ++k)
      if (!(orient2d(c[(k + 3) % 4], c[k], c[(k + 1) % 4]) > 0.0)) {
        const int v = m.quads[q][k];
        out += (boundary[v] ? " b" : " i") + std::to_string(valence[v]);
      }
  }
  return out;
}

QuadMesh pipeline_quads(const std::filesystem::path& path, int blocks) {
  const io::LoadedMesh lm = test::load_shared(path);
  Options o;
  o.blocks = blocks;
  o.quad_smoothing.enabled = false; // the raw Blossom-Quad output
  return build_block_structure(lm.metric, o).quads;
}

void real_case(const std::string& name, int blocks, bool expect_fewer_nonconvex = true) {
  BSGEN_REQUIRE_MESH(path, name);
  const QuadMesh raw = pipeline_quads(path, blocks);
  ASSERT_EQ(raw.num_quads(), std::size_t(blocks));
  QuadMesh m = raw;
  const auto rep = smooth_quad_mesh(m);
  print(name + " N_B=" + std::to_string(blocks), rep);
  std::cout << "  reflex corners before:" << reflex_corners(raw) << "\n  after:" << reflex_corners(m) << "\n";
  expect_improved(raw, m, rep, {}, expect_fewer_nonconvex);
  // Determinism: a second run and a run on one thread give the same mesh.
  QuadMesh again = raw;
  smooth_quad_mesh(again);
  EXPECT_TRUE(identical(m, again));
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  QuadMesh one = raw;
  smooth_quad_mesh(one);
  omp_set_num_threads(2);
  QuadMesh two = raw;
  smooth_quad_mesh(two);
  omp_set_num_threads(threads);
  EXPECT_TRUE(identical(m, one));
  EXPECT_TRUE(identical(m, two));
}

TEST(QuadSmoothing, RealBahamas53) { real_case("bahamas.14", 53); }
// Gulf's single non-convex quad has its reflex corner on a concave coast node that no move or re-split fixes.
TEST(QuadSmoothing, RealGulfOfMexico300) { real_case("gulf_of_mexico.14", 300, false); }
TEST(QuadSmoothing, RealWnatEast300) { real_case("wnat_east.14", 300); }
// Slow under the sanitizers (40 s): the Release pass runs it; the other real cases run in both.
TEST(QuadSmoothingSlow, RealWnatEast1000) { real_case("wnat_east.14", 1000); }
TEST(QuadSmoothing, RealNorthSea250) { real_case("north_sea.msh", 250); }

// ---- Block structure and `bsgen blocks` (unit tests: block_structure_test.cpp)

struct Case {
  const char* mesh;
  std::vector<int> blocks;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.mesh << " at";
  for (const int b : c.blocks)
    *os << " " << b;
  *os << " blocks";
}

class BlockStructureReal : public ::testing::TestWithParam<Case> {};

TEST_P(BlockStructureReal, ExactCountValidQuadsAndCoverage) {
  const Case& c = GetParam();
  BSGEN_REQUIRE_MESH(path, c.mesh);
  const io::LoadedMesh lm = test::load_shared(path);
  for (int n : c.blocks) {
    const BlockStructure bs = run(lm.metric, n);
    expect_valid_blocks(lm.metric, bs, n, std::string(c.mesh) + " N_B=" + std::to_string(n));
    expect_covers(lm.metric, bs);
  }
}

INSTANTIATE_TEST_SUITE_P(Shared, BlockStructureReal,
                         ::testing::Values(Case{"bahamas.14", {50, 53, 100, 250, 2000}},
                                           Case{"gulf_of_mexico.14", {300, 999}}, Case{"wnat_east.14", {1000}},
                                           Case{"galveston_utm.14", {53, 300}}, Case{"north_sea.msh", {250}}),
                         [](const auto& info) {
                           std::string n = info.param.mesh;
                           return n.substr(0, n.find('.'));
                         });

TEST(BlockStructure, LargeIslandSurvivesAtTheCoarseLevel) {
  BSGEN_REQUIRE_MESH(path, "gulf_of_mexico.14");
  const io::LoadedMesh lm = test::load_shared(path);
  const BlockStructure bs = run(lm.metric, 999);
  const auto loops = boundary_loops(bs.remeshed);
  const auto islands = std::count_if(loops.begin(), loops.end(), [](const auto& l) { return l.is_island(); });
  EXPECT_GE(islands, 1); // Galveston Island and the other large ones are about a block wide at N_B = 999
}

TEST(BlocksCli, WritesEveryFileAndTheSummary) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(test::run_command(
                test::cli_path() + " -q blocks " + path.string() + " --blocks 53 -o " + (dir / "out").string(), &out),
            0)
      << out;
  for (const char* f : {"simplified.vtu", "remeshed.vtu", "quads.vtu", "quads.msh", "blocks.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  std::ifstream in(dir / "out" / "blocks.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["quads"], 53);
  EXPECT_EQ(j["blocks"], 53);
  EXPECT_GT(j["quad_quality"]["min"].get<double>(), 0.0);
  EXPECT_GT(j["quad_quality"]["mean"].get<double>(), j["quad_quality"]["min"].get<double>());
  EXPECT_TRUE(j["nonconvex_quads"].is_number_integer());
  for (const char* stage : {"fields", "simplify", "remesh", "quads", "total"})
    EXPECT_TRUE(j["timings_s"].contains(stage)) << stage;
  // The Gmsh file holds 53 quadrangles (element type 3) in one surface block, after the boundary lines (type 1).
  std::ifstream msh(dir / "out" / "quads.msh");
  std::string line;
  while (std::getline(msh, line) && line != "$Elements") {
  }
  std::size_t blocks = 0, elements = 0, quads = 0, lines = 0;
  msh >> blocks >> elements;
  std::getline(msh, line);
  for (std::size_t b = 0; b < blocks; ++b) {
    int dim = 0, tag = 0, type = 0;
    std::size_t n = 0;
    msh >> dim >> tag >> type >> n;
    std::getline(msh, line);
    (type == 3 ? quads : lines) += n;
    EXPECT_EQ(dim, type == 3 ? 2 : 1);
    for (std::size_t k = 0; k < n; ++k)
      std::getline(msh, line);
  }
  EXPECT_EQ(quads, 53u);
  EXPECT_GT(lines, 0u) << "the block boundary as lines";
  EXPECT_EQ(elements, quads + lines);
  // Impossible options: exit code 2, no output folder content.
  EXPECT_EQ(test::run_command(
                test::cli_path() + " blocks " + path.string() + " --blocks 0 -o " + (dir / "bad").string(), &out),
            2);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad" / "blocks.json"));
}

// ---- Structured refinement (unit tests: structured_refinement_test.cpp)

TEST(StructuredRefinement, BahamasN5AndN9) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  Diagnostics diag;
  OceanMesh tri = io::read_fort14(path.string(), diag);
  ASSERT_EQ(split_for_even_parity(tri), 0);
  const QuadMesh qm = blossom_quad(tri);
  ASSERT_EQ(qm.quads.size(), 848u);
  for (int n : {5, 9}) {
    SCOPED_TRACE(n);
    RefinementResult rep, authors;
    const BlockGrid g = refine_blocks(qm, {.n = n}, &rep);
    expect_valid_refinement(qm, g, rep, n);
    EXPECT_EQ(g.num_triangles(), 848u * 2 * (n - 1) * (n - 1));
    // The open boundary reaches the fragments.
    int open = 0;
    for (const auto& f : g.fragments)
      for (const auto& s : f.sides)
        open += s.kind == BoundaryKind::OpenSea;
    EXPECT_GT(open, 0);
    // The paper's rule is per-block optimal, so its worst triangle is no worse than the authors' heuristic's.
    const BlockGrid ga = refine_blocks(qm, {.n = n, .orientation = OrientationRule::MaxAngle}, &authors);
    EXPECT_EQ(check_block_grid(ga), "");
    EXPECT_GE(rep.quality.min, authors.quality.min);
    EXPECT_GE(rep.quality.mean, authors.quality.mean - 1e-3);
    // Without the repair of poor blocks the placement is purely bilinear, valid, and not better.
    RefinementResult plain;
    const BlockGrid gp = refine_blocks(qm, {.n = n, .repair_below = 0.0}, &plain);
    EXPECT_EQ(check_block_grid(gp), "");
    EXPECT_EQ(plain.repaired_blocks, 0);
    EXPECT_GE(rep.quality.min, plain.quality.min);
    if (n == 9) {
      EXPECT_GT(rep.quality.min, 0.3); // measured 0.352 (0.169 bilinear only)
    }
    const OceanMesh view = to_ocean_mesh(g);
    EXPECT_EQ(view.triangles.size(), g.num_triangles());
    std::cout << "bahamas n=" << n << ": q_min " << rep.quality.min << " (max-angle rule " << authors.quality.min
              << "), q_mean " << rep.quality.mean << " (" << authors.quality.mean << "), nonconvex "
              << rep.nonconvex_blocks << ", repaired " << rep.repaired_blocks << ", rotated " << rep.rotated_blocks
              << ", bilinear only q_min " << plain.quality.min << "\n";
  }
}

// ---- Signed distance (unit tests: signed_distance_test.cpp)

TEST(SignedDistance, BahamasMatchesBruteForceAndTriangleLocation) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  check_against_mesh(test::read_fort14_file(path), 20000, 5);
}

TEST(SignedDistance, GulfOfMexicoProjectedMatchesTriangleLocation) {
  BSGEN_REQUIRE_MESH(path, "gulf_of_mexico.14");
  OceanMesh geo = test::read_fort14_file(path);
  geo.crs.kind = CoordinateKind::Geographic;
  check_against_mesh(project_to_metres(geo, CppProjection{-94.5, 29.0}), 5000, 6);
}

TEST(SignedDistance, MediterraneanSignMatchesTriangleLocation) {
  BSGEN_REQUIRE_MESH(path, "mediterranean.14");
  const OceanMesh mesh = test::read_fort14_file(path);
  const Coastline c = build_coastline(mesh);
  EXPECT_EQ(c.loops().size(), 370u); // mainland + 369 islands
  const TriangleLocator loc(mesh);
  const auto pts = test::random_points(c.bbox(), 50000, 8, 0.1);
  const auto sdf = signed_distance(c, std::span<const Vec2>(pts));
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (sdf[i] != 0.0) {
      ASSERT_EQ(sdf[i] < 0.0, loc.locate(pts[i]) >= 0) << i;
    }
  for (std::size_t i = 0; i < pts.size(); i += 250)
    ASSERT_EQ(std::fabs(sdf[i]), brute_distance(c, pts[i])) << i;
}

// ---- CFL quotients (unit tests: cfl_test.cpp)

// Nodes and elements of a fort.14 only (no boundaries), triangles made CCW; enough for metric checks.
OceanMesh read_nodes_and_elements(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::size_t ne = 0, np = 0;
  in >> ne >> np;
  OceanMesh m;
  m.xy.resize(np);
  m.depth.resize(np);
  for (std::size_t i = 0; i < np; ++i) {
    long id;
    in >> id >> m.xy[i].x >> m.xy[i].y >> m.depth[i];
  }
  m.triangles.resize(ne);
  for (auto& t : m.triangles) {
    long id, three;
    in >> id >> three >> t[0] >> t[1] >> t[2];
    for (int& v : t)
      --v;
    if (orient2d(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]]) < 0) std::swap(t[1], t[2]);
  }
  if (!in) throw std::runtime_error("cannot parse " + path);
  return m;
}

// Paper §5.1: the Gulf of Mexico input mesh has CFL quotients between 36 and 11580.
TEST(CflTest, GulfOfMexicoMatchesPaperRange) {
  BSGEN_REQUIRE_MESH(path, "gulf_of_mexico.14");
  OceanMesh geo = read_nodes_and_elements(path.string());
  ASSERT_EQ(geo.num_triangles(), 14269u);
  ASSERT_TRUE(looks_geographic(geo));
  geo.crs.kind = CoordinateKind::Geographic;
  const OceanMesh m = project_to_metres(geo, CppProjection{-94.5, 29.0});
  const CflStats s = cfl_stats(cfl_quotients(m));
  EXPECT_EQ(s.dry, 0u);
  // Measured 36.51 and 11580.52: the authors' per-edge rule reproduces the paper's figures.
  EXPECT_NEAR(s.min, 36.5, 0.5);
  EXPECT_NEAR(s.max, 11580.5, 1.0);
}

} // namespace bsgen::test::e2e_blocks
