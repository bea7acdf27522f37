#include "bsgen/adapt/ring_band.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace bsgen {

std::vector<int> ring_band(const OneRings& rings, std::span<const int> seeds, std::span<const int> candidates,
                           int radius) {
  const int n = rings.n_vertices();
  const auto check = [n](std::span<const int> ids, const char* what) {
    for (const int v : ids)
      if (v < 0 || v >= n) throw std::invalid_argument(std::string("ring_band: ") + what + " index outside the mesh");
  };
  check(seeds, "seed");
  check(candidates, "candidate");
  if (radius < 0) return {candidates.begin(), candidates.end()};
  std::vector<std::uint8_t> reached(n, 0);
  std::vector<int> frontier, next;
  for (const int v : seeds)
    if (!reached[v]) {
      reached[v] = 1;
      frontier.push_back(v);
    }
  for (int step = 0; step < radius && !frontier.empty(); ++step) {
    next.clear();
    for (const int v : frontier)
      for (const int w : rings.fan(v))
        if (!reached[w]) {
          reached[w] = 1;
          next.push_back(w);
        }
    frontier.swap(next);
  }
  std::vector<int> band;
  for (const int v : candidates)
    if (reached[v]) band.push_back(v);
  return band;
}

} // namespace bsgen
