// Real-world quirks of lon/lat meshes and of meshes in pieces, each written by the test itself: longitude conventions
// (0…360, the 180° meridian, the globe, the poles) and separate water bodies.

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
#include "grid14_text.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

using test::Grid14;
using test::standard_boundaries;

// ---------------------------------------------------------------------------------------------------------------
// Longitude conventions

OceanMesh geo(const Grid14& g, Diagnostics& diag, const std::string& name = "geo.14") {
  test::TempDir dir;
  test::write_file(dir / name, test::join_lines(g.lines()));
  io::LoadOptions opt;
  opt.auto_forcing = false;
  return io::load_mesh((dir / name).string(), opt, diag).metric;
}

TEST(Longitude, ZeroTo360ProjectsLikeItsMinus180Twin) {
  Grid14 a, b;
  a.nx = b.nx = 6;
  a.x0 = -150.3, b.x0 = 209.7, a.y0 = b.y0 = 20.0, a.h = b.h = 0.05;
  a.build(), b.build();
  standard_boundaries(a), standard_boundaries(b);
  Diagnostics diag;
  const OceanMesh ma = geo(a, diag), mb = geo(b, diag);
  ASSERT_EQ(ma.crs.kind, CoordinateKind::ProjectedCpp);
  ASSERT_EQ(mb.crs.kind, CoordinateKind::ProjectedCpp);
  for (std::size_t i = 0; i < ma.xy.size(); ++i) {
    EXPECT_NEAR(ma.xy[i].x, mb.xy[i].x, 1e-6);
    EXPECT_NEAR(ma.xy[i].y, mb.xy[i].y, 1e-6);
  }
}

TEST(Longitude, MeshAcrossTheDatelineReadsAndProjectsContinuously) {
  // A Bering-Sea-like grid from 179.78° E to 179.82° W written in −180…180: nodes east of 180° have negative
  // longitudes.
  Grid14 g;
  g.nx = 8, g.ny = 6, g.x0 = 179.78, g.y0 = 60.0, g.h = 0.05;
  g.build();
  test::to_minus180(g);
  standard_boundaries(g);
  Diagnostics diag;
  test::TempDir dir;
  test::write_file(dir / "bering.14", test::join_lines(g.lines()));
  io::LoadOptions opt;
  opt.auto_forcing = false;
  const io::LoadedMesh lm = io::load_mesh((dir / "bering.14").string(), opt, diag);
  EXPECT_TRUE(diag.warnings.empty()) << diag.warnings.front();
  EXPECT_EQ(lm.input.crs.kind, CoordinateKind::Geographic);
  EXPECT_EQ(lm.input.crs.projection.lon_wrap_min, -180.0);
  // The CPP centre is the middle of the continued range 179.78 … 180.18 (not 0, the middle of −180 … 180).
  EXPECT_NEAR(std::remainder(lm.input.crs.projection.lon0_deg - 179.98, 360.0), 0.0, 1e-9);
  // Every edge is short in metres (0.05° ≈ 2.8 km east-west at 60° N, 5.6 km north-south).
  for (const auto& t : lm.metric.triangles)
    for (int k = 0; k < 3; ++k)
      EXPECT_LT(distance(lm.metric.xy[t[k]], lm.metric.xy[t[(k + 1) % 3]]), 10e3);
  // The reader continued the longitudes (every edge short in degrees too); the projection's inverse and
  // in_file_longitudes give back the file's own values.
  const OceanMesh file = in_file_longitudes(lm.input);
  std::vector<double> written;
  for (const auto& line : g.nodes)
    written.push_back(std::stod(line.substr(line.find(' ') + 1)));
  ASSERT_EQ(file.xy.size(), written.size());
  for (std::size_t i = 0; i < lm.metric.xy.size(); ++i) {
    const Vec2 back = cpp_inverse(lm.metric.crs.projection, lm.metric.xy[i]);
    EXPECT_NEAR(back.x, written[i], 1e-9);
    EXPECT_EQ(file.xy[i].x, written[i]);
    EXPECT_NEAR(std::remainder(lm.input.xy[i].x - written[i], 360.0), 0.0, 1e-12);
  }
  for (const auto& t : lm.input.triangles)
    EXPECT_GT(orient2d(lm.input.xy[t[0]], lm.input.xy[t[1]], lm.input.xy[t[2]]), 0.0);
}

TEST(Longitude, GlobeWrappingAndPolesAreRefusedInOneLine) {
  // A band round the globe between 2.5° S and 2.5° N, 144 cells of 2.5°, the last joining the first.
  Grid14 g;
  g.nx = 144, g.ny = 2, g.x0 = -180, g.y0 = -2.5, g.h = 2.5;
  g.build();
  // Replace the last column's nodes (x = 180) by the first column's (x = −180): the band closes.
  std::vector<std::string> nodes;
  for (const auto& line : g.nodes) {
    std::istringstream in(line);
    long long id;
    double x;
    in >> id >> x;
    if (x >= 180.0 - 1e-9) continue;
    nodes.push_back(line);
  }
  const int nx = g.nx;
  auto remap = [&](long long id) {
    const long long r = (id - 1) / (nx + 1), c = (id - 1) % (nx + 1);
    return c == nx ? r * (nx + 1) + 1 : id;
  };
  for (auto& line : g.elements) {
    std::istringstream in(line);
    long long e, three, a, b, c;
    in >> e >> three >> a >> b >> c;
    line = std::to_string(e) + " 3 " + std::to_string(remap(a)) + " " + std::to_string(remap(b)) + " " +
           std::to_string(remap(c));
  }
  g.nodes = nodes;
  Diagnostics diag;
  const auto wraps = test::input_error_of([&] { test::read_q14(g.lines(), diag); }, "a mesh round the globe");
  ASSERT_TRUE(wraps);
  EXPECT_NE(std::string(wraps->message()).find("wraps all the way round the globe"), std::string::npos)
      << wraps->what();
  // A node at the north pole.
  Grid14 p;
  p.nx = 4, p.ny = 4, p.x0 = 10, p.y0 = 89.0, p.h = 0.25;
  p.build();
  standard_boundaries(p);
  const auto pole = test::input_error_of([&] { geo(p, diag); }, "a node at the pole");
  ASSERT_TRUE(pole);
  EXPECT_NE(std::string(pole->message()).find("pole"), std::string::npos) << pole->what();
  EXPECT_NE(std::string(pole->what()).find("geo.14"), std::string::npos) << pole->what();
}

// ---------------------------------------------------------------------------------------------------------------
// Separate water bodies

TEST(Components, ShareBlocksByArea) {
  EXPECT_EQ(share_blocks_by_area({3.0, 1.0}, 8), (std::vector<int>{6, 2}));
  EXPECT_EQ(share_blocks_by_area({100.0, 1.0, 1.0}, 10), (std::vector<int>{8, 1, 1})); // each at least one
  EXPECT_EQ(share_blocks_by_area({1.0, 1.0, 1.0}, 3), (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(share_blocks_by_area({1.0, 1.0}, 5), (std::vector<int>{3, 2})); // tie to the lower index
  EXPECT_EQ(share_blocks_by_area({10.0, 1.0}, 12, {0, 4}), (std::vector<int>{8, 4}));
  for (int n = 3; n < 40; ++n) {
    const auto s = share_blocks_by_area({5.0, 2.5, 0.01}, n);
    EXPECT_EQ(s[0] + s[1] + s[2], n);
    EXPECT_GE(*std::min_element(s.begin(), s.end()), 1);
  }
  try {
    share_blocks_by_area({1.0, 1.0, 1.0}, 2);
    FAIL();
  } catch (const FeasibilityError& e) {
    EXPECT_EQ(e.nearest(), 3);
  }
}

/// Two separate square grids in metres: a 12 × 12 one of 1 km cells (144 km²) and a 6 × 6 one (36 km²) 30 km east.
OceanMesh two_bodies() {
  OceanMesh a = test::grid_mesh(12, 12, 1000.0), b = test::grid_mesh(6, 6, 1000.0);
  const int off = static_cast<int>(a.xy.size());
  for (Vec2 p : b.xy)
    a.xy.push_back(p + Vec2{30000.0, 0.0});
  a.depth.insert(a.depth.end(), b.depth.begin(), b.depth.end());
  for (auto t : b.triangles)
    a.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  return a;
}

TEST(Components, SplitIntoParts) {
  const OceanMesh m = two_bodies();
  const auto parts = split_into_parts(m);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_NEAR(parts[0].area, 144e6, 1.0);
  EXPECT_NEAR(parts[1].area, 36e6, 1.0);
  EXPECT_EQ(largest_part(parts), 0u);
  EXPECT_EQ(parts[1].nodes.front(), 13 * 13);
  EXPECT_EQ(parts[1].mesh.xy.front(), m.xy[13 * 13]);
}

TEST(Components, EveryBodyGetsItsShareOfExactlyNBlocks) {
  const OceanMesh m = two_bodies();
  Options o;
  o.blocks = 10;
  const BlockStructure bs = build_block_structure(m, o);
  ASSERT_EQ(bs.quads.quads.size(), 10u);
  ASSERT_EQ(bs.bodies.size(), 2u);
  EXPECT_EQ(bs.bodies[0].blocks, 8);
  EXPECT_EQ(bs.bodies[1].blocks, 2);
  // Count the blocks by where they are (against the input: the second body lies east of x = 20 km).
  int east = 0;
  for (std::size_t q = 0; q < bs.quads.quads.size(); ++q) {
    Vec2 c{};
    for (Vec2 p : bs.quads.corners(q))
      c += 0.25 * p;
    east += c.x > 20000.0;
  }
  EXPECT_EQ(east, 2);
  // Only the largest body.
  o.components = ComponentMode::Largest;
  const BlockStructure big = build_block_structure(m, o);
  ASSERT_EQ(big.quads.quads.size(), 10u);
  for (std::size_t q = 0; q < big.quads.quads.size(); ++q)
    for (Vec2 p : big.quads.corners(q))
      EXPECT_LT(p.x, 13000.0);
  EXPECT_EQ(big.bodies[1].blocks, 0);
  // Fewer blocks than bodies: refused with the nearest feasible count.
  o.components = ComponentMode::All;
  o.blocks = 1;
  try {
    build_block_structure(m, o);
    FAIL();
  } catch (const FeasibilityError& e) {
    EXPECT_EQ(e.nearest(), 2);
  }
}

} // namespace
} // namespace bsgen
