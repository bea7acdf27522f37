#include "bsgen/io/fort17.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include "bsgen/io/text_reader.hpp"

namespace bsgen::io {

namespace {

class Fort17Parser {
public:
  Fort17Parser(TextReader& r, std::size_t total_lines, Diagnostics& diag)
      : r_(r), diag_(diag), total_lines_(total_lines) {}

  Fort17 run() {
    edges();
    elements();
    const char* names[] = {"interior", "land", "radiation", "river", "open sea"};
    std::vector<int>* lists[] = {&f_.interior, &f_.land, &f_.radiation, &f_.river, &f_.sea};
    section_of_.assign(f_.edges.size(), -1);
    for (int s = 0; s < 5; ++s)
      section(names[s], s, *lists[s]);
    for (std::size_t e = 0; e < f_.edges.size(); ++e)
      if (section_of_[e] < 0) {
        diag_.warn(r_.file(), 0,
                   std::to_string(unlisted_count()) + " edges (first: edge " + std::to_string(e + 1) +
                       ") are in no section of the fort.17");
        break;
      }
    forcing();
    return std::move(f_);
  }

private:
  std::vector<std::string_view> fields(std::string_view what, std::size_t n) {
    auto f = TextReader::split(r_.require_line(what));
    r_.require_fields(f, n, what);
    return f;
  }

  /// A 1-based id in [1, max], returned 0-based.
  int id(std::string_view field, std::string_view what, std::size_t max) {
    const long long v = r_.parse_int(field, what);
    if (v < 1 || static_cast<unsigned long long>(v) > max)
      r_.fail(std::string(what) + " " + std::to_string(v) + " out of range 1.." + std::to_string(max));
    return static_cast<int>(v - 1);
  }

  std::size_t count(std::string_view what) {
    auto f = fields(what, 1);
    const long long n = r_.parse_int(f[0], what);
    if (n < 0) r_.fail(std::string(what) + ": negative count " + std::to_string(n));
    // Every entry takes a line: a larger count cannot be honoured (and must not allocate).
    if (static_cast<unsigned long long>(n) > total_lines_ - r_.line_number())
      r_.fail(std::string(what) + ": count " + std::to_string(n) + " exceeds the lines left in the file");
    return static_cast<std::size_t>(n);
  }

  void edges() {
    const std::size_t n = count("number of edges");
    f_.edges.resize(n);
    std::vector<char> seen(n, 0);
    bool warned = false;
    constexpr auto kMax = static_cast<std::size_t>(std::numeric_limits<int>::max());
    const std::size_t max_elements = total_lines_ - r_.line_number(); // each element has a line further on
    for (std::size_t k = 0; k < n; ++k) {
      auto f = fields("edge line 'id n1 n2 t1 t2'", 5);
      const int e = id(f[0], "edge id", n);
      if (seen[e]) r_.fail("edge id " + std::to_string(e + 1) + " listed twice");
      seen[e] = 1;
      if (static_cast<std::size_t>(e) != k && !warned) {
        diag_.warn(r_.file(), r_.line_number(), "edge ids out of order; edges are indexed by id");
        warned = true;
      }
      Fort17Edge& edge = f_.edges[e];
      edge.nodes = {id(f[1], "node", kMax), id(f[2], "node", kMax)};
      if (edge.nodes[0] == edge.nodes[1]) r_.fail("edge " + std::to_string(e + 1) + " joins a node to itself");
      edge.elements[0] = id(f[3], "element", max_elements);
      const long long t2 = r_.parse_int(f[4], "element");
      if (t2 < 0 || static_cast<unsigned long long>(t2) > max_elements)
        r_.fail("element " + std::to_string(t2) + " out of range 0.." + std::to_string(max_elements));
      edge.elements[1] = static_cast<int>(t2) - 1;
      if (edge.elements[1] == edge.elements[0])
        r_.fail("edge " + std::to_string(e + 1) + " has the same element twice");
      ne_ = std::max(
          {ne_, static_cast<std::size_t>(edge.elements[0]) + 1, static_cast<std::size_t>(edge.elements[1] + 1)});
    }
  }

  void elements() {
    // NE is not written; it is the largest element id of the edge list (every element has edges).
    f_.element_edges.resize(ne_);
    std::vector<char> seen(ne_, 0);
    for (std::size_t k = 0; k < ne_; ++k) {
      auto line = r_.require_line("element line 'id e1 e2 e3'");
      auto f = TextReader::split(line);
      if (f.size() < 4)
        r_.fail("expected " + std::to_string(ne_) +
                " element lines 'id e1 e2 e3' (the largest element id of the "
                "edge list), found " +
                std::to_string(k));
      const int t = id(f[0], "element id", ne_);
      if (seen[t]) r_.fail("element id " + std::to_string(t + 1) + " listed twice");
      seen[t] = 1;
      for (int j = 0; j < 3; ++j) {
        const int e = id(f[1 + j], "edge", f_.edges.size());
        const auto& el = f_.edges[e].elements;
        if (el[0] != t && el[1] != t)
          r_.fail("element " + std::to_string(t + 1) + " lists edge " + std::to_string(e + 1) +
                  ", which does not border it");
        f_.element_edges[t][j] = e;
      }
    }
  }

  void section(const std::string& name, int s, std::vector<int>& out) {
    const std::size_t n = count("number of " + name + " edges");
    if (n > f_.edges.size())
      r_.fail(name + " edge count " + std::to_string(n) + " exceeds the number of edges " +
              std::to_string(f_.edges.size()));
    bool warned = false;
    for (std::size_t k = 0; k < n; ++k) {
      auto f = fields(name + " edge line 'i edgeId'", 2);
      const long long i = r_.parse_int(f[0], "index");
      if (i != static_cast<long long>(k + 1) && !warned) {
        diag_.warn(r_.file(), r_.line_number(), name + " edges are not numbered 1..count");
        warned = true;
      }
      const int e = id(f[1], "edge", f_.edges.size());
      if (section_of_[e] >= 0)
        r_.fail("edge " + std::to_string(e + 1) + " listed twice (already in section " +
                std::to_string(section_of_[e] + 1) + ")");
      section_of_[e] = s;
      const bool boundary = f_.edges[e].elements[1] < 0;
      if (s == 0 && boundary) r_.fail("interior list names boundary edge " + std::to_string(e + 1));
      if (s > 0 && !boundary) r_.fail(name + " list names interior edge " + std::to_string(e + 1));
      out.push_back(e);
    }
  }

  void forcing() {
    const std::size_t n = f_.sea.size();
    for (;;) {
      auto first = r_.next_line();
      while (first && first->empty())
        first = r_.next_line();
      if (!first) return;
      if (n == 0) r_.fail("forcing values after the sections, but there are no open-sea edges");
      Fort17Constituent c;
      c.emo.reserve(n);
      c.efa.reserve(n);
      std::string_view line = *first;
      for (std::size_t k = 0; k < n; ++k) {
        if (k > 0) {
          auto next = r_.next_line();
          while (next && next->empty())
            next = r_.next_line();
          if (!next)
            r_.fail("forcing constituent " + std::to_string(f_.constituents.size() + 1) + " has " + std::to_string(k) +
                    " of " + std::to_string(n) + " open-sea values: unexpected end of file");
          line = *next;
        }
        auto f = TextReader::split(line);
        r_.require_fields(f, 2, "forcing line 'emo efa'");
        c.emo.push_back(r_.parse_double(f[0], "emo"));
        c.efa.push_back(r_.parse_double(f[1], "efa"));
      }
      f_.constituents.push_back(std::move(c));
    }
  }

  std::size_t unlisted_count() const {
    return static_cast<std::size_t>(std::count(section_of_.begin(), section_of_.end(), -1));
  }

  TextReader& r_;
  Diagnostics& diag_;
  Fort17 f_;
  std::size_t total_lines_;
  std::size_t ne_ = 0;
  std::vector<int> section_of_;
};

} // namespace

Fort17 read_fort17_text(const std::string& name, const std::string& text, Diagnostics& diag) {
  const std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  TextReader r(name, text);
  return Fort17Parser(r, lines, diag).run();
}

Fort17 read_fort17(const std::string& path, Diagnostics& diag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return read_fort17_text(path, ss.str(), diag);
}

std::vector<std::pair<std::array<int, 2>, BoundaryKind>> fort17_boundary_edges(const Fort17& f) {
  std::vector<std::pair<std::array<int, 2>, BoundaryKind>> out;
  out.reserve(f.land.size() + f.radiation.size() + f.river.size() + f.sea.size());
  const std::pair<const std::vector<int>*, BoundaryKind> lists[] = {{&f.land, BoundaryKind::Land},
                                                                    {&f.radiation, BoundaryKind::Radiation},
                                                                    {&f.river, BoundaryKind::River},
                                                                    {&f.sea, BoundaryKind::OpenSea}};
  for (const auto& [list, kind] : lists)
    for (int e : *list)
      out.push_back({f.edges[static_cast<std::size_t>(e)].nodes, kind});
  return out;
}

} // namespace bsgen::io
