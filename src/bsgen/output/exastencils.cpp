#include "bsgen/output/exastencils.hpp"

#include <cmath>
#include <cstddef>
#include <iterator>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "bsgen/geometry/predicates.hpp"
#include "bsgen/io/atomic_file.hpp"

namespace bsgen::output {

// The readers and format primitives of io/ (fort.14/15/17, atomic files, boundary codes).
using namespace bsgen::io;

namespace {

constexpr std::array<Side, 4> kLineOrder = {Side::W, Side::E, Side::S, Side::N}; // the order ExaStencils reads

/// An atomic output file fed through an fmt buffer; the buffer is handed to the file every MiB so that memory stays
/// bounded on large grids while formatting avoids iostreams.
class OutFile {
public:
  explicit OutFile(const std::filesystem::path& path) : path_(path.string()), file_(path) {}
  fmt::memory_buffer& buf() { return buf_; }
  auto out() { return std::back_inserter(buf_); }
  void flush_if_full() {
    if (buf_.size() >= (std::size_t{1} << 20)) flush();
  }
  std::string commit() {
    flush();
    file_.commit();
    return path_;
  }

private:
  void flush() {
    file_.write(std::string_view(buf_.data(), buf_.size()));
    buf_.clear();
  }
  std::string path_;
  AtomicFile file_;
  fmt::memory_buffer buf_;
};

/// Fixed-point with `prec` decimals, exactly as fmt's "{:.{prec}f}" (correct rounding of the binary value), except
/// that a value that rounds to zero is written without a sign ("-0.00000" looks like an error to a reader).
/// Fast path: fmt's fixed-precision formatting costs ~400 ns a number, which dominates a 10^6-node grid. When
/// |v|·10^prec < 2^40 the product is computed with an absolute error below 2^-13, so unless its fraction is within
/// 10^-3 of one half the integer nearest to it is the correctly rounded result, printed with integer arithmetic.
void put_fixed(fmt::memory_buffer& b, double v, int prec) {
  long long p10 = 1;
  for (int k = 0; k < prec; ++k)
    p10 *= 10;
  const double scaled = v * static_cast<double>(p10); // 10^prec is exact in double for prec <= 22
  if (std::fabs(scaled) < 0x1p40) {
    const double fl = std::floor(scaled);
    const double frac = scaled - fl; // exact
    if (std::fabs(frac - 0.5) > 1e-3) {
      long long q = static_cast<long long>(frac > 0.5 ? fl + 1.0 : fl);
      if (q < 0) {
        b.push_back('-');
        q = -q;
      }
      const fmt::format_int whole(q / p10);
      b.append(whole.data(), whole.data() + whole.size());
      b.push_back('.');
      char digits[20];
      long long f = q % p10;
      for (int k = prec - 1; k >= 0; --k, f /= 10)
        digits[k] = static_cast<char>('0' + f % 10);
      b.append(digits, digits + prec);
      return;
    }
  }
  const std::size_t start = b.size();
  fmt::format_to(std::back_inserter(b), "{:.{}f}", v, prec);
  if (v < 0.0) {
    for (std::size_t k = start + 1; k < b.size(); ++k)
      if (b[k] != '0' && b[k] != '.') return;
    // All digits zero: drop the sign.
    for (std::size_t k = start; k + 1 < b.size(); ++k)
      b[k] = b[k + 1];
    b.resize(b.size() - 1);
  }
}

/// Shortest round-trip form (forcing values are written exactly); zero of either sign as "0".
void put_exact(fmt::memory_buffer& b, double v) {
  if (v == 0.0) {
    b.push_back('0');
    return;
  }
  fmt::format_to(std::back_inserter(b), "{}", v);
}

void check_name(const std::string& name) {
  if (name.empty() || name == "." || name == "..")
    throw OptionError("ExaStencils output: the grid name must be a non-empty file name (got '" + name + "')");
  for (unsigned char c : name)
    if (c == '/' || c == '\\' || c < 0x20 || c == 0x7f)
      throw OptionError("ExaStencils output: the grid name '" + name +
                        "' must not contain '/', '\\\\' or control characters (it becomes the file name <name>.bsg)");
}

bool is_mask_code(int code) {
  if (code == 0 || code == kExastencilsMasked) return true;
  for (int k = 0; k < kBoundaryKindCount; ++k)
    if (code == exastencils_code(static_cast<BoundaryKind>(k))) return true;
  return false;
}

/// The boundary kind written on side s of fragment f (only asked for boundary sides).
BoundaryKind side_kind(const ExaStencilsData& d, int f, int s) {
  return d.side_kind.empty() ? d.grid->fragments[f].sides[s].kind : d.side_kind[f][s];
}

std::string side_name(int f, int s) { return fmt::format("fragment {} side {}", f, side_letter(static_cast<Side>(s))); }

/// Checks everything the files depend on and returns, per rank, its fragments in comm id order.
std::vector<std::vector<int>> validate(const ExaStencilsData& d) {
  using std::invalid_argument;
  check_name(d.name);
  if (d.ranks < 1)
    throw OptionError(fmt::format("ExaStencils output: the number of ranks must be >= 1 (got {})", d.ranks));
  if (d.precision < 1 || d.precision > 17)
    throw OptionError(fmt::format("ExaStencils output: precision must be 1 ... 17 decimals (got {})", d.precision));
  if (!d.grid) throw invalid_argument("ExaStencils output: no grid");
  const BlockGrid& g = *d.grid;
  const int n = g.n;
  const int nf = g.num_fragments();
  if (n < 2) throw invalid_argument(fmt::format("ExaStencils output: n = {} (need at least 2 nodes per edge)", n));
  if (!exastencils_compatible(n) && !d.allow_incompatible_n)
    throw OptionError(fmt::format("ExaStencils output: n = {} nodes per fragment edge, but ExaStencils reads only "
                                  "n = 2^level + 1 (3, 5, 9, 17, 33, 65, ...)",
                                  n));
  if (nf < 1) throw invalid_argument("ExaStencils output: the grid has no fragment");
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  if (g.fragment_nodes.size() != nn * nf)
    throw invalid_argument(fmt::format("ExaStencils output: fragment_nodes has {} entries, expected {}",
                                       g.fragment_nodes.size(), nn * nf));
  if (g.depth.size() != g.xy.size())
    throw invalid_argument(fmt::format("ExaStencils output: {} depths for {} nodes", g.depth.size(), g.xy.size()));
  for (int v : g.fragment_nodes)
    if (v < 0 || v >= g.num_nodes())
      throw invalid_argument(
          fmt::format("ExaStencils output: fragment node index {} outside [0, {})", v, g.num_nodes()));
  for (std::size_t v = 0; v < g.xy.size(); ++v)
    if (!std::isfinite(g.xy[v].x) || !std::isfinite(g.xy[v].y) || !std::isfinite(g.depth[v]))
      throw invalid_argument(fmt::format("ExaStencils output: node {} has a non-finite position or depth", v));

  // Ranks and comm ids.
  if (d.rank.size() != static_cast<std::size_t>(nf) || d.comm_id.size() != static_cast<std::size_t>(nf))
    throw invalid_argument(fmt::format("ExaStencils output: {} ranks and {} comm ids for {} fragments", d.rank.size(),
                                       d.comm_id.size(), nf));
  std::vector<int> count(d.ranks, 0);
  for (int f = 0; f < nf; ++f) {
    if (d.rank[f] < 0 || d.rank[f] >= d.ranks)
      throw invalid_argument(
          fmt::format("ExaStencils output: fragment {} has rank {} outside [0, {})", f, d.rank[f], d.ranks));
    ++count[d.rank[f]];
  }
  std::vector<std::vector<int>> local(d.ranks);
  for (int r = 0; r < d.ranks; ++r) {
    if (count[r] == 0)
      throw invalid_argument(fmt::format("ExaStencils output: rank {} owns no fragment (ExaStencils runs one MPI "
                                         "process per block file)",
                                         r));
    local[r].assign(count[r], -1);
  }
  for (int f = 0; f < nf; ++f) {
    const int r = d.rank[f], c = d.comm_id[f];
    if (c < 0 || c >= count[r])
      throw invalid_argument(
          fmt::format("ExaStencils output: fragment {} has comm id {} outside [0, {}) (rank {} owns {} fragments)", f,
                      c, count[r], r, count[r]));
    if (local[r][c] >= 0)
      throw invalid_argument(
          fmt::format("ExaStencils output: fragments {} and {} both have comm id {} on rank {}", local[r][c], f, c, r));
    local[r][c] = f;
  }

  // Neighbours (mutual, as ExaStencils connects both ends from their own lines) and boundary kinds.
  if (!d.side_kind.empty() && d.side_kind.size() != static_cast<std::size_t>(nf))
    throw invalid_argument(
        fmt::format("ExaStencils output: side_kind has {} entries for {} fragments", d.side_kind.size(), nf));
  for (int f = 0; f < nf; ++f)
    for (int s = 0; s < 4; ++s) {
      const FragmentSide& fs = g.fragments[f].sides[s];
      if (fs.neighbour < 0) {
        if (side_kind(d, f, s) == BoundaryKind::Interior)
          throw invalid_argument("ExaStencils output: " + side_name(f, s) +
                                 " is on the domain boundary but its kind is interior");
        continue;
      }
      const int t = static_cast<int>(fs.neighbour_side);
      if (fs.neighbour >= nf || t < 0 || t > 3 || g.fragments[fs.neighbour].sides[t].neighbour != f ||
          static_cast<int>(g.fragments[fs.neighbour].sides[t].neighbour_side) != s)
        throw invalid_argument("ExaStencils output: " + side_name(f, s) + " names " + side_name(fs.neighbour, t) +
                               ", which does not name it back");
    }

  // Masks and forcing.
  if (!d.mask_code.empty()) {
    if (d.mask_code.size() != g.num_triangles())
      throw invalid_argument(
          fmt::format("ExaStencils output: {} mask codes for {} triangles", d.mask_code.size(), g.num_triangles()));
    for (std::size_t t = 0; t < d.mask_code.size(); ++t)
      if (!is_mask_code(d.mask_code[t]))
        throw invalid_argument(fmt::format("ExaStencils output: triangle {} has mask code {} (expected 0, {} or a "
                                           "boundary code: -100, -101, -1100, -1101, -1102)",
                                           t, d.mask_code[t], kExastencilsMasked));
  }
  if (d.emo.size() != d.efa.size())
    throw invalid_argument(fmt::format("ExaStencils output: {} amplitude (emo) and {} phase (efa) constituents",
                                       d.emo.size(), d.efa.size()));
  for (std::size_t k = 0; k < d.emo.size(); ++k)
    for (const auto* field : {&d.emo[k], &d.efa[k]}) {
      const char* what = field == &d.emo[k] ? "emo" : "efa";
      if (field->size() != g.xy.size())
        throw invalid_argument(fmt::format("ExaStencils output: {} of constituent {} has {} values for {} nodes", what,
                                           k, field->size(), g.xy.size()));
      for (std::size_t v = 0; v < field->size(); ++v)
        if (!std::isfinite((*field)[v]))
          throw invalid_argument(
              fmt::format("ExaStencils output: {} of constituent {} is not finite at node {}", what, k, v));
    }
  return local;
}

/// Active triangles that are positive in the grid but degenerate or inverted once the coordinates are rounded to
/// `prec` decimals (the consumer sees only the rounded ones).
std::size_t rounding_casualties(const ExaStencilsData& d) {
  const BlockGrid& g = *d.grid;
  const double scale = std::pow(10.0, d.precision);
  std::vector<Vec2> rounded(g.xy.size());
  for (std::size_t v = 0; v < g.xy.size(); ++v)
    rounded[v] = {std::round(g.xy[v].x * scale) / scale, std::round(g.xy[v].y * scale) / scale};
  std::size_t bad = 0;
  for (std::size_t t = 0; t < g.num_triangles(); ++t) {
    if (!d.mask_code.empty() && d.mask_code[t] != 0) continue;
    const auto tri = g.triangle(t);
    if (orient2d_sign(rounded[tri[0]], rounded[tri[1]], rounded[tri[2]]) <= 0 &&
        orient2d_sign(g.xy[tri[0]], g.xy[tri[1]], g.xy[tri[2]]) > 0)
      ++bad;
  }
  return bad;
}

std::string block_file(const ExaStencilsData& d, const std::filesystem::path& folder, int r,
                       const std::vector<int>& frags) {
  const BlockGrid& g = *d.grid;
  const int n = g.n;
  OutFile file(folder / fmt::format("b{}_{}.block", r, n));
  fmt::format_to(file.out(), "# {}\nblock_id {}\nn_fragments_local {}\nn_grid_nodes {}\n", d.name, r, frags.size(), n);
  for (std::size_t c = 0; c < frags.size(); ++c) {
    const int f = frags[c];
    fmt::format_to(file.out(),
                   "# -------------------- comm_id {} --------------------\nfragment_id {}\n"
                   "# neighbours W E S N: side nbBlockId nbCommId nbSide nbFragmentId (boundary: side -1 -1 X code)\n",
                   c, f);
    for (Side s : kLineOrder) {
      const FragmentSide& fs = g.fragments[f].sides[static_cast<int>(s)];
      if (fs.neighbour < 0)
        fmt::format_to(file.out(), "{} -1 -1 X {}\n", side_letter(s),
                       exastencils_code(side_kind(d, f, static_cast<int>(s))));
      else
        fmt::format_to(file.out(), "{} {} {} {} {}\n", side_letter(s), d.rank[fs.neighbour], d.comm_id[fs.neighbour],
                       side_letter(fs.neighbour_side), fs.neighbour);
    }
  }
  for (std::size_t c = 0; c < frags.size(); ++c) {
    const int f = frags[c];
    fmt::format_to(file.out(), "# -------------------- nodes of comm_id {} (fragment {}): x y, rows S-N, columns W-E\n",
                   c, f);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const Vec2 p = g.xy[g.node(f, i, j)];
        put_fixed(file.buf(), p.x, d.precision);
        file.buf().push_back(' ');
        put_fixed(file.buf(), p.y, d.precision);
        file.buf().push_back('\n');
      }
      file.flush_if_full();
    }
  }
  return file.commit();
}

/// A per-node file (bath, emo, efa): per fragment n lines of n values, then a blank line.
template <class Put>
std::string node_file(const std::filesystem::path& path, const BlockGrid& g, const std::vector<int>& frags, Put put) {
  const int n = g.n;
  OutFile file(path);
  for (int f : frags) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (j) file.buf().push_back(' ');
        put(file.buf(), g.node(f, i, j));
      }
      file.buf().push_back('\n');
      file.flush_if_full();
    }
    file.buf().push_back('\n');
  }
  return file.commit();
}

/// maskLower (which = 0) or maskUpper (which = 1): per fragment (n−1) lines of (n−1) codes, then a blank line.
std::string mask_file(const std::filesystem::path& path, const ExaStencilsData& d, const std::vector<int>& frags,
                      int which) {
  const BlockGrid& g = *d.grid;
  const int m = g.n - 1;
  const std::size_t u = static_cast<std::size_t>(g.triangles_per_fragment());
  OutFile file(path);
  for (int f : frags) {
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) {
        if (j) file.buf().push_back(' ');
        const std::size_t t = f * u + 2 * (static_cast<std::size_t>(i) * m + j) + which;
        fmt::format_to(file.out(), "{}", d.mask_code.empty() ? 0 : d.mask_code[t]);
      }
      file.buf().push_back('\n');
      file.flush_if_full();
    }
    file.buf().push_back('\n');
  }
  return file.commit();
}

} // namespace

std::vector<std::string> write_exastencils(const std::filesystem::path& folder, const ExaStencilsData& data,
                                           Diagnostics* diagnostics) {
  const std::vector<std::vector<int>> local = validate(data);
  const BlockGrid& g = *data.grid;
  const int n = g.n;

  if (diagnostics) {
    if (!exastencils_compatible(n))
      diagnostics->warn(fmt::format("ExaStencils output: n = {} is not 2^level + 1; ExaStencils cannot read it", n));
    if (const std::size_t bad = rounding_casualties(data))
      diagnostics->warn(fmt::format("ExaStencils output: {} active triangles become degenerate or inverted when the "
                                    "coordinates are rounded to {} decimals; write more decimals",
                                    bad, data.precision));
  }

  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw std::runtime_error(folder.string() + ": cannot create folder: " + ec.message());

  std::vector<std::string> written;
  for (int r = 0; r < data.ranks; ++r) {
    const std::vector<int>& frags = local[r];
    written.push_back(block_file(data, folder, r, frags));
    written.push_back(node_file(folder / fmt::format("bath_b{}_{}.txt", r, n), g, frags,
                                [&](fmt::memory_buffer& b, int v) { put_fixed(b, g.depth[v], data.precision); }));
    written.push_back(mask_file(folder / fmt::format("maskLower_b{}_{}.txt", r, n), data, frags, 0));
    written.push_back(mask_file(folder / fmt::format("maskUpper_b{}_{}.txt", r, n), data, frags, 1));
    for (std::size_t k = 0; k < data.emo.size(); ++k)
      written.push_back(node_file(folder / fmt::format("emo_{}_b{}_{}.txt", k, r, n), g, frags,
                                  [&](fmt::memory_buffer& b, int v) { put_exact(b, data.emo[k][v]); }));
    for (std::size_t k = 0; k < data.efa.size(); ++k)
      written.push_back(node_file(folder / fmt::format("efa_{}_b{}_{}.txt", k, r, n), g, frags,
                                  [&](fmt::memory_buffer& b, int v) { put_exact(b, data.efa[k][v]); }));
  }

  OutFile bsg(folder / (data.name + ".bsg"));
  fmt::format_to(bsg.out(), "# {}\nn_blocks {}\nn_fragments {}\nn_grid_nodes {}\n", data.name, data.ranks,
                 g.num_fragments(), n);
  written.push_back(bsg.commit());
  return written;
}

std::vector<int> comm_ids_in_fragment_order(const std::vector<int>& rank, int ranks) {
  if (ranks < 1) throw std::invalid_argument(fmt::format("comm_ids_in_fragment_order: {} ranks", ranks));
  std::vector<int> next(ranks, 0), comm(rank.size());
  for (std::size_t f = 0; f < rank.size(); ++f) {
    if (rank[f] < 0 || rank[f] >= ranks)
      throw std::invalid_argument(
          fmt::format("comm_ids_in_fragment_order: fragment {} has rank {} outside [0, {})", f, rank[f], ranks));
    comm[f] = next[rank[f]]++;
  }
  return comm;
}

} // namespace bsgen::output
