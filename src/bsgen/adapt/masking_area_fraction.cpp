#include "bsgen/adapt/masking_detail.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "bsgen/core/cpu_features.hpp"

namespace bsgen::masking_detail {
namespace {

// The crossing parities of the samples p_k = (px, py)[k], k < n, against the contour segments `local`: flip[k] is
// toggled for each segment (a, b) that crosses the closed segment g → p_k: a and b strictly on opposite sides of the
// line g p_k (a vertex ON the line counts as left, consistently for both segments sharing it, so the parity is right
// when the line passes through a contour vertex) and g, p_k strictly on opposite sides of (a, b). The samples are the
// inner loop so that it vectorises (samples outside with a branch per segment was most of the masking's
// classification); every orientation takes orient2d's operations in its order (no FMA contraction).
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
[[gnu::always_inline]] inline void crossing_parities(Vec2 g, const double* px, const double* py, int n,
                                                     const std::vector<std::array<Vec2, 2>>& local,
                                                     std::int64_t* flip) {
  for (const auto& s : local) {
    const Vec2 a = s[0], b = s[1];
    const Vec2 ag = a - g, bg = b - g, ba = b - a;
    const double og = orient2d(a, b, g);
    if (og == 0.0) continue; // g on the segment's line: crosses() is false for every sample
    const bool g_left = og > 0.0;
    for (int k = 0; k < n; ++k) {
      const double ux = px[k] - g.x, uy = py[k] - g.y;
      const bool la = ux * ag.y - uy * ag.x >= 0.0, lb = ux * bg.y - uy * bg.x >= 0.0;
      const double op = ba.x * (py[k] - a.y) - ba.y * (px[k] - a.x);
      const bool opposite = g_left ? op < 0.0 : op > 0.0;
      flip[k] ^= static_cast<std::int64_t>((la != lb) & opposite);
    }
  }
}
[[gnu::target("avx512f,avx512dq,avx512bw,avx512vl")]] void
crossing_parities_avx512(Vec2 g, const double* px, const double* py, int n,
                         const std::vector<std::array<Vec2, 2>>& local, std::int64_t* flip) {
  crossing_parities(g, px, py, n, local, flip);
}
void crossing_parities_generic(Vec2 g, const double* px, const double* py, int n,
                               const std::vector<std::array<Vec2, 2>>& local, std::int64_t* flip) {
  crossing_parities(g, px, py, n, local, flip);
}
#pragma GCC pop_options

} // namespace

double sample_fraction(const Coastline& coast, Vec2 a, Vec2 b, Vec2 c, int level, Vec2* inside_point,
                       const DomainSide* centroid_side) {
  const int m = 1 << level;
  const Vec2 e1 = (b - a) / m, e2 = (c - a) / m;
  const Vec2 g = (a + b + c) / 3.0;
  const DomainSide gs = centroid_side ? *centroid_side : domain_side(coast, g);
  // The m² samples in their order: two per lattice cell, (i + 1/3, j + 1/3) then (i + 2/3, j + 2/3).
  const int n = m * m;
  std::vector<double> px(n), py(n);
  {
    int k = 0;
    const auto add = [&](double u, double v) {
      const Vec2 p = a + u * e1 + v * e2;
      px[k] = p.x;
      py[k++] = p.y;
    };
    for (int i = 0; i < m; ++i)
      for (int j = 0; i + j < m; ++j) {
        add(i + 1.0 / 3.0, j + 1.0 / 3.0);
        if (i + j < m - 1) add(i + 2.0 / 3.0, j + 2.0 / 3.0);
      }
  }
  std::vector<std::int64_t> flip(n, 0);
  if (gs != DomainSide::OnContour) {
    const double r = std::max({distance(g, a), distance(g, b), distance(g, c)});
    std::vector<std::array<Vec2, 2>> local;
    for (const NearestHit& h : coast.within(g, r * (1.0 + 1e-9) + 1e-300)) {
      const CoastSegment& seg = coast.segments()[h.segment];
      local.push_back({seg.a, seg.b});
    }
    static const bool avx512 = cpu_has_avx512();
    (avx512 ? crossing_parities_avx512 : crossing_parities_generic)(g, px.data(), py.data(), n, local, flip.data());
  }
  int outside = 0;
  bool have = false;
  for (int k = 0; k < n; ++k) {
    const bool out = gs == DomainSide::OnContour ? domain_side(coast, {px[k], py[k]}) == DomainSide::Outside
                                                 : (gs == DomainSide::Outside) != (flip[k] != 0);
    if (out)
      ++outside;
    else if (!have) {
      have = true;
      if (inside_point) *inside_point = {px[k], py[k]};
    }
  }
  return static_cast<double>(outside) / (static_cast<double>(m) * m);
}

} // namespace bsgen::masking_detail

namespace bsgen {

double outside_area_fraction(const Coastline& coast, Vec2 a, Vec2 b, Vec2 c, int level) {
  return masking_detail::sample_fraction(coast, a, b, c, std::clamp(level, 0, 8), nullptr);
}

} // namespace bsgen
