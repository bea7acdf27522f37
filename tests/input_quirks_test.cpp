// Real-world quirks of the fort.14 boundary lists that ADCIRC and SCHISM users' meshes carry, each written by the test
// itself and asserted against the file it wrote: repeated nodes, loops closed by repetition, totals, orientation,
// every IBTYPE of ADCIRC's table with its columns, clockwise elements, unused nodes, overland nodes. The other quirks:
// input_quirks_lonlat_test (longitudes, separate water bodies), input_quirks_gmsh_test (Gmsh boundary groups) and
// input_quirks_all_test (every quirk in one file).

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
using test::read_q14;
using test::standard_boundaries;

/// 3 × 3 cells without the centre one: a hole bounded by nodes 6 7 11 10 (ids).
Grid14 holed() {
  Grid14 g;
  g.nx = g.ny = 3;
  g.build();
  g.elements.erase(g.elements.begin() + 8, g.elements.begin() + 10); // cell (1, 1)
  for (std::size_t e = 0; e < g.elements.size(); ++e)
    g.elements[e] = Grid14::fmt(static_cast<long long>(e + 1)) + g.elements[e].substr(g.elements[e].find(' '));
  return g;
}

bool has_warning(const Diagnostics& d, const std::string& prefix, const std::string& word) {
  for (const auto& w : d.warnings)
    if (w.rfind(prefix, 0) == 0 && w.find(word) != std::string::npos) return true;
  return false;
}

std::vector<std::size_t> finding_lines(const Diagnostics& d, const std::string& code) {
  std::vector<std::size_t> out;
  for (const auto& f : d.findings)
    if (f.code == code) out.push_back(f.line);
  return out;
}

/// Does the consecutive pair (a, b) run with the domain on the left in `m` (a → b is a side of some triangle)?
bool domain_on_left(const OceanMesh& m, int a, int b) {
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] == a && t[(k + 1) % 3] == b) return true;
  return false;
}

// ---------------------------------------------------------------------------------------------------------------
// fort.14 boundary lists

TEST(Fort14Quirks, ConsecutiveDuplicateNodesAreDroppedWithTheirLine) {
  Grid14 g;
  g.build();
  standard_boundaries(g);
  auto l = g.lines();
  // Repeat the 3rd open node and the 5th land node on the next line (as OceanMesh2D writes them); totals follow.
  const std::size_t open3 = g.first_tail_line() + 3 + 2; // 1-based line of the 3rd open node
  l.insert(l.begin() + static_cast<long>(open3), l[open3 - 1]);
  l[g.first_tail_line()] = "6";     // NETA
  l[g.first_tail_line() + 1] = "6"; // count
  const std::size_t nbou = g.first_tail_line() + 3 + 6;
  const std::size_t land5 = nbou + 2 + 5; // 1-based line of the 5th land node
  l.insert(l.begin() + static_cast<long>(land5), l[land5 - 1]);
  l[nbou] = "14";
  l[nbou + 1] = "14 0";
  Diagnostics diag;
  SourceLines sl;
  const OceanMesh m = read_q14(l, diag, &sl);
  ASSERT_EQ(m.segments.size(), 2u);
  EXPECT_EQ(m.segments[0].nodes.size(), 5u);
  EXPECT_EQ(m.segments[1].nodes.size(), 13u);
  EXPECT_FALSE(m.segments[1].closed);
  for (const auto& s : m.segments)
    for (std::size_t j = 1; j < s.nodes.size(); ++j)
      EXPECT_NE(s.nodes[j], s.nodes[j - 1]);
  EXPECT_EQ(finding_lines(diag, "boundary.duplicate_node"), (std::vector<std::size_t>{open3 + 1, land5 + 1}));
  ASSERT_EQ(diag.warnings.size(), 1u) << diag.warnings[0];
  EXPECT_TRUE(has_warning(diag, "q.14:" + std::to_string(open3 + 1) + ":", "first of 2")) << diag.warnings[0];
  // The lines kept follow the nodes kept.
  ASSERT_EQ(sl.segment.size(), 2u);
  EXPECT_EQ(sl.segment[0].size(), 5u);
}

TEST(Fort14Quirks, LoopClosedByRepeatingItsFirstNodeIsANoteNotAWarning) {
  Grid14 g;
  g.build();
  std::vector<int> loop = g.ring();
  loop.push_back(loop.front());
  g.tail = {"0", "0", "1", Grid14::fmt(loop.size()), Grid14::fmt(loop.size()) + " 0"};
  for (int v : loop)
    g.tail.push_back(Grid14::fmt(v));
  Diagnostics diag;
  const OceanMesh m = read_q14(g.lines(), diag);
  ASSERT_EQ(m.segments.size(), 1u);
  EXPECT_TRUE(m.segments[0].closed);
  EXPECT_EQ(m.segments[0].nodes.size(), loop.size() - 1);
  EXPECT_TRUE(diag.warnings.empty()) << diag.warnings.front();
  EXPECT_EQ(diag.finding_counts.at("boundary.closed_by_repeat"), 1u);
  // Repeated twice ([… 1 1]): one duplicate warning, still one closed loop.
  g.tail.push_back(Grid14::fmt(loop.front()));
  g.tail[3] = Grid14::fmt(loop.size() + 1);
  g.tail[4] = Grid14::fmt(loop.size() + 1) + " 0";
  Diagnostics d2;
  const OceanMesh m2 = read_q14(g.lines(), d2);
  EXPECT_TRUE(m2.segments[0].closed);
  EXPECT_EQ(m2.segments[0].nodes, m.segments[0].nodes);
  EXPECT_EQ(d2.finding_counts.at("boundary.duplicate_node"), 1u);
}

TEST(Fort14Quirks, LandListAgainstTheOrientationIsReversed) {
  Grid14 g;
  g.build();
  std::vector<int> land;
  const auto ring = g.ring();
  for (std::size_t i = static_cast<std::size_t>(g.nx); i < ring.size(); ++i)
    land.push_back(ring[i]);
  land.push_back(g.id(0, 0));
  std::reverse(land.begin(), land.end()); // land on the left: against ADCIRC's NBVV rule
  standard_boundaries(g, land);
  Diagnostics diag;
  const OceanMesh m = read_q14(g.lines(), diag);
  const auto& s = m.segments[1];
  for (std::size_t j = 0; j + 1 < s.nodes.size(); ++j)
    EXPECT_TRUE(domain_on_left(m, s.nodes[j], s.nodes[j + 1])) << j;
  EXPECT_EQ(s.nodes.front(), g.id(0, g.nx) - 1); // now from the open boundary's end round to its start
  EXPECT_EQ(diag.finding_counts.at("boundary.reversed_list"), 1u);
  const std::size_t header = g.first_tail_line() + 3 + static_cast<std::size_t>(g.nx + 1) + 2;
  EXPECT_TRUE(has_warning(diag, "q.14:" + std::to_string(header + 1) + ":", "reversed")) << diag.warnings[0];
  // The open list keeps its order whatever its direction (ADCIRC's NBDV and the fort.15 tables follow it).
  EXPECT_EQ(m.segments[0].nodes.front(), 0);
}

TEST(Fort14Quirks, ListThatTurnsBackIsAnErrorWithItsLine) {
  Grid14 g;
  g.build();
  standard_boundaries(g, {g.id(0, 4), g.id(1, 4), g.id(2, 4), g.id(1, 4), g.id(0, 4)});
  Diagnostics diag;
  const auto e = test::input_error_of([&] { read_q14(g.lines(), diag); }, "a list that turns back");
  ASSERT_TRUE(e);
  EXPECT_NE(std::string(e->message()).find("turns back"), std::string::npos) << e->what();
  const std::size_t header = g.first_tail_line() + 3 + static_cast<std::size_t>(g.nx + 1) + 2;
  EXPECT_EQ(e->line(), header + 4) << e->what(); // the node after the turn
}

TEST(Fort14Quirks, ClockwiseElementsOneWarningEveryOccurrenceAFinding) {
  Grid14 g;
  g.build();
  // Elements 3 and 8 written clockwise.
  for (int e : {3, 8}) {
    auto& line = g.elements[static_cast<std::size_t>(e - 1)];
    std::istringstream in(line);
    std::string id, three, a, b, c;
    in >> id >> three >> a >> b >> c;
    line = id + " 3 " + a + " " + c + " " + b;
  }
  standard_boundaries(g);
  Diagnostics diag;
  const OceanMesh m = read_q14(g.lines(), diag);
  for (const auto& t : m.triangles)
    EXPECT_GT(orient2d(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]]), 0.0);
  const std::size_t e0 = 2 + g.nodes.size();
  EXPECT_EQ(finding_lines(diag, "mesh.clockwise_element"), (std::vector<std::size_t>{e0 + 3, e0 + 8}));
  EXPECT_TRUE(has_warning(diag, "q.14:" + std::to_string(e0 + 3) + ":", "first of 2"));
}

TEST(Fort14Quirks, UnusedNodesAreRemovedAndNegativeDepthsKept) {
  Grid14 g;
  g.build();
  // Two nodes no element uses, between the grid's nodes (ids 100, 101); overland depths on the top row.
  g.nodes.insert(g.nodes.begin() + 3, "100 50.0 50.0 3.0");
  g.nodes.push_back("101 60.0 50.0 3.0");
  for (int c = 0; c <= g.nx; ++c) {
    auto& line = g.nodes[static_cast<std::size_t>(g.ny * (g.nx + 1) + c + 1)];
    line = line.substr(0, line.rfind(' ')) + " -1.5";
  }
  standard_boundaries(g);
  Diagnostics diag;
  const OceanMesh m = read_q14(g.lines(), diag);
  EXPECT_EQ(m.num_nodes(), static_cast<std::size_t>((g.nx + 1) * (g.ny + 1)));
  EXPECT_EQ(finding_lines(diag, "mesh.unused_node"), (std::vector<std::size_t>{6, 2 + g.nodes.size()}));
  EXPECT_EQ(std::count(m.depth.begin(), m.depth.end(), -1.5), g.nx + 1);
  EXPECT_EQ(diag.finding_counts.at("mesh.negative_depth"), static_cast<std::size_t>(g.nx + 1));
  for (const auto& w : diag.warnings)
    EXPECT_EQ(w.find("negative depth"), std::string::npos) << "overland nodes are a note, not a warning: " << w;
}

TEST(Fort14Quirks, SchismHgridIsReadAsTheFort14ItIs) {
  // SCHISM's hgrid.gr3: the fort.14 layout with its annotated count lines and land/island flags 0/1.
  Grid14 g;
  g.build();
  const auto [open, land] = g.standard_lists();
  g.tail = {"1 = Number of open boundaries", "5 = Total number of open boundary nodes",
            "5 = Number of nodes for open boundary 1"};
  for (int v : open)
    g.tail.push_back(Grid14::fmt(v));
  g.tail.push_back("1 = number of land boundaries");
  g.tail.push_back("13 = Total number of land boundary nodes");
  g.tail.push_back("13 0 = Number of nodes for land boundary 1");
  for (int v : land)
    g.tail.push_back(Grid14::fmt(v));
  test::TempDir dir;
  test::write_file(dir / "hgrid.gr3", test::join_lines(g.lines()));
  Diagnostics diag;
  io::LoadOptions lo;
  lo.auto_forcing = false;
  lo.geographic = false;
  const io::LoadedMesh lm = io::load_mesh((dir / "hgrid.gr3").string(), lo, diag);
  EXPECT_TRUE(diag.warnings.empty()) << diag.warnings.front();
  EXPECT_EQ(lm.format, io::MeshFormat::Fort14);
  ASSERT_EQ(lm.input.segments.size(), 2u);
  EXPECT_EQ(lm.input.segments[0].kind, BoundaryKind::OpenSea);
  EXPECT_EQ(lm.input.segments[1].kind, BoundaryKind::Land);
  EXPECT_EQ(lm.input.segments[1].nodes.size(), 13u);
}

// ---------------------------------------------------------------------------------------------------------------
// Every IBTYPE of ADCIRC's table

struct IbtypeCase {
  int ibtype;
  BoundaryKind kind;
  int paired;
  int values;
  int nvel_factor;
};

TEST(Fort14Quirks, EveryIbtypeIsReadWithItsColumnsAndWrittenBack) {
  using enum BoundaryKind;
  const std::vector<IbtypeCase> cases = {
      {0, Land, 0, 0, 1},       {1, Island, 0, 0, 1},   {2, River, 0, 0, 1},      {3, Barrier, 0, 2, 1},
      {4, Barrier, 1, 3, 2},    {5, Barrier, 1, 6, 2},  {10, Land, 0, 0, 1},      {11, Island, 0, 0, 1},
      {12, River, 0, 0, 1},     {13, Barrier, 0, 2, 1}, {20, Land, 0, 0, 1},      {21, Island, 0, 0, 1},
      {22, River, 0, 0, 1},     {23, Barrier, 0, 2, 1}, {24, Barrier, 1, 3, 2},   {25, Barrier, 1, 6, 2},
      {30, Radiation, 0, 0, 1}, {32, River, 0, 0, 1},   {40, Radiation, 0, 0, 1}, {41, Radiation, 0, 0, 1},
      {52, River, 0, 0, 1},     {64, Barrier, 1, 3, 2}, {94, Other, 1, 0, 1},     {102, River, 0, 0, 1},
      {112, River, 0, 0, 1},    {122, River, 0, 0, 1},  {152, River, 0, 0, 1},
  };
  for (const IbtypeCase& c : cases) {
    SCOPED_TRACE("IBTYPE " + std::to_string(c.ibtype));
    const IbtypeInfo* info = find_ibtype(c.ibtype);
    ASSERT_NE(info, nullptr);
    EXPECT_EQ(info->kind, c.kind);
    // Internal barriers: the hole's lower side 7 → 6 (land on the right), paired with its upper side 11 → 10. Other
    // types: the right side (0,4) → (4,4), land on the right, a periodic one paired with the left side.
    const bool barrier = c.nvel_factor == 2;
    Grid14 g = barrier ? holed() : Grid14{};
    if (!barrier) g.build();
    std::vector<std::pair<int, int>> front; // (node id, paired id)
    if (barrier)
      front = {{7, 11}, {6, 10}};
    else
      for (int r = 0; r <= g.ny; ++r)
        front.push_back({g.id(r, g.nx), g.id(r, 0)});
    std::vector<std::string> rows;
    std::vector<double> values;
    for (std::size_t r = 0; r < front.size(); ++r) {
      std::string row = Grid14::fmt(front[r].first);
      if (c.paired) row.append(" ").append(Grid14::fmt(front[r].second));
      for (int k = 0; k < c.values; ++k) {
        const double v = 0.25 * static_cast<double>(r + 1) + k;
        values.push_back(v);
        row.append(" ").append(Grid14::num(v));
      }
      rows.push_back(row + "   ! comment");
    }
    const std::size_t n = rows.size();
    g.tail = {"0", "0", "1", Grid14::fmt(n * static_cast<std::size_t>(c.nvel_factor)),
              Grid14::fmt(n) + " " + Grid14::fmt(c.ibtype)};
    g.tail.insert(g.tail.end(), rows.begin(), rows.end());
    Diagnostics diag;
    const OceanMesh m = read_q14(g.lines(), diag);
    EXPECT_TRUE(diag.warnings.empty()) << diag.warnings.front();
    ASSERT_EQ(m.segments.size(), 1u);
    const auto& s = m.segments[0];
    EXPECT_EQ(s.kind, c.kind);
    EXPECT_EQ(s.code, c.ibtype);
    ASSERT_EQ(s.nodes.size(), n);
    EXPECT_EQ(s.extra, values);
    EXPECT_EQ(s.extra_stride, c.values);
    if (c.paired) {
      ASSERT_EQ(s.paired.size(), n);
      for (std::size_t r = 0; r < n; ++r)
        EXPECT_EQ(s.paired[r], front[r].second - 1);
    } else {
      EXPECT_TRUE(s.paired.empty());
    }
    // Written back: the same header, columns and NVEL (both faces of internal barriers).
    test::TempDir dir;
    io::write_fort14(m, (dir / "w.14").string());
    const auto back = test::split_lines(test::read_text_file(dir / "w.14"));
    const std::size_t nvel = 2 + m.num_nodes() + m.num_triangles() + 3; // 0-based: after NOPE, NETA, NBOU
    ASSERT_GT(back.size(), nvel + 1 + n);
    EXPECT_EQ(back[nvel].substr(0, back[nvel].find(' ')), Grid14::fmt(n * static_cast<std::size_t>(c.nvel_factor)));
    EXPECT_EQ(back[nvel + 1], Grid14::fmt(n) + " " + Grid14::fmt(c.ibtype));
    Diagnostics d2;
    const OceanMesh again = io::read_fort14((dir / "w.14").string(), d2);
    EXPECT_TRUE(d2.warnings.empty()) << d2.warnings.front();
    EXPECT_EQ(again.segments[0].nodes, s.nodes);
    EXPECT_EQ(again.segments[0].paired, s.paired);
    EXPECT_EQ(again.segments[0].extra, s.extra);
  }
}

TEST(Fort14Quirks, InternalBarrierBackFaceTakesTheBarrierKind) {
  // A thin island: the hole of a 3 × 3 grid without its centre cell. Front face 7 → 6 (land on the right) paired with
  // 11 → 10, the face across the hole.
  Grid14 g = holed();
  g.tail = {"0", "0", "1", "4", "2 24", "7 11 1.5 0.8 0.9", "6 10 1.5 0.8 0.9"};
  Diagnostics diag;
  const OceanMesh m = read_q14(g.lines(), diag);
  EXPECT_TRUE(diag.warnings.empty()) << diag.warnings.front();
  std::map<std::pair<int, int>, BoundaryKind> kind;
  for (const auto& e : boundary_edges(m))
    kind[{std::min(e.a, e.b), std::max(e.a, e.b)}] = e.kind;
  EXPECT_EQ((kind[{5, 6}]), BoundaryKind::Barrier);  // front
  EXPECT_EQ((kind[{9, 10}]), BoundaryKind::Barrier); // back face, from the pairing
  EXPECT_EQ((kind[{6, 10}]), BoundaryKind::Island);  // the hole's other sides: default
  // A pairing whose back face is no boundary edge: warned, read.
  g.tail = {"0", "0", "1", "4", "2 24", "7 16 1.5 0.8 0.9", "6 10 1.5 0.8 0.9"};
  Diagnostics d2;
  const OceanMesh m2 = read_q14(g.lines(), d2);
  EXPECT_EQ(d2.finding_counts.at("boundary.barrier_back_face"), 1u);
  EXPECT_EQ(m2.segments[0].paired, (std::vector<int>{15, 9}));
}

TEST(Fort14Quirks, IbtypeOutsideTheTableKeepsItsColumns) {
  Grid14 g;
  g.build();
  g.tail = {"0", "0", "1", "5", "5 77"};
  for (int r = 0; r <= g.ny; ++r)
    g.tail.push_back(Grid14::fmt(g.id(r, g.nx)) + " " + Grid14::num(r + 0.5) + " 2 ! note");
  Diagnostics diag;
  const OceanMesh m = read_q14(g.lines(), diag);
  EXPECT_EQ(diag.finding_counts.at("boundary.unknown_ibtype"), 1u);
  EXPECT_EQ(m.segments[0].kind, BoundaryKind::Other);
  EXPECT_EQ(m.segments[0].extra_stride, 2);
  EXPECT_EQ(m.segments[0].extra, (std::vector<double>{0.5, 2, 1.5, 2, 2.5, 2, 3.5, 2, 4.5, 2}));
  test::TempDir dir;
  io::write_fort14(m, (dir / "w.14").string());
  Diagnostics d2;
  EXPECT_EQ(io::read_fort14((dir / "w.14").string(), d2).segments[0].extra, m.segments[0].extra);
}

TEST(Fort14Quirks, ReallyBrokenMeshesStayErrors) {
  Grid14 g;
  g.build();
  // An element using an edge in the same direction as its neighbour (overlap): no solver can run it.
  std::string& e2 = g.elements[1]; // "2 3 a d cc" → "2 3 a cc d" reversed → clockwise repaired; instead overlap:
  e2 = "2 3 " + Grid14::fmt(g.id(0, 0)) + " " + Grid14::fmt(g.id(0, 1)) + " " + Grid14::fmt(g.id(1, 0));
  Diagnostics diag;
  EXPECT_THROW(read_q14(g.lines(), diag), InputError);
  // A list that jumps across the mesh.
  Grid14 h;
  h.build();
  standard_boundaries(h, {h.id(0, 4), h.id(1, 4), h.id(3, 2)});
  try {
    read_q14(h.lines(), diag);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.message()).find("do not span a boundary edge"), std::string::npos);
    EXPECT_EQ(e.line(), h.lines().size());
  }
}

} // namespace
} // namespace bsgen
