#include "bsgen/refine/block_orientation.hpp"

#include <algorithm>

#include "bsgen/metrics/quad_quality.hpp"

namespace bsgen {

bool better_quality(const TriangulationQuality& a, const TriangulationQuality& b) {
  if (a.min != b.min) return a.min > b.min;
  return a.mean > b.mean;
}

std::array<int, 2> canonical_cell(int n, int rotation, int i, int j) {
  // One rotation step relabels fragment node (i, j) as node (j, n−1−i) of the previous labelling.
  for (int r = ((rotation % 4) + 4) % 4; r > 0; --r) {
    const int t = i;
    i = j;
    j = n - 1 - t;
  }
  return {i, j};
}

namespace {

// Mean ratio 4√3·A/Σl² = 2√3·orient2d/Σl², inlined (this runs for every triangle of every candidate orientation).
inline double q_of(Vec2 a, Vec2 b, Vec2 c) {
  const double s = norm2(b - a) + norm2(c - b) + norm2(a - c);
  if (!(s > 0.0)) return 0.0;
  return 3.4641016151377545870548926830117447 * orient2d(a, b, c) / s;
}

} // namespace

TriangulationQuality structured_quality(std::span<const Vec2> g, int n, int rotation) {
  double lo = INFINITY, sum = 0.0;
  const bool odd = (rotation & 1) != 0;
  for (int i = 0; i + 1 < n; ++i) {
    const Vec2* r0 = g.data() + static_cast<std::size_t>(i) * n;
    const Vec2* r1 = r0 + n;
    for (int j = 0; j + 1 < n; ++j) {
      double qa, qb;
      if (!odd) {
        qa = q_of(r0[j], r0[j + 1], r1[j]);
        qb = q_of(r1[j + 1], r1[j], r0[j + 1]);
      } else {
        // The fragment's lower/upper triangles of a rotation-1 block, written in canonical indices.
        qa = q_of(r0[j + 1], r1[j + 1], r0[j]);
        qb = q_of(r1[j], r0[j], r1[j + 1]);
      }
      lo = std::min(lo, std::min(qa, qb));
      sum += qa + qb;
    }
  }
  const double count = 2.0 * (n - 1) * (n - 1);
  return {lo, sum / count};
}

int max_angle_rotation(const std::array<Vec2, 4>& quad) {
  const double a0 = quad_corner_angle(quad, 0), a1 = quad_corner_angle(quad, 1);
  const double a2 = quad_corner_angle(quad, 2), a3 = quad_corner_angle(quad, 3);
  return std::max(a1, a3) < std::max(a0, a2) ? 1 : 0;
}

} // namespace bsgen
