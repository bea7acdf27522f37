// ADCIRC output of the final grid: active mesh, grid.14, grid.15.

#include "bsgen/output/adcirc_output.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <map>
#include <set>

#include <fmt/format.h>

#include "adcirc_checks.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/io/fort17.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/mesh/validate.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

const GeneratedGrid& archipelago() { return test::archipelago_grid(); }

using test::active_count;
using test::expect_adcirc_order;
using test::expect_segments_cover_boundary;

TEST(AdcircOutput, ActiveMeshIsAValidAdcircMesh) {
  const GeneratedGrid& g = archipelago();
  std::vector<int> old_of;
  const OceanMesh m = output::active_mesh(g, CoordinateSystem{}, &old_of);
  EXPECT_EQ(m.num_triangles(), active_count(g));
  ASSERT_EQ(old_of.size(), m.num_nodes());
  ASSERT_EQ(m.depth.size(), m.num_nodes());
  EXPECT_TRUE(std::is_sorted(old_of.begin(), old_of.end()));
  EXPECT_EQ(std::set<int>(old_of.begin(), old_of.end()).size(), old_of.size());
  // Cartesian input: coordinates and depths are the grid's, exactly.
  for (std::size_t v = 0; v < m.num_nodes(); ++v) {
    EXPECT_EQ(m.xy[v], g.grid.xy[old_of[v]]);
    EXPECT_EQ(m.depth[v], g.grid.depth[old_of[v]]);
  }
  // Triangles are the active ones, in grid order.
  const auto tris = g.grid.triangles();
  std::size_t k = 0;
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (g.adapt.active[t]) {
      ASSERT_LT(k, m.num_triangles());
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(old_of[m.triangles[k][c]], tris[t][c]);
      ++k;
    }

  OceanMesh copy = m;
  SourceLines lines;
  Diagnostics diag;
  EXPECT_NO_THROW(validate_mesh(copy, "active", lines, diag));
  EXPECT_TRUE(diag.warnings.empty()) << diag.warnings.front();
  EXPECT_EQ(copy.num_nodes(), m.num_nodes()) << "no unused node";

  expect_segments_cover_boundary(m);
  expect_adcirc_order(m);
  // The archipelago has an open sea side, a mainland and islands.
  int open = 0, islands = 0;
  for (const auto& s : m.segments) {
    open += s.source == SegmentSource::OpenList;
    islands += s.kind == BoundaryKind::Island && s.closed;
  }
  EXPECT_GE(open, 1);
  EXPECT_GE(islands, 1);
  std::printf("[adcirc] archipelago: %zu active of %zu triangles, %zu nodes, %zu segments (%d open, %d islands)\n",
              m.num_triangles(), g.adapt.active.size(), m.num_nodes(), m.segments.size(), open, islands);
  // Closed island loops go clockwise (domain on the left).
  for (const auto& s : m.segments)
    if (s.closed) {
      double area = 0.0;
      for (std::size_t i = 0; i < s.nodes.size(); ++i) {
        const Vec2 a = m.xy[s.nodes[i]], b = m.xy[s.nodes[(i + 1) % s.nodes.size()]];
        area += a.x * b.y - b.x * a.y;
      }
      EXPECT_LT(area, 0.0);
    }
  // The open nodes are open-sea nodes of the grid.
  for (const auto& s : m.segments)
    if (s.source == SegmentSource::OpenList) {
      for (int v : s.nodes)
        EXPECT_EQ(g.boundary.node_kind[old_of[v]], BoundaryKind::OpenSea);
    }
}

TEST(AdcircOutput, GeographicInputGoesBackToLonLat) {
  const GeneratedGrid& g = archipelago();
  const CoordinateSystem crs = test::archipelago_lonlat();
  std::vector<int> old_of;
  const OceanMesh m = output::active_mesh(g, crs, &old_of);
  EXPECT_EQ(m.crs.kind, CoordinateKind::Geographic);
  EXPECT_EQ(m.crs.projection.lon0_deg, -77.0);
  for (std::size_t v = 0; v < m.num_nodes(); v += 7) {
    const Vec2 ll = cpp_inverse(crs.projection, g.grid.xy[old_of[v]]);
    EXPECT_EQ(m.xy[v], ll);
    const Vec2 back = cpp_forward(crs.projection, m.xy[v]);
    EXPECT_NEAR(back.x, g.grid.xy[old_of[v]].x, 1e-6);
  }
  // The segments do not depend on the coordinate system.
  const OceanMesh metric = output::active_mesh(g, CoordinateSystem{});
  ASSERT_EQ(m.segments.size(), metric.segments.size());
  for (std::size_t s = 0; s < m.segments.size(); ++s)
    EXPECT_EQ(m.segments[s].nodes, metric.segments[s].nodes);
}

TEST(AdcircOutput, Grid14RoundTripsAndLoads) {
  const GeneratedGrid& g = archipelago();
  const OceanMesh m = output::active_mesh(g, CoordinateSystem{});
  test::TempDir dir;
  const std::string path = (dir / "grid.14").string();
  output::write_grid14(path, m);
  Diagnostics diag;
  const OceanMesh r = io::read_fort14(path, diag);
  EXPECT_EQ(r.xy, m.xy);
  EXPECT_EQ(r.depth, m.depth);
  EXPECT_EQ(r.triangles, m.triangles);
  ASSERT_EQ(r.segments.size(), m.segments.size());
  for (std::size_t s = 0; s < m.segments.size(); ++s) {
    const auto& a = r.segments[s];
    const auto& b = m.segments[s];
    EXPECT_EQ(a.source, b.source);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.code, b.code);
    if (!b.closed && b.nodes.front() == b.nodes.back()) {
      // A loop of one non-island kind repeats its first node; the reader drops it and marks the segment closed.
      EXPECT_TRUE(a.closed);
      EXPECT_EQ(a.nodes, std::vector<int>(b.nodes.begin(), b.nodes.end() - 1));
    } else {
      EXPECT_EQ(a.closed, b.closed) << s;
      EXPECT_EQ(a.nodes, b.nodes);
    }
  }
  // What `bsgen info` reads.
  io::LoadOptions lo;
  lo.geographic = false;
  const io::LoadedMesh lm = io::load_mesh(path, lo, diag);
  EXPECT_EQ(lm.input.num_triangles(), m.num_triangles());
  EXPECT_EQ(lm.input.num_nodes(), m.num_nodes());
  EXPECT_EQ(boundary_loops(lm.input).size(), boundary_loops(m).size());
  EXPECT_FALSE(lm.fort15.has_value());
}

// A plain fort.15 with NBFR 2 and tables for 3 open nodes (fort15_test's, in metres: no nodal attribute, Coriolis,
// tidal potential or lines after NFREQ), stations after the tables.
std::string plain_fort15() {
  test::PlainFort15 f;
  f.ics = 1;
  f.nodal_attributes = {};
  f.ncor = 0;
  f.ntip = 0;
  f.tidal_potential = {};
  f.elevation_stations = {{"Pier A", "1000.0 2000.0"}, {"Buoy B", "3000.0 4000.0"}};
  f.with_tail = false;
  return f.text();
}

const std::string kPlain = plain_fort15();

TEST(AdcircOutput, Grid15RewritesTheForcingTables) {
  const GeneratedGrid& g = archipelago();
  std::vector<int> old_of;
  const OceanMesh m = output::active_mesh(g, CoordinateSystem{}, &old_of);
  Diagnostics diag;
  const io::Fort15 in = io::read_fort15_text("plain.15", kPlain, diag);
  ASSERT_TRUE(in.has_forcing_tables);

  // Synthetic forcing on every grid node, constituents in the other order than the fort.15 (matched by name).
  NodeForcing f;
  f.names = {"K1", "M2"};
  f.frequency = {7.29e-5, 1.405e-4};
  const std::size_t np = g.grid.xy.size();
  f.amplitude.assign(2, std::vector<double>(np));
  f.phase_deg.assign(2, std::vector<double>(np));
  for (int c = 0; c < 2; ++c)
    for (std::size_t v = 0; v < np; ++v) {
      f.amplitude[c][v] = 0.1 * (c + 1) + 1e-4 * static_cast<double>(v);
      f.phase_deg[c][v] = std::fmod(7.0 * static_cast<double>(v) + 90.0 * c, 360.0);
    }

  std::vector<int> neta;
  for (const auto& s : m.segments)
    if (s.source == SegmentSource::OpenList) neta.insert(neta.end(), s.nodes.begin(), s.nodes.end());
  ASSERT_GT(neta.size(), 3u);

  test::TempDir dir;
  const std::string path = (dir / "grid.15").string();
  output::write_grid15(path, in, m, f, old_of);
  const io::Fort15 out = io::read_fort15(path, diag, static_cast<int>(neta.size()));
  ASSERT_TRUE(out.has_forcing_tables);
  EXPECT_EQ(out.forcing_nodes, neta.size());
  ASSERT_EQ(out.boundary_forcing.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    const auto& bf = out.boundary_forcing[c];
    const int k = bf.name == "K1" ? 0 : 1;
    EXPECT_EQ(bf.name, c == 0 ? "M2" : "K1");
    EXPECT_EQ(bf.frequency, in.boundary_forcing[c].frequency);
    ASSERT_EQ(bf.amplitude.size(), neta.size());
    for (std::size_t i = 0; i < neta.size(); ++i) {
      EXPECT_EQ(bf.amplitude[i], f.amplitude[k][old_of[neta[i]]]);
      EXPECT_EQ(bf.phase_deg[i], f.phase_deg[k][old_of[neta[i]]]);
    }
  }
  // Everything else is kept: stations, controls, tail lines.
  ASSERT_EQ(out.elevation_stations.size(), 2u);
  EXPECT_EQ(out.elevation_stations[1].name, in.elevation_stations[1].name);
  EXPECT_EQ(out.elevation_stations[1].x, 3000.0);
  EXPECT_EQ(out.rundes, in.rundes);
  EXPECT_EQ(out.anginn, in.anginn);
  const std::size_t tail = in.lines.size() - in.forcing_table_lines.end;
  ASSERT_EQ(out.lines.size(),
            in.lines.size() - (in.forcing_table_lines.end - in.forcing_table_lines.begin) + 2 * (neta.size() + 1));
  for (std::size_t i = 0; i < in.forcing_table_lines.begin; ++i)
    EXPECT_EQ(out.lines[i], in.lines[i]);
  for (std::size_t i = 0; i < tail; ++i)
    EXPECT_EQ(out.lines[out.lines.size() - 1 - i], in.lines[in.lines.size() - 1 - i]);

  // Missing constituent values and a wrong node map are refused.
  NodeForcing none = f;
  none.names = {"S2", "N2", "O1"};
  EXPECT_THROW(output::write_grid15(path, in, m, none, old_of), std::invalid_argument);
  EXPECT_THROW(output::write_grid15(path, in, m, f, std::vector<int>(3, 0)), std::invalid_argument);
}

/// The archipelago example as a fort.14 read back (LandList segments), its wall IBTYPEs replaced: mainland `land`,
/// islands `island`.
OceanMesh archipelago_with_codes(int land, int island) {
  test::TempDir dir;
  const std::string path = (dir / "a.14").string();
  io::write_fort14(make_example({"archipelago", 4500.0, 1}), path);
  Diagnostics diag;
  OceanMesh m = io::read_fort14(path, diag);
  for (auto& s : m.segments)
    if (s.source == SegmentSource::LandList && s.kind == BoundaryKind::Land)
      s.code = land;
    else if (s.source == SegmentSource::LandList && s.kind == BoundaryKind::Island)
      s.code = island;
  return m;
}

TEST(AdcircOutput, KeepsTheInputsBoundaryTypesAndTitle) {
  // ADCIRC recommends the natural types 20/21; a mix of families (10 on the mainland, 21 on islands) must come out as
  // given: walls of the mainland side 10, every island loop of the grid (the input's islands and any new hole) 21.
  const OceanMesh input = archipelago_with_codes(10, 21);
  Options o;
  o.blocks = 20;
  o.refine.n = 5;
  const GeneratedGrid g = generate_grid(input, o);
  output::AdcircOptions ao;
  ao.input = &input;
  ao.title = "bsgen test title";
  const OceanMesh m = output::active_mesh(g, CoordinateSystem{}, nullptr, ao);
  EXPECT_EQ(m.title, "bsgen test title");
  expect_segments_cover_boundary(m);
  std::set<int> outer, inner;
  const auto loops = boundary_loops(m);
  for (const auto& s : m.segments) {
    if (s.source != SegmentSource::LandList) continue;
    EXPECT_EQ(kind_from_ibtype(s.code), s.kind) << s.code;
    (s.kind == BoundaryKind::Island ? inner : outer).insert(s.code);
  }
  EXPECT_EQ(outer, std::set<int>{10});
  EXPECT_EQ(inner, std::set<int>{21});
  // Natural types throughout: only 20 and 21.
  const OceanMesh natural = archipelago_with_codes(20, 21);
  const GeneratedGrid g2 = generate_grid(natural, o);
  ao.input = &natural;
  std::set<int> codes;
  for (const auto& s : output::active_mesh(g2, CoordinateSystem{}, nullptr, ao).segments)
    if (s.source == SegmentSource::LandList) codes.insert(s.code);
  EXPECT_EQ(codes, (std::set<int>{20, 21}));
  // An input without islands gives islands its mainland code's internal member.
  OceanMesh no_islands = archipelago_with_codes(20, 21);
  for (auto& s : no_islands.segments)
    if (s.kind == BoundaryKind::Island) s.source = SegmentSource::Derived; // unlisted as ADCIRC land segments
  ao.input = &no_islands;
  for (const auto& s : output::active_mesh(g2, CoordinateSystem{}, nullptr, ao).segments)
    if (s.kind == BoundaryKind::Island) {
      EXPECT_EQ(s.code, 21);
    }
}

TEST(AdcircOutput, Grid15MovesOrDropsStationsOutsideTheGrid) {
  const GeneratedGrid& g = archipelago();
  std::vector<int> old_of;
  const OceanMesh m = output::active_mesh(g, CoordinateSystem{}, &old_of);
  output::Grid15Stations st;
  for (const int v : old_of)
    st.xy_m.push_back(g.grid.xy[v]);
  // Station A at an active triangle's centroid; B 2 km beyond the grid's bounding box.
  const auto& t0 = m.triangles[m.triangles.size() / 2];
  const Vec2 a = (m.xy[t0[0]] + m.xy[t0[1]] + m.xy[t0[2]]) * (1.0 / 3.0);
  BBox box;
  for (const Vec2& p : m.xy)
    box.add(p);
  const Vec2 b{box.hi.x + 2000.0, box.hi.y + 2000.0};
  std::string text = kPlain;
  text.replace(text.find("1000.0 2000.0"), 13, fmt::format("{} {}", a.x, a.y));
  text.replace(text.find("3000.0 4000.0"), 13, fmt::format("{} {}", b.x, b.y));
  Diagnostics diag;
  const io::Fort15 in = io::read_fort15_text("plain.15", text, diag);
  NodeForcing f;
  f.names = {"M2", "K1"};
  f.amplitude.assign(2, std::vector<double>(g.grid.xy.size(), 0.5));
  f.phase_deg.assign(2, std::vector<double>(g.grid.xy.size(), 10.0));
  test::TempDir dir;
  std::vector<std::string> notes;
  st.notes = &notes;
  output::write_grid15((dir / "move.15").string(), in, m, f, old_of, &st);
  const io::Fort15 moved = io::read_fort15((dir / "move.15").string(), diag);
  ASSERT_EQ(moved.elevation_stations.size(), 2u);
  EXPECT_EQ(moved.elevation_stations[0].x, a.x); // inside: untouched
  EXPECT_EQ(moved.elevation_stations[1].name, "Buoy B");
  OceanMesh metric = m;
  const TriangleLocator locator(metric);
  const Vec2 nb{moved.elevation_stations[1].x, moved.elevation_stations[1].y};
  EXPECT_GE(locator.locate(nb), 0) << "moved into an active triangle";
  EXPECT_LT(distance(nb, b), distance(b, box.hi) + 0.5 * (box.hi.x - box.lo.x)) << "moved to the nearest part";
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("Buoy B"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("moved"), std::string::npos) << notes[0];

  notes.clear();
  st.drop_outside = true;
  output::write_grid15((dir / "drop.15").string(), in, m, f, old_of, &st);
  const io::Fort15 dropped = io::read_fort15((dir / "drop.15").string(), diag);
  ASSERT_EQ(dropped.elevation_stations.size(), 1u);
  EXPECT_EQ(dropped.elevation_stations[0].x, a.x);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("dropped"), std::string::npos) << notes[0];
  EXPECT_EQ(dropped.lines.size(), moved.lines.size() - 1); // one station line less, the count line rewritten
}

TEST(AdcircOutput, Grid17IsTheEdgeFileOfGrid14WithEdgeForcing) {
  const GeneratedGrid& g = archipelago();
  std::vector<int> old_of;
  const OceanMesh m = output::active_mesh(g, CoordinateSystem{}, &old_of);
  NodeForcing f;
  f.names = {"M2"};
  const std::size_t np = g.grid.xy.size();
  f.amplitude.assign(1, std::vector<double>(np));
  f.phase_deg.assign(1, std::vector<double>(np));
  for (std::size_t v = 0; v < np; ++v) {
    f.amplitude[0][v] = 0.3 + 1e-4 * static_cast<double>(v % 100);
    f.phase_deg[0][v] = std::fmod(350.0 + 0.1 * static_cast<double>(v % 300), 360.0); // across 0°
  }
  test::TempDir dir;
  output::write_grid14((dir / "grid.14").string(), m);
  output::write_grid17((dir / "grid.17").string(), m, f, old_of);
  Diagnostics diag;
  const io::Fort17 r = io::read_fort17((dir / "grid.17").string(), diag);
  EXPECT_TRUE(diag.warnings.empty()) << diag.warnings.front();
  EXPECT_EQ(r.edges.size(), group_edges(m.triangles, m.num_nodes()).groups());
  EXPECT_EQ(r.element_edges.size(), m.num_triangles());
  // Edge j of a triangle is the one opposite its j-th vertex.
  for (std::size_t t = 0; t < m.num_triangles(); t += 17)
    for (int j = 0; j < 3; ++j) {
      const auto& e = r.edges[r.element_edges[t][j]].nodes;
      const std::set<int> want{m.triangles[t][(j + 1) % 3], m.triangles[t][(j + 2) % 3]};
      EXPECT_EQ((std::set<int>{e[0], e[1]}), want);
    }
  // The sections follow grid.14's boundary kinds; the sea edges carry the mean of their nodes' complex values.
  std::size_t open_edges = 0;
  for (const auto& e : boundary_edges(m))
    open_edges += e.kind == BoundaryKind::OpenSea;
  ASSERT_EQ(r.sea.size(), open_edges);
  EXPECT_EQ(r.land.size() + r.sea.size() + r.river.size() + r.radiation.size(), boundary_edges(m).size());
  ASSERT_EQ(r.constituents.size(), 1u);
  for (std::size_t k = 0; k < r.sea.size(); ++k) {
    const auto& nodes = r.edges[r.sea[k]].nodes;
    std::complex<double> z;
    for (int v : nodes)
      z += 0.5 * std::polar(f.amplitude[0][old_of[v]], f.phase_deg[0][old_of[v]] * M_PI / 180.0);
    EXPECT_NEAR(r.constituents[0].emo[k], std::abs(z), 1e-12);
    const double d = std::remainder(r.constituents[0].efa[k] - std::arg(z) * 180.0 / M_PI, 360.0);
    EXPECT_NEAR(d, 0.0, 1e-9);
    EXPECT_GE(r.constituents[0].efa[k], 0.0);
    EXPECT_LT(r.constituents[0].efa[k], 360.0);
  }
  // grid.14 with grid.17 beside it loads without any kind override: the two agree.
  io::LoadOptions lo;
  lo.geographic = false;
  Diagnostics d2;
  const io::LoadedMesh lm = io::load_mesh((dir / "grid.14").string(), lo, d2);
  ASSERT_TRUE(lm.fort17.has_value());
  for (const auto& w : d2.warnings)
    EXPECT_EQ(w.find("overrides"), std::string::npos) << w;
}

} // namespace
} // namespace bsgen
