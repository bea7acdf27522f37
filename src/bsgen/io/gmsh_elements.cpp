// The elements of a Gmsh file: the node counts of Gmsh's element types, and what each element becomes in the mesh
// (a triangle, a boundary line edge, or a skipped point or volume).
#include <algorithm>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "bsgen/io/gmsh_detail.hpp"

namespace bsgen::io::detail {

namespace {

enum class ElemClass { Point, Line, Triangle, Quad, Other, Unknown };

struct ElemType {
  int nodes = -1;
  ElemClass cls = ElemClass::Unknown;
};

// Node counts of the Gmsh element types (gmsh/src/common/GmshDefines.h numbering). Corner nodes come first, so a
// higher-order triangle or line can be reduced to its first 3 or 2 nodes.
ElemType elem_type(long long t) {
  switch (t) {
  case 15: return {1, ElemClass::Point};
  case 1: return {2, ElemClass::Line};
  case 8: return {3, ElemClass::Line};
  case 26: return {4, ElemClass::Line};
  case 27: return {5, ElemClass::Line};
  case 28: return {6, ElemClass::Line};
  case 2: return {3, ElemClass::Triangle};
  case 9: return {6, ElemClass::Triangle};
  case 20: return {9, ElemClass::Triangle};
  case 21: return {10, ElemClass::Triangle};
  case 22: return {12, ElemClass::Triangle};
  case 23: return {15, ElemClass::Triangle};
  case 24: return {15, ElemClass::Triangle};
  case 25: return {21, ElemClass::Triangle};
  case 3: return {4, ElemClass::Quad};
  case 10: return {9, ElemClass::Quad};
  case 16: return {8, ElemClass::Quad};
  case 4: return {4, ElemClass::Other};
  case 5: return {8, ElemClass::Other};
  case 6: return {6, ElemClass::Other};
  case 7: return {5, ElemClass::Other};
  case 11: return {10, ElemClass::Other};
  case 12: return {27, ElemClass::Other};
  case 13: return {18, ElemClass::Other};
  case 14: return {14, ElemClass::Other};
  case 17: return {20, ElemClass::Other};
  case 18: return {15, ElemClass::Other};
  case 19: return {13, ElemClass::Other};
  case 29: return {20, ElemClass::Other};
  case 30: return {35, ElemClass::Other};
  case 31: return {56, ElemClass::Other};
  default: return {};
  }
}

std::string type_label(long long t, ElemClass c) {
  std::string s = "element type " + std::to_string(t);
  switch (c) {
  case ElemClass::Point: return s + " (point)";
  case ElemClass::Line: return s + " (higher-order line)";
  case ElemClass::Triangle: return s + " (higher-order triangle)";
  case ElemClass::Other: return s + " (volume element)";
  default: return s + " (unknown)";
  }
}

/// The mesh index of the node whose tag is `field`; fails through `r` for an unknown tag.
int element_node(TextReader& r, const GmshParsed& p, std::string_view field) {
  const long long tag = r.parse_int(field, "element node tag");
  auto it = p.node_index.find(tag);
  if (it == p.node_index.end()) r.fail("element references unknown node tag " + std::to_string(tag));
  return it->second;
}

/// Counts a skipped element (`what` == "skipped") and warns once per element type.
void warn_element_type(TextReader& r, GmshParsed& p, Diagnostics& diag, long long type, ElemClass cls,
                       const std::string& what) {
  if (what == "skipped") ++p.skipped;
  if (p.warned_types.insert(type).second) diag.warn(r.file(), r.line_number(), type_label(type, cls) + " " + what);
}

} // namespace

void add_gmsh_element(TextReader& r, GmshParsed& p, Diagnostics& diag, long long type,
                      const std::vector<std::string_view>& f, std::size_t first, const std::vector<int>& phys,
                      int entity) {
  const ElemType et = elem_type(type);
  if (et.cls == ElemClass::Quad)
    r.fail("quadrangles are not supported as input (element type " + std::to_string(type) +
           "); triangulate the mesh first");
  if (et.cls == ElemClass::Unknown) {
    // We cannot check its node count, but the line structure lets us skip it safely.
    warn_element_type(r, p, diag, type, et.cls, "skipped");
    return;
  }
  if (f.size() != first + static_cast<std::size_t>(et.nodes))
    r.fail("element type " + std::to_string(type) + " needs " + std::to_string(et.nodes) + " nodes, found " +
           std::to_string(static_cast<long long>(f.size()) - static_cast<long long>(first)));
  if (et.cls == ElemClass::Point || et.cls == ElemClass::Other) {
    for (std::size_t k = first; k < f.size(); ++k)
      element_node(r, p, f[k]);
    warn_element_type(r, p, diag, type, et.cls, "skipped");
    return;
  }
  if (type != 1 && type != 2) warn_element_type(r, p, diag, type, et.cls, "reduced to its corner nodes");
  if (et.cls == ElemClass::Triangle) {
    std::array<int, 3> t{element_node(r, p, f[first]), element_node(r, p, f[first + 1]),
                         element_node(r, p, f[first + 2])};
    for (std::size_t k = first + 3; k < f.size(); ++k)
      element_node(r, p, f[k]);
    std::array<int, 3> s = t;
    std::sort(s.begin(), s.end());
    if (!p.tri_seen.insert(s).second) {
      ++p.repeated_tris;
      return;
    }
    p.tris.push_back(t);
    p.tri_line.push_back(r.line_number());
  } else { // line
    const int a = element_node(r, p, f[first]), b = element_node(r, p, f[first + 1]);
    for (std::size_t k = first + 2; k < f.size(); ++k)
      element_node(r, p, f[k]);
    if (a == b) r.fail("line element repeats node");
    if (phys.empty()) {
      ++p.unphysical_lines;
      p.entity_lines[entity].push_back({a, b, r.line_number()});
      return;
    }
    for (int g : phys)
      p.groups[g].push_back({a, b, r.line_number()});
  }
}

} // namespace bsgen::io::detail
