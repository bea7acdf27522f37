#pragma once
// A reader of the ExaStencils / GHODDESS files for the writer's tests, and the checks of a written folder against the
// writer's input. The reader follows docs/exastencils-format.md alone (not the writer).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "bsgen/output/exastencils.hpp"
#include "test_support.hpp"

namespace bsgen::test::exa {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------------------------
// A reader of the ExaStencils / GHODDESS files written from docs/exastencils-format.md alone (not from the writer):
// `#` starts a comment, lines are whitespace-separated tokens, node tables are n lines of n values per fragment
// followed by a blank line. Any deviation throws std::runtime_error with the file and line.

[[noreturn]] inline void fail(const fs::path& file, std::size_t line, const std::string& msg) {
  throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + msg);
}

inline std::vector<std::string> tokens(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> t;
  for (std::string s; is >> s;)
    t.push_back(s);
  return t;
}

inline int to_int(const fs::path& file, std::size_t line, const std::string& s) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end) fail(file, line, "not an integer: '" + s + "'");
  return static_cast<int>(v);
}

inline double to_double(const fs::path& file, std::size_t line, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end) fail(file, line, "not a number: '" + s + "'");
  return v;
}

inline std::vector<std::string> read_lines(const fs::path& file) {
  if (!fs::exists(file)) fail(file, 0, "missing");
  return test::split_lines(test::read_text_file(file));
}

/// The significant lines of a .bsg/.block file: comments removed, blank lines skipped (what ExaStencils' reader does),
/// each with its 1-based line number.
inline std::vector<std::pair<std::size_t, std::vector<std::string>>> significant(const fs::path& file) {
  std::vector<std::pair<std::size_t, std::vector<std::string>>> out;
  const auto lines = read_lines(file);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    std::string l = lines[k].substr(0, lines[k].find('#'));
    auto t = tokens(l);
    if (!t.empty()) out.push_back({k + 1, std::move(t)});
  }
  return out;
}

inline int key_value(const fs::path& file, const std::pair<std::size_t, std::vector<std::string>>& line,
                     const std::string& key) {
  if (line.second.size() != 2 || line.second[0] != key) fail(file, line.first, "expected '" + key + " <int>'");
  return to_int(file, line.first, line.second[1]);
}

/// The name a .bsg/.block file gives on its first line, "# <name>".
inline std::string name_line(const fs::path& file) {
  const auto lines = read_lines(file);
  if (lines.empty() || lines[0].rfind("# ", 0) != 0) fail(file, 1, "expected '# <name>'");
  return lines[0].substr(2);
}

struct Bsg {
  std::string name;
  int blocks = 0, fragments = 0, n = 0;
};

inline Bsg read_bsg(const fs::path& file) {
  Bsg b;
  b.name = name_line(file);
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

inline ReadBlock read_block(const fs::path& file) {
  ReadBlock b;
  b.name = name_line(file);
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
inline std::vector<std::vector<std::string>> read_table(const fs::path& file, int frags, int rows) {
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
inline std::vector<int> side_indices(char s, int n) {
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
inline std::string fixed_text(double v, int decimals) {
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

/// The .bsg file: the name, the ranks as blocks, the fragment count and n.
inline void check_bsg(const fs::path& dir, const output::ExaStencilsData& d) {
  const Bsg bsg = read_bsg(dir / (d.name + ".bsg"));
  EXPECT_EQ(bsg.name, d.name);
  EXPECT_EQ(bsg.blocks, d.ranks);
  EXPECT_EQ(bsg.fragments, d.grid->num_fragments());
  EXPECT_EQ(bsg.n, d.grid->n);
}

/// The fragments of the .block files: each exactly once, on its rank, at its comm id. Returns (block, comm) → fragment.
inline std::map<std::pair<int, int>, const ReadFragment*> check_placement(const output::ExaStencilsData& d,
                                                                          const std::vector<ReadBlock>& blocks) {
  const int n = d.grid->n, nf = d.grid->num_fragments();
  std::vector<int> seen(nf, 0);
  std::map<std::pair<int, int>, const ReadFragment*> at;
  for (int r = 0; r < d.ranks; ++r) {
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
  return at;
}

/// Fragment A's node coordinates equal the grid's to the written precision, as exactly that text.
inline void check_coordinates(const ReadFragment& A, const output::ExaStencilsData& d) {
  const BlockGrid& g = *d.grid;
  const int n = g.n, a = A.id;
  const double tol = 0.5 * std::pow(10.0, -d.precision) * (1 + 1e-9) + 1e-9;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 p = g.xy[g.node(a, i, j)];
      EXPECT_NEAR(std::strtod(A.x[i * n + j].c_str(), nullptr), p.x, tol);
      EXPECT_NEAR(std::strtod(A.y[i * n + j].c_str(), nullptr), p.y, tol);
      // The exact text: fixed with `precision` decimals, correctly rounded, no sign on a zero.
      EXPECT_EQ(A.x[i * n + j], fixed_text(p.x, d.precision));
      EXPECT_EQ(A.y[i * n + j], fixed_text(p.y, d.precision));
    }
}

/// One neighbour line `l` of fragment A (on rank r at comm id c): a boundary side with its code, or a shared side whose
/// neighbour names A back and shares A's nodes; counted into `sum`.
inline void check_neighbour_line(const NbLine& l, const ReadFragment& A, int r, std::size_t c,
                                 const std::map<std::pair<int, int>, const ReadFragment*>& at,
                                 const output::ExaStencilsData& d, Summary& sum) {
  const BlockGrid& g = *d.grid;
  const int n = g.n, a = A.id;
  const int s = static_cast<int>(std::string("SENW").find(l.side));
  const FragmentSide& gs = g.fragments[a].sides[s];
  if (l.block == -1) {
    ++sum.boundary_lines;
    EXPECT_EQ(l.comm, -1);
    EXPECT_EQ(l.nb_side, 'X');
    EXPECT_EQ(gs.neighbour, -1) << "fragment " << a << " side " << l.side;
    const BoundaryKind kind = d.side_kind.empty() ? gs.kind : d.side_kind[a][s];
    EXPECT_EQ(l.last, exastencils_code(kind)) << "fragment " << a << " side " << l.side;
    EXPECT_NE(l.last, 0);
    return;
  }
  ++sum.shared_lines;
  sum.cross_rank_lines += l.block != r;
  sum.side_pairs.insert(std::string({l.side, l.nb_side}));
  EXPECT_EQ(gs.neighbour, l.last);
  const auto it = at.find({l.block, l.comm});
  if (it == at.end()) {
    ADD_FAILURE() << "fragment " << a << " side " << l.side << " names a missing (block, comm)";
    return;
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

/// Rank r's bath, mask and forcing tables against the grid's depths, the masks and the forcing given.
inline void check_tables(const fs::path& dir, const output::ExaStencilsData& d, int r, const ReadBlock& block) {
  const BlockGrid& g = *d.grid;
  const int n = g.n;
  const std::string suffix = "_" + std::to_string(n) + ".txt";
  const std::size_t U = static_cast<std::size_t>(g.triangles_per_fragment());
  const std::string rb = "b" + std::to_string(r) + suffix;
  const auto& frags = block.frags;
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

/// Checks the folder `dir` the writer filled from `d` (listing `written`) file by file; reader errors throw.
inline Summary check_folder(const fs::path& dir, const output::ExaStencilsData& d,
                            const std::vector<std::string>& written) {
  const int n = d.grid->n, P = d.ranks;
  Summary sum;
  check_bsg(dir, d);
  std::vector<ReadBlock> blocks;
  for (int r = 0; r < P; ++r)
    blocks.push_back(read_block(dir / ("b" + std::to_string(r) + "_" + std::to_string(n) + ".block")));
  const auto at = check_placement(d, blocks);
  for (int r = 0; r < P; ++r)
    for (std::size_t c = 0; c < blocks[r].frags.size(); ++c) {
      const ReadFragment& A = blocks[r].frags[c];
      // Neighbour lines in the order W, E, S, N.
      EXPECT_EQ(std::string({A.lines[0].side, A.lines[1].side, A.lines[2].side, A.lines[3].side}), "WESN");
      check_coordinates(A, d);
      for (const NbLine& l : A.lines)
        check_neighbour_line(l, A, r, c, at, d, sum);
    }
  for (int r = 0; r < P; ++r)
    check_tables(dir, d, r, blocks[r]);

  // The returned list is exactly the folder's content; no temporary file is left.
  std::set<std::string> listed(written.begin(), written.end()), present;
  for (const auto& e : fs::directory_iterator(dir))
    present.insert(e.path().string());
  EXPECT_EQ(listed, present);
  EXPECT_EQ(written.size(), 1 + static_cast<std::size_t>(P) * (4 + 2 * d.emo.size()));
  EXPECT_EQ(written.back(), (dir / (d.name + ".bsg")).string());
  return sum;
}

} // namespace bsgen::test::exa
