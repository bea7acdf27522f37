// The ExaStencils / GHODDESS writer on small grids: files that re-read (exastencils_reader.hpp) as the grid, side kind
// overrides and boundary codes, precision and rounding, and every inconsistent input refused before anything is
// written. The real meshes: exastencils_shared_test.
#include "bsgen/output/exastencils.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <gtest/gtest.h>

#include "bsgen/io/load_mesh.hpp"
#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/output/grid_output.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "bsgen/report/grid_report.hpp"
#include "exastencils_reader.hpp"
#include "test_support.hpp"

using namespace bsgen;
namespace fs = std::filesystem;

using bsgen::test::exa::check_folder;
using bsgen::test::exa::read_block;
using bsgen::test::exa::ReadBlock;
using bsgen::test::exa::Summary;

namespace {

// ---------------------------------------------------------------------------------------------------------------
// Small grids.

/// Quads on an nx×ny lattice (after `warp`), quad (x, y) listed from corner (x + 2y + shift) mod 4 so that fragment
/// rotations, and hence the touching sides, vary. Boundary: OpenSea at y = 0, River at x = nx, Land elsewhere.
template <class Warp> QuadMesh lattice_quads(int nx, int ny, int shift, Warp warp) {
  QuadMesh m;
  m.title = "lattice";
  for (int y = 0; y <= ny; ++y)
    for (int x = 0; x <= nx; ++x) {
      m.xy.push_back(warp(x, y));
      m.depth.push_back(5.0 + x + 0.25 * y);
    }
  auto id = [&](int x, int y) { return y * (nx + 1) + x; };
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const std::array<int, 4> ccw = {id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1)};
      const int s = (x + 2 * y + shift) % 4;
      m.quads.push_back({ccw[s], ccw[(s + 1) % 4], ccw[(s + 2) % 4], ccw[(s + 3) % 4]});
    }
  m.boundary = unshared_sides(m, quad_adjacency(m));
  for (auto& e : m.boundary) {
    const int ya = e.a / (nx + 1), yb = e.b / (nx + 1), xa = e.a % (nx + 1), xb = e.b % (nx + 1);
    e.kind = (ya == 0 && yb == 0)     ? BoundaryKind::OpenSea
             : (xa == nx && xb == nx) ? BoundaryKind::River
                                      : BoundaryKind::Land;
  }
  return m;
}

QuadMesh three_by_two() {
  return lattice_quads(3, 2, 0, [](int x, int y) { return Vec2{1000.0 * x, 1000.0 * y}; });
}

/// A jittered 4×3 lattice rotated by 30° (irregular quads, no axis-aligned sides).
QuadMesh irregular() {
  return lattice_quads(4, 3, 1, [](int x, int y) {
    const double jx = 0.18 * std::sin(1.7 * x + 2.3 * y), jy = 0.18 * std::cos(2.9 * x - 1.1 * y);
    const double u = x + jx, v = y + jy, c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
    return Vec2{-500.0 + 700.0 * (c * u - s * v), 300.0 + 700.0 * (s * u + c * v)};
  });
}

/// A deliberate non-index rank assignment over 2 ranks, with comm ids in decreasing fragment order.
void assign_two_ranks(output::ExaStencilsData& d, int nf) {
  d.ranks = 2;
  d.rank.resize(nf);
  for (int f = 0; f < nf; ++f)
    d.rank[f] = (f % 3 == 1 || f == nf - 1) ? 0 : 1;
  const std::vector<int> up = output::comm_ids_in_fragment_order(d.rank, 2);
  const int m0 = static_cast<int>(std::count(d.rank.begin(), d.rank.end(), 0));
  d.comm_id.resize(nf);
  for (int f = 0; f < nf; ++f)
    d.comm_id[f] = (d.rank[f] == 0 ? m0 : nf - m0) - 1 - up[f];
}

std::vector<int> some_masks(std::size_t triangles) {
  std::vector<int> m(triangles, 0);
  for (std::size_t t = 0; t < triangles; ++t)
    m[t] = t % 7 == 3    ? kExastencilsMasked
           : t % 11 == 5 ? exastencils_code(BoundaryKind::OpenSea)
           : t % 13 == 2 ? exastencils_code(BoundaryKind::Land)
           : t % 17 == 8 ? exastencils_code(BoundaryKind::Island)
                         : 0;
  return m;
}

void add_forcing(output::ExaStencilsData& d, int constituents) {
  const int nn = d.grid->num_nodes();
  d.emo.assign(constituents, std::vector<double>(nn));
  d.efa.assign(constituents, std::vector<double>(nn));
  for (int k = 0; k < constituents; ++k)
    for (int v = 0; v < nn; ++v) {
      d.emo[k][v] = v % 4 == 0 ? 0.0 : 0.1 * (k + 1) + v / 3000.0; // non-terminating decimals: exactness matters
      d.efa[k][v] = v % 4 == 0 ? 0.0 : 30.0 * k + v / 7.0;
    }
}

int count_files(const fs::path& dir) {
  if (!fs::exists(dir)) return 0;
  int c = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir))
    ++c;
  return c;
}

} // namespace

TEST(ExaStencilsFormat, SmallGridsRoundTrip) {
  struct Case {
    const char* label;
    QuadMesh mesh;
  };
  const std::vector<Case> cases = {{"3x2", three_by_two()}, {"irregular", irregular()}};
  std::set<std::string> pairs_seen;
  for (const auto& c : cases)
    for (int n : {5, 9}) {
      SCOPED_TRACE(std::string(c.label) + " n=" + std::to_string(n));
      const BlockGrid g = refine_blocks(c.mesh, {.n = n});
      ASSERT_EQ(check_block_grid(g), "");
      output::ExaStencilsData d;
      d.name = std::string("test_") + c.label;
      d.grid = &g;
      assign_two_ranks(d, g.num_fragments());
      d.mask_code = some_masks(g.num_triangles());
      add_forcing(d, 2);
      test::TempDir tmp;
      Diagnostics diag;
      const auto written = output::write_exastencils(tmp.path(), d, &diag);
      EXPECT_TRUE(diag.warnings.empty()) << diag.warnings.front();
      Summary s;
      ASSERT_NO_THROW(s = check_folder(tmp.path(), d, written));
      // Every side appears once per fragment; interior sides are counted from both ends.
      EXPECT_EQ(s.boundary_lines + s.shared_lines, 4 * g.num_fragments());
      EXPECT_EQ(s.shared_lines % 2, 0);
      EXPECT_GT(s.cross_rank_lines, 0);
      EXPECT_GT(s.boundary_lines, 0);
      pairs_seen.insert(s.side_pairs.begin(), s.side_pairs.end());
      // Hand-checked layout of the first lines.
      const auto lines = test::split_lines(test::read_text_file(tmp.path() / ("b0_" + std::to_string(n) + ".block")));
      ASSERT_GE(lines.size(), 6u);
      EXPECT_EQ(lines[0], "# " + d.name);
      EXPECT_EQ(lines[1], "block_id 0");
      EXPECT_EQ(lines[3], "n_grid_nodes " + std::to_string(n));
      // Deterministic: a second write is byte-identical.
      test::TempDir again;
      output::write_exastencils(again.path(), d);
      for (const auto& p : written) {
        const fs::path rel = fs::path(p).filename();
        EXPECT_EQ(test::read_text_file(p), test::read_text_file(again / rel.string())) << rel;
      }
    }
  // Neighbour sides differ across the grids, not only E↔W.
  EXPECT_GE(pairs_seen.size(), 4u);
  std::string all;
  for (const auto& p : pairs_seen)
    all += p + " ";
  EXPECT_TRUE(pairs_seen.count("EW") + pairs_seen.count("WE") < pairs_seen.size()) << all;
}

TEST(ExaStencilsFormat, SideKindOverrideAndBoundaryCodes) {
  const BlockGrid g = refine_blocks(three_by_two(), {.n = 5});
  output::ExaStencilsData d;
  d.name = "kinds";
  d.grid = &g;
  d.rank.assign(g.num_fragments(), 0);
  d.comm_id = output::comm_ids_in_fragment_order(d.rank, 1);
  d.side_kind.resize(g.num_fragments());
  for (int f = 0; f < g.num_fragments(); ++f)
    for (int s = 0; s < 4; ++s)
      d.side_kind[f][s] = f == 0 ? BoundaryKind::Radiation : g.fragments[f].sides[s].kind;
  test::TempDir tmp;
  const auto written = output::write_exastencils(tmp.path(), d);
  ASSERT_NO_THROW(check_folder(tmp.path(), d, written));
  // Hand-checked codes: fragment 0's boundary sides are radiation (−1102); the others keep the grid's kinds, which
  // came from the quad mesh (open sea at y = 0: −1100, river at the east: −1101, land: −100).
  const ReadBlock b = read_block(tmp.path() / "b0_5.block");
  std::multiset<int> codes;
  for (const auto& f : b.frags)
    for (const auto& l : f.lines)
      if (l.block == -1) {
        if (f.id == 0)
          EXPECT_EQ(l.last, -1102);
        else
          codes.insert(l.last);
      }
  // 3×2 unit blocks: 10 boundary sides, of which fragment 0 (the SW corner block) has 2.
  EXPECT_EQ(codes.size(), 8u);
  EXPECT_EQ(codes.count(-1100), 2u); // y = 0 sides of blocks (1,0) and (2,0)
  EXPECT_EQ(codes.count(-1101), 2u); // x = 3 sides of blocks (2,0) and (2,1)
  EXPECT_EQ(codes.count(-100), 4u);  // the west side of (0,1) and the three north sides
}

TEST(ExaStencilsFormat, PrecisionNegativeZeroAndRoundingWarning) {
  // A 2 cm square: at 5 decimals its fine triangles (n = 9: 2.5 mm cells) survive; a 20 µm one does not.
  const auto square = [](double side, Vec2 origin) {
    return lattice_quads(1, 1, 0, [=](int x, int y) { return Vec2{origin.x + side * x, origin.y + side * y}; });
  };
  // The text of the node at grid position p (the fragment's rotation decides where it is in the file).
  const auto text_at = [](const BlockGrid& g, const ReadBlock& b, Vec2 p) {
    for (int v = 0; v < g.n * g.n; ++v)
      if (g.xy[g.node(0, v / g.n, v % g.n)] == p) return b.frags[0].x[v] + " " + b.frags[0].y[v];
    return std::string("not found");
  };
  {
    const BlockGrid g = refine_blocks(square(0.02, {-1e-7, -4e-6}), {.n = 9});
    output::ExaStencilsData d{.name = "cm", .grid = &g, .rank = {0}, .comm_id = {0}};
    test::TempDir tmp;
    Diagnostics diag;
    const auto written = output::write_exastencils(tmp.path(), d, &diag);
    EXPECT_TRUE(diag.warnings.empty());
    const ReadBlock b = read_block(tmp.path() / "b0_9.block");
    // −1e−7 and −4e−6 round to zero: written without a sign.
    EXPECT_EQ(text_at(g, b, {-1e-7, -4e-6}), "0.00000 0.00000");
    EXPECT_EQ(text_at(g, b, {-1e-7 + 0.02, -4e-6 + 0.02}), "0.02000 0.02000");
    ASSERT_NO_THROW(check_folder(tmp.path(), d, written));
  }
  {
    const BlockGrid g = refine_blocks(square(2e-5, {3.0, 4.0}), {.n = 9});
    output::ExaStencilsData d{.name = "tiny", .grid = &g, .rank = {0}, .comm_id = {0}};
    test::TempDir tmp;
    Diagnostics diag;
    output::write_exastencils(tmp.path(), d, &diag);
    ASSERT_EQ(diag.warnings.size(), 1u);
    EXPECT_NE(diag.warnings[0].find("rounded to 5 decimals"), std::string::npos) << diag.warnings[0];
    d.precision = 10;
    Diagnostics fine;
    const auto written = output::write_exastencils(tmp.path(), d, &fine);
    EXPECT_TRUE(fine.warnings.empty());
    const ReadBlock b = read_block(tmp.path() / "b0_9.block");
    EXPECT_EQ(text_at(g, b, {3.0, 4.0}), "3.0000000000 4.0000000000");
    for (const auto& x : b.frags[0].x)
      EXPECT_EQ(x.size() - x.find('.'), 11u) << x; // 10 decimals
    ASSERT_NO_THROW(check_folder(tmp.path(), d, written));
  }
  // Numbers beyond the writer's integer fast path (|v|·10^p ≥ 2^40), negative ones, and exact binary ties at 2
  // decimals (0.125, 0.375, …): the text still equals printf's correctly rounded form (check_folder compares it).
  for (const auto& [side, origin, decimals] :
       {std::tuple{3000.0, Vec2{-1.5e7, 2.2e7}, 5}, std::tuple{0.125, Vec2{0.375, -0.625}, 2},
        std::tuple{1.0, Vec2{-123.456789, -0.5}, 17}}) {
    SCOPED_TRACE(decimals);
    const BlockGrid g = refine_blocks(square(side, origin), {.n = 9});
    output::ExaStencilsData d{.name = "big", .grid = &g, .rank = {0}, .comm_id = {0}, .precision = decimals};
    test::TempDir tmp;
    const auto written = output::write_exastencils(tmp.path(), d);
    ASSERT_NO_THROW(check_folder(tmp.path(), d, written));
  }
}

/// One way to spoil valid writer input; the writer must refuse it (std::invalid_argument, or OptionError for an option)
/// before writing anything. `spoil` gets the input and a copy of its grid to point it at when the grid is spoiled.
struct SpoiledData {
  const char* name;
  bool option_error;
  std::function<void(output::ExaStencilsData& d, BlockGrid& grid)> spoil;
};

void PrintTo(const SpoiledData& c, std::ostream* os) { *os << c.name; }

std::vector<SpoiledData> spoiled_data() {
  using Data = output::ExaStencilsData;
  std::vector<SpoiledData> cases{
      {"NullGrid", false, [](Data& d, BlockGrid&) { d.grid = nullptr; }},
      {"RankSize", false, [](Data& d, BlockGrid&) { d.rank.pop_back(); }},
      {"RankOutOfRange", false, [](Data& d, BlockGrid&) { d.rank[2] = 2; }},
      {"NegativeRank", false, [](Data& d, BlockGrid&) { d.rank[0] = -1; }},
      {"DuplicateCommId", false,
       [](Data& d, BlockGrid&) {
         const int f0 = static_cast<int>(std::find(d.rank.begin(), d.rank.end(), 0) - d.rank.begin());
         const int f1 = static_cast<int>(std::find(d.rank.begin() + f0 + 1, d.rank.end(), 0) - d.rank.begin());
         d.comm_id[f1] = d.comm_id[f0];
       }},
      {"CommIdOutOfRange", false, [](Data& d, BlockGrid& g) { d.comm_id[0] = g.num_fragments(); }},
      {"EmptyRank", false,
       [](Data& d, BlockGrid& g) {
         d.rank.assign(g.num_fragments(), 0);
         d.comm_id = output::comm_ids_in_fragment_order(d.rank, 2);
       }},
      {"MaskSize", false, [](Data& d, BlockGrid& g) { d.mask_code.assign(g.num_triangles() - 1, 0); }},
      {"MaskCode", false,
       [](Data& d, BlockGrid& g) {
         d.mask_code.assign(g.num_triangles(), 0);
         d.mask_code[17] = -42;
       }},
      {"SideKindSize", false, [](Data& d, BlockGrid& g) { d.side_kind.assign(g.num_fragments() - 1, {}); }},
      {"InteriorKindOnABoundarySide", false,
       [](Data& d, BlockGrid& g) {
         d.side_kind.assign(g.num_fragments(), {BoundaryKind::Interior, BoundaryKind::Interior, BoundaryKind::Interior,
                                                BoundaryKind::Interior});
       }},
      {"EmoEfaConstituents", false,
       [](Data& d, BlockGrid&) {
         add_forcing(d, 2);
         d.efa.pop_back();
       }},
      {"EmoSize", false,
       [](Data& d, BlockGrid&) {
         add_forcing(d, 1);
         d.emo[0].pop_back();
       }},
      {"NonFiniteForcing", false,
       [](Data& d, BlockGrid&) {
         add_forcing(d, 1);
         d.efa[0][3] = NAN;
       }},
      {"NonFiniteCoordinate", false,
       [](Data& d, BlockGrid& bad) {
         bad.xy[5].x = INFINITY;
         d.grid = &bad;
       }},
      {"DepthSize", false,
       [](Data& d, BlockGrid& bad) {
         bad.depth.pop_back();
         d.grid = &bad;
       }},
      {"NonMutualNeighbours", false,
       [](Data& d, BlockGrid& bad) {
         d.grid = &bad;
         // Break the mutual neighbour relation of the first shared side.
         for (auto& f : bad.fragments)
           for (auto& s : f.sides)
             if (s.neighbour >= 0) {
               s.neighbour_side = static_cast<Side>((static_cast<int>(s.neighbour_side) + 1) % 4);
               return;
             }
       }},
  };
  const std::pair<const char*, const char*> names[] = {
      {"EmptyName", ""}, {"DotName", "."}, {"DotDotName", ".."}, {"NameWithSlash", "a/b"}, {"NameWithNewline", "a\nb"}};
  for (const auto& [label, name] : names)
    cases.push_back({label, true, [name = std::string(name)](Data& d, BlockGrid&) { d.name = name; }});
  for (const int p : {0, 18})
    cases.push_back({p == 0 ? "PrecisionZero" : "Precision18", true, [p](Data& d, BlockGrid&) { d.precision = p; }});
  cases.push_back({"ZeroRanks", true, [](Data& d, BlockGrid&) { d.ranks = 0; }});
  return cases;
}

class ExaStencilsRefusal : public ::testing::TestWithParam<SpoiledData> {};

TEST_P(ExaStencilsRefusal, BeforeWritingAnything) {
  const BlockGrid g = refine_blocks(three_by_two(), {.n = 5});
  output::ExaStencilsData d;
  d.name = "v";
  d.grid = &g;
  assign_two_ranks(d, g.num_fragments());
  BlockGrid copy = g;
  GetParam().spoil(d, copy);
  test::TempDir tmp;
  const fs::path out = tmp / "out";
  if (GetParam().option_error) {
    EXPECT_THROW(output::write_exastencils(out, d), OptionError);
  } else {
    EXPECT_THROW(output::write_exastencils(out, d), std::invalid_argument);
  }
  EXPECT_EQ(count_files(out), 0);
}

INSTANTIATE_TEST_SUITE_P(Validation, ExaStencilsRefusal, ::testing::ValuesIn(spoiled_data()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ExaStencilsValidation, CommIdsInFragmentOrder) {
  EXPECT_THROW(output::comm_ids_in_fragment_order({0, 3}, 2), std::invalid_argument);
  EXPECT_EQ(output::comm_ids_in_fragment_order({1, 0, 1, 1, 0}, 2), (std::vector<int>{0, 0, 1, 2, 1}));
}

TEST(ExaStencilsValidation, IncompatibleNeedsTheFlag) {
  const BlockGrid g = refine_blocks(three_by_two(), {.n = 4}); // n − 1 = 3: not a power of two
  output::ExaStencilsData d;
  d.name = "n4";
  d.grid = &g;
  d.rank.assign(g.num_fragments(), 0);
  d.comm_id = output::comm_ids_in_fragment_order(d.rank, 1);
  test::TempDir tmp;
  EXPECT_THROW(output::write_exastencils(tmp.path(), d), OptionError);
  EXPECT_EQ(count_files(tmp.path()), 0);
  d.allow_incompatible_n = true;
  Diagnostics diag;
  const auto written = output::write_exastencils(tmp.path(), d, &diag);
  EXPECT_EQ(diag.warnings.size(), 1u);
  ASSERT_NO_THROW(check_folder(tmp.path(), d, written));
}
