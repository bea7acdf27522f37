// fort.14 reader and writer: format coverage, one test per kind of bad input (each checks the line number and a word
// about the problem), and read → write → read round trips (the shared real meshes: e2e_readers_test.cpp).

#include "bsgen/io/fort14.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "bsgen/mesh/validate.hpp"
#include "mesh_checks.hpp"
#include "test_support.hpp"

namespace {

using bsgen::BoundaryKind;
using bsgen::Diagnostics;
using bsgen::InputError;
using bsgen::OceanMesh;
using bsgen::SegmentSource;
using bsgen::io::read_fort14;
using bsgen::io::write_fort14;
using bsgen::test::expect_same_mesh;
using bsgen::test::round_trip;

/// Lines of a grid mesh: (nx+1)×(ny+1) nodes at integer coordinates, ids row by row from 1, two CCW triangles per
/// cell except `skip` cells (index r·nx + c). Title on line 1, sizes on line 2, nodes from line 3, then elements.
std::vector<std::string> grid_lines(int nx, int ny, std::vector<int> skip = {}) {
  std::vector<std::string> nodes, elems;
  for (int r = 0; r <= ny; ++r)
    for (int c = 0; c <= nx; ++c)
      nodes.push_back(std::to_string(r * (nx + 1) + c + 1) + " " + std::to_string(c) + ".0 " + std::to_string(r) +
                      ".0 " + std::to_string(10 + r * (nx + 1) + c) + ".5");
  int e = 0;
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      if (std::find(skip.begin(), skip.end(), r * nx + c) != skip.end()) continue;
      const int a = r * (nx + 1) + c + 1, b = a + 1, d = a + nx + 2, cc = a + nx + 1;
      elems.push_back(std::to_string(++e) + " 3 " + std::to_string(a) + " " + std::to_string(b) + " " +
                      std::to_string(d));
      elems.push_back(std::to_string(++e) + " 3 " + std::to_string(a) + " " + std::to_string(d) + " " +
                      std::to_string(cc));
    }
  std::vector<std::string> out{"  test grid  ", std::to_string(elems.size()) + " " + std::to_string(nodes.size())};
  out.insert(out.end(), nodes.begin(), nodes.end());
  out.insert(out.end(), elems.begin(), elems.end());
  return out;
}

/// The 2×2-cell square (9 nodes, lines 3–11; 8 triangles, lines 12–19) with an open segment along the bottom
/// (NOPE line 20, NETA 21, header 22, nodes 23–25) and a mainland segment around the rest (NBOU 26, NVEL 27,
/// header 28, nodes 29–35).
std::vector<std::string> square_lines() {
  auto l = grid_lines(2, 2);
  for (const char* s :
       {"1 ! NOPE", "3 ! NETA", "3", "1", "2", "3", "1 ! NBOU", "7 ! NVEL", "7 0", "3", "6", "9", "8", "7", "4", "1"})
    l.push_back(s);
  return l;
}

/// 3×3 cells with the centre cell removed: a hole bounded by nodes 6 7 11 10. Nodes lines 3–18, elements 19–34.
std::vector<std::string> holed_lines() { return grid_lines(3, 3, {4}); }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

/// Expects reading `text` to throw an InputError on `line` whose message mentions `word`.
void expect_error(const std::string& text, std::size_t line, const std::string& word) {
  Diagnostics diag;
  try {
    read_fort14("bad.14", text, diag);
    ADD_FAILURE() << "no error; expected line " << line << " '" << word << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.file(), "bad.14");
    EXPECT_NE(lower(e.message()).find(lower(word)), std::string::npos) << e.what();
    const std::string prefix = line > 0 ? "bad.14:" + std::to_string(line) + ": " : "bad.14: ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }
}

std::string truncated(const std::vector<std::string>& lines, std::size_t keep) {
  return bsgen::test::join_lines(std::vector<std::string>(lines.begin(), lines.begin() + static_cast<long>(keep)));
}

OceanMesh read_text(const std::vector<std::string>& lines, Diagnostics& diag) {
  return read_fort14("t.14", bsgen::test::join_lines(lines), diag);
}

// ---------------------------------------------------------------------------------------------------------------
// Format coverage

TEST(Fort14Read, SquareWithOpenAndLandSegments) {
  Diagnostics diag;
  const OceanMesh m = read_text(square_lines(), diag);
  EXPECT_TRUE(diag.warnings.empty());
  EXPECT_EQ(m.title, "test grid");
  EXPECT_EQ(m.crs.kind, bsgen::CoordinateKind::Cartesian);
  ASSERT_EQ(m.num_nodes(), 9u);
  ASSERT_EQ(m.num_triangles(), 8u);
  EXPECT_EQ(m.xy[5], (bsgen::Vec2{2.0, 1.0}));
  EXPECT_EQ(m.depth[5], 15.5);
  EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 1, 4}));
  ASSERT_EQ(m.segments.size(), 2u);
  EXPECT_EQ(m.segments[0].source, SegmentSource::OpenList);
  EXPECT_EQ(m.segments[0].kind, BoundaryKind::OpenSea);
  EXPECT_EQ(m.segments[0].nodes, (std::vector<int>{0, 1, 2}));
  EXPECT_FALSE(m.segments[0].closed);
  EXPECT_EQ(m.segments[1].source, SegmentSource::LandList);
  EXPECT_EQ(m.segments[1].kind, BoundaryKind::Land);
  EXPECT_EQ(m.segments[1].code, 0);
  EXPECT_EQ(m.segments[1].nodes, (std::vector<int>{2, 5, 8, 7, 6, 3, 0}));
  EXPECT_FALSE(m.segments[1].closed); // 1 → 3 is no edge
}

TEST(Fort14Read, EndsAfterElements) {
  auto l = square_lines();
  Diagnostics diag;
  const OceanMesh m = read_fort14("t.14", truncated(l, 19), diag);
  EXPECT_EQ(m.num_triangles(), 8u);
  EXPECT_TRUE(m.segments.empty());
}

TEST(Fort14Read, EndsAfterOpenSection) {
  auto l = square_lines();
  Diagnostics diag;
  const OceanMesh m = read_fort14("t.14", truncated(l, 25), diag);
  ASSERT_EQ(m.segments.size(), 1u);
  EXPECT_EQ(m.segments[0].source, SegmentSource::OpenList);
}

TEST(Fort14Read, CommentsAnnotationsAndSparseIds) {
  // Ids 10, 20, … in scrambled order; count lines annotated as real files do ("= …", "| …", "! …").
  std::vector<std::string> l{"title with ! a comment kept verbatim",
                             "2 4   ! NE NP",
                             "40 0 1 5",
                             "10 0 0 1.5D0",
                             "30 1 1 -2",
                             "20 1 0 3e1 ! node",
                             "1 3 10 20 30",
                             "2 3 10 30 40",
                             "1 = Number of open boundaries",
                             "2 | total",
                             "2 100 = river segment",
                             "10",
                             "20",
                             "1 = Number of land boundaries",
                             "3 = total",
                             "3 20 = segment",
                             "20",
                             "30",
                             "40"};
  Diagnostics diag;
  const OceanMesh m = read_text(l, diag);
  EXPECT_EQ(m.title, "title with ! a comment kept verbatim");
  ASSERT_EQ(m.num_nodes(), 4u);
  EXPECT_EQ(m.depth[1], 1.5);
  EXPECT_EQ(m.depth[3], 30.0);
  EXPECT_EQ(m.triangles[0], (std::array<int, 3>{1, 3, 2}));
  ASSERT_EQ(m.segments.size(), 2u);
  EXPECT_EQ(m.segments[0].kind, BoundaryKind::River);
  EXPECT_EQ(m.segments[0].code, 100);
  EXPECT_EQ(m.segments[0].nodes, (std::vector<int>{1, 3}));
  EXPECT_EQ(m.segments[1].code, 20);
  EXPECT_EQ(m.segments[1].kind, BoundaryKind::Land);
  EXPECT_EQ(m.segments[1].nodes, (std::vector<int>{3, 2, 0}));
}

TEST(Fort14Read, IslandListedOnceIsClosed) {
  // Clockwise round the hole (land on the right), as ADCIRC lists islands.
  auto l = holed_lines();
  for (const char* s : {"0", "0", "1", "4", "4 1", "6", "10", "11", "7"})
    l.push_back(s);
  Diagnostics diag;
  const OceanMesh m = read_text(l, diag);
  ASSERT_EQ(m.segments.size(), 1u);
  EXPECT_EQ(m.segments[0].kind, BoundaryKind::Island);
  EXPECT_EQ(m.segments[0].nodes, (std::vector<int>{5, 9, 10, 6}));
  EXPECT_TRUE(m.segments[0].closed);
  EXPECT_TRUE(diag.warnings.empty()) << diag.warnings.front();
  // Counter-clockwise (land on the left): the same loop, reversed from its first node, with a warning.
  auto r = holed_lines();
  for (const char* s : {"0", "0", "1", "4", "4 1", "6", "7", "11", "10"})
    r.push_back(s);
  Diagnostics d2;
  const OceanMesh m2 = read_text(r, d2);
  EXPECT_EQ(m2.segments[0].nodes, (std::vector<int>{5, 9, 10, 6}));
  EXPECT_TRUE(m2.segments[0].closed);
  ASSERT_EQ(d2.warnings.size(), 1u);
  EXPECT_NE(d2.warnings[0].find("reversed"), std::string::npos) << d2.warnings[0];
}

TEST(Fort14Read, IslandRepeatingFirstNodeIsClosedWithoutRepetition) {
  auto l = holed_lines();
  for (const char* s : {"0", "0", "1", "5", "5 21", "6", "10", "11", "7", "6"})
    l.push_back(s);
  Diagnostics diag;
  const OceanMesh m = read_text(l, diag);
  ASSERT_EQ(m.segments.size(), 1u);
  EXPECT_EQ(m.segments[0].code, 21);
  EXPECT_EQ(m.segments[0].nodes, (std::vector<int>{5, 9, 10, 6}));
  EXPECT_TRUE(m.segments[0].closed);
}

TEST(Fort14Read, MainlandClosedOnlyWhenClosingEdgeIsUnnamed) {
  // Open segment 2 → 1 is a single edge; the mainland list 1 … 2 must not be closed over it.
  auto l = grid_lines(1, 1);
  for (const char* s : {"1", "2", "2", "2", "1", "1", "4", "4 0", "1", "3", "4", "2"})
    l.push_back(s);
  Diagnostics diag;
  const OceanMesh m = read_text(l, diag);
  ASSERT_EQ(m.segments.size(), 2u);
  EXPECT_FALSE(m.segments[1].closed);
  // Without the open segment the same list is a closed loop.
  auto l2 = grid_lines(1, 1);
  for (const char* s : {"0", "0", "1", "4", "4 0", "1", "3", "4", "2"})
    l2.push_back(s);
  EXPECT_TRUE(read_text(l2, diag).segments[0].closed);
}

TEST(Fort14Read, BarrierColumnsAndGenericTail) {
  auto l = holed_lines();
  // IBTYPE 24 (IBCONN + 3 values) on 7 → 6 (the hole's side, land on the right), paired with 11, 10; IBTYPE 3 (2
  // values) on 11 → 7; NVEL counts pairs twice.
  for (const char* s : {"0", "0", "2", "6", "2 24", "7 11 2.5 0.7 0.6", "6 10 1.5 0.8 0.9", "2 3", "11 4 1", "7 3.25 1",
                        "1 ! NGEN", "2 ! NNGEN", "2 5", "10", "6"})
    l.push_back(s);
  Diagnostics diag;
  const OceanMesh m = read_text(l, diag);
  EXPECT_TRUE(diag.warnings.empty()) << diag.warnings.front();
  ASSERT_EQ(m.segments.size(), 3u);
  const auto& w = m.segments[0];
  EXPECT_EQ(w.kind, BoundaryKind::Barrier);
  EXPECT_EQ(w.nodes, (std::vector<int>{6, 5}));
  EXPECT_EQ(w.paired, (std::vector<int>{10, 9}));
  EXPECT_EQ(w.extra_stride, 3);
  EXPECT_EQ(w.extra, (std::vector<double>{2.5, 0.7, 0.6, 1.5, 0.8, 0.9}));
  const auto& b = m.segments[1];
  EXPECT_EQ(b.code, 3);
  EXPECT_TRUE(b.paired.empty());
  EXPECT_EQ(b.extra_stride, 2);
  EXPECT_EQ(b.extra, (std::vector<double>{4, 1, 3.25, 1}));
  const auto& g = m.segments[2];
  EXPECT_EQ(g.source, SegmentSource::GenericList);
  EXPECT_EQ(g.kind, BoundaryKind::Other);
  EXPECT_EQ(g.code, 5);
  EXPECT_EQ(g.nodes, (std::vector<int>{9, 5}));

  // Round trip keeps every column.
  expect_same_mesh(m, round_trip(m, diag));

  // NVEL counting each pair once is accepted with a warning.
  ASSERT_EQ(l[37], "6");
  l[37] = "4";
  Diagnostics diag2;
  EXPECT_EQ(read_text(l, diag2).segments.size(), 3u);
  ASSERT_EQ(diag2.warnings.size(), 1u);
  EXPECT_NE(diag2.warnings[0].find("NVEL"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------------------------
// Bad input: each names its line and the problem.

TEST(Fort14Errors, TruncatedFile) {
  const auto l = square_lines();
  expect_error("", 0, "end of file");
  expect_error(truncated(l, 1), 1, "end of file");     // title only
  expect_error(truncated(l, 6), 6, "end of file");     // inside the node lines
  expect_error(truncated(l, 15), 15, "end of file");   // inside the element lines
  expect_error(truncated(l, 20), 20, "NETA");          // after NOPE
  expect_error(truncated(l, 24), 24, "open boundary"); // inside an open segment
  expect_error(truncated(l, 26), 26, "NVEL");          // after NBOU
  expect_error(truncated(l, 27), 27, "land boundary"); // before a land segment header
  expect_error(truncated(l, 32), 32, "land boundary"); // inside a land segment
}

/// One line of the square's file replaced (0-based index into square_lines()), and the error it must give: the
/// 1-based line it names and a phrase of its message.
struct LineEdit {
  std::string name;
  int index;
  std::string text;
  int line;
  const char* message;
};

void PrintTo(const LineEdit& e, std::ostream* os) { *os << "line " << e.index + 1 << " = \"" << e.text << "\""; }

std::vector<LineEdit> line_edits() {
  // The NE NP line.
  std::vector<LineEdit> edits{
      {"NodeCountLargerThanNodeLines", 1, "8 10", 12, "NP"},
      {"NodeCountSmallerThanNodeLines", 1, "8 8", 11, "NE/NP"},
      {"ElementCountLargerThanElementLines", 1, "9 9", 20, "NE/NP"},
      {"ElementCountSmallerThanElementLines", 1, "7 9", 19, "NE"},
      {"NegativeCount", 1, "8 -9", 2, "negative"},
      {"NonNumericCount", 1, "8 nine", 2, "integer"},
      {"MissingCount", 1, "8", 2, "fields"},
  };
  const auto add = [&edits](std::initializer_list<LineEdit> more) { edits.insert(edits.end(), more); };
  // Fields that are no numbers.
  add({
      {"NonNumericCoordinate", 4, "3 2.0 abc 12.5", 5, "expected a number"},
      {"NonNumericElementNode", 13, "3 3 2 x 6", 14, "integer"},
      {"NonNumericBoundaryCount", 22, "one", 23, "integer"},
  });
  // Element lines naming nodes that are not there, or not three.
  add({
      {"ElementNodeOutOfRange", 16, "5 3 4 5 12", 17, "out of range"},
      {"ElementNodeMissing", 16, "5 3 4 0 8", 17, "does not exist"},
      {"ElementNotATriangle", 12, "2 4 1 5 4 2", 13, "triangles"},
  });
  // Nodes that repeat an id or a position, or flatten a triangle.
  add({
      {"DuplicateNodeId", 6, "2 1.0 1.0 14.5", 7, "duplicate node id 2"},               // reuses id 2 (line 4)
      {"DuplicateCoordinates", 10, "9 0.0 2.0 18.5", 11, "duplicate node coordinates"}, // at node 7
      {"DegenerateTriangle", 6, "5 0.5 0.0 14.5", 12, "degenerate"}, // node 5 onto the bottom edge: 1 2 5 collinear
  });
  // Boundary lists naming a missing node or an interior edge.
  add({
      {"OpenBoundaryNamesMissingNode", 23, "10", 24, "does not exist"},
      {"LandBoundaryNamesMissingNode", 30, "0", 31, "does not exist"},
      {"OpenBoundaryNamesInteriorEdge", 23, "5", 24, "boundary edge"}, // 1 → 5 is an interior diagonal
      {"LandBoundaryNamesInteriorEdge", 31, "5", 32, "boundary edge"}, // 9 → 5
  });
  // Coordinates and depths that are not finite numbers.
  for (const auto& [bad, tag] : std::vector<std::pair<std::string, std::string>>{
           {"nan", "Nan"}, {"NaN", "NaN"}, {"inf", "Inf"}, {"-inf", "MinusInf"}, {"1e999", "Overflow"}}) {
    const char* message = bad == "1e999" ? "out of range" : "finite";
    edits.push_back({tag + "Coordinate", 6, "5 1.0 " + bad + " 14.5", 7, message});
    edits.push_back({tag + "Depth", 7, "6 2.0 1.0 " + bad, 8, message});
  }
  return edits;
}

class Fort14LineErrors : public ::testing::TestWithParam<LineEdit> {};

TEST_P(Fort14LineErrors, NamesItsLineAndTheProblem) {
  auto l = square_lines();
  l[GetParam().index] = GetParam().text;
  expect_error(bsgen::test::join_lines(l), GetParam().line, GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(Square, Fort14LineErrors, ::testing::ValuesIn(line_edits()),
                         [](const auto& info) { return info.param.name; });

TEST(Fort14Read, TotalMismatchIsAWarning) {
  // ADCIRC reads each segment by its own count and warns about the total; so does bsgen, naming the total's line.
  auto expect_warning = [](const std::vector<std::string>& l, std::size_t line, const std::string& word) {
    Diagnostics diag;
    const OceanMesh m = read_text(l, diag);
    EXPECT_EQ(diag.warnings.size(), 1u);
    if (diag.warnings.size() != 1) return m;
    EXPECT_EQ(diag.warnings[0].rfind("t.14:" + std::to_string(line) + ": " + word, 0), 0u) << diag.warnings[0];
    EXPECT_NE(diag.warnings[0].find("per-segment counts"), std::string::npos) << diag.warnings[0];
    EXPECT_EQ(diag.finding_counts.at("header.total_mismatch"), 1u);
    return m;
  };
  auto l = square_lines();
  l[20] = "4 ! NETA";
  EXPECT_EQ(expect_warning(l, 21, "NETA").segments[0].nodes.size(), 3u);
  l = square_lines();
  l[26] = "6 ! NVEL";
  EXPECT_EQ(expect_warning(l, 27, "NVEL").segments[1].nodes.size(), 7u);
  l = square_lines();
  for (const char* s : {"1", "3", "2 0", "1", "2"})
    l.push_back(s);
  EXPECT_EQ(expect_warning(l, 37, "NNGEN").segments[2].nodes.size(), 2u);
}

TEST(Fort14Errors, LandHeaderWithoutIbtypeAndShortBarrierLine) {
  auto l = square_lines();
  l[27] = "7";
  expect_error(bsgen::test::join_lines(l), 28, "IBTYPE");
  l = holed_lines();
  for (const char* s : {"0", "0", "1", "4", "2 24", "6 10 1.5 0.8"})
    l.push_back(s);
  expect_error(bsgen::test::join_lines(l), 40, "fields");
}

TEST(Fort14Errors, GarbageBytesNeverCrash) {
  // Random byte and line mutations of valid files (one with barriers and a generic tail) must either parse or throw
  // InputError, never crash or hang.
  auto barrier = holed_lines();
  for (const char* s : {"1", "2", "2", "6", "7", "2", "6", "2 24", "6 10 1.5 0.8 0.9", "7 11 2.5 0.7 0.6", "2 3",
                        "7 3.25 1", "11 4 1", "1", "2", "2 5", "10", "6"})
    barrier.push_back(s);
  const std::vector<std::vector<std::string>> bases{square_lines(), barrier};
  std::uint32_t state = 12345;
  auto rnd = [&] { return (state = state * 1664525u + 1013904223u) >> 8; }; // high bits: the low ones cycle
  int errors = 0, parsed = 0;
  for (int it = 0; it < 1000; ++it) {
    auto lines = bases[it % 2];
    switch (rnd() % 4) {
    case 0: lines.erase(lines.begin() + rnd() % lines.size()); break;
    case 1: lines.insert(lines.begin() + rnd() % lines.size(), lines[rnd() % lines.size()]); break;
    case 2: lines[rnd() % lines.size()] = std::to_string(static_cast<int>(rnd() % 40) - 5); break;
    default: break;
    }
    std::string t = bsgen::test::join_lines(lines);
    for (int k = 0, n = static_cast<int>(rnd() % 4); k < n; ++k)
      t[rnd() % t.size()] = static_cast<char>(rnd() % 256);
    Diagnostics diag;
    try {
      const OceanMesh m = read_fort14("fuzz.14", t, diag);
      ++parsed;
      EXPECT_EQ(m.depth.size(), m.num_nodes());
      for (const auto& tr : m.triangles)
        for (int v : tr)
          ASSERT_TRUE(v >= 0 && static_cast<std::size_t>(v) < m.num_nodes());
    } catch (const InputError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 100);
  EXPECT_GT(parsed, 10);
}

TEST(Fort14Errors, MissingFile) {
  Diagnostics diag;
  EXPECT_THROW(read_fort14("/nonexistent/dir/x.14", diag), InputError);
}

// ---------------------------------------------------------------------------------------------------------------
// Writer

TEST(Fort14Write, RoundTripSquareAndTextLayout) {
  Diagnostics diag;
  OceanMesh m = read_text(square_lines(), diag);
  m.xy[4] = {0.1 + 0.2, 1.0 / 3.0}; // needs all 17 digits
  m.depth[4] = -1e-300;
  bsgen::test::TempDir dir;
  const auto path = (dir / "sq.14").string();
  write_fort14(m, path);
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string s; std::getline(in, s);)
    lines.push_back(s);
  ASSERT_GE(lines.size(), 35u);
  EXPECT_EQ(lines[0], "test grid");
  EXPECT_EQ(lines[1], "8 9");
  EXPECT_EQ(lines[2], "1 0 0 10.5");
  EXPECT_EQ(lines[11], "1 3 1 2 5");
  EXPECT_EQ(lines[27], "7 0");
  expect_same_mesh(m, read_fort14(path, diag));
  EXPECT_TRUE(diag.warnings.empty());
}

TEST(Fort14Write, DerivedSegmentsGoToTheirSections) {
  Diagnostics diag;
  OceanMesh m = read_text(holed_lines(), diag);
  auto seg = [](BoundaryKind k, std::vector<int> nodes, bool closed = false) {
    bsgen::BoundarySegment s;
    s.source = SegmentSource::Derived;
    s.kind = k;
    s.nodes = std::move(nodes);
    s.closed = closed;
    return s;
  };
  m.segments = {seg(BoundaryKind::Island, {5, 9, 10, 6}, true), seg(BoundaryKind::OpenSea, {0, 1, 2}),
                seg(BoundaryKind::River, {2, 3}), seg(BoundaryKind::Land, {3, 7, 11, 15, 14, 13, 12, 8, 4, 0})};
  const OceanMesh r = round_trip(m, diag);
  ASSERT_EQ(r.segments.size(), 4u);
  EXPECT_EQ(r.segments[0].kind, BoundaryKind::OpenSea);
  EXPECT_EQ(r.segments[0].nodes, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(r.segments[1].kind, BoundaryKind::River);
  EXPECT_EQ(r.segments[1].code, 100);
  EXPECT_EQ(r.segments[2].kind, BoundaryKind::Island);
  EXPECT_EQ(r.segments[2].code, 1);
  EXPECT_TRUE(r.segments[2].closed);
  EXPECT_EQ(r.segments[2].nodes, (std::vector<int>{5, 9, 10, 6}));
  EXPECT_EQ(r.segments[3].kind, BoundaryKind::Land);
  EXPECT_EQ(r.segments[3].code, 0);
  EXPECT_FALSE(r.segments[3].closed);
}

} // namespace
