#include "bsgen/metrics/quad_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "bsgen/mesh/quad_mesh.hpp"

namespace bsgen {

double quad_corner_angle(const std::array<Vec2, 4>& q, int k) {
  const Vec2 p = q[k];
  const Vec2 next = q[(k + 1) % 4] - p;
  const Vec2 prev = q[(k + 3) % 4] - p;
  if (norm2(next) == 0.0 || norm2(prev) == 0.0) return 0.0;
  double a = std::atan2(cross(next, prev), dot(next, prev));
  if (a < 0.0) a += 2.0 * std::numbers::pi;
  return a;
}

double blossom_quality(const std::array<Vec2, 4>& q) {
  constexpr double half_pi = 0.5 * std::numbers::pi;
  double worst = 0.0;
  for (int k = 0; k < 4; ++k)
    worst = std::max(worst, std::fabs(half_pi - quad_corner_angle(q, k)));
  return std::max(0.0, 1.0 - worst / half_pi);
}

double condition_quality(const std::array<Vec2, 4>& q) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const Vec2 out = q[(k + 1) % 4] - q[k];
    const Vec2 in = q[k] - q[(k + 3) % 4];
    const double denom = norm2(out) + norm2(in);
    if (norm2(out) == 0.0 || norm2(in) == 0.0) return 0.0;
    best = std::min(best, 2.0 * cross(out, in * -1.0) / denom);
  }
  return best;
}

std::vector<double> quad_blossom_quality(const QuadMesh& mesh) {
  std::vector<double> out(mesh.quads.size());
  for (std::size_t i = 0; i < mesh.quads.size(); ++i)
    out[i] = blossom_quality(mesh.corners(i));
  return out;
}

QuadQualityStats quad_quality_stats(const QuadMesh& mesh) {
  QuadQualityStats s;
  s.count = mesh.quads.size();
  if (s.count == 0) {
    s.min_blossom = s.mean_blossom = s.min_condition = s.mean_condition = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  s.min_blossom = s.min_condition = std::numeric_limits<double>::infinity();
  double sum_b = 0.0, sum_c = 0.0;
  for (std::size_t i = 0; i < s.count; ++i) {
    const auto c = mesh.corners(i);
    const double b = blossom_quality(c), k = condition_quality(c);
    s.min_blossom = std::min(s.min_blossom, b);
    s.min_condition = std::min(s.min_condition, k);
    sum_b += b;
    sum_c += k;
    if (!is_convex(c)) ++s.nonconvex;
    if (!is_simple_ccw_quad(c)) ++s.invalid;
  }
  s.mean_blossom = sum_b / static_cast<double>(s.count);
  s.mean_condition = sum_c / static_cast<double>(s.count);
  return s;
}

} // namespace bsgen
