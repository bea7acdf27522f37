// Tests of the Gmsh reader (2.2 and 4.1 ASCII) and the Gmsh 4.1 writer.

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "bsgen/io/gmsh.hpp"
#include "bsgen/mesh/topology.hpp"
#include "mesh_checks.hpp"
#include "test_support.hpp"

using namespace bsgen;
using bsgen::io::GmshFileInfo;
using bsgen::io::GmshReadOptions;
using bsgen::io::read_gmsh;
using bsgen::test::expect_domain_on_left;

namespace {

// The physical names of both unit-square files: the bottom edge "open boundary" (tag 1), the other three sides
// "coast" (tag 2), the water (tag 3).
const std::string kSquareNames = R"($PhysicalNames
3
1 1 "open boundary"
1 2 "coast"
2 3 "water"
$EndPhysicalNames
)";

// Unit square, two CCW triangles, in 2.2.
const std::string kSquare22 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n" + kSquareNames + R"($Nodes
4
1 0 0 0
2 1 0 0
3 1 1 0
4 0 1 0
$EndNodes
$Elements
7
1 15 2 0 1 1
2 1 2 1 1 1 2
3 1 2 2 2 2 3
4 1 2 2 2 3 4
5 1 2 2 2 4 1
6 2 2 3 1 1 2 3
7 2 2 3 1 1 3 4
$EndElements
)";

// The same mesh in 4.1: non-contiguous node tags spread over entity blocks, a parametric block, entities carrying
// the physical tags.
const std::string kSquare41 = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n" + kSquareNames + R"($Entities
1 2 1 0
1 0 0 0 0
1 0 0 0 1 0 0 1 1 2 1 -2
2 0 0 0 1 1 0 1 2 2 2 -1
1 0 0 0 1 1 0 1 3 2 1 2
$EndEntities
$Nodes
3 4 10 40
2 1 0 2
10
20
0 0 0
1 0 0
1 2 1 1
30
1 1 0 0.5
0 1 0 1
40
0 1 0
$EndNodes
$Elements
4 7 1 7
0 1 15 1
1 10
1 1 1 1
2 10 20
1 2 1 3
3 20 30
4 30 40
5 40 10
2 1 2 2
6 10 20 30
7 10 30 40
$EndElements
)";

// A square with a square hole (outer 0..3, hole 1..2), all boundary lines in physical 200 without names; the hole's
// lines are listed counter-clockwise, i.e. against the "domain on the left" convention.
const std::string kAnnulus22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
8
1 0 0 0
2 3 0 0
3 3 3 0
4 0 3 0
5 1 1 0
6 2 1 0
7 2 2 0
8 1 2 0
$EndNodes
$Elements
16
1 1 2 200 1 1 2
2 1 2 200 1 2 3
3 1 2 200 1 3 4
4 1 2 200 1 4 1
5 1 2 200 2 5 6
6 1 2 200 2 6 7
7 1 2 200 2 7 8
8 1 2 200 2 8 5
9 2 2 1 1 1 2 6
10 2 2 1 1 1 6 5
11 2 2 1 1 2 3 7
12 2 2 1 1 2 7 6
13 2 2 1 1 3 4 8
14 2 2 1 1 3 8 7
15 2 2 1 1 4 1 5
16 2 2 1 1 4 5 8
$EndElements
)";

OceanMesh read_text(const std::string& text, const GmshReadOptions& opt = {}, GmshFileInfo* info = nullptr) {
  Diagnostics diag;
  return read_gmsh("mem.msh", text, opt, diag, info);
}

// Replaces the first occurrence of `from` (must exist).
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

// Expects read_gmsh to throw InputError at `line` with `fragment` in the message.
void expect_gmsh_error(const std::string& text, std::size_t line, const std::string& fragment) {
  try {
    read_text(text);
    ADD_FAILURE() << "no error; expected line " << line << ": " << fragment;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "mem.msh");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
  }
}

std::map<BoundaryKind, int> edges_per_kind(const OceanMesh& m) {
  std::map<BoundaryKind, int> out;
  for (const auto& e : boundary_edges(m))
    ++out[e.kind];
  return out;
}

} // namespace

TEST(GmshRead, Square22) {
  GmshFileInfo info;
  const OceanMesh m = read_text(kSquare22, {}, &info);
  EXPECT_EQ(info.version, "2.2");
  EXPECT_FALSE(info.depth_from_file);
  EXPECT_EQ(info.skipped_elements, 1u); // the point element
  ASSERT_EQ(m.num_nodes(), 4u);
  EXPECT_EQ(m.xy[2], (Vec2{1, 1}));
  ASSERT_EQ(m.num_triangles(), 2u);
  EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(m.triangles[1], (std::array<int, 3>{0, 2, 3}));
  for (double d : m.depth)
    EXPECT_EQ(d, GmshReadOptions{}.default_depth);
  ASSERT_EQ(m.segments.size(), 2u);
  EXPECT_EQ(m.segments[0].kind, BoundaryKind::OpenSea);
  EXPECT_EQ(m.segments[0].code, 1);
  EXPECT_EQ(m.segments[0].name, "open boundary");
  EXPECT_EQ(m.segments[0].source, SegmentSource::PhysicalTag);
  EXPECT_EQ(m.segments[0].nodes, (std::vector<int>{0, 1}));
  EXPECT_EQ(m.segments[1].kind, BoundaryKind::Land);
  EXPECT_EQ(m.segments[1].name, "coast");
  EXPECT_EQ(m.segments[1].nodes, (std::vector<int>{1, 2, 3, 0}));
  EXPECT_FALSE(m.segments[1].closed);
  expect_domain_on_left(m);
  const auto kinds = edges_per_kind(m);
  EXPECT_EQ(kinds.at(BoundaryKind::OpenSea), 1);
  EXPECT_EQ(kinds.at(BoundaryKind::Land), 3);
}

TEST(GmshRead, Square41MatchesSquare22) {
  GmshFileInfo info;
  const OceanMesh a = read_text(kSquare22);
  const OceanMesh b = read_text(kSquare41, {}, &info);
  EXPECT_EQ(info.version, "4.1");
  EXPECT_EQ(info.line_names.at(1), "open boundary");
  EXPECT_EQ(info.group_kinds.at(2), BoundaryKind::Land);
  EXPECT_EQ(a.xy, b.xy);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.depth, b.depth);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    EXPECT_EQ(a.segments[s].kind, b.segments[s].kind);
    EXPECT_EQ(a.segments[s].code, b.segments[s].code);
    EXPECT_EQ(a.segments[s].name, b.segments[s].name);
    EXPECT_EQ(a.segments[s].nodes, b.segments[s].nodes);
    EXPECT_EQ(a.segments[s].closed, b.segments[s].closed);
  }
}

TEST(GmshRead, FileAndMemoryOverloadsAgree) {
  test::TempDir dir;
  test::write_file(dir / "sq.msh", kSquare41);
  Diagnostics diag;
  const OceanMesh f = read_gmsh((dir / "sq.msh").string(), GmshReadOptions{}, diag);
  const OceanMesh m = read_text(kSquare41);
  EXPECT_EQ(f.xy, m.xy);
  EXPECT_EQ(f.triangles, m.triangles);
  EXPECT_EQ(f.title, "sq.msh");
}

TEST(GmshRead, KindPrecedence) {
  GmshReadOptions opt;
  opt.kinds[2] = BoundaryKind::River; // user map beats the name "coast"
  const OceanMesh m = read_text(kSquare22, opt);
  EXPECT_EQ(m.segments[0].kind, BoundaryKind::OpenSea);
  EXPECT_EQ(m.segments[1].kind, BoundaryKind::River);
  // Without names, tags 1 and 2 are not in the default map: Land.
  const std::string unnamed = edit(kSquare22, "3\n1 1 \"open boundary\"\n1 2 \"coast\"\n", "1\n");
  const OceanMesh u = read_text(unnamed);
  EXPECT_EQ(u.segments[0].kind, BoundaryKind::Land);
  EXPECT_EQ(u.segments[1].kind, BoundaryKind::Land);
  EXPECT_EQ(u.segments[0].name, "");
}

TEST(GmshRead, PhysicalNameRules) {
  using io::kind_from_physical_name;
  EXPECT_EQ(kind_from_physical_name("Open Ocean"), BoundaryKind::OpenSea);
  EXPECT_EQ(kind_from_physical_name("north_sea"), BoundaryKind::OpenSea);
  EXPECT_EQ(kind_from_physical_name("RIVER Elbe"), BoundaryKind::River);
  EXPECT_EQ(kind_from_physical_name("island_3"), BoundaryKind::Island);
  EXPECT_EQ(kind_from_physical_name("coastline"), BoundaryKind::Land);
  EXPECT_EQ(kind_from_physical_name("mainland"), BoundaryKind::Land);
  EXPECT_EQ(kind_from_physical_name("seawall"), BoundaryKind::Land);
  EXPECT_EQ(kind_from_physical_name("radiation"), BoundaryKind::Radiation);
  EXPECT_EQ(kind_from_physical_name("weir"), BoundaryKind::Barrier);
  EXPECT_EQ(kind_from_physical_name("boundary 7"), BoundaryKind::Interior);
}

TEST(GmshRead, HoleBecomesIslandAndSegmentsFollowDomain) {
  const OceanMesh m = read_text(kAnnulus22);
  ASSERT_EQ(m.segments.size(), 2u);
  EXPECT_TRUE(m.segments[0].closed);
  EXPECT_TRUE(m.segments[1].closed);
  EXPECT_EQ(m.segments[0].kind, BoundaryKind::Land); // default map: 200 = coast
  EXPECT_EQ(m.segments[1].kind, BoundaryKind::Island);
  EXPECT_EQ(m.segments[0].nodes, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(m.segments[1].nodes, (std::vector<int>{4, 7, 6, 5})); // reversed: hole runs clockwise
  expect_domain_on_left(m);

  GmshReadOptions keep;
  keep.islands_from_loops = false;
  EXPECT_EQ(read_text(kAnnulus22, keep).segments[1].kind, BoundaryKind::Land);
  GmshReadOptions none;
  none.default_kinds.clear();
  none.kinds[200] = BoundaryKind::OpenSea;
  const OceanMesh o = read_text(kAnnulus22, none);
  EXPECT_EQ(o.segments[0].kind, BoundaryKind::OpenSea);
  EXPECT_EQ(o.segments[1].kind, BoundaryKind::OpenSea); // only Land loops turn into islands
}

TEST(GmshRead, DepthFromZ) {
  const std::string text = edit(edit(kSquare22, "3 1 1 0", "3 1 1 -4.5"), "4 0 1 0", "4 0 1 2");
  GmshFileInfo info;
  Diagnostics diag;
  OceanMesh m = read_gmsh("mem.msh", text, GmshReadOptions{}, diag, &info);
  EXPECT_TRUE(info.z_nonzero);
  EXPECT_FALSE(info.depth_from_file);
  EXPECT_EQ(m.depth[2], 10.0);
  EXPECT_EQ(diag.warnings.size(), 2u); // the point element type, the ignored z
  GmshReadOptions opt;
  opt.use_z_as_depth = true;
  opt.z_depth_scale = -1.0; // z is an elevation
  m = read_text(text, opt, &info);
  EXPECT_TRUE(info.depth_from_file);
  EXPECT_EQ(m.depth, (std::vector<double>{0.0, 0.0, 4.5, -2.0}));
  opt.default_depth = 25.0;
  m = read_text(kSquare22, opt, &info); // all z zero: depth absent
  EXPECT_FALSE(info.depth_from_file);
  EXPECT_EQ(m.depth[0], 25.0);
}

TEST(GmshRead, RepeatedTrianglesAndHigherOrder) {
  // A triangle listed again under a second physical surface is kept once.
  std::string text = edit(kSquare22, "7\n1 15", "8\n1 15");
  text = edit(text, "$EndElements", "8 2 2 4 1 3 4 1\n$EndElements");
  Diagnostics diag;
  EXPECT_EQ(read_gmsh("mem.msh", text, GmshReadOptions{}, diag).num_triangles(), 2u);
  // A quadratic line is reduced to its end nodes (the mid node must exist).
  text = edit(kSquare22, "2 1 2 1 1 1 2", "2 8 2 1 1 1 2 3");
  const OceanMesh m = read_text(text);
  EXPECT_EQ(m.segments[0].nodes, (std::vector<int>{0, 1}));
}

TEST(GmshRead, Errors) {
  // kSquare22 lines: 1 $MeshFormat, 2 version, 10 $Nodes, 11 count, 12..15 nodes, 16 $EndNodes, 17 $Elements,
  // 18 count, 19..25 elements, 26 $EndElements.
  expect_gmsh_error(edit(kSquare22, "2.2 0 8", "2.2 1 8"), 2, "binary .msh is not supported; save as ASCII");
  expect_gmsh_error(edit(kSquare41, "4.1 0 8", "4.1 1 8"), 2, "binary .msh is not supported");
  expect_gmsh_error(edit(kSquare41, "4.1 0 8", "4 0 8"), 2, "not supported; save as version 4.1 or 2.2");
  expect_gmsh_error(edit(kSquare22, "$EndNodes\n", ""), 16, "expected $EndNodes");
  expect_gmsh_error(edit(kSquare22, "$EndElements\n", ""), 25, "missing $EndElements");
  expect_gmsh_error(edit(kSquare22, "7 2 2 3 1 1 3 4", "7 2 2 3 1 1 3 9"), 25, "unknown node tag 9");
  expect_gmsh_error(kSquare22.substr(0, kSquare22.find("3 1 1 0")), 13, "unexpected end of file");
  expect_gmsh_error(edit(kSquare22, "2 1 0 0", "2 abc 0 0"), 13, "expected a number");
  expect_gmsh_error(edit(kSquare22, "3 1 1 0", "3 1 nan 0"), 14, "not a finite number");
  expect_gmsh_error(edit(kSquare22, "4\n1 0 0 0", "5\n1 0 0 0"), 16, "section ended early");
  expect_gmsh_error(edit(kSquare22, "4 0 1 0", "1 0 1 0"), 15, "duplicate node tag 1");
  expect_gmsh_error(edit(kSquare22, "7 2 2 3 1 1 3 4", "7 3 2 3 1 1 2 3 4"), 25,
                    "quadrangles are not supported as input");
  expect_gmsh_error(edit(kSquare22, "7 2 2 3 1 1 3 4", "7 2 2 3 1 1 3"), 25, "needs 3 nodes, found 2");
  expect_gmsh_error(edit(kSquare22, "$MeshFormat", "$Mesh"), 1, "must start with $MeshFormat");
  // kSquare41: 18 node header, 29 last coordinates, 41 triangle block header.
  expect_gmsh_error(edit(kSquare41, "3 4 10 40", "3 5 10 40"), 29, "node blocks hold 4 nodes, the header announces 5");
  expect_gmsh_error(edit(kSquare41, "4 7 1 7", "4 6 1 7"), 41, "hold more than the 6 elements");
  expect_gmsh_error(edit(kSquare41, "1 1 0 0.5", "1 1 0"), 26, "expected 4 fields");
  expect_gmsh_error(edit(kSquare41, "$PhysicalNames", "$PartitionedEntities\n$EndPartitionedEntities\n$PhysicalNames"),
                    4, "partitioned");
}

TEST(GmshRead, NoTrianglesIsAnError) {
  const std::string text = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$EndNodes\n$Elements\n0\n"
                           "$EndElements\n";
  expect_gmsh_error(text, 10, "no triangles");
}

TEST(GmshRead, EveryTruncationIsACleanError) {
  // No prefix of a valid file may crash, hang or be accepted silently as something else than an InputError.
  for (const std::string* text : {&kSquare22, &kSquare41}) {
    for (std::size_t n = 0; n + 1 < text->size(); ++n) {
      try {
        read_text(text->substr(0, n));
        // A cut inside the final "$EndElements\n" newline is still a complete file.
        EXPECT_GE(n, text->size() - 1) << "prefix of " << n << " bytes accepted";
      } catch (const InputError& e) {
        if (n > 0) {
          EXPECT_GT(e.line(), 0u) << n;
        }
      }
    }
  }
}

TEST(GmshWrite, PolygonsRoundTrip) {
  test::TempDir dir;
  const OceanMesh sq = read_text(kSquare22);
  std::vector<std::vector<int>> polys;
  for (const auto& t : sq.triangles)
    polys.push_back({t[0], t[1], t[2]});
  const std::vector<Vec2> xy = {{0.1, 1.0 / 3.0}, {1e6 + 0.7, 2.5e-7}, {1e6 + 0.9, 1.25}, {-3.0, 1.0}};
  io::write_gmsh41((dir / "t.msh").string(), xy, {}, polys);
  Diagnostics diag;
  GmshFileInfo info;
  const OceanMesh m = read_gmsh((dir / "t.msh").string(), GmshReadOptions{}, diag, &info);
  EXPECT_EQ(info.version, "4.1");
  EXPECT_EQ(m.xy, xy); // bit-exact coordinates
  EXPECT_EQ(m.triangles, sq.triangles);
  EXPECT_TRUE(m.segments.empty());
  EXPECT_TRUE(diag.warnings.empty());

  // Quadrangles are written as type 3 in their own block.
  io::write_gmsh41((dir / "q.msh").string(), sq.xy, {0, 0, 1, 1}, {{0, 1, 2, 3}});
  std::ifstream in(dir / "q.msh");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("$Elements\n1 1 1 1\n2 1 3 1\n1 1 2 3 4\n$EndElements"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("1 1 1\n"), std::string::npos);
  try {
    read_gmsh((dir / "q.msh").string(), GmshReadOptions{}, diag);
    ADD_FAILURE() << "quads accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("quadrangles"), std::string::npos);
  }
  EXPECT_THROW(io::write_gmsh41((dir / "bad.msh").string(), sq.xy, {}, {{0, 1}}), std::invalid_argument);
  EXPECT_THROW(io::write_gmsh41((dir / "bad.msh").string(), sq.xy, {}, {{0, 1, 4}}), std::invalid_argument);
  EXPECT_THROW(io::write_gmsh41((dir / "bad.msh").string(), sq.xy, {1.0}, polys), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.msh"));
}

TEST(GmshWrite, OceanMeshRoundTrip) {
  test::TempDir dir;
  OceanMesh a = read_text(kAnnulus22);
  for (std::size_t i = 0; i < a.depth.size(); ++i)
    a.depth[i] = 1.5 * static_cast<double>(i) + 0.1;
  // A segment that did not come from Gmsh is grouped by kind.
  a.segments[1].source = SegmentSource::LandList;
  a.segments[1].code = 1;
  io::GmshWriteOptions wopt;
  wopt.depth_as_z = true;
  io::write_gmsh41((dir / "a.msh").string(), a, wopt);
  GmshReadOptions ropt;
  ropt.use_z_as_depth = true;
  GmshFileInfo info;
  Diagnostics diag;
  const OceanMesh b = read_gmsh((dir / "a.msh").string(), ropt, diag, &info);
  EXPECT_TRUE(info.depth_from_file);
  EXPECT_EQ(b.xy, a.xy);
  EXPECT_EQ(b.depth, a.depth);
  EXPECT_EQ(b.triangles, a.triangles);
  ASSERT_EQ(b.segments.size(), 2u);
  EXPECT_EQ(b.segments[0].code, 200);
  EXPECT_EQ(b.segments[0].name, "land");
  EXPECT_EQ(b.segments[0].kind, BoundaryKind::Land);
  EXPECT_EQ(b.segments[1].code, 1003);
  EXPECT_EQ(b.segments[1].name, "island");
  EXPECT_EQ(b.segments[1].kind, BoundaryKind::Island);
  EXPECT_EQ(b.segments[1].nodes, a.segments[1].nodes);
  EXPECT_TRUE(b.segments[1].closed);
}
