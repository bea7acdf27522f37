#include "bsgen/metrics/quality.hpp"

#include <cmath>
#include <limits>

namespace bsgen {

double mean_ratio(Vec2 a, Vec2 b, Vec2 c) {
  const double sum_l2 = norm2(b - a) + norm2(c - b) + norm2(a - c);
  if (!(sum_l2 > 0.0)) return 0.0;
  const double area = 0.5 * orient2d(a, b, c);
  return 4.0 * std::sqrt(3.0) * area / sum_l2;
}

std::vector<double> triangle_quality(const OceanMesh& mesh) {
  const auto n = static_cast<std::ptrdiff_t>(mesh.triangles.size());
  std::vector<double> q(mesh.triangles.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    q[i] = mean_ratio(mesh.xy[t[0]], mesh.xy[t[1]], mesh.xy[t[2]]);
  }
  return q;
}

QualityStats quality_stats(const std::vector<double>& quality) {
  QualityStats s;
  double sum = 0.0;
  double lo = std::numeric_limits<double>::infinity();
  for (double v : quality) {
    if (std::isnan(v)) continue;
    ++s.count;
    sum += v;
    lo = std::fmin(lo, v);
    if (v < 0.0) ++s.inverted;
    const int bin = v <= 0.0 ? 0 : (v >= 1.0 ? 9 : static_cast<int>(v * 10.0));
    ++s.histogram[static_cast<std::size_t>(bin < 0 ? 0 : (bin > 9 ? 9 : bin))];
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.min = s.count ? lo : nan;
  s.mean = s.count ? sum / static_cast<double>(s.count) : nan;
  return s;
}

} // namespace bsgen
