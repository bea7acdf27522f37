#pragma once
// A fort.14 written line by line for the tests of the quirks real meshes carry: a structured grid of cells whose node,
// element and boundary lines a test edits as text.

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/io/fort14.hpp"
#include "test_support.hpp"

namespace bsgen::test {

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
  /// The open list along the bottom (0,0)→(0,nx) and the land list round the rest back to (0,0), as ADCIRC wants them.
  struct Lists {
    std::vector<int> open, land;
  };
  Lists standard_lists() const {
    Lists l;
    for (int c = 0; c <= nx; ++c)
      l.open.push_back(id(0, c));
    const auto outer = ring();
    for (std::size_t i = static_cast<std::size_t>(nx); i < outer.size(); ++i)
      l.land.push_back(outer[i]);
    l.land.push_back(id(0, 0));
    return l;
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

/// Open list along the bottom (0,0)→(0,nx), land list round the rest back to (0,0), as ADCIRC wants them.
inline void standard_boundaries(Grid14& g, std::vector<int> land_override = {}) {
  auto [open, land] = g.standard_lists();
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

/// Longitudes east of 180° written as negative ones (the −180…180 convention).
inline void to_minus180(Grid14& g) {
  for (auto& line : g.nodes) {
    std::istringstream in(line);
    std::string id;
    double x, y, d;
    in >> id >> x >> y >> d;
    if (x > 180.0) x -= 360.0;
    line = id + " " + Grid14::num(x) + " " + Grid14::num(y) + " " + Grid14::num(d);
  }
}

/// Reads `lines` as the fort.14 "q.14".
inline OceanMesh read_q14(const std::vector<std::string>& lines, Diagnostics& diag, SourceLines* sl = nullptr) {
  return io::read_fort14("q.14", join_lines(lines), diag, sl);
}

} // namespace bsgen::test
