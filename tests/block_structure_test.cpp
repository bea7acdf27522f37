// End-to-end tests of the block-structure stage (paper §3): input mesh → exactly N_B quad blocks.

#include "bsgen/pipeline/block_structure.hpp"

#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bsgen/examples/example_domains.hpp"
#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/metrics/quad_quality.hpp"
#include "test_support.hpp"

using namespace bsgen;

namespace {

/// The properties every result must have.
void expect_valid_blocks(const OceanMesh& input, const BlockStructure& bs, int blocks, const std::string& what) {
  SCOPED_TRACE(what);
  const QuadMesh& q = bs.quads;
  ASSERT_EQ(q.num_quads(), static_cast<std::size_t>(blocks));
  EXPECT_EQ(check_quad_mesh(q), "");
  EXPECT_TRUE(non_manifold_nodes(q).empty());
  for (std::size_t f = 0; f < q.num_quads(); ++f) {
    const auto& v = q.quads[f];
    const std::array<Vec2, 4> p{q.xy[v[0]], q.xy[v[1]], q.xy[v[2]], q.xy[v[3]]};
    ASSERT_TRUE(is_simple_ccw_quad(p)) << "quad " << f;
    ASSERT_GE(valid_diagonal(p), 0) << "quad " << f;
  }
  // The quads tile exactly the remeshed triangles.
  double quad_area_sum = 0.0, tri_area = 0.0;
  for (std::size_t f = 0; f < q.num_quads(); ++f)
    quad_area_sum += quad_area(q, f);
  for (const auto& t : bs.remeshed.triangles)
    tri_area += 0.5 * orient2d(bs.remeshed.xy[t[0]], bs.remeshed.xy[t[1]], bs.remeshed.xy[t[2]]);
  EXPECT_NEAR(quad_area_sum, tri_area, 1e-9 * tri_area);
  EXPECT_EQ(bs.remeshed.num_triangles(), static_cast<std::size_t>(2 * blocks));
  // No stage leaves a non-manifold vertex or an inverted triangle.
  for (const OceanMesh* m : {&bs.simplified, &bs.remeshed}) {
    for (const auto& t : m->triangles)
      ASSERT_GT(orient2d(m->xy[t[0]], m->xy[t[1]], m->xy[t[2]]), 0.0);
    std::vector<int> starts(m->num_nodes(), 0);
    for (const auto& e : boundary_edges(*m))
      ++starts[e.a];
    for (int c : starts)
      ASSERT_LE(c, 1); // a pinch vertex would start two boundary edges
  }
  // Open-sea boundary survives when the input has one.
  bool input_open = false, quad_open = false;
  for (const auto& e : boundary_edges(input))
    input_open |= e.kind == BoundaryKind::OpenSea;
  for (const auto& e : q.boundary)
    quad_open |= e.kind == BoundaryKind::OpenSea;
  EXPECT_EQ(input_open, quad_open);
  // Strict convexity is the rule (the paper tolerates a few, Fig. 1c).
  EXPECT_LE(bs.blossom.quality.nonconvex, q.num_quads() / 10 + 1);
}

/// §3.1: the simplified mesh covers the input domain — every input node is inside it or within a small fraction of
/// the nearest coarse boundary edge's length of its boundary (nearly straight boundary vertices, with turn angles
/// below the 3° convexity threshold, are collapsed to the midpoint and may cut off a thin sliver). The exception are
/// the dead-end channels closed before simplifying: only nodes of their triangles (3 per triangle at most) may lie
/// farther out.
void expect_covers(const OceanMesh& input, const BlockStructure& bs) {
  const TriangleLocator loc(bs.simplified);
  const Coastline coast = build_coastline(bs.simplified);
  std::size_t outside = 0, far_out = 0;
  for (Vec2 p : input.xy) {
    if (loc.locate(p) >= 0) continue;
    ++outside;
    const NearestHit hit = coast.nearest(p);
    const CoastSegment& seg = coast.segments()[hit.segment];
    far_out += hit.distance / distance(seg.a, seg.b) >= 0.03;
  }
  EXPECT_LE(far_out, 3 * bs.simplify.channel_triangles) << outside << " input nodes outside the simplified mesh, "
                                                        << bs.simplify.channel_triangles << " channel triangles closed";
}

io::LoadedMesh load(const std::filesystem::path& path) {
  Diagnostics diag;
  return io::load_mesh(path.string(), {}, diag);
}

BlockStructure run(const OceanMesh& metric, int blocks) {
  Options opt;
  opt.blocks = blocks;
  return build_block_structure(metric, opt);
}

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
  const io::LoadedMesh lm = load(path);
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
  const io::LoadedMesh lm = load(path);
  const BlockStructure bs = run(lm.metric, 999);
  const auto loops = boundary_loops(bs.remeshed);
  const auto islands = std::count_if(loops.begin(), loops.end(), [](const auto& l) { return l.is_island(); });
  EXPECT_GE(islands, 1); // Galveston Island and the other large ones are about a block wide at N_B = 999
}

// Slow under the sanitizers (40 s): the Release pass runs it.
TEST(BlockStructureSlow, ArchipelagoRandomSweep) {
  std::mt19937 rng(20261213);
  for (int k = 0; k < 6; ++k) {
    const unsigned seed = 1 + rng() % 40;
    const int blocks = 40 + static_cast<int>(rng() % 900);
    const OceanMesh mesh = make_example({"archipelago", 0.0, seed});
    const BlockStructure bs = run(mesh, blocks);
    expect_valid_blocks(mesh, bs, blocks,
                        "archipelago seed " + std::to_string(seed) + " N_B=" + std::to_string(blocks));
    expect_covers(mesh, bs);
  }
}

TEST(BlockStructure, ImpossibleCountsAreRefusedWithTheNearestFeasibleValue) {
  Options opt;
  opt.blocks = 0;
  const OceanMesh mesh = make_example({"harbour", 0.0, 1});
  EXPECT_THROW(build_block_structure(mesh, opt), OptionError);
  // Every change of boundary kind is a fixed corner of the coarse mesh: a square whose 40 boundary edges alternate
  // between open sea and land keeps 40 corners, far more than 2 blocks can have.
  OceanMesh grid = test::grid_mesh(10, 10, 1000.0);
  const auto edges = boundary_edges(grid);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const auto& e = edges[k];
    BoundarySegment s;
    s.source = SegmentSource::OpenList;
    s.kind = k % 2 ? BoundaryKind::OpenSea : BoundaryKind::Land;
    s.nodes = {e.a, e.b};
    grid.segments.push_back(s);
  }
  opt.blocks = 2;
  try {
    build_block_structure(grid, opt);
    FAIL() << "expected FeasibilityError";
  } catch (const FeasibilityError& e) {
    EXPECT_GT(e.nearest(), 2);
    EXPECT_NE(std::string(e.what()).find("nearest feasible: --blocks"), std::string::npos) << e.what();
  }
  // With ranks, the value named also splits evenly over them (the sweep's case: 69 blocks named for --ranks 4).
  opt.partition.ranks = 5;
  opt.blocks = 5; // valid for the ranks, below the coarsest structure
  try {
    build_block_structure(grid, opt);
    FAIL() << "expected FeasibilityError";
  } catch (const FeasibilityError& e) {
    EXPECT_GT(e.nearest(), 2);
    EXPECT_EQ(e.nearest() % 5, 0) << e.what();
    EXPECT_NE(std::string(e.what()).find("not reachable"), std::string::npos) << e.what();
  }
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

} // namespace
