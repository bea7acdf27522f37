#include "bsgen/io/fort14.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cstdint>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include <fmt/format.h>

#include "bsgen/io/atomic_file.hpp"
#include "bsgen/io/text_reader.hpp"
#include "bsgen/mesh/edge_key.hpp"
#include "bsgen/mesh/segment_repair.hpp"
#include "bsgen/mesh/validate.hpp"

namespace bsgen::io {

namespace {

constexpr long long kMaxCount = INT_MAX / 4;
// Cap on reservations so that an absurd count in a small file cannot exhaust memory before the EOF error.
constexpr std::size_t kMaxReserve = 1 << 20;

std::optional<long long> try_int(std::string_view f) {
  long long v = 0;
  const char* b = f.data();
  const char* e = b + f.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e) return std::nullopt;
  return v;
}

/// True for "id 3 n1 n2 n3" — used to explain count mismatches (NP or NE larger/smaller than the lines present).
bool looks_like_element(const std::vector<std::string_view>& f) {
  if (f.size() != 5 || f[1] != "3") return false;
  return std::all_of(f.begin(), f.end(), [](std::string_view s) { return try_int(s).has_value(); });
}

class Fort14Parser {
public:
  Fort14Parser(TextReader& in, Diagnostics& diag) : in_(in), diag_(diag) {}

  OceanMesh parse() {
    std::string_view title = in_.require_raw_line("the title line");
    mesh_.title = std::string(trim(title));
    read_sizes();
    read_nodes();
    read_elements();
    read_boundaries();
    tidy_boundary_lists(mesh_, in_.file(), lines_, diag_);
    validate_mesh(mesh_, in_.file(), lines_, diag_);
    close_loops_by_geometry(mesh_); // before orienting: a reversed loop keeps its first node
    orient_boundary_lists(mesh_, in_.file(), lines_, diag_);
    return std::move(mesh_);
  }

  /// The line of every node, element and segment node of the mesh parse() returned.
  SourceLines take_lines() { return std::move(lines_); }

private:
  TextReader& in_;
  Diagnostics& diag_;
  OceanMesh mesh_;
  SourceLines lines_;
  long long ne_ = 0, np_ = 0;
  bool identity_ids_ = true;                      ///< node ids are 1..NP in order: no lookup table needed
  std::vector<std::pair<long long, int>> id_map_; ///< sorted (id, index) otherwise
  std::vector<std::string_view> buf_;

  static std::string_view trim(std::string_view s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string_view::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
  }

  std::vector<std::string_view> fields(std::string_view what) { return TextReader::split(in_.require_line(what)); }

  /// As fields(), into a reused buffer (the hot loops over node and element lines avoid an allocation per line).
  /// Same separators as TextReader::split: whitespace and commas.
  const std::vector<std::string_view>& fields_reused(std::string_view what) {
    const std::string_view line = in_.require_line(what);
    buf_.clear();
    auto sep = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == ','; };
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && sep(line[i]))
        ++i;
      const std::size_t b = i;
      while (i < line.size() && !sep(line[i]))
        ++i;
      if (i > b) buf_.push_back(line.substr(b, i - b));
    }
    return buf_;
  }

  long long count(std::string_view field, std::string_view what) const {
    const long long v = in_.parse_int(field, what);
    if (v < 0) in_.fail(std::string(what) + " must not be negative (found " + std::to_string(v) + ")");
    if (v > kMaxCount) in_.fail(std::string(what) + " is too large (" + std::to_string(v) + ")");
    return v;
  }

  /// A line holding one count (NOPE, NETA, …); words after the number are ignored.
  long long count_line(std::string_view what) { return count(fields(what)[0], what); }

  std::optional<std::string_view> next_nonblank() {
    while (auto line = in_.next_line())
      if (!line->empty()) return line;
    return std::nullopt;
  }

  void read_sizes() {
    auto f = fields("the NE NP line");
    in_.require_fields(f, 2, "NE NP line");
    ne_ = count(f[0], "NE (number of elements)");
    np_ = count(f[1], "NP (number of nodes)");
  }

  void read_nodes() {
    const auto n = static_cast<std::size_t>(np_);
    mesh_.xy.reserve(std::min(n, kMaxReserve));
    mesh_.depth.reserve(std::min(n, kMaxReserve));
    lines_.node.reserve(std::min(n, kMaxReserve));
    std::vector<long long> ids;
    ids.reserve(std::min(n, kMaxReserve));
    const std::string what = "node lines (NP = " + std::to_string(np_) + ")";
    for (std::size_t i = 0; i < n; ++i) {
      const auto& f = fields_reused(what);
      if (looks_like_element(f) && try_int(f[0]) != static_cast<long long>(i + 1))
        in_.fail("expected a node line but this looks like an element line: NP (" + std::to_string(np_) +
                 ") is larger than the number of node lines");
      if (f.size() < 4)
        in_.fail("node line: expected 4 fields 'id x y depth', found " + std::to_string(f.size()) +
                 (i > 0 ? " (NP may not match the number of node lines)" : ""));
      const long long id = in_.parse_int(f[0], "node id");
      const double x = in_.parse_double(f[1], "node x coordinate");
      const double y = in_.parse_double(f[2], "node y coordinate");
      const double d = in_.parse_double(f[3], "node depth");
      if (id != static_cast<long long>(i + 1)) identity_ids_ = false;
      ids.push_back(id);
      mesh_.xy.push_back({x, y});
      mesh_.depth.push_back(d);
      lines_.node.push_back(in_.line_number());
    }
    if (!identity_ids_) {
      id_map_.reserve(n);
      for (std::size_t i = 0; i < n; ++i)
        id_map_.emplace_back(ids[i], static_cast<int>(i));
      std::sort(id_map_.begin(), id_map_.end());
      for (std::size_t k = 1; k < id_map_.size(); ++k)
        if (id_map_[k].first == id_map_[k - 1].first) {
          const auto a = static_cast<std::size_t>(std::min(id_map_[k].second, id_map_[k - 1].second));
          const auto b = static_cast<std::size_t>(std::max(id_map_[k].second, id_map_[k - 1].second));
          throw InputError(in_.file(), lines_.node[b],
                           "duplicate node id " + std::to_string(id_map_[k].first) + " (first on line " +
                               std::to_string(lines_.node[a]) + "; does NP match the number of node lines?)");
        }
    }
  }

  /// 0-based index of node `field` on the current line; throws naming the line when no node has that id.
  int node_index(std::string_view field, const char* what) const {
    const long long id = in_.parse_int(field, what);
    if (identity_ids_) {
      if (id >= 1 && id <= np_) return static_cast<int>(id - 1);
    } else {
      auto it = std::lower_bound(id_map_.begin(), id_map_.end(), std::pair<long long, int>{id, INT_MIN});
      if (it != id_map_.end() && it->first == id) return it->second;
    }
    in_.fail(std::string(what) + " " + std::to_string(id) + " does not exist (no node line has this id; out of range)");
  }

  void read_elements() {
    const auto n = static_cast<std::size_t>(ne_);
    mesh_.triangles.reserve(std::min(n, kMaxReserve));
    lines_.element.reserve(std::min(n, kMaxReserve));
    const std::string what = "element lines (NE = " + std::to_string(ne_) + ")";
    for (std::size_t i = 0; i < n; ++i) {
      const auto& f = fields_reused(what);
      if (f.size() < 5)
        in_.fail("element line: expected 5 fields 'id 3 n1 n2 n3', found " + std::to_string(f.size()) +
                 " (NE/NP may not match the number of lines)");
      in_.parse_int(f[0], "element id");
      const long long nv = in_.parse_int(f[1], "element node count");
      if (nv != 3) in_.fail("element has " + std::to_string(nv) + " nodes; only triangles (3) are supported");
      mesh_.triangles.push_back({node_index(f[2], "element node id"), node_index(f[3], "element node id"),
                                 node_index(f[4], "element node id")});
      lines_.element.push_back(in_.line_number());
    }
  }

  /// Reads one segment's node lines. Land segments carry `extra_cols` barrier columns after the node id, the first
  /// of which is IBCONN when `paired`. `extra_cols` < 0 (a type outside ADCIRC's table): as many numeric columns as
  /// the first node line has after the node id (at most 16), kept as values.
  void read_segment_nodes(BoundarySegment& seg, long long n, int extra_cols, bool paired, std::string_view what) {
    if (extra_cols < 0) {
      extra_cols = 0;
      if (n > 0) {
        const TextReader::Mark mark = in_.mark();
        const auto& f = fields_reused(what);
        while (extra_cols < 16 && static_cast<std::size_t>(extra_cols) + 1 < f.size() &&
               looks_numeric(f[static_cast<std::size_t>(extra_cols) + 1]))
          ++extra_cols;
        in_.rewind(mark);
      }
    }
    std::vector<std::size_t> seg_lines;
    const auto cap = std::min(static_cast<std::size_t>(n), kMaxReserve);
    seg.nodes.reserve(cap);
    seg_lines.reserve(cap);
    if (paired) seg.paired.reserve(cap);
    seg.extra_stride = paired ? extra_cols - 1 : extra_cols;
    const std::string fields_what = std::string(what) + " (node id and IBTYPE columns)";
    for (long long j = 0; j < n; ++j) {
      const auto& f = fields_reused(what);
      in_.require_fields(f, static_cast<std::size_t>(1 + extra_cols), fields_what);
      seg.nodes.push_back(node_index(f[0], "boundary node id"));
      int col = 1;
      if (paired) seg.paired.push_back(node_index(f[col++], "paired node id (IBCONN)"));
      for (; col <= extra_cols; ++col)
        seg.extra.push_back(in_.parse_double(f[col], "barrier parameter"));
      seg_lines.push_back(in_.line_number());
    }
    mesh_.segments.push_back(std::move(seg));
    lines_.segment.push_back(std::move(seg_lines));
  }

  /// Reads `nseg` segments of plain node lists, each a header "count [code]" and `count` node lines (the open and the
  /// generic boundaries), named "<label> k" in messages; a code that is not an int keeps 0. `kind_of(code)` gives
  /// the segment's kind. Returns the sum of their counts.
  template <class KindOf>
  long long read_node_lists(long long nseg, const std::string& label, SegmentSource source, KindOf kind_of) {
    long long sum = 0;
    for (long long k = 0; k < nseg; ++k) {
      const std::string what = label + " " + std::to_string(k + 1);
      auto h = fields(what + " header");
      BoundarySegment seg;
      seg.source = source;
      const long long n = count(h[0], "number of nodes of " + what);
      if (h.size() > 1)
        if (auto code = try_int(h[1]); code && *code >= INT_MIN && *code <= INT_MAX) seg.code = static_cast<int>(*code);
      seg.kind = kind_of(seg.code);
      sum += n;
      read_segment_nodes(seg, n, 0, false, what + " node lines");
    }
    return sum;
  }

  /// ADCIRC reads each segment by its own count and only warns when a header total disagrees: so does bsgen.
  void check_total(long long total, long long sum, std::size_t total_line, const char* name) {
    if (total == sum) return;
    FindingGroup g(diag_, in_.file(), "header.total_mismatch", "the per-segment counts are used, as ADCIRC does");
    g.add(total_line, std::string(name) + " = " + std::to_string(total) + " but the segments list " +
                          std::to_string(sum) + " nodes");
    g.flush();
  }

  static bool looks_numeric(std::string_view f) {
    double v = 0;
    const char* b = f.data();
    if (!f.empty() && *b == '+') ++b;
    auto [p, ec] = std::from_chars(b, f.data() + f.size(), v);
    return ec == std::errc() && p == f.data() + f.size();
  }

  void read_boundaries() {
    // Open boundaries (optional: the file may end after the elements).
    auto line = next_nonblank();
    if (!line) return;
    {
      auto f = TextReader::split(*line);
      if (looks_like_element(f))
        in_.fail("expected NOPE but this looks like an element line: NE (" + std::to_string(ne_) +
                 ") is smaller than the number of element lines");
      const long long nope = count(f[0], "NOPE (number of open boundary segments)");
      const long long neta = count_line("NETA (number of open boundary nodes)");
      const std::size_t neta_line = in_.line_number();
      const long long sum = read_node_lists(nope, "open boundary segment", SegmentSource::OpenList, [](int code) {
        return code == 100 ? BoundaryKind::River : BoundaryKind::OpenSea;
      });
      check_total(neta, sum, neta_line, "NETA");
    }

    // Land boundaries (optional).
    line = next_nonblank();
    if (!line) return;
    {
      const long long nbou = count(TextReader::split(*line)[0], "NBOU (number of land boundary segments)");
      const long long nvel = count_line("NVEL (number of land boundary nodes)");
      const std::size_t nvel_line = in_.line_number();
      long long plain = 0, pairs = 0;
      FindingGroup unknown_types(diag_, in_.file(), "boundary.unknown_ibtype",
                                 "read as a node list of kind other, its extra columns kept");
      for (long long k = 0; k < nbou; ++k) {
        const std::string what = "land boundary segment " + std::to_string(k + 1);
        auto h = fields(what + " header");
        in_.require_fields(h, 2, what + " header 'count IBTYPE'");
        const long long n = count(h[0], "number of nodes of " + what);
        const long long ib = in_.parse_int(h[1], "IBTYPE of " + what);
        if (ib < INT_MIN || ib > INT_MAX) in_.fail("IBTYPE out of range");
        BoundarySegment seg;
        seg.source = SegmentSource::LandList;
        seg.code = static_cast<int>(ib);
        seg.kind = kind_from_ibtype(seg.code);
        const IbtypeInfo* type = find_ibtype(seg.code);
        if (!type)
          unknown_types.add(in_.line_number(),
                            what + " has IBTYPE " + std::to_string(ib) + ", which is not in ADCIRC's table");
        const bool paired = type && type->paired;
        plain += n;
        if (type && type->nvel_per_node == 2) pairs += n;
        read_segment_nodes(seg, n, type ? ibtype_extra_columns(seg.code) : -1, paired, what + " node lines");
      }
      unknown_types.flush();
      // ADCIRC counts both nodes of each barrier pair in NVEL; some tools count pairs once.
      if (nvel != plain + pairs) {
        if (pairs > 0 && nvel == plain)
          diag_.warn(in_.file(), nvel_line,
                     "NVEL counts barrier node pairs once; ADCIRC counts both nodes (" + std::to_string(plain + pairs) +
                         ")");
        else
          check_total(nvel, plain + pairs, nvel_line, "NVEL");
      }
    }

    // Generic boundaries (optional).
    line = next_nonblank();
    if (!line) return;
    {
      const long long ngen = count(TextReader::split(*line)[0], "NGEN (number of generic boundary segments)");
      const long long nngen = count_line("NNGEN (number of generic boundary nodes)");
      const std::size_t nngen_line = in_.line_number();
      const long long sum = read_node_lists(ngen, "generic boundary segment", SegmentSource::GenericList,
                                            [](int) { return BoundaryKind::Other; });
      check_total(nngen, sum, nngen_line, "NNGEN");
    }

    if (next_nonblank())
      diag_.warn(in_.file(), in_.line_number(), "ignored trailing content after the boundary sections");
  }
};

// ---- writer ----

enum class Group { Open, Land, Generic };

Group group_of(const BoundarySegment& s) {
  switch (s.source) {
  case SegmentSource::OpenList: return Group::Open;
  case SegmentSource::LandList: return Group::Land;
  case SegmentSource::GenericList: return Group::Generic;
  case SegmentSource::PhysicalTag:
  case SegmentSource::Derived: break;
  }
  return (s.kind == BoundaryKind::OpenSea || s.kind == BoundaryKind::River) ? Group::Open : Group::Land;
}

int natural_ibtype(BoundaryKind kind) {
  switch (kind) {
  case BoundaryKind::Island: return 1;
  case BoundaryKind::River: return 2;
  case BoundaryKind::Radiation: return 30;
  case BoundaryKind::Barrier: return 3;
  default: return 0;
  }
}

/// The IBTYPE to write: a LandList segment keeps its code when it agrees with its kind.
int ibtype_of(const BoundarySegment& s) {
  if (s.source == SegmentSource::LandList && kind_from_ibtype(s.code) == s.kind) return s.code;
  return natural_ibtype(s.kind);
}

/// The optional flag of an open segment header (0 = none).
int open_flag(const BoundarySegment& s) {
  if (s.kind == BoundaryKind::River) return 100;
  if (s.source == SegmentSource::OpenList && s.code != 100) return s.code;
  return 0;
}

class BufferedWriter {
public:
  explicit BufferedWriter(const std::string& path) : file_(path) {}
  fmt::memory_buffer& buf() { return buf_; }
  auto out() { return std::back_inserter(buf_); }
  void maybe_flush() {
    if (buf_.size() > (1u << 20)) flush();
  }
  void commit() {
    flush();
    file_.commit();
  }

private:
  void flush() {
    file_.write(std::string_view(buf_.data(), buf_.size()));
    buf_.clear();
  }
  AtomicFile file_;
  fmt::memory_buffer buf_;
};

} // namespace

OceanMesh read_fort14(const std::string& path, Diagnostics& diag, SourceLines* lines) {
  TextReader in(path, '!');
  Fort14Parser parser(in, diag);
  OceanMesh mesh = parser.parse();
  if (lines) *lines = parser.take_lines();
  return mesh;
}

OceanMesh read_fort14(const std::string& name, const std::string& text, Diagnostics& diag, SourceLines* lines) {
  TextReader in(name, text, '!');
  Fort14Parser parser(in, diag);
  OceanMesh mesh = parser.parse();
  if (lines) *lines = parser.take_lines();
  return mesh;
}

void write_fort14(const OceanMesh& mesh, const std::string& path) {
  BufferedWriter w(path);
  std::string title = mesh.title;
  std::replace_if(
      title.begin(), title.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  fmt::format_to(w.out(), "{}\n{} {}\n", title, mesh.triangles.size(), mesh.xy.size());
  for (std::size_t i = 0; i < mesh.xy.size(); ++i) {
    const double d = i < mesh.depth.size() ? mesh.depth[i] : 0.0;
    fmt::format_to(w.out(), "{} {} {} {}\n", i + 1, mesh.xy[i].x, mesh.xy[i].y, d);
    w.maybe_flush();
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tr = mesh.triangles[t];
    fmt::format_to(w.out(), "{} 3 {} {} {}\n", t + 1, tr[0] + 1, tr[1] + 1, tr[2] + 1);
    w.maybe_flush();
  }

  std::vector<const BoundarySegment*> open, land, generic;
  for (const auto& s : mesh.segments) {
    switch (group_of(s)) {
    case Group::Open: open.push_back(&s); break;
    case Group::Land: land.push_back(&s); break;
    case Group::Generic: generic.push_back(&s); break;
    }
  }
  auto write_nodes = [&](const BoundarySegment& s) {
    for (int v : s.nodes) {
      fmt::format_to(w.out(), "{}\n", v + 1);
      w.maybe_flush();
    }
  };
  // Sections are optional at the end of the file; write the open section whenever a later one follows.
  if (open.empty() && land.empty() && generic.empty()) {
    w.commit();
    return;
  }
  std::size_t neta = 0;
  for (auto* s : open)
    neta += s->nodes.size();
  fmt::format_to(w.out(), "{} ! NOPE\n{} ! NETA\n", open.size(), neta);
  for (auto* s : open) {
    const int flag = open_flag(*s);
    if (flag != 0)
      fmt::format_to(w.out(), "{} {}\n", s->nodes.size(), flag);
    else
      fmt::format_to(w.out(), "{}\n", s->nodes.size());
    write_nodes(*s);
  }

  std::size_t nvel = 0;
  for (auto* s : land)
    nvel += s->nodes.size() * static_cast<std::size_t>(ibtype_nvel_per_node(ibtype_of(*s)));
  fmt::format_to(w.out(), "{} ! NBOU\n{} ! NVEL\n", land.size(), nvel);
  for (std::size_t k = 0; k < land.size(); ++k) {
    const auto& s = *land[k];
    const int ib = ibtype_of(s);
    // A type outside ADCIRC's table keeps the columns it was read with.
    const int cols = find_ibtype(ib) ? ibtype_extra_columns(ib) : std::max(s.extra_stride, 0);
    const bool paired = ibtype_has_paired_node(ib);
    const int stride = paired ? cols - 1 : cols;
    if (paired && s.paired.size() != s.nodes.size())
      throw std::runtime_error(path + ": land segment " + std::to_string(k + 1) + " has IBTYPE " + std::to_string(ib) +
                               " but no paired (IBCONN) nodes");
    const bool have_extra =
        stride > 0 && s.extra_stride == stride && s.extra.size() == s.nodes.size() * static_cast<std::size_t>(stride);
    fmt::format_to(w.out(), "{} {}\n", s.nodes.size(), ib);
    if (cols == 0) {
      write_nodes(s);
      continue;
    }
    for (std::size_t j = 0; j < s.nodes.size(); ++j) {
      fmt::format_to(w.out(), "{}", s.nodes[j] + 1);
      if (paired) fmt::format_to(w.out(), " {}", s.paired[j] + 1);
      for (int c = 0; c < stride; ++c)
        fmt::format_to(w.out(), " {}", have_extra ? s.extra[j * static_cast<std::size_t>(stride) + c] : 0.0);
      fmt::format_to(w.out(), "\n");
      w.maybe_flush();
    }
  }

  if (!generic.empty()) {
    std::size_t nngen = 0;
    for (auto* s : generic)
      nngen += s->nodes.size();
    fmt::format_to(w.out(), "{} ! NGEN\n{} ! NNGEN\n", generic.size(), nngen);
    for (auto* s : generic) {
      fmt::format_to(w.out(), "{} {}\n", s->nodes.size(), s->code);
      write_nodes(*s);
    }
  }
  w.commit();
}

} // namespace bsgen::io
