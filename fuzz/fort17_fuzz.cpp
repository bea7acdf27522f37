// libFuzzer target: the UTBEST fort.17 edge-file reader, from memory. Any input must throw bsgen::InputError or give
// a Fort17 whose indices are all in range and whose forcing groups match the open-sea list.

#include <cstddef>
#include <cstdint>
#include <string>

#include "bsgen/io/fort17.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using bsgen::fuzz::require;
  const std::string text(reinterpret_cast<const char*>(data), size);
  bsgen::Diagnostics diag;
  try {
    const bsgen::io::Fort17 f = bsgen::io::read_fort17_text("fuzz.17", text, diag);
    const auto ne = static_cast<int>(f.element_edges.size());
    const auto nedges = static_cast<int>(f.edges.size());
    for (const auto& e : f.edges) {
      require(e.nodes[0] >= 0 && e.nodes[1] >= 0 && e.nodes[0] != e.nodes[1], "edge nodes valid");
      require(e.elements[0] >= 0 && e.elements[0] < ne, "first element in range");
      require(e.elements[1] >= -1 && e.elements[1] < ne, "second element in range");
    }
    for (const auto& t : f.element_edges)
      for (int e : t)
        require(e >= 0 && e < nedges, "element edge in range");
    for (const auto* list : {&f.interior, &f.land, &f.radiation, &f.river, &f.sea})
      for (int e : *list)
        require(e >= 0 && e < nedges, "section edge in range");
    for (const auto& c : f.constituents)
      require(c.emo.size() == f.sea.size() && c.efa.size() == f.sea.size(), "one value per open-sea edge");
    require(bsgen::io::fort17_boundary_edges(f).size() ==
                f.land.size() + f.radiation.size() + f.river.size() + f.sea.size(),
            "every listed boundary edge returned");
  } catch (const bsgen::InputError& e) {
    bsgen::fuzz::rejected(e);
  }
  return 0;
}
