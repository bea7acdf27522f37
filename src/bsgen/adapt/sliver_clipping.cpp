#include "bsgen/adapt/sliver_clipping.hpp"

#include <algorithm>

#include "bsgen/metrics/quality.hpp"

namespace bsgen {

namespace {

/// The triangle other than t on edge (a, b), −1 on the grid boundary; −2 when a's fan is not manifold (unknown).
int twin_across(const OneRings& rings, const FanTriangles& slots, int t, int a, int b) {
  if (rings.kind[a] != OneRings::Closed && rings.kind[a] != OneRings::Open) return -2;
  for (int k = rings.offsets[a]; k + 1 < rings.offsets[a + 1]; ++k) {
    const int u = slots.slot_triangle[k];
    if (u >= 0 && u != t && (rings.ring[k] == b || rings.ring[k + 1] == b)) return u;
  }
  return -1;
}

} // namespace

int clip_sliver_ears(std::span<const Vec2> xy, std::span<const std::array<int, 3>> tris, const OneRings& rings,
                     const FanTriangles& slots, std::vector<std::uint8_t>& active, double floor) {
  const auto quality = [&](int t) { return mean_ratio(xy[tris[t][0]], xy[tris[t][1]], xy[tris[t][2]]); };
  // Active neighbours of t (−1 boundary or masked) and whether every edge was resolved.
  const auto neighbours = [&](int t, std::array<int, 3>& nb) {
    for (int i = 0; i < 3; ++i) {
      const int u = twin_across(rings, slots, t, tris[t][i], tris[t][(i + 1) % 3]);
      if (u == -2) return false;
      nb[i] = u >= 0 && active[u] ? u : -1;
    }
    return true;
  };
  std::vector<int> queue;
  for (int t = 0; t < static_cast<int>(tris.size()); ++t)
    if (active[t] && quality(t) < floor) queue.push_back(t);
  int clipped = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int t = queue[head];
    std::array<int, 3> nb{};
    if (!active[t] || !neighbours(t, nb)) continue;
    if (std::count(nb.begin(), nb.end(), -1) != 2) continue;
    const int u = *std::max_element(nb.begin(), nb.end());
    std::array<int, 3> nu{};
    if (!neighbours(u, nu) || std::count(nu.begin(), nu.end(), -1) >= 2) continue; // u would be left alone
    active[t] = 0;
    ++clipped;
    if (quality(u) < floor) queue.push_back(u);
  }
  return clipped;
}

} // namespace bsgen
