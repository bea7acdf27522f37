#include "bsgen/output/fort17_writer.hpp"

#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "bsgen/io/atomic_file.hpp"
#include "bsgen/mesh/edge_key.hpp"

namespace bsgen::output {

// The readers and format primitives of io/ (fort.14/15/17, atomic files, boundary codes).
using namespace bsgen::io;

Fort17 fort17_of(const OceanMesh& mesh) {
  Fort17 f;
  std::unordered_map<std::uint64_t, int> id_of;
  id_of.reserve(mesh.triangles.size() * 2);
  f.element_edges.resize(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tr = mesh.triangles[t];
    for (int j = 0; j < 3; ++j) {
      const int a = tr[(j + 1) % 3], b = tr[(j + 2) % 3];
      const auto [it, fresh] = id_of.try_emplace(undirected_key(a, b), static_cast<int>(f.edges.size()));
      if (fresh) {
        Fort17Edge e;
        e.nodes = {a, b};
        e.elements = {static_cast<int>(t), -1};
        f.edges.push_back(e);
      } else {
        f.edges[static_cast<std::size_t>(it->second)].elements[1] = static_cast<int>(t);
      }
      f.element_edges[t][j] = it->second;
    }
  }
  std::vector<BoundaryKind> kind(f.edges.size(), BoundaryKind::Interior);
  for (const BoundaryEdge& e : boundary_edges(mesh)) {
    const auto it = id_of.find(undirected_key(e.a, e.b));
    if (it != id_of.end()) kind[static_cast<std::size_t>(it->second)] = e.kind;
  }
  for (std::size_t e = 0; e < f.edges.size(); ++e) {
    const int id = static_cast<int>(e);
    if (f.edges[e].elements[1] >= 0) {
      f.interior.push_back(id);
      continue;
    }
    switch (kind[e]) {
    case BoundaryKind::OpenSea: f.sea.push_back(id); break;
    case BoundaryKind::River: f.river.push_back(id); break;
    case BoundaryKind::Radiation: f.radiation.push_back(id); break;
    default: f.land.push_back(id); break;
    }
  }
  return f;
}

void write_fort17(const std::string& path, const Fort17& f) {
  for (const Fort17Constituent& c : f.constituents)
    if (c.emo.size() != f.sea.size() || c.efa.size() != f.sea.size())
      throw std::invalid_argument("write_fort17: a forcing group has not one value per open-sea edge");
  fmt::memory_buffer out;
  auto o = std::back_inserter(out);
  fmt::format_to(o, "{} ! NUMBER OF EDGES\n", f.edges.size());
  for (std::size_t e = 0; e < f.edges.size(); ++e) {
    const Fort17Edge& x = f.edges[e];
    fmt::format_to(o, "{} {} {} {} {}\n", e + 1, x.nodes[0] + 1, x.nodes[1] + 1, x.elements[0] + 1, x.elements[1] + 1);
  }
  for (std::size_t t = 0; t < f.element_edges.size(); ++t)
    fmt::format_to(o, "{} {} {} {}\n", t + 1, f.element_edges[t][0] + 1, f.element_edges[t][1] + 1,
                   f.element_edges[t][2] + 1);
  const std::pair<const std::vector<int>*, const char*> sections[] = {{&f.interior, "INTERIOR"},
                                                                      {&f.land, "LAND"},
                                                                      {&f.radiation, "RADIATION"},
                                                                      {&f.river, "RIVER"},
                                                                      {&f.sea, "OPEN SEA"}};
  for (const auto& [list, name] : sections) {
    fmt::format_to(o, "{} ! NUMBER OF {} EDGES\n", list->size(), name);
    for (std::size_t k = 0; k < list->size(); ++k)
      fmt::format_to(o, "{} {}\n", k + 1, (*list)[k] + 1);
  }
  for (const Fort17Constituent& c : f.constituents)
    for (std::size_t k = 0; k < f.sea.size(); ++k)
      fmt::format_to(o, "{} {}\n", c.emo[k], c.efa[k]);
  write_text_atomically(path, std::string_view(out.data(), out.size()));
}

} // namespace bsgen::output
