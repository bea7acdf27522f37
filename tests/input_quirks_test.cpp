// Real-world input quirks that ADCIRC, SCHISM and Thetis users' meshes carry, each written by the test itself and
// asserted against the file it wrote: fort.14 boundary lists (repeated nodes, loops closed by repetition, totals,
// orientation), every IBTYPE of ADCIRC's table with its columns, clockwise elements, unused nodes, overland nodes,
// longitude conventions (0…360, the 180° meridian, the globe, the poles), separate water bodies, Gmsh boundary groups.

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

using test::join_lines;

/// A fort.14 of an nx × ny grid of cells (spacing h, lower-left corner (x0, y0)), two CCW triangles per cell split
/// along (r, c)–(r+1, c+1); node (r, c) has id r·(nx+1) + c + 1 + id_offset. Sections are appended as raw lines.
struct Grid14 {
  int nx = 4, ny = 4;
  double x0 = 0, y0 = 0, h = 1;
  int id_offset = 0;
  std::vector<std::string> nodes, elements, tail;
  double depth_at(int r, int c) const { return 5.0 + r + c; }

  int id(int r, int c) const { return r * (nx + 1) + c + 1 + id_offset; }
  void build() {
    nodes.clear();
    elements.clear();
    for (int r = 0; r <= ny; ++r)
      for (int c = 0; c <= nx; ++c)
        nodes.push_back(fmt(id(r, c)) + " " + num(x0 + c * h) + " " + num(y0 + r * h) + " " + num(depth_at(r, c)));
    int e = 0;
    for (int r = 0; r < ny; ++r)
      for (int c = 0; c < nx; ++c) {
        elements.push_back(fmt(++e) + " 3 " + fmt(id(r, c)) + " " + fmt(id(r, c + 1)) + " " + fmt(id(r + 1, c + 1)));
        elements.push_back(fmt(++e) + " 3 " + fmt(id(r, c)) + " " + fmt(id(r + 1, c + 1)) + " " + fmt(id(r + 1, c)));
      }
  }
  /// The outer ring, counter-clockwise from (0, 0) (domain on the left), without repeating the start.
  std::vector<int> ring() const {
    std::vector<int> v;
    for (int c = 0; c < nx; ++c)
      v.push_back(id(0, c));
    for (int r = 0; r < ny; ++r)
      v.push_back(id(r, nx));
    for (int c = nx; c > 0; --c)
      v.push_back(id(ny, c));
    for (int r = ny; r > 0; --r)
      v.push_back(id(r, 0));
    return v;
  }
  /// Title, sizes, nodes, elements, tail. Line numbers: title 1, sizes 2, node k on 2 + k, element k on 2 + NP + k.
  std::vector<std::string> lines() const {
    std::vector<std::string> l{"quirks", fmt(elements.size()) + " " + fmt(nodes.size())};
    l.insert(l.end(), nodes.begin(), nodes.end());
    l.insert(l.end(), elements.begin(), elements.end());
    l.insert(l.end(), tail.begin(), tail.end());
    return l;
  }
  std::size_t first_tail_line() const { return 3 + nodes.size() + elements.size(); }
  static std::string fmt(long long v) { return std::to_string(v); }
  static std::string num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
  }
};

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

/// Open list along the bottom (0,0)→(0,nx), land list round the rest back to (0,0), as ADCIRC wants them.
void standard_boundaries(Grid14& g, std::vector<int> land_override = {}) {
  std::vector<int> open, land;
  for (int c = 0; c <= g.nx; ++c)
    open.push_back(g.id(0, c));
  const auto ring = g.ring();
  for (std::size_t i = static_cast<std::size_t>(g.nx); i < ring.size(); ++i)
    land.push_back(ring[i]);
  land.push_back(g.id(0, 0));
  if (!land_override.empty()) land = land_override;
  g.tail = {"1", Grid14::fmt(open.size()), Grid14::fmt(open.size())};
  for (int v : open)
    g.tail.push_back(Grid14::fmt(v));
  g.tail.push_back("1");
  g.tail.push_back(Grid14::fmt(land.size()));
  g.tail.push_back(Grid14::fmt(land.size()) + " 0");
  for (int v : land)
    g.tail.push_back(Grid14::fmt(v));
}

OceanMesh read(const std::vector<std::string>& lines, Diagnostics& diag, SourceLines* sl = nullptr) {
  return io::read_fort14("q.14", join_lines(lines), diag, sl);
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
  const OceanMesh m = read(l, diag, &sl);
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
  const OceanMesh m = read(g.lines(), diag);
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
  const OceanMesh m2 = read(g.lines(), d2);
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
  const OceanMesh m = read(g.lines(), diag);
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
  try {
    read(g.lines(), diag);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.message()).find("turns back"), std::string::npos) << e.what();
    const std::size_t header = g.first_tail_line() + 3 + static_cast<std::size_t>(g.nx + 1) + 2;
    EXPECT_EQ(e.line(), header + 4) << e.what(); // the node after the turn
  }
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
  const OceanMesh m = read(g.lines(), diag);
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
  const OceanMesh m = read(g.lines(), diag);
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
  std::vector<int> open, land;
  for (int c = 0; c <= g.nx; ++c)
    open.push_back(g.id(0, c));
  const auto ring = g.ring();
  for (std::size_t i = static_cast<std::size_t>(g.nx); i < ring.size(); ++i)
    land.push_back(ring[i]);
  land.push_back(g.id(0, 0));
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
  test::write_file(dir / "hgrid.gr3", join_lines(g.lines()));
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
  const std::vector<IbtypeCase> cases = {
      {0, BoundaryKind::Land, 0, 0, 1},       {1, BoundaryKind::Island, 0, 0, 1},
      {2, BoundaryKind::River, 0, 0, 1},      {3, BoundaryKind::Barrier, 0, 2, 1},
      {4, BoundaryKind::Barrier, 1, 3, 2},    {5, BoundaryKind::Barrier, 1, 6, 2},
      {10, BoundaryKind::Land, 0, 0, 1},      {11, BoundaryKind::Island, 0, 0, 1},
      {12, BoundaryKind::River, 0, 0, 1},     {13, BoundaryKind::Barrier, 0, 2, 1},
      {20, BoundaryKind::Land, 0, 0, 1},      {21, BoundaryKind::Island, 0, 0, 1},
      {22, BoundaryKind::River, 0, 0, 1},     {23, BoundaryKind::Barrier, 0, 2, 1},
      {24, BoundaryKind::Barrier, 1, 3, 2},   {25, BoundaryKind::Barrier, 1, 6, 2},
      {30, BoundaryKind::Radiation, 0, 0, 1}, {32, BoundaryKind::River, 0, 0, 1},
      {40, BoundaryKind::Radiation, 0, 0, 1}, {41, BoundaryKind::Radiation, 0, 0, 1},
      {52, BoundaryKind::River, 0, 0, 1},     {64, BoundaryKind::Barrier, 1, 3, 2},
      {94, BoundaryKind::Other, 1, 0, 1},     {102, BoundaryKind::River, 0, 0, 1},
      {112, BoundaryKind::River, 0, 0, 1},    {122, BoundaryKind::River, 0, 0, 1},
      {152, BoundaryKind::River, 0, 0, 1},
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
    const OceanMesh m = read(g.lines(), diag);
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
  const OceanMesh m = read(g.lines(), diag);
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
  const OceanMesh m2 = read(g.lines(), d2);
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
  const OceanMesh m = read(g.lines(), diag);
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
  EXPECT_THROW(read(g.lines(), diag), InputError);
  // A list that jumps across the mesh.
  Grid14 h;
  h.build();
  standard_boundaries(h, {h.id(0, 4), h.id(1, 4), h.id(3, 2)});
  try {
    read(h.lines(), diag);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.message()).find("do not span a boundary edge"), std::string::npos);
    EXPECT_EQ(e.line(), h.lines().size());
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Longitude conventions

OceanMesh geo(const Grid14& g, Diagnostics& diag, const std::string& name = "geo.14") {
  test::TempDir dir;
  test::write_file(dir / name, join_lines(g.lines()));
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
  for (auto& line : g.nodes) {
    std::istringstream in(line);
    std::string id;
    double x, y, d;
    in >> id >> x >> y >> d;
    if (x > 180.0) x -= 360.0;
    line = id + " " + Grid14::num(x) + " " + Grid14::num(y) + " " + Grid14::num(d);
  }
  standard_boundaries(g);
  Diagnostics diag;
  test::TempDir dir;
  test::write_file(dir / "bering.14", join_lines(g.lines()));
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
  try {
    read(g.lines(), diag);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.message()).find("wraps all the way round the globe"), std::string::npos) << e.what();
  }
  // A node at the north pole.
  Grid14 p;
  p.nx = 4, p.ny = 4, p.x0 = 10, p.y0 = 89.0, p.h = 0.25;
  p.build();
  standard_boundaries(p);
  try {
    geo(p, diag);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.message()).find("pole"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("geo.14"), std::string::npos) << e.what();
  }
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

// ---------------------------------------------------------------------------------------------------------------
// All quirks in one file: `bsgen check` lists them, `bsgen convert` writes the repaired mesh, `bsgen generate` runs.

/// Longitudes east of 180° written as negative ones (the −180…180 convention).
void to_minus180(Grid14& g) {
  for (auto& line : g.nodes) {
    std::istringstream in(line);
    std::string id;
    double x, y, d;
    in >> id >> x >> y >> d;
    if (x > 180.0) x -= 360.0;
    line = id + " " + Grid14::num(x) + " " + Grid14::num(y) + " " + Grid14::num(d);
  }
}

/// A Bering-Sea-like lon/lat mesh across the 180° meridian with a second, separate body west of it, carrying every
/// quirk at once: clockwise elements, unused nodes, overland (negative) depths, repeated boundary nodes, a land list
/// against the orientation, a loop closed by repeating its first node, wrong NETA and NVEL totals, an internal barrier
/// with its pairs and values, an external barrier, a river. Element lines are 2 + NP + k; `lines` gets the nodes'.
struct Everything {
  Grid14 main, small;
  std::vector<std::string> text;
  int hole_r = 3, hole_c = 6;
  Everything() {
    main.nx = 12, main.ny = 8, main.x0 = 179.87, main.y0 = 60.0, main.h = 0.02;
    main.build();
    small.nx = small.ny = 4, small.x0 = 179.0, small.y0 = 60.05, small.h = 0.02;
    small.id_offset = (main.nx + 1) * (main.ny + 1);
    small.build();
    to_minus180(main);
    // Overland nodes on the top row of the main body.
    for (int c = 0; c <= 3; ++c) {
      auto& line = main.nodes[static_cast<std::size_t>(main.id(main.ny, c) - 1)];
      line = line.substr(0, line.rfind(' ')) + " -0.75";
    }
    // The hole (cell hole_r, hole_c): its two triangles left out.
    const std::size_t cell = static_cast<std::size_t>(hole_r * main.nx + hole_c);
    main.elements.erase(main.elements.begin() + static_cast<long>(2 * cell),
                        main.elements.begin() + static_cast<long>(2 * cell + 2));
    std::vector<std::string> elements = main.elements;
    elements.insert(elements.end(), small.elements.begin(), small.elements.end());
    for (std::size_t e = 0; e < elements.size(); ++e) {
      std::istringstream in(elements[e]);
      std::string id, three, a, b, c;
      in >> id >> three >> a >> b >> c;
      // Elements 5 and 17 clockwise.
      elements[e] = std::to_string(e + 1) + " 3 " + a + " " + (e == 4 || e == 16 ? c + " " + b : b + " " + c);
    }
    std::vector<std::string> nodes = main.nodes;
    nodes.insert(nodes.end(), small.nodes.begin(), small.nodes.end());
    // Two nodes no element uses.
    const int unused = small.id_offset + (small.nx + 1) * (small.ny + 1) + 1;
    nodes.push_back(std::to_string(unused) + " 179.5 61.5 12");
    nodes.push_back(std::to_string(unused + 1) + " 179.6 61.5 12");
    text = {"everything at once", std::to_string(elements.size()) + " " + std::to_string(nodes.size())};
    text.insert(text.end(), nodes.begin(), nodes.end());
    text.insert(text.end(), elements.begin(), elements.end());
    auto id = [](const Grid14& g, int r, int c) { return std::to_string(g.id(r, c)); };
    // Open boundary: the main body's bottom row, node (0, 3) repeated; NETA says 99.
    text.push_back("1 ! NOPE");
    text.push_back("99 ! NETA (wrong)");
    text.push_back(std::to_string(main.nx + 2));
    for (int c = 0; c <= main.nx; ++c) {
      text.push_back(id(main, 0, c));
      if (c == 3) text.push_back(id(main, 0, c));
    }
    // Land boundaries; NVEL says 7.
    text.push_back("5 ! NBOU");
    text.push_back("7 ! NVEL (wrong)");
    // 1. The mainland from (0, 0) up the left side, along the top and down to (0, nx): land on the left (reversed),
    //    with (ny, 5) repeated.
    std::vector<std::string> land;
    for (int r = 0; r <= main.ny; ++r)
      land.push_back(id(main, r, 0));
    for (int c = 1; c <= main.nx; ++c) {
      land.push_back(id(main, main.ny, c));
      if (c == 5) land.push_back(id(main, main.ny, c));
    }
    for (int r = main.ny - 1; r >= 0; --r)
      land.push_back(id(main, r, main.nx));
    // Split it: the right side (ny..0 at column nx) becomes an external barrier (IBTYPE 3) and a river (IBTYPE 22).
    const std::size_t right = land.size() - static_cast<std::size_t>(main.ny);
    std::vector<std::string> mainland(land.begin(), land.begin() + static_cast<long>(right));
    text.push_back(std::to_string(mainland.size()) + " 20");
    text.insert(text.end(), mainland.begin(), mainland.end());
    // 2. External barrier: (ny, nx) down to (4, nx)... listed with the land on the right: upwards (4, nx) → (ny, nx).
    text.push_back(std::to_string(main.ny - 4 + 1) + " 3");
    for (int r = 4; r <= main.ny; ++r)
      text.push_back(id(main, r, main.nx) + " 1.25 0.9");
    // 3. River from (0, nx) up to (4, nx).
    text.push_back("5 22");
    for (int r = 0; r <= 4; ++r)
      text.push_back(id(main, r, main.nx));
    // 4. Internal barrier round the hole: front (r, c+1) → (r, c), paired with (r+1, c+1) → (r+1, c).
    text.push_back("2 24");
    text.push_back(id(main, hole_r, hole_c + 1) + " " + id(main, hole_r + 1, hole_c + 1) + " 0.5 1.0 1.0");
    text.push_back(id(main, hole_r, hole_c) + " " + id(main, hole_r + 1, hole_c) + " 0.5 1.0 1.0");
    // 5. The small body: a loop closed by repeating its first node.
    const auto ring = small.ring();
    text.push_back(std::to_string(ring.size() + 1) + " 0");
    for (int v : ring)
      text.push_back(std::to_string(v));
    text.push_back(std::to_string(ring.front()));
  }
};

TEST(AllQuirks, CheckListsEveryQuirkWithItsLine) {
  const Everything e;
  test::TempDir dir;
  const auto path = dir / "everything.14";
  test::write_file(path, join_lines(e.text));
  io::LoadOptions lo;
  lo.auto_forcing = false;
  const InputCheck c = check_input(path.string(), lo);
  ASSERT_TRUE(c.readable) << c.error;
  for (const char* code :
       {"boundary.duplicate_node", "header.total_mismatch", "boundary.reversed_list", "boundary.closed_by_repeat",
        "mesh.clockwise_element", "mesh.unused_node", "mesh.negative_depth", "coordinates.crosses_seam"})
    EXPECT_TRUE(c.finding_counts.count(code)) << code;
  EXPECT_EQ(c.finding_counts.at("boundary.duplicate_node"), 2u);
  EXPECT_EQ(c.finding_counts.at("header.total_mismatch"), 2u);
  EXPECT_EQ(c.finding_counts.at("mesh.clockwise_element"), 2u);
  EXPECT_EQ(c.finding_counts.at("mesh.unused_node"), 2u);
  EXPECT_EQ(c.finding_counts.at("mesh.negative_depth"), 4u);
  // Each finding names the line the test wrote it on.
  const std::size_t np = static_cast<std::size_t>(std::stoul(e.text[1].substr(e.text[1].find(' ') + 1)));
  std::set<std::size_t> clockwise;
  for (const Finding& f : c.findings)
    if (f.code == "mesh.clockwise_element") clockwise.insert(f.line);
  EXPECT_EQ(clockwise, (std::set<std::size_t>{2 + np + 5, 2 + np + 17}));
  for (const Finding& f : c.findings)
    if (f.code == "boundary.duplicate_node") {
      ASSERT_GT(f.line, 1u);
      EXPECT_EQ(e.text[f.line - 1], e.text[f.line - 2]) << f.line; // the repeated line equals the one before it
    }
  // The modeller's checks: the grid's two corners in one element each, per body, are boundary nodes of valence 1.
  bool valence = false;
  for (const InputCheckResult& r : c.checks)
    if (r.code == "boundary.low_valence_node") {
      valence = true;
      EXPECT_GE(r.count, 4u);
    }
  EXPECT_TRUE(valence);
  // JSON carries the same.
  const nlohmann::json j = to_json(c);
  EXPECT_EQ(j["readable"], true);
  EXPECT_EQ(j["finding_counts"]["mesh.unused_node"], 2);
}

TEST(AllQuirks, CheckConvertAndGenerateThroughTheCli) {
  const Everything e;
  test::TempDir dir;
  const auto path = dir / "everything.14";
  test::write_file(path, join_lines(e.text));
  const std::string bsgen = test::cli_path();
  std::string out;
  // check: text and JSON, exit 0 (readable after the repairs it lists).
  ASSERT_EQ(test::run_command(bsgen + " check " + path.string(), &out), 0) << out;
  EXPECT_NE(out.find("everything.14:"), std::string::npos) << out;
  EXPECT_NE(out.find("result: readable"), std::string::npos) << out;
  ASSERT_EQ(test::run_command(bsgen + " check --json " + path.string() + " 2>/dev/null", &out), 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["finding_counts"]["boundary.reversed_list"], 1);
  // info counts the warnings.
  ASSERT_EQ(test::run_command(bsgen + " info --json " + path.string() + " 2>/dev/null", &out), 0) << out;
  const nlohmann::json info = nlohmann::json::parse(out);
  EXPECT_EQ(info["warning_counts"]["mesh.clockwise_element"], 2);
  EXPECT_EQ(info["components"], 2);
  EXPECT_EQ(info["coordinates"]["crosses_seam"], true);
  // convert writes the repaired mesh: read back, it has no warning left and the same model.
  const auto repaired = dir / "repaired.14";
  ASSERT_EQ(test::run_command(bsgen + " -q convert " + path.string() + " -o " + repaired.string(), &out), 0) << out;
  Diagnostics d1, d2;
  const OceanMesh m1 = io::read_fort14(path.string(), d1), m2 = io::read_fort14(repaired.string(), d2);
  EXPECT_TRUE(d2.warnings.empty()) << d2.warnings.front();
  EXPECT_EQ(m1.xy, m2.xy);
  EXPECT_EQ(m1.depth, m2.depth);
  EXPECT_EQ(m1.triangles, m2.triangles);
  ASSERT_EQ(m1.segments.size(), m2.segments.size());
  for (std::size_t s = 0; s < m1.segments.size(); ++s) {
    EXPECT_EQ(m1.segments[s].nodes, m2.segments[s].nodes) << s;
    EXPECT_EQ(m1.segments[s].paired, m2.segments[s].paired) << s;
    EXPECT_EQ(m1.segments[s].extra, m2.segments[s].extra) << s;
  }
  // generate: exactly N_B blocks shared between the two bodies, the choice in report.json; grid.14 keeps −180…180.
  const auto grid = dir / "grid";
  ASSERT_EQ(test::run_command(bsgen + " -q generate " + path.string() + " --blocks 12 -U 32 -o " + grid.string(), &out),
            0)
      << out;
  const nlohmann::json rep = nlohmann::json::parse(test::read_text_file(grid / "report.json"));
  EXPECT_EQ(rep["blocks"], 12);
  EXPECT_EQ(rep["components"]["count"], 2);
  EXPECT_EQ(rep["components"]["mode"], "shared_by_area");
  EXPECT_EQ(rep["components"]["bodies"][0]["blocks"].get<int>() + rep["components"]["bodies"][1]["blocks"].get<int>(),
            12);
  // 95 cells against 16 of (nearly) the same area: 12 · 95/111 = 10.3 blocks and 1.7, by the largest remainder 10
  // and 2.
  EXPECT_EQ(rep["components"]["bodies"][0]["blocks"], 10);
  EXPECT_EQ(rep["components"]["bodies"][1]["blocks"], 2);
  EXPECT_EQ(rep["quality"]["inverted_all"], 0);
  // The node lines of grid.14 as written (the reader would continue them across the meridian again).
  const auto g14 = test::split_lines(test::read_text_file(grid / "grid.14"));
  const std::size_t np14 = std::stoul(g14.at(1).substr(g14.at(1).find(' ') + 1));
  bool east = false, west = false;
  for (std::size_t i = 2; i < 2 + np14; ++i) {
    std::istringstream in(g14.at(i));
    long long id;
    double x;
    in >> id >> x;
    EXPECT_GE(x, -180.0);
    EXPECT_LT(x, 180.0);
    east |= x < -179.0;
    west |= x > 179.0;
  }
  EXPECT_TRUE(east && west) << "the grid crosses the 180° meridian";
  // Only the largest body.
  const auto big = dir / "big";
  ASSERT_EQ(test::run_command(bsgen + " -q generate " + path.string() + " --blocks 12 -U 32 --component largest -o " +
                                  big.string(),
                              &out),
            0)
      << out;
  const nlohmann::json rb = nlohmann::json::parse(test::read_text_file(big / "report.json"));
  EXPECT_EQ(rb["components"]["mode"], "largest");
  EXPECT_EQ(rb["components"]["bodies"][1]["blocks"], 0);
  // A really broken file: exit 2, file:line, no output.
  auto broken = e.text;
  broken[2 + 3] = broken[2 + 2]; // node 4's line repeats node 3's id
  test::write_file(dir / "broken.14", join_lines(broken));
  EXPECT_EQ(test::run_command(bsgen + " check " + (dir / "broken.14").string(), &out), 2);
  EXPECT_NE(out.find("broken.14:"), std::string::npos) << out;
  EXPECT_EQ(test::run_command(bsgen + " -q generate " + (dir / "broken.14").string() + " --blocks 12 -o " +
                                  (dir / "none").string(),
                              &out),
            2);
  EXPECT_NE(out.find("broken.14:"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "none" / "grid.14"));
}

} // namespace
} // namespace bsgen
