#include "bsgen/io/fort17.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace bsgen;
using bsgen::io::Fort17;
using bsgen::io::read_fort17;
using bsgen::io::read_fort17_text;

namespace {

// Unit square split along 1-3: triangles (1,2,3) and (1,3,4); edge j of a triangle is opposite its vertex j.
// Edges: 1=(2,3) 2=(3,1) interior 3=(1,2) 4=(3,4) 5=(4,1). Sea: edges 3 and 4; land: 1 and 5.
const char* const kSquare = R"(5  ! edges
1 2 3 1 0
2 3 1 1 2
3 1 2 1 0
4 3 4 2 0
5 4 1 2 0
1 1 2 3
2 4 5 2
1 ! interior
1 2
2 ! land
1 1
2 5
0 ! radiation
0 ! river
2 ! sea
1 3
2 4
0.5 10.0
0.6 20.0
0.1 30.0
0.2 40.0
)";

std::string with(std::size_t line, const std::string& value) {
  auto l = test::split_lines(kSquare);
  l.at(line - 1) = value;
  return test::join_lines(l);
}

} // namespace

TEST(Fort17Square, HandWrittenFileParses) {
  Diagnostics d;
  const Fort17 f = read_fort17_text("square.17", kSquare, d);
  ASSERT_EQ(f.edges.size(), 5u);
  EXPECT_EQ(f.edges[1].nodes, (std::array<int, 2>{2, 0}));
  EXPECT_EQ(f.edges[1].elements, (std::array<int, 2>{0, 1}));
  EXPECT_EQ(f.edges[3].elements, (std::array<int, 2>{1, -1}));
  ASSERT_EQ(f.element_edges.size(), 2u);
  EXPECT_EQ(f.element_edges[1], (std::array<int, 3>{3, 4, 1}));
  EXPECT_EQ(f.interior, std::vector<int>{1});
  EXPECT_EQ(f.land, (std::vector<int>{0, 4}));
  EXPECT_TRUE(f.radiation.empty());
  EXPECT_TRUE(f.river.empty());
  EXPECT_EQ(f.sea, (std::vector<int>{2, 3}));
  ASSERT_EQ(f.constituents.size(), 2u);
  EXPECT_EQ(f.constituents[0].emo, (std::vector<double>{0.5, 0.6}));
  EXPECT_EQ(f.constituents[1].efa, (std::vector<double>{30.0, 40.0}));
  EXPECT_TRUE(d.warnings.empty());

  const auto b = io::fort17_boundary_edges(f);
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[0].first, (std::array<int, 2>{1, 2}));
  EXPECT_EQ(b[0].second, BoundaryKind::Land);
  EXPECT_EQ(b[3].first, (std::array<int, 2>{2, 3}));
  EXPECT_EQ(b[3].second, BoundaryKind::OpenSea);
}

TEST(Fort17Square, RadiationAndRiverKinds) {
  auto l = test::split_lines(kSquare);
  // Move land edge 5 to radiation and sea edge 4 to river; drop the forcing of the moved sea edge.
  l = {l.begin(), l.begin() + 10};
  for (const char* s : {"1 ! land", "1 1", "1 ! radiation", "1 5", "1 ! river", "1 4", "1 ! sea", "1 3", "0.5 10.0"})
    l.push_back(s);
  Diagnostics d;
  const Fort17 f = read_fort17_text("square.17", test::join_lines(l), d);
  const auto b = io::fort17_boundary_edges(f);
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[1].second, BoundaryKind::Radiation);
  EXPECT_EQ(b[1].first, (std::array<int, 2>{3, 0}));
  EXPECT_EQ(b[2].second, BoundaryKind::River);
  EXPECT_EQ(b[3].second, BoundaryKind::OpenSea);
  ASSERT_EQ(f.constituents.size(), 1u);
  EXPECT_EQ(f.constituents[0].emo, std::vector<double>{0.5});
}

TEST(Fort17Errors, BadInputsNameTheLine) {
  Diagnostics d;
  auto rd = [&](const std::string& text) { read_fort17_text("bad.17", text, d); };
  test::expect_input_error([&] { rd(with(3, "2 3 x 1 2")); }, 3, "expected an integer");
  test::expect_input_error([&] { rd(with(20, "0.6 nan")); }, 20, "not a finite number");
  test::expect_input_error([&] { rd(with(1, "6")); }, 7, "edge line"); // the first element line is read as a sixth edge
  test::expect_input_error([&] { rd(with(3, "1 3 1 1 2")); }, 3, "edge id 1 listed twice");
  test::expect_input_error([&] { rd(with(8, "2 4 5 3")); }, 8, "does not border it");
  test::expect_input_error([&] { rd(with(10, "1 3")); }, 10, "interior list names boundary edge 3");
  test::expect_input_error([&] { rd(with(13, "2 3")); }, 17, "edge 3 listed twice");
  test::expect_input_error([&] { rd(with(11, "7 ! land")); }, 11, "exceeds");
  test::expect_input_error([&] { rd(with(3, "2 3 1 1 99")); }, 3, "out of range");
  // Truncated: the last constituent lacks its second value.
  auto l = test::split_lines(kSquare);
  l.pop_back();
  test::expect_input_error([&] { rd(test::join_lines(l)); }, 21, "has 1 of 2 open-sea values");
  // Truncated inside the element list.
  l = {l.begin(), l.begin() + 7};
  test::expect_input_error([&] { rd(test::join_lines(l)); }, 7, "unexpected end of file");
  // Forcing values with no sea edges.
  l = test::split_lines(kSquare);
  l.at(16 - 1) = "0 ! sea";
  l.erase(l.begin() + 16, l.begin() + 18);
  test::expect_input_error([&] { rd(test::join_lines(l)); }, 17, "no open-sea edges");
  // A land entry naming the interior edge (the interior list emptied first).
  l = test::split_lines(kSquare);
  l.at(9 - 1) = "0 ! interior";
  l.erase(l.begin() + 9);
  l.at(11 - 1) = "1 2";
  test::expect_input_error([&] { rd(test::join_lines(l)); }, 11, "land list names interior edge 2");
  EXPECT_THROW(read_fort17("/nonexistent/fort.17", d), InputError);
}
