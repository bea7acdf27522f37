#include "bsgen/metrics/relative_length.hpp"

#include <cmath>

namespace bsgen {

double relative_length(const ScalarGrid& h, Vec2 p, Vec2 q) {
  const double len = distance(p, q);
  if (len == 0.0) return 0.0;
  const double mean = h.mean_along(p, q);
  return mean > 0.0 ? len / mean : INFINITY;
}

double position_error(const ScalarGrid& h, Vec2 p0, Vec2 x) {
  const double r = relative_length(h, p0, x);
  return r * r;
}

} // namespace bsgen
