// End-to-end tests of the readers and `bsgen info` on ../shared/meshes, each skipped with a message where absent.

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/io/fort17.hpp"
#include "bsgen/io/gmsh.hpp"
#include "bsgen/mesh/topology.hpp"
#include "cli_json.hpp"
#include "mesh_checks.hpp"
#include "test_support.hpp"

namespace bsgen::test::e2e_readers {

using io::Fort17;
using io::GmshFileInfo;
using io::GmshReadOptions;
using io::read_fort14;
using io::read_fort17;
using io::read_gmsh;

// ---- fort.14 reader (unit tests: fort14_test.cpp)

struct RealMesh {
  const char* file;
  std::size_t nodes, triangles, open, islands;
};

void PrintTo(const RealMesh& m, std::ostream* os) {
  *os << m.file << ": " << m.nodes << " nodes, " << m.triangles << " triangles";
}

class Fort14RealMesh : public ::testing::TestWithParam<RealMesh> {};

TEST_P(Fort14RealMesh, ReadsAndRoundTrips) {
  const RealMesh& want = GetParam();
  BSGEN_REQUIRE_MESH(path, want.file);
  Diagnostics diag;
  const auto t0 = std::chrono::steady_clock::now();
  const OceanMesh m = read_fort14(path.string(), diag);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ info ] " << want.file << ": read in " << ms << " ms, " << diag.warnings.size() << " warning(s)\n";
  for (const auto& w : diag.warnings)
    std::cout << "[ info ]   " << w << "\n";
  EXPECT_EQ(m.num_nodes(), want.nodes);
  EXPECT_EQ(m.num_triangles(), want.triangles);
  std::size_t open = 0, islands = 0;
  for (const auto& s : m.segments) {
    open += s.source == SegmentSource::OpenList;
    islands += s.kind == BoundaryKind::Island;
    if (s.kind == BoundaryKind::Island) {
      EXPECT_TRUE(s.closed) << want.file;
    }
  }
  EXPECT_EQ(open, want.open);
  EXPECT_EQ(islands, want.islands);
  for (const auto& t : m.triangles)
    ASSERT_GT(bsgen::orient2d(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]]), 0.0);

  Diagnostics diag2;
  const OceanMesh r = round_trip(m, diag2);
  EXPECT_TRUE(diag2.warnings.empty());
  expect_same_mesh(m, r);
}

INSTANTIATE_TEST_SUITE_P(
    Shared, Fort14RealMesh,
    ::testing::Values(RealMesh{"bahamas.14", 926, 1696, 1, 1}, RealMesh{"gulf_of_mexico.14", 8006, 14269, 2, 12},
                      RealMesh{"gulf_of_mexico_3k.14", 1798, 3325, 2, 0}, RealMesh{"wnat_east.14", 10147, 18578, 1, 2},
                      RealMesh{"wnat_east_3k.14", 2068, 3420, 1, 2}, RealMesh{"galveston_utm.14", 2113, 3397, 1, 17},
                      RealMesh{"mediterranean.14", 83010, 134059, 1, 369}),
    [](const auto& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.'));
    });

TEST(Fort14RealMeshDetail, BahamasSegments) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  Diagnostics diag;
  const OceanMesh m = read_fort14(path.string(), diag);
  ASSERT_EQ(m.segments.size(), 3u);
  EXPECT_EQ(m.segments[0].kind, BoundaryKind::OpenSea);
  EXPECT_EQ(m.segments[0].nodes.size(), 39u);
  EXPECT_EQ(m.segments[0].nodes.front(), 925); // node 926
  EXPECT_EQ(m.segments[1].kind, BoundaryKind::Land);
  EXPECT_EQ(m.segments[1].nodes.size(), 101u);
  EXPECT_FALSE(m.segments[1].closed);
  EXPECT_EQ(m.segments[2].kind, BoundaryKind::Island);
  EXPECT_EQ(m.segments[2].nodes.size(), 18u);
  EXPECT_TRUE(m.segments[2].closed);
  EXPECT_EQ(m.xy[0], (bsgen::Vec2{56666.672, 5500.0}));
  EXPECT_EQ(m.depth[0], 1.0);
}

// ---- fort.17 reader (unit tests: fort17_test.cpp)

std::array<int, 2> key(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

TEST(Fort17Shared, BahamasMatchesTheMesh) {
  BSGEN_REQUIRE_MESH(path, "bahamas.17");
  BSGEN_REQUIRE_MESH(mesh14, "bahamas.14");
  const test::Mini14 m = test::read_mini14(mesh14);
  ASSERT_EQ(m.triangles.size(), 1696u);
  std::map<std::array<int, 2>, int> uses;
  for (const auto& t : m.triangles)
    for (int j = 0; j < 3; ++j)
      ++uses[key(t[j], t[(j + 1) % 3])];
  const auto boundary =
      static_cast<std::size_t>(std::count_if(uses.begin(), uses.end(), [](const auto& kv) { return kv.second == 1; }));
  EXPECT_EQ(uses.size(), (3 * m.triangles.size() + boundary) / 2);

  Diagnostics d;
  const Fort17 f = read_fort17(path.string(), d);
  EXPECT_TRUE(d.warnings.empty());
  EXPECT_EQ(f.edges.size(), uses.size());
  EXPECT_EQ(f.edges.size(), 2622u);
  EXPECT_EQ(f.element_edges.size(), m.triangles.size());
  EXPECT_EQ(f.interior.size(), 2466u);
  EXPECT_EQ(f.land.size(), 118u);
  EXPECT_TRUE(f.radiation.empty());
  EXPECT_TRUE(f.river.empty());
  EXPECT_EQ(f.sea.size(), 38u);
  EXPECT_EQ(f.land.size() + f.sea.size(), boundary);

  // Every edge is a mesh edge, on the boundary exactly when t2 is absent; edge j of element t is opposite vertex j.
  for (const auto& e : f.edges) {
    auto it = uses.find(key(e.nodes[0], e.nodes[1]));
    ASSERT_NE(it, uses.end());
    EXPECT_EQ(it->second == 1, e.elements[1] < 0);
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int j = 0; j < 3; ++j) {
      const auto& e = f.edges[static_cast<std::size_t>(f.element_edges[t][j])];
      const auto& tri = m.triangles[t];
      EXPECT_EQ(key(e.nodes[0], e.nodes[1]), key(tri[(j + 1) % 3], tri[(j + 2) % 3])) << "element " << t + 1;
    }

  // The sea edges are exactly the 38 edges of the 39-node open boundary; land edges lie on the land lists.
  ASSERT_EQ(m.open_segments.size(), 1u);
  ASSERT_EQ(m.open_segments[0].size(), 39u);
  std::set<std::array<int, 2>> open;
  for (std::size_t j = 0; j + 1 < m.open_segments[0].size(); ++j)
    open.insert(key(m.open_segments[0][j], m.open_segments[0][j + 1]));
  std::set<int> land_nodes;
  for (const auto& s : m.land_segments)
    land_nodes.insert(s.begin(), s.end());
  const auto b = io::fort17_boundary_edges(f);
  ASSERT_EQ(b.size(), 156u);
  std::size_t sea = 0;
  for (const auto& [nodes, kind] : b) {
    if (kind == BoundaryKind::OpenSea) {
      ++sea;
      EXPECT_TRUE(open.count(key(nodes[0], nodes[1])));
    } else {
      EXPECT_EQ(kind, BoundaryKind::Land);
      EXPECT_TRUE(land_nodes.count(nodes[0]) && land_nodes.count(nodes[1]));
    }
  }
  EXPECT_EQ(sea, 38u);

  // Five constituents (O1 K1 N2 M2 S2 in bahamas.15), one value per sea edge.
  ASSERT_EQ(f.constituents.size(), 5u);
  for (const auto& c : f.constituents) {
    EXPECT_EQ(c.emo.size(), 38u);
    EXPECT_EQ(c.efa.size(), 38u);
  }
  EXPECT_DOUBLE_EQ(f.constituents[0].emo[0], 0.075);
  EXPECT_DOUBLE_EQ(f.constituents[0].efa[37], 194.806);
  EXPECT_DOUBLE_EQ(f.constituents[1].emo[0], 0.095);
  EXPECT_DOUBLE_EQ(f.constituents[4].emo[37], 0.06);
  EXPECT_DOUBLE_EQ(f.constituents[4].efa[37], 42.9718);
}

// ---- Gmsh reader and writer (unit tests: gmsh_test.cpp)

TEST(GmshRead, NorthSea) {
  BSGEN_REQUIRE_MESH(path, "north_sea.msh");
  Diagnostics diag;
  GmshFileInfo info;
  const OceanMesh m = read_gmsh(path.string(), GmshReadOptions{}, diag, &info);
  EXPECT_EQ(info.version, "2.2");
  EXPECT_FALSE(info.depth_from_file);
  EXPECT_TRUE(info.line_names.empty()); // the file has no $PhysicalNames
  EXPECT_EQ(m.num_nodes(), 6565u);
  EXPECT_EQ(m.num_triangles(), 10920u);
  EXPECT_EQ(info.group_kinds.at(100), BoundaryKind::OpenSea);
  EXPECT_EQ(info.group_kinds.at(200), BoundaryKind::Land);
  expect_domain_on_left(m);

  std::map<BoundaryKind, int> segs;
  for (const auto& s : m.segments) {
    ++segs[s.kind];
    if (s.kind == BoundaryKind::Island) {
      EXPECT_TRUE(s.closed);
    }
  }
  const auto edges = boundary_edges(m);
  std::map<BoundaryKind, int> kinds;
  int unnamed = 0;
  for (const auto& e : edges) {
    ++kinds[e.kind];
    if (e.segment < 0) ++unnamed;
  }
  EXPECT_EQ(unnamed, 0); // every boundary edge is a physical line
  // 111 + 2169 line elements in physical 100 / 200; the coast is one mainland chain and 36 island loops.
  EXPECT_EQ(edges.size(), 2280u);
  EXPECT_EQ(kinds[BoundaryKind::OpenSea], 111);
  EXPECT_EQ(kinds[BoundaryKind::Land], 846);
  EXPECT_EQ(kinds[BoundaryKind::Island], 1323);
  EXPECT_EQ(segs[BoundaryKind::OpenSea], 1);
  EXPECT_EQ(segs[BoundaryKind::Land], 1);
  EXPECT_EQ(segs[BoundaryKind::Island], 36);
  std::cout << "north_sea.msh: " << edges.size() << " boundary edges: open " << kinds[BoundaryKind::OpenSea]
            << ", land " << kinds[BoundaryKind::Land] << ", island " << kinds[BoundaryKind::Island]
            << "; segments: open " << segs[BoundaryKind::OpenSea] << ", land " << segs[BoundaryKind::Land]
            << ", island " << segs[BoundaryKind::Island] << "; " << diag.warnings.size() << " warnings\n";
  for (const auto& w : diag.warnings)
    std::cout << "  warning: " << w << "\n";

  // Write and read back: same mesh, same kinds per edge.
  test::TempDir dir;
  io::write_gmsh41((dir / "ns.msh").string(), m);
  const OceanMesh r = read_gmsh((dir / "ns.msh").string(), GmshReadOptions{}, diag);
  EXPECT_EQ(r.xy, m.xy);
  EXPECT_EQ(r.triangles, m.triangles);
  const auto redges = boundary_edges(r);
  ASSERT_EQ(redges.size(), edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i)
    EXPECT_EQ(redges[i].kind, edges[i].kind) << i;
}

// ---- The contour (unit tests: coastline_test.cpp)

TEST(Coastline, BahamasKindsAndOrientation) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  const OceanMesh mesh = test::read_fort14_file(path);
  const Coastline c = build_coastline(mesh);
  EXPECT_EQ(c.loops().size(), 2u); // mainland + 1 island
  int open = 0;
  for (const auto& s : c.segments())
    open += s.kind == BoundaryKind::OpenSea;
  EXPECT_EQ(open, 38); // 39 open nodes
  expect_water_on_left(c, mesh, 1e-3);
  // A point just outside the middle of every open edge classifies as OpenSea.
  for (const auto& s : c.segments())
    if (s.kind == BoundaryKind::OpenSea) {
      const Vec2 d = s.b - s.a;
      EXPECT_EQ(c.kind_at(midpoint(s.a, s.b) - Vec2{-d.y, d.x} * 0.01), BoundaryKind::OpenSea);
    }
}

// ---- `bsgen info` (unit tests: info_cli_test.cpp)

TEST(InfoCli, Bahamas) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  auto j = info_json(path.string());
  EXPECT_EQ(j["nodes"], 926);
  EXPECT_EQ(j["triangles"], 1696);
  EXPECT_EQ(j["open_boundaries"]["segments"], 1);
  EXPECT_EQ(j["open_boundaries"]["nodes"], 39);
  EXPECT_EQ(j["islands"], 1);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["coordinates"]["system"], "cartesian");
  EXPECT_EQ(j["boundary"]["open_sea"]["edges"], 38);
  EXPECT_EQ(j["boundary"]["island"]["edges"], 18);
  EXPECT_EQ(j["boundary"]["land"]["edges"], 100);
  EXPECT_EQ(j["unlisted_boundary_edges"], 0);
  EXPECT_EQ(j["quality"]["inverted"], 0);
  EXPECT_GT(j["quality"]["min"].get<double>(), 0.6);
  EXPECT_EQ(j["forcing"]["constituents"].size(), 5u);
  EXPECT_EQ(j["forcing"]["elevation_stations"], 4);
  EXPECT_EQ(j["fort17"]["forcing_groups"], 5);
  EXPECT_EQ(j["fort17"]["sea_edges"], 38);
}

TEST(InfoCli, GulfOfMexicoIsGeographicWithCentreFromFort15) {
  BSGEN_REQUIRE_MESH(path, "gulf_of_mexico.14");
  auto j = info_json(path.string());
  EXPECT_EQ(j["nodes"], 8006);
  EXPECT_EQ(j["triangles"], 14269);
  EXPECT_EQ(j["open_boundaries"]["segments"], 2);
  EXPECT_EQ(j["islands"], 12);
  EXPECT_EQ(j["boundary"]["island"]["segments"], 12);
  EXPECT_EQ(j["coordinates"]["system"], "geographic");
  EXPECT_EQ(j["coordinates"]["cpp_centre"]["from"], "fort15");
  EXPECT_DOUBLE_EQ(j["coordinates"]["cpp_centre"]["lon"].get<double>(), -94.5);
  EXPECT_DOUBLE_EQ(j["coordinates"]["cpp_centre"]["lat"].get<double>(), 29.0);
  // The paper's input CFL quotient range for this mesh: 36 to 11580.
  EXPECT_NEAR(j["cfl_quotient"]["min"].get<double>(), 36.5, 0.5);
  EXPECT_NEAR(j["cfl_quotient"]["max"].get<double>(), 11580.5, 1.0);
  // Projected extent is about 1600 km × 1400 km.
  const double w = j["bbox_m"]["xmax"].get<double>() - j["bbox_m"]["xmin"].get<double>();
  EXPECT_NEAR(w, 1.6146e6, 2e3);
}

TEST(InfoCli, NorthSeaGmshTagsAndAbsentDepth) {
  BSGEN_REQUIRE_MESH(path, "north_sea.msh");
  auto j = info_json(path.string());
  EXPECT_EQ(j["format"], "gmsh");
  EXPECT_EQ(j["nodes"], 6565);
  EXPECT_EQ(j["triangles"], 10920);
  EXPECT_EQ(j["boundary"]["open_sea"]["edges"], 111);
  EXPECT_EQ(j["boundary"]["land"]["edges"].get<int>() + j["boundary"]["island"]["edges"].get<int>(), 2169);
  EXPECT_EQ(j["open_boundaries"]["segments"], 1);
  EXPECT_FALSE(j["depth"]["from_file"].get<bool>());
  EXPECT_EQ(j["coordinates"]["system"], "cartesian");
}

TEST(InfoCli, EveryFort14InTheSharedFolderIsDescribed) {
  for (const char* name :
       {"gulf_of_mexico_3k.14", "wnat_east.14", "wnat_east_3k.14", "galveston_utm.14", "mediterranean.14"}) {
    const auto path = bsgen::test::shared_mesh(name);
    if (path.empty()) GTEST_SKIP() << "shared meshes absent";
    auto j = info_json(path.string());
    EXPECT_GT(j["triangles"].get<int>(), 0) << name;
    EXPECT_EQ(j["quality"]["inverted"], 0) << name;
    EXPECT_EQ(j["components"], 1) << name;
  }
  auto med = info_json(bsgen::test::shared_mesh("mediterranean.14").string());
  EXPECT_EQ(med["islands"], 369);
  EXPECT_EQ(med["nodes"], 83010);
  EXPECT_EQ(med["triangles"], 134059);
  auto wnat = info_json(bsgen::test::shared_mesh("wnat_east.14").string());
  EXPECT_EQ(wnat["forcing"]["elevation_stations"], 147);
  EXPECT_EQ(wnat["coordinates"]["system"], "geographic");
}

} // namespace bsgen::test::e2e_readers
