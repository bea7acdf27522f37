#include "bsgen/output/exastencils.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
#include "test_support.hpp"

using namespace bsgen;
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------------------------
// A reader of the ExaStencils / GHODDESS files written from docs/exastencils-format.md alone (not from the writer):
// `#` starts a comment, lines are whitespace-separated tokens, node tables are n lines of n values per fragment
// followed by a blank line. Any deviation throws std::runtime_error with the file and line.

[[noreturn]] void fail(const fs::path& file, std::size_t line, const std::string& msg) {
  throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + msg);
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> t;
  for (std::string s; is >> s;)
    t.push_back(s);
  return t;
}

int to_int(const fs::path& file, std::size_t line, const std::string& s) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end) fail(file, line, "not an integer: '" + s + "'");
  return static_cast<int>(v);
}

double to_double(const fs::path& file, std::size_t line, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end) fail(file, line, "not a number: '" + s + "'");
  return v;
}

std::vector<std::string> read_lines(const fs::path& file) {
  if (!fs::exists(file)) fail(file, 0, "missing");
  return test::split_lines(test::read_text_file(file));
}

/// The significant lines of a .bsg/.block file: comments removed, blank lines skipped (what ExaStencils' reader does),
/// each with its 1-based line number.
std::vector<std::pair<std::size_t, std::vector<std::string>>> significant(const fs::path& file) {
  std::vector<std::pair<std::size_t, std::vector<std::string>>> out;
  const auto lines = read_lines(file);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    std::string l = lines[k].substr(0, lines[k].find('#'));
    auto t = tokens(l);
    if (!t.empty()) out.push_back({k + 1, std::move(t)});
  }
  return out;
}

int key_value(const fs::path& file, const std::pair<std::size_t, std::vector<std::string>>& line,
              const std::string& key) {
  if (line.second.size() != 2 || line.second[0] != key) fail(file, line.first, "expected '" + key + " <int>'");
  return to_int(file, line.first, line.second[1]);
}

struct Bsg {
  std::string name;
  int blocks = 0, fragments = 0, n = 0;
};

Bsg read_bsg(const fs::path& file) {
  Bsg b;
  const auto lines = read_lines(file);
  if (lines.empty() || lines[0].rfind("# ", 0) != 0) fail(file, 1, "expected '# <name>'");
  b.name = lines[0].substr(2);
  const auto sig = significant(file);
  if (sig.size() != 3) fail(file, 0, "expected 3 key lines");
  b.blocks = key_value(file, sig[0], "n_blocks");
  b.fragments = key_value(file, sig[1], "n_fragments");
  b.n = key_value(file, sig[2], "n_grid_nodes");
  return b;
}

struct NbLine {
  char side = '?';
  int block = 0, comm = 0;
  char nb_side = '?';
  int last = 0; ///< neighbour fragment id, or the boundary code
};

struct ReadFragment {
  int id = -1;
  std::array<NbLine, 4> lines;   ///< in file order
  std::vector<std::string> x, y; ///< n·n, as text (row-major, S→N outer, W→E inner)
  const NbLine& line(char side) const {
    for (const auto& l : lines)
      if (l.side == side) return l;
    throw std::runtime_error(std::string("no line for side ") + side);
  }
};

struct ReadBlock {
  std::string name;
  int block_id = -1, n = 0;
  std::vector<ReadFragment> frags; ///< in comm id order
};

ReadBlock read_block(const fs::path& file) {
  ReadBlock b;
  const auto raw = read_lines(file);
  if (raw.empty() || raw[0].rfind("# ", 0) != 0) fail(file, 1, "expected '# <name>'");
  b.name = raw[0].substr(2);
  const auto sig = significant(file);
  if (sig.size() < 3) fail(file, 0, "truncated header");
  b.block_id = key_value(file, sig[0], "block_id");
  const int m = key_value(file, sig[1], "n_fragments_local");
  b.n = key_value(file, sig[2], "n_grid_nodes");
  const std::size_t nn = static_cast<std::size_t>(b.n) * b.n;
  if (sig.size() != 3 + m * 5 + m * nn) fail(file, 0, "wrong number of lines for " + std::to_string(m) + " fragments");
  std::size_t k = 3;
  b.frags.resize(m);
  for (auto& f : b.frags) {
    f.id = key_value(file, sig[k++], "fragment_id");
    for (auto& l : f.lines) {
      const auto& [ln, t] = sig[k++];
      if (t.size() != 5 || t[0].size() != 1 || t[3].size() != 1) fail(file, ln, "bad neighbour line");
      l.side = t[0][0];
      l.block = to_int(file, ln, t[1]);
      l.comm = to_int(file, ln, t[2]);
      l.nb_side = t[3][0];
      l.last = to_int(file, ln, t[4]);
    }
  }
  for (auto& f : b.frags)
    for (std::size_t v = 0; v < nn; ++v) {
      const auto& [ln, t] = sig[k++];
      if (t.size() != 2) fail(file, ln, "expected 'x y'");
      to_double(file, ln, t[0]);
      to_double(file, ln, t[1]);
      f.x.push_back(t[0]);
      f.y.push_back(t[1]);
    }
  return b;
}

/// A per-fragment table file: `frags` × (`rows` lines of `rows` values, then a blank line), nothing else.
std::vector<std::vector<std::string>> read_table(const fs::path& file, int frags, int rows) {
  const auto lines = read_lines(file);
  if (lines.size() != static_cast<std::size_t>(frags) * (rows + 1))
    fail(file, 0, "expected " + std::to_string(frags * (rows + 1)) + " lines, got " + std::to_string(lines.size()));
  std::vector<std::vector<std::string>> out(frags);
  std::size_t k = 0;
  for (int f = 0; f < frags; ++f) {
    for (int i = 0; i < rows; ++i, ++k) {
      const auto t = tokens(lines[k]);
      if (t.size() != static_cast<std::size_t>(rows)) fail(file, k + 1, "expected " + std::to_string(rows) + " values");
      out[f].insert(out[f].end(), t.begin(), t.end());
    }
    if (!tokens(lines[k]).empty()) fail(file, k + 1, "expected a blank line after each fragment");
    ++k;
  }
  return out;
}

/// Row-major indices of side `s`'s n nodes in its counter-clockwise direction: S SW→SE, E SE→NE, N NE→NW, W NW→SW.
std::vector<int> side_indices(char s, int n) {
  std::vector<int> idx;
  for (int t = 0; t < n; ++t) {
    int i = 0, j = 0;
    switch (s) {
    case 'S': i = 0, j = t; break;
    case 'E': i = t, j = n - 1; break;
    case 'N': i = n - 1, j = n - 1 - t; break;
    case 'W': i = n - 1 - t, j = 0; break;
    default: throw std::runtime_error(std::string("bad side ") + s);
    }
    idx.push_back(i * n + j);
  }
  return idx;
}

// ---------------------------------------------------------------------------------------------------------------
// The checks of a written folder against what was given to the writer.

/// printf's correctly rounded fixed notation, with "-0.000…" written as "0.000…" (the format's 5 decimals).
std::string fixed_text(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s[0] == '-' && s.find_first_not_of("0.", 1) == std::string::npos) s.erase(0, 1);
  return s;
}

struct Summary {
  int boundary_lines = 0;
  int shared_lines = 0;
  int cross_rank_lines = 0;
  std::set<std::string> side_pairs; ///< e.g. "EW", "NS", "ES" (this side, neighbour's side)
};

Summary check_folder(const fs::path& dir, const output::ExaStencilsData& d, const std::vector<std::string>& written) {
  const BlockGrid& g = *d.grid;
  const int n = g.n, nf = g.num_fragments(), P = d.ranks;
  const double tol = 0.5 * std::pow(10.0, -d.precision) * (1 + 1e-9) + 1e-9;
  Summary sum;

  const Bsg bsg = read_bsg(dir / (d.name + ".bsg"));
  EXPECT_EQ(bsg.name, d.name);
  EXPECT_EQ(bsg.blocks, P);
  EXPECT_EQ(bsg.fragments, nf);
  EXPECT_EQ(bsg.n, n);

  std::vector<ReadBlock> blocks;
  for (int r = 0; r < P; ++r)
    blocks.push_back(read_block(dir / ("b" + std::to_string(r) + "_" + std::to_string(n) + ".block")));

  // Fragments: each exactly once, on its rank, at its comm id.
  std::vector<int> seen(nf, 0);
  std::map<std::pair<int, int>, const ReadFragment*> at; // (block, comm) → fragment
  for (int r = 0; r < P; ++r) {
    const ReadBlock& b = blocks[r];
    EXPECT_EQ(b.name, d.name);
    EXPECT_EQ(b.block_id, r);
    EXPECT_EQ(b.n, n);
    EXPECT_EQ(static_cast<int>(b.frags.size()), std::count(d.rank.begin(), d.rank.end(), r));
    for (std::size_t c = 0; c < b.frags.size(); ++c) {
      const int id = b.frags[c].id;
      EXPECT_TRUE(id >= 0 && id < nf) << id;
      if (id < 0 || id >= nf) continue;
      ++seen[id];
      EXPECT_EQ(d.rank[id], r);
      EXPECT_EQ(d.comm_id[id], static_cast<int>(c));
      at[{r, static_cast<int>(c)}] = &b.frags[c];
    }
  }
  for (int f = 0; f < nf; ++f)
    EXPECT_EQ(seen[f], 1) << "fragment " << f;

  const std::string letters = "SENW";
  for (int r = 0; r < P; ++r)
    for (std::size_t c = 0; c < blocks[r].frags.size(); ++c) {
      const ReadFragment& A = blocks[r].frags[c];
      const int a = A.id;
      // Neighbour lines in the order W, E, S, N.
      EXPECT_EQ(std::string({A.lines[0].side, A.lines[1].side, A.lines[2].side, A.lines[3].side}), "WESN");
      // Coordinates equal the grid's to the written precision.
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const Vec2 p = g.xy[g.node(a, i, j)];
          EXPECT_NEAR(std::strtod(A.x[i * n + j].c_str(), nullptr), p.x, tol);
          EXPECT_NEAR(std::strtod(A.y[i * n + j].c_str(), nullptr), p.y, tol);
          // The exact text: fixed with `precision` decimals, correctly rounded, no sign on a zero.
          EXPECT_EQ(A.x[i * n + j], fixed_text(p.x, d.precision));
          EXPECT_EQ(A.y[i * n + j], fixed_text(p.y, d.precision));
        }
      for (const NbLine& l : A.lines) {
        const int s = static_cast<int>(letters.find(l.side));
        const FragmentSide& gs = g.fragments[a].sides[s];
        if (l.block == -1) {
          ++sum.boundary_lines;
          EXPECT_EQ(l.comm, -1);
          EXPECT_EQ(l.nb_side, 'X');
          EXPECT_EQ(gs.neighbour, -1) << "fragment " << a << " side " << l.side;
          const BoundaryKind kind = d.side_kind.empty() ? gs.kind : d.side_kind[a][s];
          EXPECT_EQ(l.last, exastencils_code(kind)) << "fragment " << a << " side " << l.side;
          EXPECT_NE(l.last, 0);
          continue;
        }
        ++sum.shared_lines;
        sum.cross_rank_lines += l.block != r;
        sum.side_pairs.insert(std::string({l.side, l.nb_side}));
        EXPECT_EQ(gs.neighbour, l.last);
        const auto it = at.find({l.block, l.comm});
        if (it == at.end()) {
          ADD_FAILURE() << "fragment " << a << " side " << l.side << " names a missing (block, comm)";
          continue;
        }
        const ReadFragment& B = *it->second;
        EXPECT_EQ(B.id, l.last) << "neighbour block/comm and fragment id disagree";
        // Symmetry: B's line for the touching side names A and A's side.
        const NbLine& back = B.line(l.nb_side);
        EXPECT_EQ(back.block, r);
        EXPECT_EQ(back.comm, static_cast<int>(c));
        EXPECT_EQ(back.nb_side, l.side);
        EXPECT_EQ(back.last, a);
        // Shared nodes: the same text, traversed in opposite directions.
        const auto ia = side_indices(l.side, n);
        auto ib = side_indices(l.nb_side, n);
        std::reverse(ib.begin(), ib.end());
        for (int t = 0; t < n; ++t) {
          EXPECT_EQ(A.x[ia[t]], B.x[ib[t]]) << "fragments " << a << "/" << B.id << " node " << t;
          EXPECT_EQ(A.y[ia[t]], B.y[ib[t]]) << "fragments " << a << "/" << B.id << " node " << t;
        }
      }
    }

  // Bath, masks, forcing.
  const std::string suffix = "_" + std::to_string(n) + ".txt";
  const std::size_t U = static_cast<std::size_t>(g.triangles_per_fragment());
  for (int r = 0; r < P; ++r) {
    const std::string rb = "b" + std::to_string(r) + suffix;
    const auto& frags = blocks[r].frags;
    const int m = static_cast<int>(frags.size());
    const auto bath = read_table(dir / ("bath_" + rb), m, n);
    const auto lower = read_table(dir / ("maskLower_" + rb), m, n - 1);
    const auto upper = read_table(dir / ("maskUpper_" + rb), m, n - 1);
    for (int c = 0; c < m; ++c) {
      const int f = frags[c].id;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          EXPECT_EQ(bath[c][i * n + j], fixed_text(g.depth[g.node(f, i, j)], d.precision));
      for (int i = 0; i < n - 1; ++i)
        for (int j = 0; j < n - 1; ++j) {
          const std::size_t t = f * U + 2 * static_cast<std::size_t>(i * (n - 1) + j);
          // The lower triangle of cell (i, j) is (SW, SE, NW) — BlockGrid's triangle t, the upper one t + 1.
          EXPECT_EQ(g.triangle(t), (std::array<int, 3>{g.node(f, i, j), g.node(f, i, j + 1), g.node(f, i + 1, j)}));
          const int lo = d.mask_code.empty() ? 0 : d.mask_code[t];
          const int up = d.mask_code.empty() ? 0 : d.mask_code[t + 1];
          EXPECT_EQ(std::atoi(lower[c][i * (n - 1) + j].c_str()), lo) << "fragment " << f << " cell " << i << "," << j;
          EXPECT_EQ(std::atoi(upper[c][i * (n - 1) + j].c_str()), up) << "fragment " << f << " cell " << i << "," << j;
        }
    }
    for (std::size_t k = 0; k < d.emo.size(); ++k) {
      const std::string kb = std::to_string(k) + "_" + rb;
      const auto emo = read_table(dir / ("emo_" + kb), m, n);
      const auto efa = read_table(dir / ("efa_" + kb), m, n);
      for (int c = 0; c < m; ++c)
        for (int v = 0; v < n * n; ++v) {
          const int node = g.node(frags[c].id, v / n, v % n);
          EXPECT_EQ(std::strtod(emo[c][v].c_str(), nullptr), d.emo[k][node]);
          EXPECT_EQ(std::strtod(efa[c][v].c_str(), nullptr), d.efa[k][node]);
        }
    }
    EXPECT_FALSE(fs::exists(dir / ("emo_" + std::to_string(d.emo.size()) + "_" + rb)));
  }

  // The returned list is exactly the folder's content; no temporary file is left.
  std::set<std::string> listed(written.begin(), written.end()), present;
  for (const auto& e : fs::directory_iterator(dir))
    present.insert(e.path().string());
  EXPECT_EQ(listed, present);
  EXPECT_EQ(written.size(), 1 + static_cast<std::size_t>(P) * (4 + 2 * d.emo.size()));
  EXPECT_EQ(written.back(), (dir / (d.name + ".bsg")).string());
  return sum;
}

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

TEST(ExaStencilsValidation, RejectsInconsistentDataBeforeWritingAnything) {
  const BlockGrid g = refine_blocks(three_by_two(), {.n = 5});
  const int nf = g.num_fragments();
  output::ExaStencilsData good;
  good.name = "v";
  good.grid = &g;
  assign_two_ranks(good, nf);
  test::TempDir tmp;
  const fs::path out = tmp / "out";
  auto expect_invalid = [&](const output::ExaStencilsData& d, const char* what) {
    EXPECT_THROW(output::write_exastencils(out, d), std::invalid_argument) << what;
    EXPECT_EQ(count_files(out), 0) << what;
  };
  auto expect_option = [&](const output::ExaStencilsData& d, const char* what) {
    EXPECT_THROW(output::write_exastencils(out, d), OptionError) << what;
    EXPECT_EQ(count_files(out), 0) << what;
  };
  {
    auto d = good;
    d.grid = nullptr;
    expect_invalid(d, "null grid");
  }
  {
    auto d = good;
    d.rank.pop_back();
    expect_invalid(d, "rank size");
  }
  {
    auto d = good;
    d.rank[2] = 2;
    expect_invalid(d, "rank out of range");
  }
  {
    auto d = good;
    d.rank[0] = -1;
    expect_invalid(d, "negative rank");
  }
  {
    auto d = good;
    const int f0 = static_cast<int>(std::find(d.rank.begin(), d.rank.end(), 0) - d.rank.begin());
    const int f1 = static_cast<int>(std::find(d.rank.begin() + f0 + 1, d.rank.end(), 0) - d.rank.begin());
    d.comm_id[f1] = d.comm_id[f0];
    expect_invalid(d, "duplicate comm id");
  }
  {
    auto d = good;
    d.comm_id[0] = nf;
    expect_invalid(d, "comm id out of range");
  }
  {
    auto d = good;
    d.rank.assign(nf, 0);
    d.comm_id = output::comm_ids_in_fragment_order(d.rank, 2);
    expect_invalid(d, "empty rank");
  }
  {
    auto d = good;
    d.mask_code.assign(g.num_triangles() - 1, 0);
    expect_invalid(d, "mask size");
  }
  {
    auto d = good;
    d.mask_code.assign(g.num_triangles(), 0);
    d.mask_code[17] = -42;
    expect_invalid(d, "mask code");
  }
  {
    auto d = good;
    d.side_kind.assign(nf - 1, {});
    expect_invalid(d, "side_kind size");
  }
  {
    auto d = good;
    d.side_kind.assign(
        nf, {BoundaryKind::Interior, BoundaryKind::Interior, BoundaryKind::Interior, BoundaryKind::Interior});
    expect_invalid(d, "interior kind on a boundary side");
  }
  {
    auto d = good;
    add_forcing(d, 2);
    d.efa.pop_back();
    expect_invalid(d, "emo/efa constituents");
  }
  {
    auto d = good;
    add_forcing(d, 1);
    d.emo[0].pop_back();
    expect_invalid(d, "emo size");
  }
  {
    auto d = good;
    add_forcing(d, 1);
    d.efa[0][3] = NAN;
    expect_invalid(d, "non-finite forcing");
  }
  {
    BlockGrid bad = g;
    bad.xy[5].x = INFINITY;
    auto d = good;
    d.grid = &bad;
    expect_invalid(d, "non-finite coordinate");
  }
  {
    BlockGrid bad = g;
    bad.depth.pop_back();
    auto d = good;
    d.grid = &bad;
    expect_invalid(d, "depth size");
  }
  {
    BlockGrid bad = g;
    // Break the mutual neighbour relation of the first shared side.
    for (auto& f : bad.fragments)
      for (auto& s : f.sides)
        if (s.neighbour >= 0) {
          s.neighbour_side = static_cast<Side>((static_cast<int>(s.neighbour_side) + 1) % 4);
          goto broken;
        }
  broken:
    auto d = good;
    d.grid = &bad;
    expect_invalid(d, "non-mutual neighbours");
  }
  for (const char* name : {"", ".", "..", "a/b", "a\nb"}) {
    auto d = good;
    d.name = name;
    expect_option(d, "name");
  }
  for (int p : {0, 18}) {
    auto d = good;
    d.precision = p;
    expect_option(d, "precision");
  }
  {
    auto d = good;
    d.ranks = 0;
    expect_option(d, "ranks");
  }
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

TEST(ExaStencilsFormat, BahamasP4N33) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  Diagnostics load_diag;
  const io::LoadedMesh lm = io::load_mesh(path.string(), {}, load_diag);
  Options opt;
  opt.blocks = 84;
  const BlockStructure bs = build_block_structure(lm.metric, opt);
  ASSERT_EQ(bs.quads.quads.size(), 84u);
  const BlockGrid g = refine_blocks(bs.quads, {.n = 33});
  ASSERT_EQ(check_block_grid(g), "");

  output::ExaStencilsData d;
  d.name = "bahamas";
  d.grid = &g;
  d.ranks = 4;
  for (int f = 0; f < g.num_fragments(); ++f)
    d.rank.push_back(f / 21); // the authors' index order
  d.comm_id = output::comm_ids_in_fragment_order(d.rank, 4);
  test::TempDir tmp;
  Diagnostics diag;
  const auto t0 = std::chrono::steady_clock::now();
  const auto written = output::write_exastencils(tmp.path(), d, &diag);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(diag.warnings.empty());
  Summary s;
  ASSERT_NO_THROW(s = check_folder(tmp.path(), d, written));
  for (int r = 0; r < 4; ++r)
    EXPECT_EQ(read_block(tmp.path() / ("b" + std::to_string(r) + "_33.block")).frags.size(), 21u);
  EXPECT_EQ(s.boundary_lines + s.shared_lines, 4 * 84);
  EXPECT_GT(s.boundary_lines, 0);
  std::uintmax_t bytes = 0;
  for (const auto& p : written)
    bytes += fs::file_size(p);
  std::cout << "bahamas N_B=84 n=33 P=4: " << g.num_nodes() << " nodes, " << written.size() << " files, " << bytes
            << " bytes written in " << seconds << " s; " << s.boundary_lines << " boundary sides, "
            << s.cross_rank_lines / 2 << " sides shared across ranks (index order)\n";
}

// ---------------------------------------------------------------------------------------------------------------
// End to end (issue 5's acceptance cases): `generate` writes every file; the ExaStencils folder re-read by the
// format-description reader above matches the grid, with exactly N_B/P fragments per rank and masks that agree with
// the grid's own active flags.

struct EndToEndCase {
  const char* mesh;
  int blocks, n, ranks;
};

void PrintTo(const EndToEndCase& c, std::ostream* os) {
  *os << c.mesh << " " << c.blocks << " blocks, n = " << c.n << ", " << c.ranks << " ranks";
}

class ExaStencilsEndToEndSlow : public ::testing::TestWithParam<EndToEndCase> {};

TEST_P(ExaStencilsEndToEndSlow, GenerateWritesConsistentFiles) {
  const EndToEndCase c = GetParam();
  BSGEN_REQUIRE_MESH(path, c.mesh);
  Diagnostics load_diag;
  const io::LoadedMesh lm = io::load_mesh(path.string(), {}, load_diag);
  Options opt;
  opt.blocks = c.blocks;
  opt.refine.n = c.n;
  opt.partition.ranks = c.ranks;
  const GeneratedGrid g =
      generate_grid(lm.metric, opt, nullptr, {lm.fort15 ? &*lm.fort15 : nullptr, lm.fort17 ? &*lm.fort17 : nullptr});
  const GridReport r = measure_grid(g, lm.metric);
  output::OutputContext ctx;
  ctx.name = path.stem().string();
  ctx.input_crs = lm.input.crs;
  ctx.fort15 = lm.fort15 ? &*lm.fort15 : nullptr;
  ctx.input = &lm.metric;
  test::TempDir tmp;
  const auto files = output::write_generated_grid(tmp.path(), g, r, report_json(r, g), ctx);
  for (const char* f : {"grid.vtu", "grid.14", "grid.15", "grid.nc", "overview.png", "quality.png", "report.json"})
    EXPECT_TRUE(fs::is_regular_file(tmp.path() / f)) << f;

  // The folder against the grid: counts, neighbour symmetry, shared-node coordinates, masks, forcing.
  const output::ExaStencilsData d = output::exastencils_data(g, ctx.name);
  std::vector<std::string> written;
  for (const auto& f : files)
    if (f.rfind("exastencils/", 0) == 0) written.push_back((tmp.path() / f).string());
  Summary s;
  ASSERT_NO_THROW(s = check_folder(tmp.path() / "exastencils", d, written));
  EXPECT_EQ(s.boundary_lines + s.shared_lines, 4 * c.blocks);
  for (int rank = 0; rank < c.ranks; ++rank)
    EXPECT_EQ(
        read_block(tmp.path() / "exastencils" / ("b" + std::to_string(rank) + "_" + std::to_string(c.n) + ".block"))
            .frags.size(),
        static_cast<std::size_t>(c.blocks / c.ranks));

  // Masks against the grid itself, not the writer's input: 0 exactly on active triangles, −5000 or a boundary code
  // (1 land, 2 island, 3 open sea … per the format) on masked ones, and a code only next to an active triangle.
  ASSERT_EQ(g.mask_codes.size(), g.adapt.active.size());
  std::size_t active = 0;
  for (std::size_t t = 0; t < g.mask_codes.size(); ++t) {
    active += g.adapt.active[t] ? 1 : 0;
    EXPECT_EQ(g.mask_codes[t] == 0, g.adapt.active[t] != 0) << t;
  }
  EXPECT_EQ(static_cast<long long>(active), r.active_triangles);
  EXPECT_GT(active, 0u);

  // grid.14 re-reads as a valid mesh of exactly the active triangles.
  Diagnostics diag14;
  io::LoadOptions no_forcing;
  no_forcing.auto_forcing = false;
  const io::LoadedMesh back = io::load_mesh((tmp.path() / "grid.14").string(), no_forcing, diag14);
  EXPECT_EQ(back.input.num_triangles(), active);
  std::cout << c.mesh << " N_B=" << c.blocks << " n=" << c.n << " P=" << c.ranks << ": " << files.size() << " files, "
            << active << " active of " << g.mask_codes.size() << ", " << s.cross_rank_lines / 2
            << " sides shared across ranks\n";
}

INSTANTIATE_TEST_SUITE_P(Shared, ExaStencilsEndToEndSlow,
                         ::testing::Values(EndToEndCase{"bahamas.14", 84, 33, 4},
                                           EndToEndCase{"gulf_of_mexico.14", 300, 9, 12}),
                         [](const auto& info) { return std::string(info.param.blocks == 84 ? "Bahamas" : "Gulf"); });
