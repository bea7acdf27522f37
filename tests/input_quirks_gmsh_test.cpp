// Real-world quirks of the Gmsh boundary groups that Thetis and Gmsh users' meshes carry, each file written by the test
// itself: physical names whatever their case, numbered groups without names, names that are not UTF-8, several
// surfaces without physical groups.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bsgen/core/error.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/io/gmsh.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/mesh/mesh_parts.hpp"
#include "bsgen/mesh/mesh_projection.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/pipeline/component_blocks.hpp"
#include "bsgen/report/mesh_check.hpp"
#include "bsgen/report/utf8.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

// ---------------------------------------------------------------------------------------------------------------
// Gmsh boundary groups

/// Two unit squares side by side as two Gmsh surfaces: nodes 1 (0,0) 2 (1,0) 3 (2,0) 4 (2,1) 5 (1,1) 6 (0,1); curves
/// (entity tags) 1 bottom-left, 2 bottom-right, 3 right, 4 top-right, 5 top-left, 6 left. `phys[c]` is the physical
/// tag of curve c (0: none); `names` the $PhysicalNames of dimension 1.
std::string two_squares_22(const std::map<int, int>& phys, const std::map<int, std::string>& names) {
  const int curves[6][2] = {{1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}, {6, 1}};
  std::string s = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  if (!names.empty()) {
    s += "$PhysicalNames\n" + std::to_string(names.size()) + "\n";
    for (const auto& [tag, name] : names)
      s += "1 " + std::to_string(tag) + " \"" + name + "\"\n";
    s += "$EndPhysicalNames\n";
  }
  s += "$Nodes\n6\n1 0 0 0\n2 1000 0 0\n3 2000 0 0\n4 2000 1000 0\n5 1000 1000 0\n6 0 1000 0\n$EndNodes\n";
  s += "$Elements\n10\n";
  int e = 0;
  for (int c = 1; c <= 6; ++c) {
    const int p = phys.count(c) ? phys.at(c) : 0;
    s += std::to_string(++e) + " 1 2 " + std::to_string(p) + " " + std::to_string(c) + " " +
         std::to_string(curves[c - 1][0]) + " " + std::to_string(curves[c - 1][1]) + "\n";
  }
  s += "7 2 2 0 1 1 2 5\n8 2 2 0 1 1 5 6\n9 2 2 0 2 2 3 4\n10 2 2 0 2 2 4 5\n";
  s += "$EndElements\n";
  return s;
}

std::map<BoundaryKind, std::size_t> edge_kinds(const OceanMesh& m) {
  std::map<BoundaryKind, std::size_t> k;
  for (const auto& e : boundary_edges(m))
    ++k[e.kind];
  return k;
}

TEST(GmshQuirks, PhysicalNamesAreRecognisedWhateverTheirCase) {
  io::GmshReadOptions opt;
  Diagnostics diag;
  const OceanMesh m = io::read_gmsh(
      "n.msh",
      two_squares_22({{1, 7}, {2, 7}, {3, 8}, {4, 9}, {5, 9}, {6, 9}}, {{7, "COAST"}, {8, "Open"}, {9, "River"}}), opt,
      diag);
  const auto k = edge_kinds(m);
  EXPECT_EQ(k.at(BoundaryKind::Land), 2u);
  EXPECT_EQ(k.at(BoundaryKind::OpenSea), 1u);
  EXPECT_EQ(k.at(BoundaryKind::River), 3u);
  for (const char* name : {"ocean", "OCEAN_boundary", "open", "Land", "coastline", "island", "river_inflow"})
    EXPECT_NE(io::kind_from_physical_name(name), BoundaryKind::Interior) << name;
  EXPECT_EQ(io::kind_from_physical_name("ocean"), BoundaryKind::OpenSea);
  EXPECT_EQ(io::kind_from_physical_name("Island 3"), BoundaryKind::Island);
}

TEST(GmshQuirks, NumberedGroupsWithoutNamesWarnAndOpenBoundaryMarksThem) {
  // Tags only (as a coastal model's examples write them): 1 open ocean (right), 2 river (left), 3 coast (the rest).
  const std::string text = two_squares_22({{1, 3}, {2, 3}, {3, 1}, {4, 3}, {5, 3}, {6, 2}}, {});
  io::GmshReadOptions opt;
  Diagnostics diag;
  const OceanMesh all_land = io::read_gmsh("t.msh", text, opt, diag);
  EXPECT_EQ(edge_kinds(all_land).at(BoundaryKind::Land), 6u);
  ASSERT_EQ(diag.warnings.size(), 1u);
  EXPECT_NE(diag.warnings[0].find("--open-boundary"), std::string::npos) << diag.warnings[0];
  EXPECT_NE(diag.warnings[0].find("1, 2, 3"), std::string::npos) << diag.warnings[0];
  opt.open_boundary = {"1"};
  Diagnostics d2;
  io::GmshFileInfo info;
  const OceanMesh open = io::read_gmsh("t.msh", text, opt, d2, &info);
  EXPECT_EQ(edge_kinds(open).at(BoundaryKind::OpenSea), 1u);
  EXPECT_TRUE(d2.warnings.empty()) << d2.warnings.front();
  EXPECT_EQ(info.group_kinds.at(1), BoundaryKind::OpenSea);
  EXPECT_EQ(info.group_edges.at(3), 4u);
  // By name, case-insensitive; an unknown one lists what the file has.
  opt.open_boundary = {"Right Side"};
  Diagnostics d3;
  const std::string named = two_squares_22({{1, 3}, {2, 3}, {3, 1}, {4, 3}, {5, 3}, {6, 2}}, {{1, "right side"}});
  EXPECT_EQ(edge_kinds(io::read_gmsh("t.msh", named, opt, d3)).at(BoundaryKind::OpenSea), 1u);
  opt.open_boundary = {"42"};
  try {
    io::read_gmsh("t.msh", text, opt, d3);
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("it has: 1, 2, 3"), std::string::npos) << e.what();
  }
}

TEST(GmshQuirks, NamesWithInvalidUtf8StillGiveJson) {
  EXPECT_EQ(valid_utf8("open sea"), "open sea");
  EXPECT_EQ(valid_utf8("K\xc3\xbcste"), "K\xc3\xbcste"); // valid UTF-8 stays
  EXPECT_EQ(valid_utf8("open \xbb"
                       "ea"),
            "open \xef\xbf\xbd"
            "ea");
  EXPECT_EQ(valid_utf8("\xe0\x80\x80"), "\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd"); // overlong
  EXPECT_EQ(valid_utf8("\xed\xa0\x80"), "\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd"); // surrogate
  EXPECT_EQ(valid_utf8("\xf0\x9f\x8c\x8a"), "\xf0\x9f\x8c\x8a");                 // U+1F30A
  EXPECT_EQ(valid_utf8("ab\xc3"), "ab\xef\xbf\xbd");                             // cut short
}

TEST(GmshQuirks, SeveralSurfacesWithoutPhysicalGroups) {
  // 2.2 without any physical group: the curves go by their entity tags.
  io::GmshReadOptions opt;
  Diagnostics diag;
  io::GmshFileInfo info;
  const OceanMesh m = io::read_gmsh("s.msh", two_squares_22({}, {}), opt, diag, &info);
  EXPECT_EQ(m.num_triangles(), 4u);
  EXPECT_TRUE(info.groups_from_entities);
  EXPECT_EQ(info.group_kinds.size(), 6u);
  EXPECT_EQ(edge_kinds(m).at(BoundaryKind::Land), 6u);
  opt.open_boundary = {"3"}; // the right curve, by entity tag
  Diagnostics d2;
  const OceanMesh open = io::read_gmsh("s.msh", two_squares_22({}, {}), opt, d2);
  EXPECT_EQ(edge_kinds(open).at(BoundaryKind::OpenSea), 1u);

  // 4.1, two surface entities, curves without physical tags.
  std::string s = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 6 2 0\n";
  const int curves[6][2] = {{1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}, {6, 1}};
  for (int c = 1; c <= 6; ++c)
    s += std::to_string(c) + " 0 0 0 2000 1000 0 0 0\n";
  s += "1 0 0 0 1000 1000 0 0 0\n2 1000 0 0 2000 1000 0 0 0\n$EndEntities\n";
  s += "$Nodes\n1 6 1 6\n2 1 0 6\n1\n2\n3\n4\n5\n6\n0 0 0\n1000 0 0\n2000 0 0\n2000 1000 0\n1000 1000 0\n0 1000 0\n"
       "$EndNodes\n";
  s += "$Elements\n8 10 1 10\n";
  for (int c = 1; c <= 6; ++c)
    s += "1 " + std::to_string(c) + " 1 1\n" + std::to_string(c) + " " + std::to_string(curves[c - 1][0]) + " " +
         std::to_string(curves[c - 1][1]) + "\n";
  s += "2 1 2 2\n7 1 2 5\n8 1 5 6\n2 2 2 2\n9 2 3 4\n10 2 4 5\n$EndElements\n";
  Diagnostics d3;
  io::GmshFileInfo i41;
  opt.open_boundary = {"6"};
  const OceanMesh m41 = io::read_gmsh("s41.msh", s, opt, d3, &i41);
  EXPECT_EQ(m41.num_triangles(), 4u);
  EXPECT_TRUE(i41.groups_from_entities);
  EXPECT_EQ(edge_kinds(m41).at(BoundaryKind::OpenSea), 1u);
}

} // namespace
} // namespace bsgen
